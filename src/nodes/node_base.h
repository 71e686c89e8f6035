// What every node of the graph shares, once: its typed configuration (the plant's or the
// flight software's view, never both for the flight software), the tick clock, diagnostics,
// gated inputs (publisher, stamp and content checks before anything reaches a stage), the
// stale-input watchdog and the start-up announcement on adcs/ready. A node file then says
// only what is its own: which inputs, which stage, which outputs.
//
// Threads: a standalone node spins one thread, so its callbacks never overlap. In one
// nodelet manager the callbacks of a node can run on several worker threads: each node
// serialises its own callbacks with NodeBase::mutex() (Input callbacks, timers and services
// all take it), and nodes share no state.
#pragma once

#include <diagnostic_updater/diagnostic_updater.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <std_msgs/String.h>

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "cubesat_adcs/core/fsw/onboard_config.h"
#include "cubesat_adcs/core/fsw/stages.h"
#include "cubesat_adcs/core/plant/plant_config.h"
#include "cubesat_adcs/core/plant/stages.h"
#include "cubesat_adcs/nodes/msg_conversions.h"
#include "cubesat_adcs/nodes/names.h"
#include "cubesat_adcs/nodes/tick_clock.h"

namespace adcs::nodes {

double wallNow_s();

/// Which configuration a node reads: the plant's view (simulator side), the flight
/// software's (on-board side), or both (ground support: monitor, recorder).
enum class NodeSide { kPlant, kOnboard, kGround };

/// Counts of what a node accepted and rejected, reported through diagnostics.
struct InputHealth {
  long accepted = 0;
  long rejected = 0;
  long untrusted = 0;  ///< messages from a publisher other than the configured one
  std::string last_error;
  std::string last_untrusted;
  double last_input_wall_s = 0.0;  ///< 0: nothing received yet
  bool stale = false;              ///< set by the watchdog
  double stale_for_s = 0.0;
  void report(diagnostic_updater::DiagnosticStatusWrapper& stat) const;
};

class NodeBase;

/// The configuration a node of `side` reads from the parameter server: the side's
/// namespaces (names.h) and its optional override tree. Throws ConfigError naming the key.
MapParamSource loadRosParams(const ros::NodeHandle& nh, NodeSide side);

/// Announces this node's name on the latched topic adcs/ready once every watched subscriber
/// has at least one publisher; the truth starts ticking when every required node has.
class ReadyAnnouncer {
 public:
  ReadyAnnouncer(ros::NodeHandle& nh, std::string name, std::vector<ros::Subscriber*> inputs);

 private:
  void check(const ros::WallTimerEvent&);
  std::string name_;
  std::vector<ros::Subscriber*> inputs_;
  ros::Publisher pub_;
  ros::WallTimer timer_;
};

/// One subscribed topic. Each message is checked before it goes on: the publisher must be
/// the trusted one (NodeBase::trustedPublisher), the stamp on the tick grid, newer than the
/// last tick accepted on this topic and at most max_lead ticks after it, and every field
/// valid (fromMsg). Rejections are counted in the node's InputHealth and never delivered.
/// Deliver gets the tick and the converted core struct, with the node's mutex held.
template <class Msg, class Core>
class Input {
 public:
  using Convert = std::function<Core(const Msg&)>;
  using Deliver = std::function<void(long, Core&&)>;
  Input(NodeBase& node, const std::string& topic, std::uint32_t queue, Convert convert,
        Deliver deliver);
  ros::Subscriber& subscriber() { return sub_; }
  long lastTick() const { return last_; }

 private:
  void onMessage(const ros::MessageEvent<const Msg>& event);
  NodeBase& node_;
  std::string topic_;
  std::string trusted_;
  Convert convert_;
  Deliver deliver_;
  long last_ = -1;
  ros::Subscriber sub_;
};

/// Joins one value per input for the same tick and calls back when a tick is complete;
/// incomplete older ticks are dropped then (an exact-time synchroniser over validated core
/// structs). At most max_pending ticks are kept.
template <class... Ts>
class TickJoin {
 public:
  using Callback = std::function<void(long, const Ts&...)>;
  explicit TickJoin(Callback callback, std::size_t max_pending = 1000)
      : callback_(std::move(callback)), max_pending_(max_pending) {}

