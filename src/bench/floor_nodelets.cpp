// Middleware floor of the lockstep graph (scripts/bench_floor): what a control tick would cost
// if only ROS mattered. FloorDriver publishes message 0 of a round and, as soon as the last
// hop's message comes back, the next round; each FloorHop answers its input at once with a
// fresh message of its output type. With msg "chain" the n messages of a round are the
// graph's own types: TruthState, Imu, AttitudeEstimate, TorqueCommand, ..., ActuatorCommand
// (n = 5: truth -> gyro -> estimator -> mode manager -> allocator -> truth); "truth" sends
// TruthState on every hop, "empty" std_msgs/Empty. Nodelets (cubesat_adcs/FloorHop,
// cubesat_adcs/FloorDriver) and standalone executables (floor_main.cpp) share these classes.
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <std_msgs/Empty.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <pluginlib/class_list_macros.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "cubesat_adcs/ActuatorCommand.h"
#include "cubesat_adcs/AttitudeEstimate.h"
#include "cubesat_adcs/TorqueCommand.h"
#include "cubesat_adcs/TruthState.h"
#include "cubesat_adcs/bridge/names.h"
#include "floor.h"
#include "node_base.h"

namespace adcs::floor {

enum class Type { kTruth, kImu, kAttitude, kTorque, kActuator, kEmpty };
using Stamped = std::function<void(const ros::Time&)>;
using Clock = std::chrono::steady_clock;
namespace names = adcs::names;

/// Type of message i (0: the driver's) of a round of n messages.
Type typeAt(const std::string& msg, int i, int n) {
  if (msg == "truth") return Type::kTruth;
  if (msg == "empty") return Type::kEmpty;
  if (msg != "chain") throw std::invalid_argument("~msg: chain, truth or empty, not " + msg);
  return i == n - 1 ? Type::kActuator : static_cast<Type>(std::min(i, 3));
}

/// ~name, else the nearest name up the namespaces (floor.launch sets hops, msg, by_value once).
template <class T>
T param(const ros::NodeHandle& pnh, const std::string& name, const T& fallback) {
  std::string key;
  return pnh.searchParam(name, key) ? pnh.param(key, fallback) : fallback;
}

template <class M>
struct Tag {
  using Msg = M;
  const char* frame;
};

/// f(Tag<message class of t>{frame_id the graph uses for it}).
template <class F>
auto dispatch(Type t, F&& f) {
  switch (t) {
    case Type::kTruth:
      return f(Tag<cubesat_adcs::TruthState>{names::frame::kEci});
    case Type::kImu:
      return f(Tag<sensor_msgs::Imu>{names::frame::kBody});
    case Type::kAttitude:
      return f(Tag<cubesat_adcs::AttitudeEstimate>{names::frame::kEci});
    case Type::kTorque:
      return f(Tag<cubesat_adcs::TorqueCommand>{names::frame::kBody});
    case Type::kActuator:
      return f(Tag<cubesat_adcs::ActuatorCommand>{names::frame::kBody});
    case Type::kEmpty:
      break;
  }
  return f(Tag<std_msgs::Empty>{""});
}

template <class M>
M make(const ros::Time& stamp, const char* frame) {
  M m;
  if constexpr (ros::message_traits::HasHeader<M>::value) {
    m.header.stamp = stamp;
    m.header.frame_id = frame;
  }
  return m;
}

template <class M>
ros::Time stampOf(const M& m) {
  if constexpr (ros::message_traits::HasHeader<M>::value) return m.header.stamp;
  return ros::Time();
}

uint32_t serializedSize(Type t) {
  return dispatch(t, [](auto tag) {
    return ros::serialization::serializationLength(
        make<typename decltype(tag)::Msg>(ros::Time(1), tag.frame));
  });
}

/// A publisher of one type that sends a fresh message per call: by const shared_ptr (roscpp
/// hands the pointer to in-process subscribers), or by value (always serialized).
class Output {
 public:
  Output(ros::NodeHandle& nh, const std::string& topic, Type type, bool by_value) {
    dispatch(type, [&](auto tag) {
      using M = typename decltype(tag)::Msg;
      pub_ = nh.advertise<M>(topic, 10);
      publish_ = [this, by_value, frame = tag.frame](const ros::Time& stamp) {
        if (by_value) {
          pub_.publish(make<M>(stamp, frame));
        } else {
          pub_.publish(boost::shared_ptr<const M>(boost::make_shared<M>(make<M>(stamp, frame))));
        }
      };
    });
  }
  void publish(const ros::Time& stamp) const { publish_(stamp); }

