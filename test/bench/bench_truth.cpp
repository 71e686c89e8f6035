// Truth propagation speed: one orbit at dt 0.1 s with all four torques and the IGRF at
// degree 13, reported as simulated seconds per wall-clock second (counter sim_s_per_s).
#include <benchmark/benchmark.h>

#include <memory>

#include "cubesat_adcs/config/yaml_config.h"
#include "cubesat_adcs/core/plant/plant_config.h"
#include "cubesat_adcs/core/plant/truth_dynamics.h"

namespace adcs {
namespace {

void BM_TruthOneOrbit(benchmark::State& state) {
  const MapParamSource cfg = loadConfigDirectory(ADCS_CONFIG_DIR);
  const PlantConfig plant = loadPlantConfig(cfg);
  const std::unique_ptr<Environment> env = makeEnvironment(plant);
  const double dt = plant.control_period_s;
  const double period = env->orbit().period_s();
  const long steps = static_cast<long>(period / dt);
  double simulated = 0.0;
  for (auto _ : state) {
    TruthDynamics truth(plant.spacecraft, plant.jets, plant.wheels, *env, TorqueSet::all(),
                        plant.mission.seed, plant.mission.physics_substeps);
    TruthState s = truth.initialState(0.0, plant.mission.initial_A_BN,
                                      plant.mission.initial_omega_BN_B, Vec4::Zero());
    const ActuatorCommand idle;
    for (long k = 0; k < steps; ++k) truth.step(s, dt, idle);
    benchmark::DoNotOptimize(s.omega_BN_B);
    simulated += steps * dt;
  }
  state.counters["sim_s_per_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["substeps"] = plant.mission.physics_substeps;
  state.counters["igrf_degree"] = plant.environment.igrf_degree;
}
BENCHMARK(BM_TruthOneOrbit)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();

}  // namespace
}  // namespace adcs
