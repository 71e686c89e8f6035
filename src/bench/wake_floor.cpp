// The operating system's floor for real-time pacing (make bench, docs/results.md "Speed"):
// how late a thread that sleeps to an absolute deadline wakes up, and how long a thread that
// spins on the clock is kept from running, with no ROS involved. The truth's pacing thread
// does one of the two (mission/pacing_spin_us), so its tick start jitter cannot beat these.
//
//   adcs_wake_floor PERIOD_S COUNT    -> one JSON object on stdout
#include <sys/prctl.h>
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

double now_s() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Quantiles {
  double p50_us, p99_us, max_us;
  long over_200us;
};

Quantiles quantiles(std::vector<double> late_s) {
  std::sort(late_s.begin(), late_s.end());
  const std::size_t n = late_s.size();
  const long over =
      std::count_if(late_s.begin(), late_s.end(), [](double x) { return x > 200e-6; });
  return {late_s[n / 2] * 1e6, late_s[std::min(n - 1, n * 99 / 100)] * 1e6, late_s.back() * 1e6,
          over};
}

std::string json(const char* name, const Quantiles& q) {
  char buf[200];
  std::snprintf(buf, sizeof(buf),
                "\"%s\": {\"p50_us\": %.1f, \"p99_us\": %.1f, \"max_us\": %.1f, "
                "\"over_200us\": %ld}",
                name, q.p50_us, q.p99_us, q.max_us, q.over_200us);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: adcs_wake_floor PERIOD_S COUNT\n");
    return 2;
  }
  const double period = std::atof(argv[1]);
  const long count = std::atol(argv[2]);
  if (!(period > 0.0 && period < 10.0) || count < 1) {
    std::fprintf(stderr, "adcs_wake_floor: PERIOD_S in (0, 10) s and COUNT >= 1\n");
    return 2;
  }
  prctl(PR_SET_TIMERSLACK, 1UL);  // as the truth's pacing thread
  // 1: sleep to each deadline (clock_nanosleep, absolute): lateness of the wake-up.
  std::vector<double> sleep_late;
  double start = now_s();
  for (long k = 1; k <= count; ++k) {
    const double due = start + period * static_cast<double>(k);
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(due);
    ts.tv_nsec = static_cast<long>((due - static_cast<double>(ts.tv_sec)) * 1e9);
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    sleep_late.push_back(now_s() - due);
  }
  // 2: spin on the clock through each period: lateness at each deadline (a stall of the
  // spinning thread that covers the deadline).
  std::vector<double> spin_late;
  start = now_s();
  for (long k = 1; k <= count; ++k) {
    const double due = start + period * static_cast<double>(k);
    double t = now_s();
    while (t < due) t = now_s();
    spin_late.push_back(t - due);
  }
  std::printf("{\"period_s\": %g, \"count\": %ld, %s, %s}\n", period, count,
              json("sleep", quantiles(sleep_late)).c_str(),
              json("spin", quantiles(spin_late)).c_str());
  return 0;
}
