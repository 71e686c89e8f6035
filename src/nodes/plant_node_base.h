// The node base of the simulator side (truth_dynamics, gyro, star_tracker): NodeBase with
// the plant's configuration (the nominal values with plant/... on top), checked as adcs_sim
// checks it, and the plant's conversions.
#pragma once

#include <memory>
#include <string>
#include <utility>

#include "cubesat_adcs/bridge/plant/msg_conversions.h"
#include "cubesat_adcs/core/plant/plant_config.h"
#include "node_base.h"

namespace adcs::nodes {

/// A simulator node's configuration, loaded and checked (loadPlantSide).
struct PlantSide {
  MapParamSource params;
  PlantConfig plant;
};
/// The plant's view from the parameter server, loaded and validated, then every key checked
/// (requireKnownSimulatorKeys). Throws ConfigError naming the key.
PlantSide loadPlantSide(const ros::NodeHandle& nh);

class PlantNodeBase : public NodeBase {
 protected:
  /// Throws ConfigError naming the key.
  PlantNodeBase(ros::NodeHandle nh, ros::NodeHandle pnh, std::string name)
      : PlantNodeBase(nh, pnh, std::move(name), loadPlantSide(nh)) {}

  const PlantConfig& plant() const { return plant_; }

  /// An event input (not per tick) that one node publishes in every layout: deliver(core
  /// struct) for each message from `publisher` (any with /adcs/trusted_publisher "*") whose
  /// fields are valid (fromMsg), with the node's mutex held; the others are counted. (Here
  /// rather than in NodeBase: fromMsg of a message without a stamp is looked up where the
  /// template is defined, so among the plant's conversions.)
  template <class Msg, class F>
  ros::Subscriber& subscribeFrom(const std::string& topic, const char* publisher, F&& deliver) {
    ros::SubscribeOptions options;
    // The full callback type: a callback of the message alone would build its event without
    // the connection header, so without the publisher's name.
    options.template initByFullCallbackType<const ros::MessageEvent<const Msg>&>(
        topic, 100,
        [this, topic, from = ros::names::resolve(publisher),
         deliver = std::forward<F>(deliver)](const ros::MessageEvent<const Msg>& event) {
          const std::lock_guard<std::mutex> lock(mutex());
          if (!acceptsAnyPublisher() && event.getPublisherName() != from) {
            return untrusted(topic, event.getPublisherName());
          }
          try {
            deliver(fromMsg(*event.getConstMessage()));
          } catch (const std::invalid_argument& e) {
            reject(topic, e);
          }
        });
    auto sub = std::make_shared<ros::Subscriber>(nh_.subscribe(options));
    keep(sub);
    return *sub;
  }

 private:
  PlantNodeBase(ros::NodeHandle nh, ros::NodeHandle pnh, std::string name, PlantSide side)
      : NodeBase(nh, pnh, std::move(name), std::move(side.params), side.plant),
        plant_(std::move(side.plant)) {}

  PlantConfig plant_;
};

}  // namespace adcs::nodes
