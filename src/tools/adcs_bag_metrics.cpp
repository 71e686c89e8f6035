// adcs_bag_metrics: the mission metrics of a recorded bag, computed as adcs_sim computes them.
// It reads the graph's recorded topics, converts each message with the bridge's fromMsg (so
// a message the graph's nodes would refuse is refused here too), builds each tick's record
// with tickRecord and feeds MissionStatistics; it writes the same JSON as adcs_sim
// --summary-json (summary_json.h). For a bag recorded with every topic at every tick (the
// full profile) the numbers are those of adcs_sim with the run's configuration.
//
// Bags that hold the flight software's outputs at a lower rate (the default profile's 1 Hz)
// or not at all still give the metrics of the truth (detumble time, propellant, wheel
// momentum): a tick's record holds the latest estimate, command, star-tracker and actuation
// record (the allocator's, fsw/allocation) at or before it, its mode is the latest fsw/mode, and
// its error angles are NaN (not counted) unless the estimate or command of that very tick is in the
// bag.
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <optional>

#include "cli.h"
#include "cubesat_adcs/bridge/fsw/msg_conversions.h"
#include "cubesat_adcs/bridge/ground/msg_conversions.h"
#include "cubesat_adcs/bridge/names.h"
#include "cubesat_adcs/bridge/plant/msg_conversions.h"
#include "cubesat_adcs/config/yaml_config.h"
#include "cubesat_adcs/core/common/epoch.h"
#include "cubesat_adcs/core/mission/statistics.h"
#include "summary_json.h"

namespace {

using namespace adcs;
using adcs::bridge::TickClock;
using adcs::bridge::UnitCounts;

const std::vector<cli::FlagSpec> kFlags = {
    {"out", true, "write the metrics JSON here (default: stdout)"},
    {"config", true,
     "configuration directory under the bag's adcs/metadata (default: $ADCS_CONFIG_DIR or the "
     "package's); a bag without metadata is analysed with it alone"},
    {"series", true,
     "also write each scored tick's error angles here as CSV (tick, then adcs_sim --out's t, "
     "mode, error_deg, est_error_deg; nan where the bag lacks the tick's command or estimate, or "
     "without a target or a valid estimate), for the bag analysis's figures"},
    {"report-reference", false,
     "write the report's reference numbers (the summary's \"report\" column) instead, as one "
     "JSON object; no BAG"},
    {"help", false, "print this help"},
};

// The registry's mode_sets.pointing (names.h), which the Python analysis reads, is the core's
// isPointingMode (the core may not include the bridge's names.h, so it is checked here).
constexpr bool pointingModesAgree() {
  for (int m = 0; m < names::mode::kCount; ++m) {
    if (names::mode::isIn(names::mode::kPointing, m) != isPointingMode(static_cast<Mode>(m))) {
      return false;
    }
  }
  return true;
}
static_assert(pointingModesAgree(),
              "names.yaml mode_sets.pointing is not adcs::isPointingMode's set of modes");

std::string bagTopic(const char* name) { return std::string("/") + name; }

// The plant's configuration of the recorded run: the configuration directory with the plant
// view the bag's adcs/metadata recorded on top (what the run used).
PlantConfig runConfiguration(rosbag::Bag& bag, const cli::Args& args) {
  MapParamSource config = loadConfigDirectory(cli::configDirectory(args, ADCS_CONFIG_DIR));
  rosbag::View view(bag, rosbag::TopicQuery(bagTopic(names::topic::kMetadata)));
  for (const rosbag::MessageInstance& m : view) {
    const auto meta = m.instantiate<cubesat_adcs::MissionMetadata>();
    if (meta == nullptr) continue;
    char path[] = "/tmp/adcs_bag_metrics_XXXXXX";
    const int fd = mkstemp(path);
    if (fd < 0) throw std::runtime_error("cannot create a temporary file for the metadata");
    close(fd);
    std::ofstream(path) << meta->plant_config_yaml;
    MapParamSource recorded;
    try {
      loadYamlFile(path, recorded);
    } catch (...) {
      std::remove(path);
      throw;
    }
    std::remove(path);
    for (const auto& [key, value] : recorded.values()) config.set(key, value);
    break;
  }
  return loadPlantConfig(config);
}

// What the bag holds of one tick.
struct TickInputs {
  std::optional<TruthSample> truth;
  std::optional<TorqueCommand> command;
  std::optional<AttitudeEstimate> estimate;
  std::optional<StarTrackerMeasurement> star;
  std::optional<ActuatorCommand> actuators;  ///< the allocator's record (fsw/allocation)
  std::optional<ModeChange> mode;
  std::optional<FaultStatus> faults;  ///< the fault verdicts (fsw/faults): their declarations
};

// Ticks gathered from the bag in its order, scored in tick order once no later message can
// belong to them (the lockstep graph publishes tick k+1 after tick k's command). Only the
// run's ticks 0 .. plant.ticks() - 1 count, as in adcs_sim: the bag's last truth state (tick
// plant.ticks()) is where the run ended, and the flight software's answer to it acts on no tick.
class BagScorer {
 public:
  explicit BagScorer(const PlantConfig& plant)
      : stats_(missionStatistics(plant)), ticks_(plant.ticks()) {}