 private:
  ros::Publisher pub_;
  Stamped publish_;
};

/// Subscribes as the graph's nodes do (MessageEvent callback, tcpNoDelay); cb(header.stamp).
ros::Subscriber subscribe(ros::NodeHandle& nh, const std::string& topic, Type type, Stamped cb) {
  return dispatch(type, [&](auto tag) {
    using M = typename decltype(tag)::Msg;
    ros::SubscribeOptions options;
    options.template initByFullCallbackType<const ros::MessageEvent<const M>&>(
        topic, 10,
        [cb](const ros::MessageEvent<const M>& e) { cb(stampOf(*e.getConstMessage())); });
    options.transport_hints = ros::TransportHints().tcpNoDelay();
    return nh.subscribe(options);
  });
}

/// Hop `stage` (1 .. hops-1): message stage-1 on ~in, message stage on ~out.
class FloorHop : public FloorNode {
 public:
  FloorHop(ros::NodeHandle /*nh*/, ros::NodeHandle pnh) {
    const int hops = param(pnh, "hops", 5), stage = param(pnh, "stage", 1);
    const std::string msg = param<std::string>(pnh, "msg", "chain");
    if (stage < 1 || stage >= hops) throw std::invalid_argument("~stage: 1 .. ~hops - 1");
    out_ = std::make_unique<Output>(pnh, "out", typeAt(msg, stage, hops),
                                    param(pnh, "by_value", false));
    sub_ = subscribe(pnh, "in", typeAt(msg, stage - 1, hops),
                     [this](const ros::Time& stamp) { out_->publish(stamp); });
  }

 private:
  std::unique_ptr<Output> out_;
  ros::Subscriber sub_;
};

/// Message 0 on ~out, the last hop's on ~in. Probes every 0.2 s until the chain answers,
/// drains stray probes for 0.3 s, then runs ~warmup + ~rounds rounds back to back (round k
/// stamped k + 1 s; answers with another stamp are ignored), appends a JSON line to ~out_file
/// and shuts ROS down. Fails after ~timeout_s without progress. The line: latency per round
/// (p50, p99, max [us]), rounds per second, and this process's CPU time and context switches
/// per round (getrusage: in one process that is every hop's).
class FloorDriver : public FloorNode {
 public:
  FloorDriver(ros::NodeHandle /*nh*/, ros::NodeHandle pnh)
      : hops_(param(pnh, "hops", 5)),
        rounds_(param(pnh, "rounds", 20000)),
        warmup_(param(pnh, "warmup", 2000)),
        timeout_s_(param(pnh, "timeout_s", 10.0)),
        msg_(param<std::string>(pnh, "msg", "chain")),
        file_(param<std::string>(pnh, "out_file", "")),
        label_(param<std::string>(pnh, "label", "")),
        by_value_(param(pnh, "by_value", false)) {
    if (hops_ < 2 || rounds_ < 1 || warmup_ < 0) {
      throw std::invalid_argument("~hops >= 2, ~rounds >= 1, ~warmup >= 0");
    }
    typed_ = typeAt(msg_, hops_ - 1, hops_) != Type::kEmpty;  // then every hop has a header
    out_ = std::make_unique<Output>(pnh, "out", typeAt(msg_, 0, hops_), by_value_);
    sub_ = subscribe(pnh, "in", typeAt(msg_, hops_ - 1, hops_),
                     [this](const ros::Time& stamp) { onReply(stamp); });
    latency_ns_.reserve(rounds_);
    last_progress_ = Clock::now();
    timer_ = pnh.createWallTimer(ros::WallDuration(0.2),
                                 [this](const ros::WallTimerEvent&) { onTimer(); });
  }
  int exitCode() const override { return status_; }

 private:
  enum class State { kProbing, kDraining, kRunning, kDone };

  void onTimer() {
    const Clock::time_point now = Clock::now();
    if (state_ == State::kProbing) {
      out_->publish(ros::Time());
    } else if (state_ == State::kDraining &&
               now - last_progress_ > std::chrono::milliseconds(300)) {
      state_ = State::kRunning;
      send(now);
    }
    if (state_ != State::kDone &&
        now - last_progress_ > std::chrono::duration<double>(timeout_s_)) {
      finish(state_ == State::kRunning
                 ? "no answer within ~timeout_s in round " + std::to_string(k_)
                 : "the chain never answered (every hop running?)");
    }
  }

  void send(Clock::time_point now) {
    last_progress_ = sent_ = now;
    out_->publish(ros::Time(k_ + 1, 0));
  }