  template <std::size_t I, class V>
  void add(long k, V&& value) {
    auto& entry = pending_[k];
    std::get<I>(entry) = std::forward<V>(value);
    if (complete(entry, std::index_sequence_for<Ts...>{})) {
      auto ready = std::move(entry);
      pending_.erase(pending_.begin(), pending_.upper_bound(k));
      fire(k, ready, std::index_sequence_for<Ts...>{});
      return;
    }
    while (pending_.size() > max_pending_) pending_.erase(pending_.begin());
  }

 private:
  using Entry = std::tuple<std::optional<Ts>...>;
  template <std::size_t... I>
  static bool complete(const Entry& e, std::index_sequence<I...>) {
    return (std::get<I>(e).has_value() && ...);
  }
  template <std::size_t... I>
  void fire(long k, const Entry& e, std::index_sequence<I...>) {
    callback_(k, *std::get<I>(e)...);
  }
  Callback callback_;
  std::size_t max_pending_;
  std::map<long, Entry> pending_;
};

class NodeBase {
 public:
  virtual ~NodeBase() = default;
  NodeBase(const NodeBase&) = delete;
  NodeBase& operator=(const NodeBase&) = delete;

  const std::string& name() const { return name_; }
  ros::NodeHandle& nodeHandle() { return nh_; }
  /// The standalone executable's exit status once the node has ended (0: normal end).
  virtual int exitCode() const { return 0; }
  const TickClock& clock() const { return *clock_; }
  InputHealth& health() { return health_; }
  std::mutex& mutex() { return mutex_; }
  /// The caller id a message on `topic` must carry ("": any): /adcs/trusted_publisher if
  /// set, else the nodelet manager (/adcs/manager) when the graph runs in one process, else
  /// the node that publishes the topic in this graph (names.h).
  std::string trustedPublisher(const std::string& topic) const;
  /// Count a rejected message (throttled warning naming the node, the input and why).
  void reject(const std::string& what, const std::exception& e);
  void untrusted(const std::string& topic, const std::string& publisher);

 protected:
  /// Loads and validates the node's configuration: throws ConfigError naming the key.
  NodeBase(ros::NodeHandle nh, ros::NodeHandle pnh, std::string name, NodeSide side);

  const PlantConfig& plant() const { return *plant_; }
  const OnboardConfig& onboard() const { return *onboard_; }
  const MapParamSource& params() const { return params_; }

  template <class Msg, class Core>
  std::unique_ptr<Input<Msg, Core>> input(const std::string& topic, std::uint32_t queue,
                                          typename Input<Msg, Core>::Convert convert,
                                          typename Input<Msg, Core>::Deliver deliver) {
    auto in = std::make_unique<Input<Msg, Core>>(*this, topic, queue, std::move(convert),
                                                 std::move(deliver));
    inputs_.push_back(&in->subscriber());
    return in;
  }
  /// Also wait for this subscriber (one not made with input()) before announcing.
  void watchConnection(ros::Subscriber* s) { inputs_.push_back(s); }
  /// Announce on adcs/ready once every input has a publisher (call after the inputs and
  /// publishers exist); the truth starts ticking when every required node has.
  void announceWhenConnected();
  /// Once per processed tick: diagnostics at their own (sim-time) rate.
  void tickDone() { diagnostics_.update(); }

  ros::NodeHandle nh_, pnh_;
  std::string name_;
  MapParamSource params_;
  std::optional<PlantConfig> plant_;
  std::optional<OnboardConfig> onboard_;
  std::optional<TickClock> clock_;
  diagnostic_updater::Updater diagnostics_;
  InputHealth health_;

 private:
  void checkStale(const ros::WallTimerEvent&);

