// Real-time pacing of the truth (realtime_factor > 0): a thread of its own starts each
// scheduled tick at its wall time. It sleeps until spin_s before the tick is due and spins on
// the clock for the rest: measured here (docs/results.md "Speed"), a wake-up from sleep is now
// and then milliseconds late and a spinning thread is not, and a ROS wall timer adds a
// second hand-off (timer thread, then the callback queue's spinner).
#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

namespace adcs::nodes {

class PaceThread {
 public:
  /// `start(k)` runs on the thread with `mutex` held when tick k is due (`due_s(k)`, wall
  /// seconds of wallNow_s).
  PaceThread(std::mutex& mutex, double spin_s, std::function<double(long)> due_s,
             std::function<void(long)> start);
  ~PaceThread();
  /// Start tick k when it is due; the caller holds `mutex`.
  void schedule(long k);

 private:
  void run();
  std::mutex& mutex_;
  double spin_s_;
  std::function<double(long)> due_s_;
  std::function<void(long)> start_;
  std::condition_variable cv_;
  long due_tick_ = -1;  ///< the tick to start (-1: none)
  bool quit_ = false;
  std::thread thread_;
};

}  // namespace adcs::nodes
