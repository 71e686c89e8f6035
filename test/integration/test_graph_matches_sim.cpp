// The node graph reproduces the headless runner: the same configuration and seed give the
// same truth trajectory, tick by tick, to 1e-9 in every state component, over the whole
// mission the launch file was given (default: detumbling plus two orbits). With ~other_seed
// the same graph is also compared with a headless run of another seed, which must differ.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <algorithm>
#include <memory>

#include "cubesat_adcs/TruthState.h"
#include "cubesat_adcs/core/mission/simulation.h"
#include "cubesat_adcs/nodes/common.h"

namespace adcs::nodes {
namespace {

class GraphMatchesSim : public ::testing::Test {
 protected:
  void SetUp() override {
    ros::NodeHandle nh, pnh("~");
    config_ = loadRosConfig(nh);
    plant_ = loadPlantConfig(config_);
    flight_ = loadFlightConfig(config_);
    std::string actuators;
    pnh.param<std::string>("actuators", actuators, "wheels_and_jets");
    sim_ = std::make_unique<MissionSimulation>(plant_, flight_, parseActuatorConfig(actuators),
                                               plant_.mission.seed);
    int other_seed = -1;
    pnh.param("other_seed", other_seed, other_seed);
    if (other_seed >= 0) {
      other_ = std::make_unique<MissionSimulation>(plant_, flight_, parseActuatorConfig(actuators),
                                                   static_cast<std::uint64_t>(other_seed));
    }
    ticks_ = std::lround(missionDuration_s(plant_.mission, flight_.modes, sim_->orbitPeriod_s()) /
                         plant_.mission.control_period_s);
    clock_ = std::make_unique<TickClock>(makeTickClock(config_));
    sub_ = nh.subscribe("sim/state", 100, &GraphMatchesSim::onState, this,
                        ros::TransportHints().tcpNoDelay());
    ready_ =
        std::make_unique<ReadyAnnouncer>(nh, "graph_check", std::vector<ros::Subscriber>{sub_});
  }

  static double deviation(const cubesat_adcs::TruthState& msg, const TruthState& truth) {
    double dev = 0.0;
    for (int i = 0; i < 9; ++i)
      dev =
          std::max(dev, std::abs(msg.A_BN[static_cast<std::size_t>(i)] - truth.A_BN(i / 3, i % 3)));
    dev = std::max(dev, std::abs(msg.omega_BN_B.x - truth.omega_BN_B.x()));
    dev = std::max(dev, std::abs(msg.omega_BN_B.y - truth.omega_BN_B.y()));
    dev = std::max(dev, std::abs(msg.omega_BN_B.z - truth.omega_BN_B.z()));
    for (int i = 0; i < 4; ++i)
      dev = std::max(dev, std::abs(msg.h_rw[static_cast<std::size_t>(i)] - truth.h_rw_Nms(i)));
    return std::max(dev, std::abs(msg.propellant_used - truth.propellant_used_kg));
  }

  void onState(const cubesat_adcs::TruthState::ConstPtr& msg) {
    const long k = clock_->tickOf(msg->header.stamp);
    if (k != next_tick_) {
      ++gaps_;
      return;
    }
    if (k >= ticks_) {  // the final state, after the last tick
      done_ = true;
      return;
    }
    const double dev = deviation(*msg, sim_->tick().truth);
    if (dev > max_dev_) {
      max_dev_ = dev;
      worst_tick_ = k;
    }
    if (other_) max_dev_other_ = std::max(max_dev_other_, deviation(*msg, other_->tick().truth));
    ++next_tick_;
  }

  MapParamSource config_;
  PlantConfig plant_;
  FlightConfig flight_;
  std::unique_ptr<MissionSimulation> sim_, other_;
  std::unique_ptr<TickClock> clock_;
  ros::Subscriber sub_;
  std::unique_ptr<ReadyAnnouncer> ready_;
  long ticks_ = 0, next_tick_ = 0, gaps_ = 0, worst_tick_ = -1;
  double max_dev_ = 0.0, max_dev_other_ = 0.0;
  bool done_ = false;
};

TEST_F(GraphMatchesSim, TruthTrajectoryIsTheHeadlessOne) {
  const ros::WallTime start = ros::WallTime::now();
  while (ros::ok() && !done_ && (ros::WallTime::now() - start).toSec() < 1500.0) {
    ros::spinOnce();
    ros::WallDuration(0.0005).sleep();
  }
  EXPECT_TRUE(done_) << "saw " << next_tick_ << " of " << ticks_ << " ticks";
  EXPECT_EQ(gaps_, 0) << "ticks missing or out of order";
  EXPECT_EQ(next_tick_, ticks_);
  EXPECT_LT(max_dev_, 1e-9) << "worst at tick " << worst_tick_;
  ROS_INFO("graph_check: %ld ticks compared, max deviation %.3e", next_tick_, max_dev_);
  if (other_) {
    // Another seed draws other sensor noise and gusts: the closed loop departs from the
    // first tick the noise enters (measured ~1e-5 rad/s within the first seconds).
    EXPECT_GT(max_dev_other_, 1e-6) << "a different seed gave the same trajectory";
    ROS_INFO("graph_check: max deviation from the other seed's run %.3e", max_dev_other_);
  }
}

}  // namespace
}  // namespace adcs::nodes

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "graph_check");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
