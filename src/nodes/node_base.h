// What every node of the graph shares, once, whatever its side: the tick clock, diagnostics,
// gated inputs (publisher, stamp and content checks before anything reaches a stage), the
// stale-input watchdog and the start-up announcement on adcs/ready. Nothing of the plant or
// of the flight software: each side's node base adds its typed configuration
// (plant_node_base.h: PlantConfig; fsw_node_base.h: OnboardConfig; ground_node_base.h: both),
// so a flight-software node cannot reach the plant's. A node file then says only what is its
// own: which inputs, which stage, which outputs.
//
// Threads: a standalone node spins one thread, so its callbacks never overlap. In one
// nodelet manager the callbacks of a node can run on several worker threads: each node
// serialises its own callbacks with NodeBase::mutex() (inputs, timers and services all take
// it), and nodes share no state.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <tf2_msgs/TFMessage.h>

#include <array>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "cubesat_adcs/bridge/common/msg_conversions.h"
#include "cubesat_adcs/bridge/names.h"
#include "cubesat_adcs/bridge/ros_param_source.h"
#include "cubesat_adcs/bridge/tick_clock.h"
#include "cubesat_adcs/core/common/map_param_source.h"
#include "cubesat_adcs/core/common/shared_config.h"
#include "cubesat_adcs/core/common/status_report.h"
#include "cubesat_adcs/graph/input_health.h"
#include "cubesat_adcs/graph/tick_gate.h"
#include "cubesat_adcs/graph/tick_join.h"

namespace adcs::nodes {

using namespace adcs::bridge;  // the nodes speak through the bridge's conversions

/// Seconds of the steady clock (wall time for timeouts, pacing and statistics).
double wallNow_s();

/// Announces `name` on the latched topic adcs/ready once every watched subscriber has at
/// least one publisher; the truth starts ticking when every required node has.
class ReadyAnnouncer {
 public:
  ReadyAnnouncer(ros::NodeHandle& nh, std::string name, std::vector<ros::Subscriber*> inputs);
  /// True when every watched subscriber has a publisher.
  static bool connected(const std::vector<ros::Subscriber*>& inputs);

 private:
  std::string name_;
  std::vector<ros::Subscriber*> inputs_;
  ros::Publisher pub_;
  ros::WallTimer timer_;
};

class NodeBase {
 public:
  virtual ~NodeBase() = default;
  NodeBase(const NodeBase&) = delete;
  NodeBase& operator=(const NodeBase&) = delete;

  const std::string& name() const { return name_; }
  /// The standalone executable's exit status once the node has ended (0: normal end).
  virtual int exitCode() const { return 0; }
  const TickClock& clock() const { return clock_; }
  std::mutex& mutex() { return mutex_; }
  /// The caller id a message on `topic` must carry ("": any) when one node publishes it
  /// (names.h kTopicPublishers, kEventTopicPublishers): /adcs/trusted_publisher if set, else
  /// the nodelet manager (/adcs/manager) when the graph runs in one process, else that node.
  std::string trustedPublisher(const std::string& topic) const;
  /// True when /adcs/trusted_publisher is "*": inputs from any publisher (the fuzz test).
  bool acceptsAnyPublisher() const { return trusted_override_ == "*"; }
  /// Count a rejected message (throttled warning naming the node, the input and why).
  void reject(const std::string& what, const std::exception& e);
  void untrusted(const std::string& topic, const std::string& publisher);
  /// Announce on adcs/ready once every input has a publisher; the truth starts ticking when
  /// every required node has. The factories (registerNode, NodeletOf) call it once the node
  /// is built, so a node file never does.
  void announceWhenConnected();

 protected:
  /// `params`: the node's configuration, loaded and checked by its side's node base; the
  /// tick clock starts at `shared`'s epoch with ticks of its control period, and its jets and
  /// wheels are the units. Throws ConfigError naming the key of an invalid private parameter.
  NodeBase(ros::NodeHandle nh, ros::NodeHandle pnh, std::string name, MapParamSource params,
           const SharedConfig& shared);

