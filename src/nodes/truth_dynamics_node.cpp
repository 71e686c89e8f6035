#include "truth_dynamics_node.h"

#include <geometry_msgs/TransformStamped.h>
#include <rosgraph_msgs/Clock.h>

#include <chrono>

#include "cubesat_adcs/Disturbances.h"
#include "cubesat_adcs/TruthState.h"
#include "cubesat_adcs/WheelMeasurement.h"
#include "cubesat_adcs/core/common/frames.h"
#include "cubesat_adcs/core/common/rotations.h"
#include "cubesat_adcs/core/mission/simulation.h"

namespace adcs::nodes {

namespace {

geometry_msgs::TransformStamped frame(const ros::Time& stamp, const std::string& parent,
                                      const std::string& child, const Mat3& A_child_parent,
                                      const Vec3& origin_parent) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = stamp;
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.transform.translation = toMsg(origin_parent);
  t.transform.rotation = orientationMsg(A_child_parent);
  return t;
}

// A frame whose x axis is `x_B`, for drawing jets and wheels: rows are the frame's axes.
Mat3 frameWithX(const Vec3& x_B) {
  const Vec3 x = x_B.normalized();
  const Vec3 helper = std::abs(x.z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitX();
  const Vec3 y = helper.cross(x).normalized();
  Mat3 A;
  A.row(0) = x.transpose();
  A.row(1) = y.transpose();
  A.row(2) = x.cross(y).transpose();
  return A;
}

}  // namespace

TruthDynamicsNode::TruthDynamicsNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh),
      pnh_(pnh),
      config_(loadRosConfig(nh)),
      plant_(loadPlantConfig(config_)),
      clock_(makeTickClock(config_)),
      diagnostics_(nh, pnh),
      faults_(nh, "", plant_.mission.faults,
              {FaultKind::JET_STUCK_OFF, FaultKind::JET_STUCK_ON, FaultKind::WHEEL_FAILED},
              diagnostics_, "truth_dynamics") {
  const FlightConfig flight = loadFlightConfig(config_);
  environment_ = makeEnvironment(plant_);
  truth_ = std::make_unique<TruthDynamics>(plant_.spacecraft, plant_.jets, plant_.wheels,
                                           *environment_, plant_.environment.torques,
                                           plant_.mission.seed, plant_.mission.physics_substeps);
  state_ = truth_->initialState(0.0, plant_.mission.initial_A_BN, plant_.mission.initial_omega_BN_B,
                                plant_.mission.initial_h_rw_Nms);
  ticks_ = std::lround(
      missionDuration_s(plant_.mission, flight.modes, environment_->orbit().period_s()) /
      plant_.mission.control_period_s);
  std::vector<std::string> required{"gyro", "star_tracker", "estimator", "mode_manager",
                                    "allocator"};
  pnh_.param("required_nodes", required, required);
  required_.insert(required.begin(), required.end());

  clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
  state_pub_ = nh_.advertise<cubesat_adcs::TruthState>("sim/state", 10);
  disturbance_pub_ = nh_.advertise<cubesat_adcs::Disturbances>("sim/disturbances", 10);
  wheels_pub_ = nh_.advertise<cubesat_adcs::WheelMeasurement>("sensors/wheels", 10);
  applied_pub_ = nh_.advertise<cubesat_adcs::ActuatorCommand>("sim/applied_command", 10);
  inject_srv_ = nh_.advertiseService("sim/inject_fault", &TruthDynamicsNode::onInjectFault, this);
  command_sub_ = nh_.subscribe("actuators/command", 1000, &TruthDynamicsNode::onCommand, this,
                               ros::TransportHints().tcpNoDelay());
  ready_sub_ = nh_.subscribe("adcs/ready", 20, &TruthDynamicsNode::onReady, this);
  diagnostics_.setHardwareID("cubesat_adcs/truth");
  diagnostics_.add("lockstep", this, &TruthDynamicsNode::diagnose);
  publishStaticFrames();
  worker_ = std::thread(&TruthDynamicsNode::run, this);
}

