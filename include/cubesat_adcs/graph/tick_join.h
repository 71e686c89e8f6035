// Joins the values of several inputs that belong to the same tick, without ROS (graph
// plumbing, adcs_graph_plumbing): an exact-time synchroniser over validated core structs,
// used by every node with more than one input (node_base) and tested in test_graph_plumbing.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <tuple>
#include <utility>

namespace adcs {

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

}  // namespace adcs