  /// The private parameter ~key (`fallback` when absent), passed through `check`, which
  /// returns the value to use or throws std::invalid_argument saying what is wrong: that
  /// stops the node with ConfigError "<resolved key>: <what>".
  template <class T, class Check>
  auto param(const std::string& key, const T& fallback, Check&& check) const {
    T value = fallback;
    pnh_.param(key, value, fallback);
    try {
      return check(value);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(pnh_.resolveName(key) + ": " + e.what());
    }
  }
  template <class T>
  T param(const std::string& key, const T& fallback) const {
    return param(key, fallback, [](const T& v) { return v; });
  }

  const MapParamSource& params() const { return params_; }

  /// A gated per-tick input on `topic`: deliver(k, core struct) for each message that passes
  /// the gate, with the node's mutex held. The gate: the publisher must be the trusted one
  /// (trustedPublisher), the stamp on the tick grid and accepted by the topic's TickGate,
  /// and every field valid (fromTickMsg; per-unit arrays of the configured length). Rejections
  /// are counted in health_ and never delivered.
  template <class Msg, class F>
  ros::Subscriber& subscribeTicks(const std::string& topic, F&& deliver) {
    auto gate = std::make_shared<TickGate>();
    owned_.push_back(gate);
    ros::SubscribeOptions options;
    options.template initByFullCallbackType<const ros::MessageEvent<const Msg>&>(
        topic, names::kTickQueue,
        [this, topic, trusted = trustedPublisher(topic), gate = gate.get(),
         deliver = std::forward<F>(deliver)](const ros::MessageEvent<const Msg>& event) {
          const std::lock_guard<std::mutex> lock(mutex_);
          health_.last_input_wall_s = wallNow_s();
          if (!trusted.empty() && event.getPublisherName() != trusted) {
            untrusted(topic, event.getPublisherName());
            return;
          }
          try {
            const long k = clock().tickOf(event.getConstMessage()->header.stamp);
            gate->check(k);
            CoreOf<Msg> core = fromTickMsg(*event.getConstMessage(), clock(), units_);
            gate->accepted(k);
            deliver(k, std::move(core));
          } catch (const std::invalid_argument& e) {
            reject(topic, e);
          }
        });
    options.transport_hints = ros::TransportHints().tcpNoDelay();
    auto sub = std::make_shared<ros::Subscriber>(nh_.subscribe(options));
    owned_.push_back(sub);
    watchConnection(sub.get());
    return *sub;
  }
  /// Gated inputs on `topics` (one message type each, in order) joined by tick: callback(k,
  /// core structs...) once every input of tick k has arrived.
  template <class... Msgs, class F>
  void joinTicks(const std::array<const char*, sizeof...(Msgs)>& topics, F&& callback) {
    joinTicksOf<Msgs...>(topics, std::forward<F>(callback), std::index_sequence_for<Msgs...>{});
  }
  /// One tick's stage call: counted accepted, or rejected naming the tick when the stage
  /// refuses its inputs (std::invalid_argument); then the diagnostics at their own rate.
  template <class F>
  void runTick(long k, F&& stage_call) {
    try {
      stage_call();
      ++health_.accepted;
    } catch (const std::invalid_argument& e) {
      reject("tick " + std::to_string(k), e);
    }
    diagnostics_.update();
  }
  /// A diagnostic task "<node>: <task>" whose content the core states.
  void addStatus(const std::string& task, std::function<StatusReport()> report);
  /// A per-tick output (queue names::kTickQueue).
  template <class Msg>
  ros::Publisher advertiseTick(const std::string& topic) {
    return nh_.advertise<Msg>(topic, names::kTickQueue);
  }
  /// /tf as a per-tick output (tf2_ros' broadcaster keeps only 100 messages per connection).
  ros::Publisher advertiseTf() { return advertiseTick<tf2_msgs::TFMessage>(names::topic::kTf); }
  /// True when every watched input has at least one publisher.
  bool inputsConnected() const { return ReadyAnnouncer::connected(inputs_); }
  /// Shut the process's ROS down after `wall_s` seconds (the truth, at the end of a run).
  void endGraphAfter(double wall_s);
  /// Also wait for this subscriber before announcing.
  void watchConnection(ros::Subscriber* s) { inputs_.push_back(s); }
  /// Keep `owned` (a subscriber, gate or join) as long as the node.
  void keep(std::shared_ptr<void> owned) { owned_.push_back(std::move(owned)); }