TruthDynamicsNode::~TruthDynamicsNode() {
  stop_ = true;
  cv_.notify_all();
  if (worker_.joinable()) worker_.join();
}

void TruthDynamicsNode::onReady(const std_msgs::String::ConstPtr& msg) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    ready_.insert(msg->data);
  }
  cv_.notify_all();
}

void TruthDynamicsNode::onCommand(const cubesat_adcs::ActuatorCommand::ConstPtr& msg) {
  ActuatorCommand u;
  long k = -1;
  try {
    k = clock_.tickOf(msg->header.stamp);
    validateActuatorCommand(*msg);
    for (int i = 0; i < 4; ++i) {
      u.jet_on[static_cast<std::size_t>(i)] = msg->jet_on[static_cast<std::size_t>(i)];
      u.h_dot_rw_Nm(i) = msg->h_dot_rw[static_cast<std::size_t>(i)];
    }
  } catch (const BadMessage& e) {
    const std::lock_guard<std::mutex> lock(mutex_);
    ++rejected_commands_;
    ROS_WARN_THROTTLE(5.0, "truth_dynamics: rejected actuator command: %s", e.what());
    return;
  }
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (k == awaited_tick_ && received_) {
      ++rejected_commands_;
      ROS_WARN_THROTTLE(5.0, "truth_dynamics: a second actuator command for tick %ld (repeated)",
                        k);
      return;
    }
    if (k != awaited_tick_) {
      ++rejected_commands_;
      ROS_WARN_THROTTLE(
          5.0, "truth_dynamics: actuator command for tick %ld while at tick %ld (stale or future)",
          k, awaited_tick_);
      return;
    }
    received_ = u;
    received_wall_s_ = wallNow_s();
  }
  cv_.notify_all();
}

bool TruthDynamicsNode::onInjectFault(cubesat_adcs::InjectFault::Request& req,
                                      cubesat_adcs::InjectFault::Response& res) {
  using Srv = cubesat_adcs::InjectFault::Request;
  if (req.kind == Srv::STAR_TRACKER_BLACKOUT || req.kind == Srv::GYRO_BIAS_STEP) {
    const std::string service =
        req.kind == Srv::GYRO_BIAS_STEP ? "sim/gyro/inject_fault" : "sim/star_tracker/inject_fault";
    cubesat_adcs::InjectFault call;
    call.request = req;
    if (!ros::service::call(nh_.resolveName(service), call)) {
      res.accepted = false;
      res.reason = "kind: the sensor node's " + nh_.resolveName(service) + " did not answer";
      return true;
    }
    res = call.response;
    return true;
  }
  faults_.add(req, res);
  return true;
}

void TruthDynamicsNode::publishApplied(long k, const ActuatorCommand& u) {
  cubesat_adcs::ActuatorCommand m;
  m.header.stamp = clock_.stamp(k);
  m.header.frame_id = "body";
  Vec3 T_jets = Vec3::Zero();
  int open = 0;
  for (std::size_t j = 0; j < 4; ++j) {
    m.jet_on[j] = u.jet_on[j];
    m.h_dot_rw[j] = u.h_dot_rw_Nm(static_cast<int>(j));
    if (u.jet_on[j]) {
      T_jets += plant_.jets.torque_B.col(static_cast<int>(j));
      ++open;
    }
  }
  m.jet_torque_B = toMsg(T_jets);
  m.delivered_torque_B = toMsg(T_jets - plant_.wheels.A_rw * u.h_dot_rw_Nm);
  m.propellant_rate = open * plant_.jets.massFlowPerJet_kg_s();
  applied_pub_.publish(m);
}

