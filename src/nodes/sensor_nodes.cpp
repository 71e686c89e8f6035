#include "sensor_nodes.h"

#include <sensor_msgs/Imu.h>

#include "cubesat_adcs/StarTrackerMeasurement.h"

namespace adcs::nodes {

void InputHealth::reject(const std::string& node, const std::string& what, const std::exception& e) {
  ++rejected;
  last_error = what + ": " + e.what();
  ROS_WARN_THROTTLE(5.0, "%s: rejected %s (%ld so far)", node.c_str(), last_error.c_str(), rejected);
}

void InputHealth::report(diagnostic_updater::DiagnosticStatusWrapper& stat) const {
  stat.summary(rejected == 0 ? diagnostic_msgs::DiagnosticStatus::OK : diagnostic_msgs::DiagnosticStatus::WARN,
               rejected == 0 ? "inputs ok" : "rejected malformed input messages");
  stat.add("accepted messages", accepted);
  stat.add("rejected messages", rejected);
  stat.add("last rejection", last_error.empty() ? "none" : last_error);
}

GyroNode::GyroNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : config_(loadNodeConfig(nh)), clock_(config_.clock), diagnostics_(nh, pnh) {
  const PlantConfig& plant = config_.plant;
  const FlightConfig& flight = config_.flight;
  gyro_ = std::make_unique<GyroSampler>(flight.gyro, plant.mission.seed, plant.mission.control_period_s);
  // Noise of the averaged output: ARW / sqrt(t_s) / sqrt(samples per tick) = ARW / sqrt(dt).
  sigma_rad_s_ = flight.gyro.arw_rad_sqrt_s / std::sqrt(plant.mission.control_period_s);
  pub_ = nh.advertise<sensor_msgs::Imu>("sensors/gyro", 10);
  sub_ = nh.subscribe("sim/state", 10, &GyroNode::onState, this, ros::TransportHints().tcpNoDelay());
  diagnostics_.setHardwareID("cubesat_adcs/gyro");
  diagnostics_.add("inputs", [this](diagnostic_updater::DiagnosticStatusWrapper& s) { health_.report(s); });
  ready_ = std::make_unique<ReadyAnnouncer>(nh, "gyro", std::vector<ros::Subscriber>{sub_});
}

void GyroNode::onState(const cubesat_adcs::TruthState::ConstPtr& msg) {
  try {
    const long k = clock_.tickOf(msg->header.stamp);
    if (k <= last_tick_) throw BadMessage("header.stamp: tick " + std::to_string(k) + " already sampled");
    const Vec3 w = fromMsg(msg->omega_BN_B, "omega_BN_B");
    last_tick_ = k;
    const Vec3 m = gyro_->sample(w);
    sensor_msgs::Imu imu;
    imu.header.stamp = msg->header.stamp;
    imu.header.frame_id = "body";
    imu.orientation_covariance[0] = -1.0;  // REP 145: no orientation
    imu.linear_acceleration_covariance[0] = -1.0;  // no accelerometer
    imu.angular_velocity = toMsg(m);
    for (int i = 0; i < 3; ++i) imu.angular_velocity_covariance[static_cast<std::size_t>(4 * i)] = sigma_rad_s_ * sigma_rad_s_;
    pub_.publish(imu);
    ++health_.accepted;
  } catch (const std::invalid_argument& e) {
    health_.reject("gyro", "sim/state", e);
  }
  diagnostics_.update();
}

StarTrackerNode::StarTrackerNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : config_(loadNodeConfig(nh)), clock_(config_.clock), diagnostics_(nh, pnh) {
  const PlantConfig& plant = config_.plant;
  const FlightConfig& flight = config_.flight;
  tracker_ = std::make_unique<StarTrackerModel>(flight.star_tracker, plant.mission.seed);
  pub_ = nh.advertise<cubesat_adcs::StarTrackerMeasurement>("sensors/star_tracker", 10);
  sub_ = nh.subscribe("sim/state", 10, &StarTrackerNode::onState, this, ros::TransportHints().tcpNoDelay());
  diagnostics_.setHardwareID("cubesat_adcs/star_tracker");
  diagnostics_.add("inputs", [this](diagnostic_updater::DiagnosticStatusWrapper& s) { health_.report(s); });
  diagnostics_.add("availability", [this](diagnostic_updater::DiagnosticStatusWrapper& s) {
    s.summary(diagnostic_msgs::DiagnosticStatus::OK, blinded_ == 0 ? "tracking" : "blinded at times");
    s.add("valid samples", valid_);
    s.add("blinded samples", blinded_);
  });
  ready_ = std::make_unique<ReadyAnnouncer>(nh, "star_tracker", std::vector<ros::Subscriber>{sub_});
}

void StarTrackerNode::onState(const cubesat_adcs::TruthState::ConstPtr& msg) {
  try {
    const long k = clock_.tickOf(msg->header.stamp);
    if (k <= last_tick_) throw BadMessage("header.stamp: tick " + std::to_string(k) + " already sampled");
    const Mat3 A_BN = dcmFromArray(msg->A_BN, "A_BN");
    const Vec3 sun = fromMsg(msg->sun_dir_N, "sun_dir_N");
    const Vec3 r(msg->r_N.x, msg->r_N.y, msg->r_N.z);
    if (!r.allFinite()) throw BadMessage("r_N: non-finite component");
    last_tick_ = k;
    const StarTrackerMeasurement m = tracker_->measure(A_BN, sun, r);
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
  } catch (const std::invalid_argument& e) {
    health_.reject("star_tracker", "sim/state", e);
  }
  diagnostics_.update();
}

}  // namespace adcs::nodes
