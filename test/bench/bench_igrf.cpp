// Google Benchmark of the IGRF-14 field evaluation (called once per truth-dynamics step).
#include <benchmark/benchmark.h>

#include <string>

#include "cubesat_adcs/core/plant/igrf.h"

#ifndef ADCS_CONFIG_DIR
#error "ADCS_CONFIG_DIR (the project's config directory) must be defined by the build"
#endif

namespace adcs {
namespace {

/// IGRF reference radius 6371.2 km (docs/model.md "Perturbation torques").
constexpr double kIgrfRadius_m = 6371.2e3;

IgrfModel loadModel() {
  return IgrfModel::fromFile(std::string(ADCS_CONFIG_DIR) + "/data/igrf14coeffs.txt",
                             kIgrfRadius_m);
}

void BM_IgrfFieldEcef(benchmark::State& state) {
  const IgrfModel model = loadModel();
  const IgrfCoefficients c = model.coefficientsAt(2024.73, static_cast<int>(state.range(0)));
  Vec3 r_E(5000e3, -3000e3, 3900e3);
  for (auto _ : state) {
    benchmark::DoNotOptimize(r_E);
    Vec3 b = model.fieldEcef(c, r_E);
    benchmark::DoNotOptimize(b);
    r_E.x() += 1.0;
  }
}
BENCHMARK(BM_IgrfFieldEcef)->Arg(1)->Arg(8)->Arg(13);

void BM_IgrfCoefficientsAt(benchmark::State& state) {
  const IgrfModel model = loadModel();
  double year = 2024.73;
  for (auto _ : state) {
    benchmark::DoNotOptimize(year);
    IgrfCoefficients c = model.coefficientsAt(year, 13);
    benchmark::DoNotOptimize(c);
  }
}
BENCHMARK(BM_IgrfCoefficientsAt);

}  // namespace
}  // namespace adcs
