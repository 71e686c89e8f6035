#include "sensor_nodes.h"

#include <sensor_msgs/Imu.h>

#include "cubesat_adcs/StarTrackerMeasurement.h"

namespace adcs::nodes {

void validateTruthState(const cubesat_adcs::TruthState& m) {
  dcmFromArray(m.A_BN, "A_BN");
  fromMsg(m.omega_BN_B, "omega_BN_B");
  for (double h : m.h_rw) {
    if (!std::isfinite(h)) throw BadMessage("h_rw: non-finite element");
  }
  if (!(std::isfinite(m.propellant_used) && m.propellant_used >= 0.0)) {
    throw BadMessage("propellant_used: must be finite and non-negative");
  }
  const Vec3 r(m.r_N.x, m.r_N.y, m.r_N.z);
  if (!r.allFinite()) throw BadMessage("r_N: non-finite component");
  if (r.norm() < 6.0e6) throw BadMessage("r_N: inside the Earth");
  fromMsg(m.v_N, "v_N");
  if (!std::isfinite(m.true_anomaly)) throw BadMessage("true_anomaly: not finite");
  const Vec3 sun = fromMsg(m.sun_dir_N, "sun_dir_N");
  if (std::abs(sun.norm() - 1.0) > 1e-6) throw BadMessage("sun_dir_N: not a unit vector");
  if (!(m.lit_fraction >= 0.0 && m.lit_fraction <= 1.0))
    throw BadMessage("lit_fraction: outside [0, 1]");
  fromMsg(m.b_N, "b_N");
  if (!std::isfinite(m.gmst)) throw BadMessage("gmst: not finite");
}

GyroNode::GyroNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : config_(loadNodeConfig(nh)),
      clock_(config_.clock),
      diagnostics_(nh, pnh),
      input_(nh, "sim/state", 100, clock_, health_, "gyro", validateTruthState),
      watchdog_(nh, pnh, health_, diagnostics_, "gyro"),
      faults_(nh, "sim/gyro/inject_fault", config_.plant.mission.faults,
              {FaultKind::GYRO_BIAS_STEP}, diagnostics_, "gyro") {
  const PlantConfig& plant = config_.plant;
  const FlightConfig& flight = config_.flight;
  gyro_ = std::make_unique<GyroSampler>(flight.gyro, plant.mission.seed,
                                        plant.mission.control_period_s);
  // Noise of the averaged output: ARW / sqrt(t_s) / sqrt(samples per tick) = ARW / sqrt(dt).
  sigma_rad_s_ = flight.gyro.arw_rad_sqrt_s / std::sqrt(plant.mission.control_period_s);
  pub_ = nh.advertise<sensor_msgs::Imu>("sensors/gyro", 10);
  input_.out().registerCallback(&GyroNode::onState, this);
  diagnostics_.setHardwareID("cubesat_adcs/gyro");
  diagnostics_.add("inputs",
                   [this](diagnostic_updater::DiagnosticStatusWrapper& s) { health_.report(s); });
  ready_ = std::make_unique<ReadyAnnouncer>(nh, "gyro",
                                            std::vector<ros::Subscriber>{input_.subscriber()});
}

void GyroNode::onState(const cubesat_adcs::TruthState::ConstPtr& msg) {
  const long k = clock_.tickOf(msg->header.stamp);  // admitted by the gate
  const double t = clock_.time_s(k);
  const Vec3 m = gyro_->sample(fromMsg(msg->omega_BN_B, "omega_BN_B")) +
                 faults_.at(t, clock_.dt_s()).gyroBias_rad_s(t);
  sensor_msgs::Imu imu;
  imu.header.stamp = msg->header.stamp;
  imu.header.frame_id = "body";
  imu.orientation_covariance[0] = -1.0;          // REP 145: no orientation
  imu.linear_acceleration_covariance[0] = -1.0;  // no accelerometer
  imu.angular_velocity = toMsg(m);
  for (int i = 0; i < 3; ++i)
    imu.angular_velocity_covariance[static_cast<std::size_t>(4 * i)] = sigma_rad_s_ * sigma_rad_s_;
  pub_.publish(imu);
  ++health_.accepted;
  diagnostics_.update();
}

StarTrackerNode::StarTrackerNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : config_(loadNodeConfig(nh)),
      clock_(config_.clock),
      diagnostics_(nh, pnh),
      input_(nh, "sim/state", 100, clock_, health_, "star_tracker", validateTruthState),
      watchdog_(nh, pnh, health_, diagnostics_, "star_tracker"),
      faults_(nh, "sim/star_tracker/inject_fault", config_.plant.mission.faults,
              {FaultKind::STAR_TRACKER_BLACKOUT}, diagnostics_, "star_tracker") {
  const PlantConfig& plant = config_.plant;
  const FlightConfig& flight = config_.flight;
  tracker_ = std::make_unique<StarTrackerModel>(flight.star_tracker, plant.mission.seed);
  pub_ = nh.advertise<cubesat_adcs::StarTrackerMeasurement>("sensors/star_tracker", 10);
  input_.out().registerCallback(&StarTrackerNode::onState, this);
  diagnostics_.setHardwareID("cubesat_adcs/star_tracker");
  diagnostics_.add("inputs",
                   [this](diagnostic_updater::DiagnosticStatusWrapper& s) { health_.report(s); });
  diagnostics_.add("availability", [this](diagnostic_updater::DiagnosticStatusWrapper& s) {
    s.summary(tracker_->blackout() ? diagnostic_msgs::DiagnosticStatus::WARN
                                   : diagnostic_msgs::DiagnosticStatus::OK,
              tracker_->blackout() ? "blackout (injected fault)"
              : blinded_ == 0      ? "tracking"
                                   : "blinded at times");
    s.add("valid samples", valid_);
    s.add("blinded samples", blinded_);
  });
  ready_ = std::make_unique<ReadyAnnouncer>(nh, "star_tracker",
                                            std::vector<ros::Subscriber>{input_.subscriber()});
}

void StarTrackerNode::onState(const cubesat_adcs::TruthState::ConstPtr& msg) {
  const long k = clock_.tickOf(msg->header.stamp);  // admitted by the gate
  const double t = clock_.time_s(k);
  tracker_->setBlackout(faults_.at(t, clock_.dt_s()).starTrackerBlackout(t));
  const StarTrackerMeasurement m =
      tracker_->measure(dcmFromArray(msg->A_BN, "A_BN"), fromMsg(msg->sun_dir_N, "sun_dir_N"),
                        Vec3(msg->r_N.x, msg->r_N.y, msg->r_N.z));
  cubesat_adcs::StarTrackerMeasurement out;
  out.header.stamp = msg->header.stamp;
  out.header.frame_id = "star_tracker";
  out.valid = m.valid;
  out.sun_in_fov = m.sun_in_fov;
  out.earth_in_fov = m.earth_in_fov;
  for (std::size_t i = 0; i < 3; ++i) {
    out.v_N[i] = toMsg(m.v_N[i]);
    out.s_B[i] = toMsg(m.s_B[i]);
  }
  (m.valid ? valid_ : blinded_)++;
  pub_.publish(out);
  ++health_.accepted;
  diagnostics_.update();
}

}  // namespace adcs::nodes
