#include "cubesat_adcs/core/mission/simulation.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "cubesat_adcs/core/frames/rotations.h"

namespace adcs {

FlightConfig loadFlightConfig(const ParamSource& source) {
  FlightConfig f;
  const ParamReader sensors(source, "sensors");
  f.gyro = loadGyroParams(sensors);
  f.star_tracker =
      loadStarTrackerParams(sensors, loadOrbitParams(ParamReader(source, "orbit")).earth_radius_m);
  f.estimator = loadEstimatorParams(ParamReader(source, "estimator"));
  const ParamReader control(source, "control");
  f.control = loadControlParams(control);
  f.modes = loadModeParams(control);
  f.allocation = loadAllocationParams(ParamReader(source, "allocation"));
  f.fault_detection = loadFaultDetectionParams(ParamReader(source, "allocation"));
  // The sensors run on the lockstep tick: check it here, so every node refuses such a
  // configuration at start-up, not only the ones that sample.
  const double dt = ParamReader(source, "mission").inRange("control_period_s", 1e-4, 10.0);
  const double per_tick = f.gyro.sample_rate_hz * dt;
  if (std::abs(per_tick - std::round(per_tick)) > 1e-9 || std::round(per_tick) < 1.0) {
    sensors.sub("gyro").fail(
        "sample_rate_hz",
        "must be a whole multiple of the control rate 1 / mission/control_period_s");
  }
  if (std::abs(f.star_tracker.rate_hz * dt - 1.0) > 1e-9) {
    sensors.sub("star_tracker")
        .fail("rate_hz",
              "the star tracker samples once per control tick: must be "
              "1 / mission/control_period_s");
  }
  return f;
}

double missionDuration_s(const MissionParams& mission, const ModeParams& modes,
                         double orbit_period_s) {
  if (mission.duration_s > 0.0) return mission.duration_s;
  return modes.detumble_coarse_duration_s + modes.detumble_fine_duration_s + 2.0 * orbit_period_s;
}

GyroSampler::GyroSampler(const GyroParams& params, std::uint64_t seed, double control_period_s)
    : gyro_(params, seed), samples_per_tick_(0) {
  const double n = params.sample_rate_hz * control_period_s;
  samples_per_tick_ = static_cast<int>(std::lround(n));
  if (samples_per_tick_ < 1 || std::abs(n - samples_per_tick_) > 1e-9) {
    throw std::invalid_argument(
        "sensors/gyro/sample_rate_hz: must be a whole multiple of the control rate 1 / "
        "mission/control_period_s");
  }
}

Vec3 GyroSampler::sample(const Vec3& omega_BN_B_true) {
  Vec3 sum = Vec3::Zero();
  for (int i = 0; i < samples_per_tick_; ++i) sum += gyro_.sample(omega_BN_B_true);
  return sum / samples_per_tick_;
}

MissionSimulation::MissionSimulation(const PlantConfig& plant, const FlightConfig& flight,
                                     ActuatorConfig actuators, std::uint64_t seed)
    : dt_(plant.mission.control_period_s),
      environment_([&] {
        PlantConfig p = plant;
        p.mission.seed = seed;
        return makeEnvironment(p);
      }()),
      truth_(plant.spacecraft, plant.jets, plant.wheels, *environment_, plant.environment.torques,
             seed, plant.mission.physics_substeps),
      truth_state_(truth_.initialState(0.0, plant.mission.initial_A_BN,
                                       plant.mission.initial_omega_BN_B,
                                       plant.mission.initial_h_rw_Nms)),
      gyro_(flight.gyro, seed, plant.mission.control_period_s),
      star_tracker_(flight.star_tracker, seed),
      estimator_(flight.estimator, plant.spacecraft.inertia_B),
      mode_manager_(flight.modes, flight.control, plant.spacecraft.inertia_B, plant.jets,
                    plant.wheels, actuators, flight.fault_detection, plant.mission.control_period_s,
                    OnboardGuidance(plant.orbit, plant.environment.sun,
                                    MissionClock::fromIso8601(plant.mission.epoch_utc)),
                    Mode::DETUMBLE_COARSE, 0.0),
      allocator_(plant.jets, plant.wheels, plant.spacecraft.inertia_B, flight.allocation),
      fdir_(plant.jets, flight.fault_detection, plant.mission.control_period_s),
      faults_(plant.mission.faults) {
  if (std::abs(star_tracker_.samplePeriod_s() - dt_) > 1e-9) {
    throw std::invalid_argument(
        "sensors/star_tracker/rate_hz: the star tracker samples once per control tick");
  }
}

TickRecord MissionSimulation::tick() {
  TickRecord r;
  // Sim time as an integer count of ticks, so it carries no accumulated round-off.
  const double t = tick_index_ * dt_;
  truth_state_.t_s = t;
  r.t_s = t;
  r.truth = truth_state_;
  r.environment = truth_.environmentAt(t);
  r.disturbances = truth_.disturbances(truth_state_);

  // Sim side: sensors sample the truth at t.
  r.omega_gyro_B = gyro_.sample(truth_state_.omega_BN_B) + faults_.gyroBias_rad_s(t);
  star_tracker_.setBlackout(faults_.starTrackerBlackout(t));
  r.star_tracker =
      star_tracker_.measure(truth_state_.A_BN, r.environment.sun_dir_N, r.environment.orbit.r_N);
  const Vec4 h_measured = truth_state_.h_rw_Nms;

  // Flight side: estimator, mode manager, allocator.
  r.estimate = estimator_.update(t, tick_index_ == 0 ? 0.0 : dt_, r.omega_gyro_B, &r.star_tracker,
                                 last_T_p_B_);
  r.command = mode_manager_.update(r.estimate, h_measured);
  AllocatorInput in;
  in.config = r.command.actuators;
  in.desaturating = r.command.desaturate;
  in.T_c_B = r.command.T_c_B;
  in.omega_BN_B = r.estimate.omega_BN_B;
  in.h_rw_Nms = h_measured;
  in.dt_s = dt_;
  r.fault_events = fdir_.beforeAllocation(r.estimate.d_est_B, h_measured, allocator_);
  r.actuators = allocator_.allocate(in);
  fdir_.afterAllocation(r.actuators);
  last_T_p_B_ = r.actuators.T_p_B;

  r.true_error_angle_rad = r.command.target == PointingTarget::NONE
                               ? std::numeric_limits<double>::quiet_NaN()
                               : errorAngle(truth_state_.A_BN, r.command.A_TN);
  r.estimation_error_rad = r.estimate.attitude_valid
                               ? errorAngle(r.estimate.A_BN, truth_state_.A_BN)
                               : std::numeric_limits<double>::quiet_NaN();

  // Truth integrates to t + dt with the command held.
  ActuatorCommand u;
  u.jet_on = r.actuators.jet_on;
  u.h_dot_rw_Nm = r.actuators.h_dot_rw_Nm;
  truth_.step(truth_state_, dt_, faults_.applyToActuators(u, t));
  ++tick_index_;
  return r;
}

}  // namespace adcs
