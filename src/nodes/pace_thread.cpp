#include "pace_thread.h"

#include <sys/prctl.h>

#include "node_base.h"

namespace adcs::nodes {

static std::chrono::steady_clock::time_point steadyTimePoint(double wall_s) {  // of wallNow_s
  return std::chrono::steady_clock::time_point(
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(wall_s)));
}

PaceThread::PaceThread(std::mutex& mutex, double spin_s, std::function<double(long)> due_s,
                       std::function<void(long)> start)
    : mutex_(mutex),
      spin_s_(spin_s),
      due_s_(std::move(due_s)),
      start_(std::move(start)),
      thread_(&PaceThread::run, this) {}

PaceThread::~PaceThread() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
  }
  cv_.notify_one();
  thread_.join();
}

void PaceThread::schedule(long k) {
  due_tick_ = k;
  cv_.notify_one();
}

void PaceThread::run() {
  prctl(PR_SET_TIMERSLACK, 1UL);  // 1 ns: the default 50 us slack would delay each wake-up
  std::unique_lock<std::mutex> lock(mutex_);
  while (!quit_) {
    if (due_tick_ < 0) {
      cv_.wait(lock);
      continue;
    }
    const double due = due_s_(due_tick_);
    if (wallNow_s() < due - spin_s_) {
      cv_.wait_until(lock, steadyTimePoint(due - spin_s_));
      continue;
    }
    lock.unlock();
    while (wallNow_s() < due) {
    }
    lock.lock();
    if (quit_ || due_tick_ < 0) continue;
    const long k = due_tick_;
    due_tick_ = -1;
    start_(k);
  }
}

}  // namespace adcs::nodes
