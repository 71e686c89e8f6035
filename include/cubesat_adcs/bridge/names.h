// Every ROS name of the graph in one place: node, topic, service and frame names, the
// parameters every node reads and the configuration namespaces of each side. The launch
// files use the same strings; test/python/test_names.py parses this header and every launch
// and .test file and fails on any name, remap, parameter or required-node list that differs.
#pragma once

#include <array>
#include <utility>

namespace adcs::names {

// ---- nodes
inline constexpr const char* kTruthDynamics = "truth_dynamics";
inline constexpr const char* kGyro = "gyro";
inline constexpr const char* kStarTracker = "star_tracker";
inline constexpr const char* kEstimator = "estimator";
inline constexpr const char* kModeManager = "mode_manager";
inline constexpr const char* kAllocator = "allocator";
inline constexpr const char* kMissionMonitor = "mission_monitor";
inline constexpr const char* kMissionRecorder = "mission_recorder";
/// The nodes the truth waits for (adcs/ready) before the first tick, unless the launch
/// names others (~required_nodes).
inline constexpr std::array<const char*, 5> kRequiredNodes = {kGyro, kStarTracker, kEstimator,
                                                              kModeManager, kAllocator};
/// The nodes of one tick, which adcs_graph runs unless ~nodes names others.
inline constexpr std::array<const char*, 6> kTickNodes = {
    kTruthDynamics, kGyro, kStarTracker, kEstimator, kModeManager, kAllocator};

// ---- topics (relative: a launch may push the whole graph into a namespace)
inline constexpr const char* kClock = "/clock";
inline constexpr const char* kTruthState = "sim/state";
inline constexpr const char* kDisturbances = "sim/disturbances";
inline constexpr const char* kAppliedCommand = "sim/applied_command";
inline constexpr const char* kMissionStatus = "sim/mission_status";
inline constexpr const char* kGyroTopic = "sensors/gyro";
inline constexpr const char* kStarTrackerTopic = "sensors/star_tracker";
inline constexpr const char* kWheels = "sensors/wheels";
inline constexpr const char* kAttitude = "fsw/attitude";
inline constexpr const char* kEstimatorHealth = "fsw/estimator_health";
inline constexpr const char* kTorqueCommand = "fsw/torque_command";
inline constexpr const char* kMode = "fsw/mode";
inline constexpr const char* kActuatorCommand = "actuators/command";
inline constexpr const char* kReady = "adcs/ready";
inline constexpr const char* kTf = "/tf";
inline constexpr const char* kTfStatic = "/tf_static";
inline constexpr const char* kDiagnostics = "/diagnostics";
inline constexpr const char* kRosoutAgg = "/rosout_agg";
inline constexpr const char* kMetadata = "adcs/metadata";
/// The mission recorder's progress: the truth runs at most mission/record_window_ticks ahead
/// of it. Only the recorder publishes it, in every layout (it always runs in its own process).
inline constexpr const char* kRecorderStatus = "adcs/recorder_status";
/// Publisher and subscriber queue of the per-tick topics (/tf and /diagnostics too: the node
/// base advertises them with it, where tf2_ros and diagnostic_updater would keep 100 and 1). The
/// lockstep loop waits only for the allocator, so a subscriber in another process (recorder, test
/// checker) can lag the graph by many ticks at 2,000x real time, and a burst of foreign messages
/// (test_fuzz) can outrun a node for a moment; roscpp keeps up to this many messages per connection
/// and subscriber (1,000 sim-s of ticks, a few MB) before it drops the oldest.
inline constexpr unsigned kTickQueue = 10000;
/// The node that publishes each per-tick input topic: a node accepts such an input only from
/// it (unless kManagerParam or kTrustedPublisherParam says otherwise).
inline constexpr std::array<std::pair<const char*, const char*>, 10> kTopicPublishers = {{
    {kTruthState, kTruthDynamics},
    {kDisturbances, kTruthDynamics},
    {kWheels, kTruthDynamics},
    {kAppliedCommand, kTruthDynamics},
    {kGyroTopic, kGyro},
    {kStarTrackerTopic, kStarTracker},
    {kAttitude, kEstimator},
    {kEstimatorHealth, kEstimator},
    {kTorqueCommand, kModeManager},
    {kActuatorCommand, kAllocator},
}};
/// The other topics with one publisher (not per tick): the recorder keeps them only from it.
inline constexpr std::array<std::pair<const char*, const char*>, 3> kEventTopicPublishers = {{
    {kClock, kTruthDynamics},
    {kMissionStatus, kTruthDynamics},
    {kMode, kModeManager},
}};

// ---- services
inline constexpr const char* kInjectFault = "sim/inject_fault";
inline constexpr const char* kSetMode = "fsw/set_mode";
inline constexpr const char* kGetStatus = "fsw/get_status";

// ---- tf frames
inline constexpr const char* kFrameEci = "eci";
inline constexpr const char* kFrameEcef = "ecef";
inline constexpr const char* kFrameLvlh = "lvlh";
inline constexpr const char* kFrameSun = "sun";
inline constexpr const char* kFrameBody = "body";
inline constexpr const char* kFrameBodyEstimate = "body_est";
inline constexpr const char* kFrameStarTracker = "star_tracker";
inline constexpr const char* kFrameJetPrefix = "jet_";   ///< jet_1 .. jet_4
inline constexpr const char* kFrameWheelPrefix = "rw_";  ///< rw_1 .. rw_4

// ---- parameters
/// Directory of config/*.yaml (relative file names such as the IGRF file resolve there).
inline constexpr const char* kConfigDirParam = "/adcs/config_dir";
/// The overrides file config.launch loaded (absent: none); the simulator side checks its
/// top-level names, which no node reads when misspelt.
inline constexpr const char* kOverridesFileParam = "/adcs/overrides_file";
/// Set by launch/mission.launch in_process:=true or one_process:=true: the process every
/// publisher of the graph lives in (nodelet manager or adcs_graph; all messages then carry its
/// caller id).
inline constexpr const char* kManagerParam = "/adcs/manager";
/// If set, every node accepts inputs only from this publisher (e.g. /player for a replayed
/// bag); "*" accepts any publisher (the fuzz test, to reach the content checks).
inline constexpr const char* kTrustedPublisherParam = "/adcs/trusted_publisher";

/// Configuration namespaces each side loads from the parameter server (config/*.yaml), and
/// the side's override tree ("plant" / "onboard", optional). The flight software never
/// loads "plant".
inline constexpr std::array<const char*, 6> kPlantNamespaces = {
    "mission", "orbit", "environment", "spacecraft", "actuators", "sensors"};
inline constexpr std::array<const char*, 9> kOnboardNamespaces = {
    "mission", "orbit",     "environment", "spacecraft", "actuators",
    "sensors", "estimator", "control",     "allocation"};

}  // namespace adcs::names