bool TruthDynamicsNode::waitForGraph() {
  const double t0 = wallNow_s();
  double last_log = t0;
  std::unique_lock<std::mutex> lock(mutex_);
  while (ros::ok() && !stop_) {
    bool all = command_sub_.getNumPublishers() > 0;
    for (const auto& name : required_) all = all && ready_.count(name) != 0;
    if (all) return true;
    cv_.wait_for(lock, std::chrono::milliseconds(50));
    if (wallNow_s() - last_log > 5.0) {
      last_log = wallNow_s();
      std::string missing;
      for (const auto& name : required_) {
        if (ready_.count(name) == 0) missing += " " + name;
      }
      ROS_INFO("truth_dynamics: waiting for the graph:%s", missing.c_str());
    }
  }
  return false;
}

ActuatorCommand TruthDynamicsNode::commandFor(long k) {
  const double rf = plant_.mission.realtime_factor;
  const double deadline_pace = rf > 0.0 ? wall_start_s_ + clock_.time_s(k + 1) / rf : 0.0;
  std::unique_lock<std::mutex> lock(mutex_);
  const bool got =
      cv_.wait_for(lock, std::chrono::duration<double>(plant_.mission.command_timeout_s),
                   [&] { return received_.has_value() || !ros::ok() || stop_; });
  if (got && received_) {
    held_ = *received_;
    if (rf > 0.0 && received_wall_s_ > deadline_pace) {
      ++paced_late_commands_;
      ROS_WARN_THROTTLE(5.0,
                        "truth_dynamics: actuator command for tick %ld came %.3f s after its paced "
                        "tick (%ld late at realtime_factor %.1f)",
                        k, received_wall_s_ - deadline_pace, paced_late_commands_, rf);
    }
  } else if (ros::ok()) {
    ++late_commands_;
    ROS_WARN_THROTTLE(5.0,
                      "truth_dynamics: no actuator command for tick %ld within %.1f s: holding the "
                      "last one (%ld late)",
                      k, plant_.mission.command_timeout_s, late_commands_);
  }
  received_.reset();
  lock.unlock();
  if (rf > 0.0) {
    const double wait = deadline_pace - wallNow_s();
    if (wait > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
  }
  return held_;
}

void TruthDynamicsNode::publishTick(long k) {
  const ros::Time stamp = clock_.stamp(k);
  rosgraph_msgs::Clock c;
  c.clock = stamp;
  clock_pub_.publish(c);

  state_.t_s = clock_.time_s(k);
  const EnvironmentSample& e = truth_->environmentAt(state_.t_s);
  cubesat_adcs::TruthState s;
  s.header.stamp = stamp;
  s.header.frame_id = "eci";
  s.tick = static_cast<std::uint64_t>(k);
  s.A_BN = toArray(state_.A_BN);
  s.omega_BN_B = toMsg(state_.omega_BN_B);
  for (int i = 0; i < 4; ++i) s.h_rw[static_cast<std::size_t>(i)] = state_.h_rw_Nms(i);
  s.propellant_used = state_.propellant_used_kg;
  s.r_N.x = e.orbit.r_N.x();
  s.r_N.y = e.orbit.r_N.y();
  s.r_N.z = e.orbit.r_N.z();
  s.v_N = toMsg(e.orbit.v_N);
  s.true_anomaly = e.orbit.true_anomaly_rad;
  s.sun_dir_N = toMsg(e.sun_dir_N);
  s.lit_fraction = e.lit_fraction;
  s.b_N = toMsg(e.b_N_T);
  s.gmst = e.gmst_rad;

  cubesat_adcs::WheelMeasurement w;
  w.header = s.header;
  w.header.frame_id = "body";
  w.h_rw = s.h_rw;

  const DisturbanceTorques d = truth_->disturbances(state_);
  cubesat_adcs::Disturbances dm;
  dm.header = w.header;
  dm.gravity_gradient = toMsg(d.gg_B);
  dm.drag = toMsg(d.ad_B);
  dm.magnetic = toMsg(d.mf_B);
  dm.srp = toMsg(d.srp_B);
  dm.total = toMsg(d.total_B());
  dm.density = e.density_kg_m3;
  dm.gust_N = toMsg(e.gust_N);

  const Mat3 L = A_LN(e.orbit.r_N, e.orbit.v_N);
  tf_.sendTransform(
      {frame(stamp, "eci", "ecef", A_EN(e.gmst_rad), Vec3::Zero()),
       frame(stamp, "eci", "lvlh", L, e.orbit.r_N),
       frame(stamp, "eci", "sun", A_SN(e.sun_dir_N, L.row(1).transpose()), e.orbit.r_N),
       frame(stamp, "eci", "body", state_.A_BN, e.orbit.r_N)});
  wheels_pub_.publish(w);
  disturbance_pub_.publish(dm);
  state_pub_.publish(s);
}

void TruthDynamicsNode::publishStaticFrames() {
  const ros::Time stamp = clock_.stamp(0);
  std::vector<geometry_msgs::TransformStamped> frames;
  const ParamReader st(config_, "sensors/star_tracker");
  const Mat3 A_BS = st.mat3("a_b_s");
  frames.push_back(frame(stamp, "body", "star_tracker", A_BS.transpose(), Vec3::Zero()));
  for (int j = 0; j < 4; ++j) {
    frames.push_back(frame(stamp, "body", "jet_" + std::to_string(j + 1),
                           frameWithX(plant_.jets.direction_B[static_cast<std::size_t>(j)]),
                           plant_.jets.position_B[static_cast<std::size_t>(j)]));
    const Vec3 axis = plant_.wheels.A_rw.col(j);
    frames.push_back(
        frame(stamp, "body", "rw_" + std::to_string(j + 1), frameWithX(axis), 0.03 * axis));
  }
  static_tf_.sendTransform(frames);
}

void TruthDynamicsNode::run() {
  if (!waitForGraph()) return;
  ROS_INFO("truth_dynamics: graph ready, %ld ticks of %.3f s (realtime_factor %.1f)", ticks_,
           clock_.dt_s(), plant_.mission.realtime_factor);
  wall_start_s_ = wallNow_s();
  for (long k = 0; k < ticks_ && ros::ok() && !stop_; ++k) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      awaited_tick_ = k;
      current_tick_ = k;
    }
    publishTick(k);
    const double t = clock_.time_s(k);
    const ActuatorCommand u = faults_.at(t, clock_.dt_s()).applyToActuators(commandFor(k), t);
    publishApplied(k, u);
    truth_->step(state_, clock_.dt_s(), u);
    if (!(state_.omega_BN_B.allFinite() && state_.A_BN.allFinite())) {
      // Nothing sensible can follow: stop the mission without publishing the bad state.
      ROS_FATAL("truth_dynamics: the truth state became non-finite at tick %ld: mission aborted",
                k);
      ros::shutdown();
      return;
    }
    diagnostics_.update();
  }
  if (stop_) return;
  publishTick(ticks_);
  ROS_INFO(
      "truth_dynamics: mission complete at t = %.1f s (%ld commands held after the timeout, %ld "
      "after their paced tick, %ld rejected)",
      clock_.time_s(ticks_), late_commands_, paced_late_commands_, rejected_commands_);
  ros::shutdown();
}

void TruthDynamicsNode::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const double wall = wallNow_s() - wall_start_s_;
  stat.summary(late_commands_ == 0 && rejected_commands_ == 0 && paced_late_commands_ == 0
                   ? diagnostic_msgs::DiagnosticStatus::OK
                   : diagnostic_msgs::DiagnosticStatus::WARN,
               late_commands_ == 0 ? "lockstep" : "late actuator commands held");
  stat.add("tick", current_tick_);
  stat.add("sim time [s]", clock_.time_s(current_tick_));
  stat.add("late commands", late_commands_);
  stat.add("commands after their paced tick", paced_late_commands_);
  stat.add("rejected commands", rejected_commands_);
  stat.add("real-time factor", wall > 0.0 ? clock_.time_s(current_tick_) / wall : 0.0);
}

}  // namespace adcs::nodes