  /// The inputs of tick k, to fill in; a message of a tick already scored goes nowhere.
  TickInputs& at(long k) {
    if (k > newest_) {
      newest_ = k;
      scoreBefore(k - kWindow);
    }
    if (k <= scored_) {
      ++late_;
      discarded_ = TickInputs();
      return discarded_;
    }
    return pending_[k];
  }
  void finish() { scoreBefore(newest_ + 1); }
  /// Each scored tick's error angles go to `series` too (CSV, header written here).
  void writeSeries(std::FILE* series) {
    series_ = series;
    std::fputs("tick,t,mode,error_deg,est_error_deg\n", series_);
  }
  MissionSummary summary() const { return stats_.summary(); }
  long late() const { return late_; }
  long scored() const { return records_; }

 private:
  static constexpr long kWindow = 100;  ///< ticks a message may arrive after a later tick's

  void scoreBefore(long k_end) {
    while (!pending_.empty() && pending_.begin()->first < k_end) {
      score(pending_.begin()->first, pending_.begin()->second);
      pending_.erase(pending_.begin());
    }
  }

  void score(long k, const TickInputs& in) {
    scored_ = k;
    if (in.command) command_ = *in.command;
    if (in.estimate) estimate_ = *in.estimate;
    if (in.star) star_ = *in.star;
    if (in.actuators) actuators_ = *in.actuators;
    if (in.mode) mode_ = in.mode->transition.to;
    if (!in.truth || k >= ticks_) return;  // a tick the recording lacks, or after the run
    TorqueCommand command = command_;
    if (!in.command && mode_) command.mode = *mode_;
    if (in.mode && in.mode->transition.from != in.mode->transition.to) {
      command.transition = in.mode->transition;
    }
    TickRecord r = tickRecord(*in.truth, star_, estimate_, command, actuators_);
    if (!in.command) r.true_error_angle_rad = std::numeric_limits<double>::quiet_NaN();
    if (!in.estimate) r.estimation_error_rad = std::numeric_limits<double>::quiet_NaN();
    if (in.faults) r.fault_events = in.faults->declared;
    stats_.add(r);
    ++records_;
    if (series_ != nullptr) {
      std::fprintf(series_, "%ld,%.3f,%s,%.6e,%.6e\n", k, r.t_s, modeName(r.command.mode),
                   r.true_error_angle_rad * kRadToDeg, r.estimation_error_rad * kRadToDeg);
    }
  }

