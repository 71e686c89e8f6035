// Reproducible random streams: every random source (a sensor, the gusts, the dipole
// noise) owns a generator seeded from the run seed and the component's name, so that
// adding a component never changes the draws of another.
#pragma once

#include <cstdint>
#include <random>
#include <string>

namespace adcs {

/// 64-bit FNV-1a hash of a name (stable across compilers and runs, unlike std::hash).
std::uint64_t stableHash(const std::string& name);

/// Generator for component `component` of the run with seed `seed`.
std::mt19937_64 makeGenerator(std::uint64_t run_seed, const std::string& component);

/// Standard-normal draws, deterministic for a given generator state. Box-Muller on
/// 53-bit uniforms, so the sequence does not depend on the standard library's
/// distribution implementation.
class NormalSource {
 public:
  explicit NormalSource(std::mt19937_64 engine) : engine_(std::move(engine)) {}
  double normal();
  /// Uniform in [0, 1).
  double uniform();

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace adcs