  ros::NodeHandle nh_, pnh_;
  std::string name_;
  MapParamSource params_;
  TickClock clock_;
  UnitCounts units_;  ///< the configuration's jets and wheels: the per-unit arrays' length
  /// /diagnostics advertised with the tick queue before diagnostics_ advertises it with a
  /// queue of 1: roscpp keeps the first advertisement's queue for the process's publication,
  /// so a recorder behind the graph loses no status.
  ros::Publisher diagnostics_queue_;
  diagnostic_updater::Updater diagnostics_;
  InputHealth health_;

 private:
  template <class... Msgs, class F, std::size_t... I>
  void joinTicksOf(const std::array<const char*, sizeof...(Msgs)>& topics, F&& callback,
                   std::index_sequence<I...>) {
    auto join = std::make_shared<TickJoin<CoreOf<Msgs>...>>(std::forward<F>(callback));
    owned_.push_back(join);
    (subscribeTicks<Msgs>(
         topics[I],
         [j = join.get()](long k, CoreOf<Msgs>&& v) { j->template add<I>(k, std::move(v)); }),
     ...);
  }
  void checkStale(const ros::WallTimerEvent&);

  std::mutex mutex_;
  std::string trusted_override_, manager_;
  std::vector<ros::Subscriber*> inputs_;
  std::vector<std::shared_ptr<void>> owned_;  ///< the subscribers, gates and joins made above
  double stale_after_s_;
  ros::WallTimer stale_timer_, end_timer_;
  std::unique_ptr<ReadyAnnouncer> ready_;
};

/// Publish by shared pointer: a subscriber in the same process (nodelets, adcs_graph) gets
/// the message itself, neither serialised nor copied.
template <class M>
void publishShared(const ros::Publisher& pub, M&& msg) {
  pub.publish(boost::make_shared<std::decay_t<M>>(std::forward<M>(msg)));
}
/// One tf message of `transforms` on a publisher of advertiseTf().
void publishTf(const ros::Publisher& pub, std::vector<geometry_msgs::TransformStamped> transforms);

/// A node that cannot start: log it (FATAL, naming the node) and leave the reason on the
/// parameter server as /adcs/failures/<node>, where adcs_launch reads it for its last line.
void reportStartupFailure(const std::string& node, const std::string& reason);

/// Each node is a nodelet (all in one manager with in_process:=true) and a standalone
/// executable (<name>_node, graph_main.cpp); ADCS_NODE(Class, name) makes both.
template <class Node>
class NodeletOf : public nodelet::Nodelet {
 private:
  void onInit() override {
    try {
      node_ = std::make_unique<Node>(getNodeHandle(), getPrivateNodeHandle());
      if constexpr (std::is_base_of_v<NodeBase, Node>) node_->announceWhenConnected();
    } catch (const std::exception& e) {
      std::string name = getName();
      reportStartupFailure(name.substr(name.rfind('/') + 1), e.what());
      throw;
    }
  }
  std::unique_ptr<Node> node_;
};

using NodeFactory = std::unique_ptr<NodeBase> (*)(ros::NodeHandle, ros::NodeHandle);
/// Every node of the library by name (names.h), for adcs_graph and the standalone mains;
/// ADCS_NODE registers each.
std::map<std::string, NodeFactory>& nodeFactories();
template <class Node>
bool registerNode(const char* name) {
  nodeFactories()[name] = [](ros::NodeHandle nh, ros::NodeHandle pnh) -> std::unique_ptr<NodeBase> {
    auto node = std::make_unique<Node>(nh, pnh);
    node->announceWhenConnected();
    return node;
  };
  return true;
}

}  // namespace adcs::nodes

/// Defines the nodelet class <Class>let (exported to pluginlib) and registers the node
/// under `name` in nodeFactories() for the standalone executables and adcs_graph.
#define ADCS_NODE(Class, name)                                        \
  namespace adcs::nodes {                                             \
  class Class##let : public NodeletOf<Class> {};                      \
  static const bool k##Class##Registered = registerNode<Class>(name); \
  }                                                                   \
  PLUGINLIB_EXPORT_CLASS(adcs::nodes::Class##let, nodelet::Nodelet)