  std::mutex mutex_;
  std::string trusted_override_, manager_;
  std::vector<ros::Subscriber*> inputs_;
  double stale_after_s_ = 3.0;
  ros::WallTimer stale_timer_;
  std::unique_ptr<ReadyAnnouncer> ready_;
};

/// Publish by shared pointer: a subscriber in the same process (nodelets, adcs_graph) gets
/// the message itself, neither serialised nor copied.
template <class M>
void publishShared(const ros::Publisher& pub, M&& msg) {
  pub.publish(boost::make_shared<std::decay_t<M>>(std::forward<M>(msg)));
}

/// A node that cannot start: log it (FATAL, naming the node) and leave the reason on the
/// parameter server as /adcs/failures/<node>, where adcs_launch reads it for its last line.
void reportStartupFailure(const std::string& node, const std::string& reason);

/// Each node is a nodelet (all in one manager with in_process:=true) and a standalone
/// executable (<name>_node, standalone_main.cpp); ADCS_NODE(Class) makes both.
template <class Node>
class NodeletOf : public nodelet::Nodelet {
 private:
  void onInit() override {
    try {
      node_ = std::make_unique<Node>(getNodeHandle(), getPrivateNodeHandle());
    } catch (const std::exception& e) {
      std::string name = getName();
      reportStartupFailure(name.substr(name.rfind('/') + 1), e.what());
      throw;
    }
  }
  std::unique_ptr<Node> node_;
};

using NodeFactory = std::unique_ptr<NodeBase> (*)(ros::NodeHandle, ros::NodeHandle);

// ------------------------------------------------------------------ Input implementation
template <class Msg, class Core>
Input<Msg, Core>::Input(NodeBase& node, const std::string& topic, std::uint32_t queue,
                        Convert convert, Deliver deliver)
    : node_(node),
      topic_(topic),
      trusted_(node.trustedPublisher(topic)),
      convert_(std::move(convert)),
      deliver_(std::move(deliver)) {
  ros::SubscribeOptions options;
  options.template initByFullCallbackType<const ros::MessageEvent<const Msg>&>(
      topic, queue, [this](const ros::MessageEvent<const Msg>& e) { onMessage(e); });
  options.transport_hints = ros::TransportHints().tcpNoDelay();
  sub_ = node.nodeHandle().subscribe(options);
}

template <class Msg, class Core>
void Input<Msg, Core>::onMessage(const ros::MessageEvent<const Msg>& event) {
  const std::lock_guard<std::mutex> lock(node_.mutex());
  node_.health().last_input_wall_s = wallNow_s();
  if (!trusted_.empty() && event.getPublisherName() != trusted_) {
    node_.untrusted(topic_, event.getPublisherName());
    return;
  }
  const Msg& msg = *event.getConstMessage();
  try {
    const long k = node_.clock().tickOf(msg.header.stamp);
    if (k <= last_) {
      throw BadMessage("header.stamp: tick " + std::to_string(k) +
                       " is stale or repeated (last accepted " + std::to_string(last_) + ")");
    }
    // The reference is this input's own last tick, not the node's /clock: under load a
    // node's sim clock can lag the data by tens of ticks.
    constexpr long kMaxLeadTicks = 1000;
    if (last_ >= 0 && k > last_ + kMaxLeadTicks) {
      throw BadMessage("header.stamp: tick " + std::to_string(k) +
                       " is in the future (last accepted " + std::to_string(last_) + ")");
    }
    Core core = convert_(msg);
    last_ = k;
    deliver_(k, std::move(core));
  } catch (const std::invalid_argument& e) {
    node_.reject(topic_, e);
  }
}

}  // namespace adcs::nodes

/// Defines the nodelet class <Class>Nodelet (exported to pluginlib) and the factory
/// make<Class> used by the standalone executable.
#define ADCS_NODE(Class)                                                           \
  namespace adcs::nodes {                                                          \
  std::unique_ptr<NodeBase> make##Class(ros::NodeHandle nh, ros::NodeHandle pnh) { \
    return std::make_unique<Class>(nh, pnh);                                       \
  }                                                                                \
  class Class##let : public NodeletOf<Class> {};                                   \
  }                                                                                \
  PLUGINLIB_EXPORT_CLASS(adcs::nodes::Class##let, nodelet::Nodelet)
