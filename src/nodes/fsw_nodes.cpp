#include "fsw_nodes.h"

#include <geometry_msgs/TransformStamped.h>

#include <cmath>
#include <limits>

namespace adcs::nodes {

namespace {
// Deep enough that a replay at many times real time loses nothing (the lockstep needs 2).
constexpr std::uint32_t kQueue = 1000;

std::uint8_t toMsg(AttitudeSource s) { return static_cast<std::uint8_t>(s); }

void checkUnit(const Vec3& v, const char* field) {
  if (std::abs(v.norm() - 1.0) > 1e-6) throw BadMessage(std::string(field) + ": not a unit vector");
}
}  // namespace

cubesat_adcs::AttitudeEstimate toMsg(const AttitudeEstimate& e, const ros::Time& stamp) {
  cubesat_adcs::AttitudeEstimate m;
  m.header.stamp = stamp;
  m.header.frame_id = "eci";
  m.attitude_valid = e.attitude_valid;
  m.source = toMsg(e.attitude_source);
  m.A_BN = toArray(e.A_BN);
  m.orientation = orientationMsg(e.A_BN);
  m.omega_BN_B = nodes::toMsg(e.omega_BN_B);
  m.omega_gyro_B = nodes::toMsg(e.omega_gyro_B);
  m.disturbance_B = nodes::toMsg(e.d_est_B);
  m.time_since_fix = std::isfinite(e.time_since_fix_s) ? e.time_since_fix_s : -1.0;
  return m;
}

AttitudeEstimate fromMsg(const cubesat_adcs::AttitudeEstimate& m, double t_s) {
  AttitudeEstimate e;
  e.t_s = t_s;
  e.attitude_valid = m.attitude_valid;
  if (m.source > cubesat_adcs::AttitudeEstimate::SOURCE_GYRO_PROPAGATION) {
    throw BadMessage("source: unknown value " + std::to_string(m.source));
  }
  e.attitude_source = static_cast<AttitudeSource>(m.source);
  e.A_BN = m.attitude_valid ? dcmFromArray(m.A_BN, "A_BN") : Mat3::Identity();
  e.omega_BN_B = nodes::fromMsg(m.omega_BN_B, "omega_BN_B");
  e.omega_gyro_B = nodes::fromMsg(m.omega_gyro_B, "omega_gyro_B");
  e.d_est_B = nodes::fromMsg(m.disturbance_B, "disturbance_B");
  e.time_since_fix_s =
      m.time_since_fix < 0.0 ? std::numeric_limits<double>::infinity() : m.time_since_fix;
  return e;
}

void validateGyro(const sensor_msgs::Imu& m) {
  nodes::fromMsg(m.angular_velocity, "angular_velocity");
  nodes::fromMsg(m.linear_acceleration, "linear_acceleration");
  const Eigen::Vector4d q(m.orientation.x, m.orientation.y, m.orientation.z, m.orientation.w);
  if (!q.allFinite()) throw BadMessage("orientation: non-finite component");
  for (const auto* cov : {&m.orientation_covariance, &m.angular_velocity_covariance,
                          &m.linear_acceleration_covariance}) {
    for (double c : *cov) {
      if (!std::isfinite(c)) throw BadMessage("covariance: non-finite element");
    }
  }
}

void validateStarTracker(const cubesat_adcs::StarTrackerMeasurement& m) {
  for (std::size_t i = 0; i < 3; ++i) {
    const Vec3 v = nodes::fromMsg(m.v_N[i], "v_N");
    const Vec3 s = nodes::fromMsg(m.s_B[i], "s_B");
    if (m.valid) {
      checkUnit(v, "v_N");
      checkUnit(s, "s_B");
    }
  }
}

void validateAttitude(const cubesat_adcs::AttitudeEstimate& m) {
  fromMsg(m, 0.0);
  for (double a : m.A_BN) {
    if (!std::isfinite(a)) throw BadMessage("A_BN: non-finite element");
  }
  if (!std::isfinite(m.time_since_fix)) throw BadMessage("time_since_fix: not finite");
  const Eigen::Vector4d q(m.orientation.x, m.orientation.y, m.orientation.z, m.orientation.w);
  if (!q.allFinite() || std::abs(q.norm() - 1.0) > 1e-6)
    throw BadMessage("orientation: not a unit quaternion");
}

void validateWheels(const cubesat_adcs::WheelMeasurement& m) {
  for (double h : m.h_rw) {
    if (!std::isfinite(h)) throw BadMessage("h_rw: non-finite element");
  }
}

void validateTorqueCommand(const cubesat_adcs::TorqueCommand& m) {
  nodes::fromMsg(m.torque_B, "torque_B");
  if (m.actuators > cubesat_adcs::TorqueCommand::ACTUATORS_WHEELS_AND_JETS) {
    throw BadMessage("actuators: unknown value " + std::to_string(m.actuators));
  }
  if (m.mode >= kModeCount) throw BadMessage("mode: unknown value " + std::to_string(m.mode));
  if (m.target > cubesat_adcs::TorqueCommand::TARGET_LVLH) {
    throw BadMessage("target: unknown value " + std::to_string(m.target));
  }
  dcmFromArray(m.A_TN, "A_TN");
  // NaN means "no error known" (no target, or no attitude yet); else an angle in [0, pi].
  if (!std::isnan(m.error_angle) && !(m.error_angle >= 0.0 && m.error_angle <= kPi + 1e-9)) {
    throw BadMessage("error_angle: must be in [0, pi] rad or NaN");
  }
}

// ---------------------------------------------------------------- estimator
EstimatorNode::EstimatorNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : config_(loadNodeConfig(nh)),
      clock_(config_.clock),
      diagnostics_(nh, pnh),
      gyro_in_(nh, "sensors/gyro", kQueue, clock_, health_, "estimator", validateGyro),
      st_in_(nh, "sensors/star_tracker", kQueue, clock_, health_, "estimator", validateStarTracker),
      command_in_(nh, "actuators/command", kQueue, clock_, health_, "estimator",
                  validateActuatorCommand),
      sync_(gyro_in_.out(), st_in_.out(), kQueue),
      watchdog_(nh, pnh, health_, diagnostics_, "estimator") {
  const PlantConfig& plant = config_.plant;
  const FlightConfig& flight = config_.flight;
  estimator_ = std::make_unique<AttitudeEstimator>(flight.estimator, plant.spacecraft.inertia_B);
  pnh.param("command_wait_ticks", command_wait_ticks_, command_wait_ticks_);
  if (command_wait_ticks_ < 0) {
    throw ConfigError(pnh.resolveName("command_wait_ticks") + ": must not be negative");
  }
  sync_.registerCallback(&EstimatorNode::onSensors, this);
  command_in_.out().registerCallback(&EstimatorNode::onCommand, this);
  pub_ = nh.advertise<cubesat_adcs::AttitudeEstimate>("fsw/attitude", kQueue);
  diagnostics_.setHardwareID("cubesat_adcs/estimator");
  diagnostics_.add("inputs",
                   [this](diagnostic_updater::DiagnosticStatusWrapper& s) { health_.report(s); });
  diagnostics_.add("attitude", [this](diagnostic_updater::DiagnosticStatusWrapper& s) {
    const AttitudeEstimate& e = estimator_->estimate();
    s.summary(e.attitude_valid ? diagnostic_msgs::DiagnosticStatus::OK
                               : diagnostic_msgs::DiagnosticStatus::WARN,
              e.attitude_source == AttitudeSource::STAR_TRACKER       ? "star tracker"
              : e.attitude_source == AttitudeSource::GYRO_PROPAGATION ? "gyro propagation"
                                                                      : "no attitude");
    s.add("time since fix [s]", e.time_since_fix_s);
    s.add("rejected star fixes", estimator_->rejectedFixCount());
  });
  ready_ = std::make_unique<ReadyAnnouncer>(
      nh, "estimator",
      std::vector<ros::Subscriber>{gyro_in_.subscriber(), st_in_.subscriber(),
                                   command_in_.subscriber()});
}

void EstimatorNode::onSensors(const sensor_msgs::Imu::ConstPtr& gyro,
                              const cubesat_adcs::StarTrackerMeasurement::ConstPtr& st) {
  try {
    const long k = clock_.tickOf(gyro->header.stamp);
    if (k <= last_tick_ || pending_.count(k) != 0) {
      throw BadMessage("header.stamp: tick " + std::to_string(k) + " is stale or repeated");
    }
    pending_[k] = {*gyro, *st};
  } catch (const std::invalid_argument& e) {
    health_.reject("estimator", "sensor samples", e);
  }
  drain();
}

void EstimatorNode::onCommand(const cubesat_adcs::ActuatorCommand::ConstPtr& msg) {
  try {
    const long k = clock_.tickOf(msg->header.stamp);
    delivered_[k] = nodes::fromMsg(msg->delivered_torque_B, "delivered_torque_B");
  } catch (const std::invalid_argument& e) {
    health_.reject("estimator", "actuator command", e);
  }
  drain();
}

void EstimatorNode::drain() {
  while (!pending_.empty()) {
    const long k = pending_.begin()->first;
    Vec3 T_p = last_T_p_B_;
    const auto it = delivered_.find(k - 1);
    if (it != delivered_.end()) {
      T_p = it->second;
    } else if (last_tick_ >= 0 && static_cast<long>(pending_.size()) <= command_wait_ticks_) {
      return;  // the previous tick's command is still on its way
    }
    const auto sample = pending_.begin()->second;
    pending_.erase(pending_.begin());
    process(k, sample.first, sample.second, T_p);
  }
  while (!delivered_.empty() && delivered_.begin()->first < last_tick_)
    delivered_.erase(delivered_.begin());
}

void EstimatorNode::process(long k, const sensor_msgs::Imu& gyro,
                            const cubesat_adcs::StarTrackerMeasurement& st, const Vec3& T_p_B) {
  try {
    const Vec3 w = nodes::fromMsg(gyro.angular_velocity, "sensors/gyro.angular_velocity");
    StarTrackerMeasurement m;
    m.valid = st.valid;
    m.sun_in_fov = st.sun_in_fov;
    m.earth_in_fov = st.earth_in_fov;
    for (std::size_t i = 0; i < 3; ++i) {
      m.v_N[i] = nodes::fromMsg(st.v_N[i], "sensors/star_tracker.v_N");
      m.s_B[i] = nodes::fromMsg(st.s_B[i], "sensors/star_tracker.s_B");
      if (m.valid) {
        checkUnit(m.v_N[i], "sensors/star_tracker.v_N");
        checkUnit(m.s_B[i], "sensors/star_tracker.s_B");
      }
    }
    const double t = clock_.time_s(k);
    const double dt = last_tick_ < 0 ? 0.0 : (k - last_tick_) * clock_.dt_s();
    const AttitudeEstimate e = estimator_->update(t, dt, w, &m, T_p_B);
    last_tick_ = k;
    last_T_p_B_ = T_p_B;
    pub_.publish(toMsg(e, gyro.header.stamp));
    if (e.attitude_valid) {
      geometry_msgs::TransformStamped tf;
      tf.header.stamp = gyro.header.stamp;
      tf.header.frame_id = "eci";
      tf.child_frame_id = "body_est";
      tf.transform.rotation = orientationMsg(e.A_BN);
      tf.transform.translation.x = 0.0;
      tf_.sendTransform(tf);
    }
    ++health_.accepted;
  } catch (const std::invalid_argument& e) {
    health_.reject("estimator", "tick " + std::to_string(k), e);
  }
  diagnostics_.update();
}

// ---------------------------------------------------------------- mode manager
ModeManagerNode::ModeManagerNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : config_(loadNodeConfig(nh)),
      clock_(config_.clock),
      diagnostics_(nh, pnh),
      att_in_(nh, "fsw/attitude", kQueue, clock_, health_, "mode_manager", validateAttitude),
      wheel_in_(nh, "sensors/wheels", kQueue, clock_, health_, "mode_manager", validateWheels),
      sync_(att_in_.out(), wheel_in_.out(), kQueue),
      watchdog_(nh, pnh, health_, diagnostics_, "mode_manager") {
  const PlantConfig& plant = config_.plant;
  const FlightConfig& flight = config_.flight;
  std::string actuators = "wheels_and_jets";
  pnh.param<std::string>("actuators", actuators, actuators);
  ActuatorConfig which;
  try {
    which = parseActuatorConfig(actuators);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(pnh.resolveName("actuators") + ": " + e.what());
  }
  manager_ = std::make_unique<ModeManager>(
      flight.modes, flight.control, plant.spacecraft.inertia_B, plant.jets, plant.wheels, which,
      flight.fault_detection, plant.mission.control_period_s,
      OnboardGuidance(plant.orbit, plant.environment.sun,
                      MissionClock::fromIso8601(plant.mission.epoch_utc)),
      Mode::DETUMBLE_COARSE, 0.0);
  sync_.registerCallback(&ModeManagerNode::onInputs, this);
  command_pub_ = nh.advertise<cubesat_adcs::TorqueCommand>("fsw/torque_command", kQueue);
  mode_pub_ = nh.advertise<cubesat_adcs::ModeStatus>("fsw/mode", 10, true);
  set_mode_srv_ = nh.advertiseService("fsw/set_mode", &ModeManagerNode::onSetMode, this);
  status_srv_ = nh.advertiseService("fsw/get_status", &ModeManagerNode::onGetStatus, this);
  last_status_.header.stamp = clock_.stamp(0);
  last_status_.mode = static_cast<std::uint8_t>(manager_->mode());
  last_status_.mode_name = modeName(manager_->mode());
  last_status_.previous_mode = last_status_.mode;
  last_status_.reason = "initial mode";  // published with the first input (tick 0)
  diagnostics_.setHardwareID("cubesat_adcs/mode_manager");
  diagnostics_.add("inputs",
                   [this](diagnostic_updater::DiagnosticStatusWrapper& s) { health_.report(s); });
  diagnostics_.add("mode", [this](diagnostic_updater::DiagnosticStatusWrapper& s) {
    s.summary(manager_->mode() == Mode::SAFE ? diagnostic_msgs::DiagnosticStatus::WARN
                                             : diagnostic_msgs::DiagnosticStatus::OK,
              modeName(manager_->mode()));
    s.add("time in mode [s]", manager_->machine().timeInMode(last_t_s_));
    s.add("error angle [deg]", last_error_rad_ * kRadToDeg);
    s.add("actuator fault detected", manager_->stuckJetDetector().faultDetected());
  });
  ready_ = std::make_unique<ReadyAnnouncer>(
      nh, "mode_manager",
      std::vector<ros::Subscriber>{att_in_.subscriber(), wheel_in_.subscriber()});
}

void ModeManagerNode::publishTransition(const Transition& t, bool commanded) {
  last_status_.header.stamp = clock_.stamp(std::lround(t.t_s / clock_.dt_s()));
  last_status_.previous_mode = static_cast<std::uint8_t>(t.from);
  last_status_.mode = static_cast<std::uint8_t>(t.to);
  last_status_.mode_name = modeName(t.to);
  last_status_.reason = t.reason;
  last_status_.commanded = commanded;
  mode_pub_.publish(last_status_);
  ROS_INFO("mode_manager: t=%.1f s %s -> %s%s: %s", t.t_s, modeName(t.from), modeName(t.to),
           commanded ? " (commanded)" : "", t.reason.c_str());
}

void ModeManagerNode::onInputs(const cubesat_adcs::AttitudeEstimate::ConstPtr& att,
                               const cubesat_adcs::WheelMeasurement::ConstPtr& wheels) {
  try {
    const long k = clock_.tickOf(att->header.stamp);
    if (k <= last_tick_)
      throw BadMessage("header.stamp: tick " + std::to_string(k) + " is stale or repeated");
    const AttitudeEstimate e = fromMsg(*att, clock_.time_s(k));
    Vec4 h;
    for (int i = 0; i < 4; ++i) h(i) = wheels->h_rw[static_cast<std::size_t>(i)];
    if (!h.allFinite()) throw BadMessage("sensors/wheels.h_rw: non-finite element");
    if (last_tick_ < 0 && k == 0) {
      mode_pub_.publish(last_status_);
    } else if (last_tick_ < 0) {
      // Joining a running mission (a respawned node): resume from the current state.
      publishTransition(manager_->resume(e, h), false);
    }
    last_tick_ = k;
    last_t_s_ = e.t_s;
    const TorqueCommand c = manager_->update(e, h);
    ++ticks_;
    last_error_rad_ = c.error_angle_rad;
    if (c.transition) publishTransition(*c.transition, false);
    cubesat_adcs::TorqueCommand m;
    m.header.stamp = att->header.stamp;
    m.header.frame_id = "body";
    m.mode = static_cast<std::uint8_t>(c.mode);
    m.torque_B = nodes::toMsg(c.T_c_B);
    m.actuators = c.actuators == ActuatorConfig::kJets
                      ? cubesat_adcs::TorqueCommand::ACTUATORS_JETS
                      : cubesat_adcs::TorqueCommand::ACTUATORS_WHEELS_AND_JETS;
    m.desaturate = c.desaturate;
    m.target = static_cast<std::uint8_t>(c.target);
    m.A_TN = toArray(c.A_TN);
    m.error_angle = c.error_angle_rad;
    m.sunlit = c.sunlit;
    m.pericenter_crossed = c.pericenter_crossed;
    command_pub_.publish(m);
    ++health_.accepted;
  } catch (const std::invalid_argument& e) {
    health_.reject("mode_manager", "inputs", e);
  }
  diagnostics_.update();
}

bool ModeManagerNode::onSetMode(cubesat_adcs::SetMode::Request& req,
                                cubesat_adcs::SetMode::Response& res) {
  if (req.mode >= kModeCount) {
    res.accepted = false;
    res.reason = "mode " + std::to_string(req.mode) + " is not a mode (0.." +
                 std::to_string(kModeCount - 1) + ")";
  } else {
    const CommandResult r = manager_->command(static_cast<Mode>(req.mode));
    res.accepted = r.accepted;
    res.reason = r.reason;
    if (r.transition) publishTransition(*r.transition, true);
  }
  res.mode = static_cast<std::uint8_t>(manager_->mode());
  ROS_INFO("mode_manager: set_mode %u %s: %s", req.mode, res.accepted ? "accepted" : "refused",
           res.reason.c_str());
  return true;
}

bool ModeManagerNode::onGetStatus(cubesat_adcs::GetStatus::Request&,
                                  cubesat_adcs::GetStatus::Response& res) {
  res.status = last_status_;
  res.time_in_mode = manager_->machine().timeInMode(last_t_s_);
  res.error_angle = last_error_rad_;
  res.ticks = static_cast<std::uint64_t>(ticks_);
  return true;
}

// ---------------------------------------------------------------- allocator
AllocatorNode::AllocatorNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : config_(loadNodeConfig(nh)),
      clock_(config_.clock),
      diagnostics_(nh, pnh),
      cmd_in_(nh, "fsw/torque_command", kQueue, clock_, health_, "allocator",
              validateTorqueCommand),
      att_in_(nh, "fsw/attitude", kQueue, clock_, health_, "allocator", validateAttitude),
      wheel_in_(nh, "sensors/wheels", kQueue, clock_, health_, "allocator", validateWheels),
      sync_(cmd_in_.out(), att_in_.out(), wheel_in_.out(), kQueue),
      watchdog_(nh, pnh, health_, diagnostics_, "allocator") {
  const PlantConfig& plant = config_.plant;
  const FlightConfig& flight = config_.flight;
  allocator_ = std::make_unique<Allocator>(plant.jets, plant.wheels, plant.spacecraft.inertia_B,
                                           flight.allocation);
  fdir_ = std::make_unique<AllocatorFdir>(plant.jets, flight.fault_detection,
                                          plant.mission.control_period_s);
  sync_.registerCallback(&AllocatorNode::onInputs, this);
  pub_ = nh.advertise<cubesat_adcs::ActuatorCommand>("actuators/command", kQueue);
  diagnostics_.setHardwareID("cubesat_adcs/allocator");
  diagnostics_.add("inputs",
                   [this](diagnostic_updater::DiagnosticStatusWrapper& s) { health_.report(s); });
  diagnostics_.add("propellant", [this](diagnostic_updater::DiagnosticStatusWrapper& s) {
    s.summary(diagnostic_msgs::DiagnosticStatus::OK, "commanded propellant");
    s.add("commanded propellant [g]", propellant_commanded_kg_ * 1e3);
  });
  diagnostics_.add("actuator health", this, &AllocatorNode::diagnoseActuators);
  ready_ = std::make_unique<ReadyAnnouncer>(
      nh, "allocator",
      std::vector<ros::Subscriber>{cmd_in_.subscriber(), att_in_.subscriber(),
                                   wheel_in_.subscriber()});
}

void AllocatorNode::onInputs(const cubesat_adcs::TorqueCommand::ConstPtr& cmd,
                             const cubesat_adcs::AttitudeEstimate::ConstPtr& att,
                             const cubesat_adcs::WheelMeasurement::ConstPtr& wheels) {
  try {
    const long k = clock_.tickOf(cmd->header.stamp);
    if (k <= last_tick_)
      throw BadMessage("header.stamp: tick " + std::to_string(k) + " is stale or repeated");
    AllocatorInput in;
    if (cmd->actuators > cubesat_adcs::TorqueCommand::ACTUATORS_WHEELS_AND_JETS) {
      throw BadMessage("fsw/torque_command.actuators: unknown value");
    }
    in.config = cmd->actuators == cubesat_adcs::TorqueCommand::ACTUATORS_JETS
                    ? ActuatorConfig::kJets
                    : ActuatorConfig::kWheelsAndJets;
    in.desaturating = cmd->desaturate;
    in.T_c_B = nodes::fromMsg(cmd->torque_B, "fsw/torque_command.torque_B");
    in.omega_BN_B = nodes::fromMsg(att->omega_BN_B, "fsw/attitude.omega_BN_B");
    for (int i = 0; i < 4; ++i) in.h_rw_Nms(i) = wheels->h_rw[static_cast<std::size_t>(i)];
    if (!in.h_rw_Nms.allFinite()) throw BadMessage("sensors/wheels.h_rw: non-finite element");
    in.dt_s = clock_.dt_s();
    const Vec3 d_est_B = nodes::fromMsg(att->disturbance_B, "fsw/attitude.disturbance_B");
    for (const std::string& event : fdir_->beforeAllocation(d_est_B, in.h_rw_Nms, *allocator_)) {
      ROS_WARN("allocator: t=%.1f s fault detection: %s", clock_.time_s(k), event.c_str());
      fault_events_.push_back("t=" + std::to_string(clock_.time_s(k)) + " s: " + event);
      diagnostics_.force_update();
    }
    const AllocatorOutput out = allocator_->allocate(in);
    fdir_->afterAllocation(out);
    last_tick_ = k;
    propellant_commanded_kg_ += out.propellant_rate_kg_s * in.dt_s;
    cubesat_adcs::ActuatorCommand m;
    m.header.stamp = cmd->header.stamp;
    m.header.frame_id = "body";
    for (std::size_t i = 0; i < 4; ++i) {
      m.jet_on[i] = out.jet_on[i];
      m.h_dot_rw[i] = out.h_dot_rw_Nm(static_cast<int>(i));
    }
    m.jet_torque_B = nodes::toMsg(out.T_jets_B);
    m.delivered_torque_B = nodes::toMsg(out.T_p_B);
    m.propellant_rate = out.propellant_rate_kg_s;
    pub_.publish(m);
    ++health_.accepted;
  } catch (const std::invalid_argument& e) {
    health_.reject("allocator", "inputs", e);
  }
  diagnostics_.update();
}

void AllocatorNode::diagnoseActuators(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  std::string jets, wheels;
  for (int i = 0; i < 4; ++i) {
    if (allocator_->jetsStuckOn()[static_cast<std::size_t>(i)])
      jets += " jet_" + std::to_string(i + 1);
    if (allocator_->wheelsFailed()[static_cast<std::size_t>(i)])
      wheels += " rw_" + std::to_string(i + 1);
  }
  if (jets.empty() && wheels.empty()) {
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "all actuators healthy");
  } else {
    stat.summary(allocator_->wheelsUsable() ? diagnostic_msgs::DiagnosticStatus::WARN
                                            : diagnostic_msgs::DiagnosticStatus::ERROR,
                 "accommodating actuator faults:" + jets + wheels);
  }
  stat.add("jets stuck open", jets.empty() ? "none" : jets.substr(1));
  stat.add("wheels failed", wheels.empty() ? "none" : wheels.substr(1));
  stat.add("wheels usable", allocator_->wheelsUsable());
  stat.add("stuck-jet threshold [N m]", fdir_->jets().threshold_Nm());
  for (std::size_t i = 0; i < fault_events_.size(); ++i)
    stat.add("event " + std::to_string(i + 1), fault_events_[i]);
}

}  // namespace adcs::nodes