  MissionStatistics stats_;
  long ticks_;
  std::map<long, TickInputs> pending_;
  TickInputs discarded_;
  long newest_ = -1, scored_ = -1, late_ = 0, records_ = 0;
  TorqueCommand command_;
  AttitudeEstimate estimate_;
  StarTrackerMeasurement star_;
  ActuatorCommand actuators_;
  std::optional<Mode> mode_;
  std::FILE* series_ = nullptr;  ///< --series, not owned
};

// Converts one message into its tick's inputs; false when the instance is none of them.
template <class Msg, class Field>
bool take(const rosbag::MessageInstance& m, const TickClock& clock, const UnitCounts& units,
          BagScorer& scorer, Field field) {
  const auto msg = m.instantiate<Msg>();
  if (msg == nullptr) return false;
  const long k = clock.tickOf(msg->header.stamp);
  (scorer.at(k).*field).emplace(bridge::fromTickMsg(*msg, clock, units));
  return true;
}

bool takeMode(const rosbag::MessageInstance& m, const TickClock& clock, BagScorer& scorer) {
  const auto msg = m.instantiate<cubesat_adcs::ModeStatus>();
  if (msg == nullptr) return false;
  scorer.at(clock.tickOf(msg->header.stamp)).mode = bridge::fromMsg(*msg, clock);
  return true;
}

void read(rosbag::Bag& bag, const TickClock& clock, const UnitCounts& units, BagScorer& scorer,
          long& refused) {
  const std::vector<std::string> topics = {
      bagTopic(names::topic::kTruthState), bagTopic(names::topic::kTorqueCommand),
      bagTopic(names::topic::kAttitude),   bagTopic(names::topic::kStarTracker),
      bagTopic(names::topic::kAllocation), bagTopic(names::topic::kMode),
      bagTopic(names::topic::kFaults)};
  rosbag::View view(bag, rosbag::TopicQuery(topics));
  for (const rosbag::MessageInstance& m : view) {
    try {
      take<cubesat_adcs::TruthState>(m, clock, units, scorer, &TickInputs::truth) ||
          take<cubesat_adcs::TorqueCommand>(m, clock, units, scorer, &TickInputs::command) ||
          take<cubesat_adcs::AttitudeEstimate>(m, clock, units, scorer, &TickInputs::estimate) ||
          take<cubesat_adcs::StarTrackerMeasurement>(m, clock, units, scorer, &TickInputs::star) ||
          take<cubesat_adcs::ActuationRecord>(m, clock, units, scorer, &TickInputs::actuators) ||
          take<cubesat_adcs::FaultStatus>(m, clock, units, scorer, &TickInputs::faults) ||
          takeMode(m, clock, scorer);
    } catch (const std::invalid_argument& e) {  // BadMessage: what the graph would refuse
      if (refused++ < 3) {
        std::fprintf(stderr, "adcs_bag_metrics: %s refused: %s\n", m.getTopic().c_str(), e.what());
      }
    }
  }
  scorer.finish();
}

// Writes `text` to the file --out names, or to stdout without --out.
void writeOut(const cli::Args& args, const std::string& text) {
  const std::string out = args.text("out", "");
  if (out.empty()) {
    std::fputs(text.c_str(), stdout);
  } else if (!(std::ofstream(out) << text)) {
    throw cli::UsageError("--out: cannot write '" + out + "'");
  }
}

int run(const cli::Args& args) {
  if (args.has("report-reference")) {
    if (!args.positionals().empty()) throw cli::UsageError("--report-reference takes no BAG");
    writeOut(args, report::writeJson(report::reportReferenceJson()) + "\n");
    return 0;
  }
  if (args.positionals().size() != 1) throw cli::UsageError("expected one BAG");
  const std::string path = args.positionals().front();
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error("cannot read the bag " + path + ": " + e.what());
  }
  const PlantConfig plant = runConfiguration(bag, args);
  const TickClock clock(MissionClock::fromIso8601(plant.epoch_utc).epochUnixSeconds(),
                        plant.control_period_s);
  BagScorer scorer(plant);
  const std::string series_path = args.text("series", "");
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> series(nullptr, &std::fclose);
  if (!series_path.empty()) {
    series.reset(std::fopen(series_path.c_str(), "w"));
    if (series == nullptr) throw cli::UsageError("--series: cannot write '" + series_path + "'");
    scorer.writeSeries(series.get());
  }
  long refused = 0;
  read(bag, clock, bridge::unitCounts(plant.jets, plant.wheels), scorer, refused);
  if (series != nullptr && std::fclose(series.release()) != 0) {
    throw std::runtime_error("--series: cannot write '" + series_path + "'");
  }
  if (refused > 0 || scorer.late() > 0) {
    std::fprintf(stderr,
                 "adcs_bag_metrics: %ld message(s) refused, %ld after their tick was "
                 "scored; %ld tick(s) scored\n",
                 refused, scorer.late(), scorer.scored());
  }
  writeOut(args, report::summaryText(scorer.summary()) + "\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return adcs::cli::guarded("adcs_bag_metrics", [&] {
    const adcs::cli::Args args(argc, argv, 1, kFlags);
    if (args.has("help")) {
      std::printf(
          "usage: adcs_bag_metrics BAG [--out FILE] [--config DIR] [--series CSV]\n"
          "       adcs_bag_metrics --report-reference [--out FILE]\n"
          "The mission metrics of a recorded bag, as adcs_sim --summary-json writes "
          "them.\n%s",
          adcs::cli::describeFlags(kFlags).c_str());
      return 0;
    }
    return run(args);
  });
}