  void onReply(const ros::Time& stamp) {
    const Clock::time_point now = Clock::now();
    if (state_ == State::kProbing) {
      state_ = State::kDraining;
      last_progress_ = now;
    }
    if (state_ != State::kRunning || (typed_ && stamp != ros::Time(k_ + 1, 0))) return;
    if (k_ == warmup_) {
      start_ = sent_;
      getrusage(RUSAGE_SELF, &usage0_);
    }
    if (k_ >= warmup_) latency_ns_.push_back((now - sent_).count());
    if (++k_ == warmup_ + rounds_) {
      end_ = now;
      getrusage(RUSAGE_SELF, &usage1_);
      finish("");
    } else {
      send(Clock::now());
    }
  }

  void finish(const std::string& error) {
    state_ = State::kDone;
    timer_.stop();
    std::string json = "{\"label\": \"" + label_ + "\", \"hops\": " + std::to_string(hops_) +
                       ", \"msg\": \"" + msg_ +
                       "\", \"by_value\": " + (by_value_ ? "true" : "false") + ", \"bytes\": [";
    for (int i = 0; i < hops_; ++i) {
      json += (i ? ", " : "") + std::to_string(serializedSize(typeAt(msg_, i, hops_)));
    }
    double load[1] = {-1.0};
    getloadavg(load, 1);
    char tail[320];
    if (error.empty()) {
      std::vector<int64_t> v = latency_ns_;
      std::sort(v.begin(), v.end());
      const auto at = [&v](double q) {
        return v[std::min(v.size() - 1, size_t(q * v.size()))] / 1e3;
      };
      const double s = std::chrono::duration<double>(end_ - start_).count();
      const auto us = [](const timeval& t) { return t.tv_sec * 1e6 + t.tv_usec; };
      const double cpu =
          us(usage1_.ru_utime) + us(usage1_.ru_stime) - us(usage0_.ru_utime) - us(usage0_.ru_stime);
      const long csw = usage1_.ru_nvcsw + usage1_.ru_nivcsw - usage0_.ru_nvcsw - usage0_.ru_nivcsw;
      std::snprintf(tail, sizeof tail,
                    "], \"rounds\": %d, \"p50_us\": %.2f, \"p99_us\": %.2f, \"max_us\": %.1f, "
                    "\"rounds_per_s\": %.0f, \"per_hop_p50_us\": %.2f, \"cpu_us_per_round\": "
                    "%.2f, \"csw_per_round\": %.2f, \"load1\": %.2f}",
                    rounds_, at(0.5), at(0.99), v.back() / 1e3, rounds_ / s, at(0.5) / hops_,
                    cpu / rounds_, double(csw) / rounds_, load[0]);
    } else {
      std::snprintf(tail, sizeof tail, "], \"error\": \"%s\", \"load1\": %.2f}", error.c_str(),
                    load[0]);
      ROS_ERROR("floor driver: %s", error.c_str());
      status_ = 1;
    }
    json += tail;
    ROS_INFO("floor driver: %s", json.c_str());
    if (!file_.empty()) {
      if (FILE* f = std::fopen(file_.c_str(), "a")) {
        std::fprintf(f, "%s\n", json.c_str());
        std::fclose(f);
      } else {
        ROS_ERROR("floor driver: cannot write %s", file_.c_str());
        status_ = 1;
      }
    }
    ros::requestShutdown();
  }

  const int hops_, rounds_, warmup_;
  const double timeout_s_;
  const std::string msg_, file_, label_;
  const bool by_value_;
  bool typed_ = true;
  std::unique_ptr<Output> out_;
  ros::Subscriber sub_;
  ros::WallTimer timer_;
  State state_ = State::kProbing;
  int k_ = 0, status_ = 0;
  Clock::time_point sent_, start_, end_, last_progress_;
  rusage usage0_{}, usage1_{};
  std::vector<int64_t> latency_ns_;
};

std::unique_ptr<FloorNode> makeFloorHop(ros::NodeHandle nh, ros::NodeHandle pnh) {
  return std::make_unique<FloorHop>(nh, pnh);
}
std::unique_ptr<FloorNode> makeFloorDriver(ros::NodeHandle nh, ros::NodeHandle pnh) {
  return std::make_unique<FloorDriver>(nh, pnh);
}

// The nodes on the nodelet's own single-threaded callback queue, wrapped as the graph's
// nodelets are (node_base.h).
class FloorHopNodelet : public nodes::NodeletOf<FloorHop> {};
class FloorDriverNodelet : public nodes::NodeletOf<FloorDriver> {};

}  // namespace adcs::floor

PLUGINLIB_EXPORT_CLASS(adcs::floor::FloorHopNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(adcs::floor::FloorDriverNodelet, nodelet::Nodelet)
