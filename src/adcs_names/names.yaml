# Every ROS name of the graph in one place: node, topic, service and frame names, the
# parameters every node reads, the configuration namespaces of each side and the flight
# software's modes. The one source of them: the build generates the C++ header
# cubesat_adcs/bridge/names.h from this file (src/adcs_names/cpp_header.py, namespace
# adcs::names) and the Python module adcs_names reads it. The launch files repeat some names
# by hand; test/python/test_names.py checks every launch and .test file against this file.
#
# Form: each of nodes, topics, services, frames and params maps a key to its name, or to
# {name, doc}; C++ spells a key k + CamelCase in the section's namespace (topics: gyro ->
# adcs::names::topic::kGyro), Python upper case (adcs_names.topic.GYRO). The lists refer to
# those keys.

nodes:
  truth_dynamics: truth_dynamics
  gyro: gyro
  star_tracker: star_tracker
  estimator: estimator
  mode_manager: mode_manager
  allocator: allocator
  mission_monitor: mission_monitor
  mission_recorder: mission_recorder

# Relative (a launch may push the whole graph into a namespace), but for /clock, /tf and the
# like.
topics:
  clock: /clock
  truth_state: sim/state
  disturbances: sim/disturbances
  applied_command:
    name: sim/applied_command
    doc: >-
      The truth's record of what the plant applied each tick (ActuationRecord): the command
      after the injected faults and the latch valve, with the torques of the true geometry and
      the propellant burnt; the mission recorder waits for it.
  mission_status: sim/mission_status
  gyro: sensors/gyro
  star_tracker: sensors/star_tracker
  wheels: sensors/wheels
  attitude: fsw/attitude
  estimator_health:
    name: fsw/estimator_health
    doc: >-
      The estimator's health each tick (EstimatorHealth): the star tracker's innovation test
      (NIS and its gate), the NIS window, accepted and rejected samples, bias-change events.
  torque_command: fsw/torque_command
  mode: fsw/mode
  faults:
    name: fsw/faults
    doc: >-
      The flight software's fault verdicts of each tick (FaultStatus), from the estimator
      node's FaultStage, the one owner of fault detection; the mode manager and the allocator
      read them.
  allocation:
    name: fsw/allocation
    doc: >-
      The allocator's own record of what it commanded each tick (ActuationRecord), with the
      torque it expects the actuators to deliver (T_p) and the propellant rate: the estimator
      and the fault detection read it, never the hardware command actuators/command.
  actuator_command:
    name: actuators/command
    doc: >-
      The hardware command of each tick (ActuatorCommand): jets, wheel momentum rates and the
      latch valve, nothing of the flight software's state; the truth holds it over the tick.
  ready: adcs/ready
  tf: /tf
  tf_static: /tf_static
  diagnostics: /diagnostics
  rosout_agg: /rosout_agg
  metadata: adcs/metadata
  recorder_status:
    name: adcs/recorder_status
    doc: >-
      The mission recorder's progress: the truth runs at most mission/record_window_ticks
      ahead of it. Only the recorder publishes it, in every layout (it always runs in its own
      process).

services:
  inject_fault: sim/inject_fault
  set_mode: fsw/set_mode
  get_status: fsw/get_status

# tf frames.
frames:
  eci: eci
  ecef: ecef
  lvlh: lvlh
  sun: sun
  body: body
  body_estimate: body_est
  star_tracker: star_tracker
  jet_prefix: {name: jet_, doc: jet_1 .. jet_4}
  wheel_prefix: {name: rw_, doc: rw_1 .. rw_4}

params:
  config_dir:
    name: /adcs/config_dir
    doc: >-
      Directory of config/*.yaml (relative file names such as the IGRF file resolve there).
  overrides_file:
    name: /adcs/overrides_file
    doc: >-
      The overrides file config.launch loaded (absent: none); the simulator side checks its
      top-level names, which no node reads when misspelt.
  manager:
    name: /adcs/manager
    doc: >-
      Set by launch/mission.launch in_process:=true or one_process:=true: the process every
      publisher of the graph lives in (nodelet manager or adcs_graph; all messages then carry
      its caller id).
  trusted_publisher:
    name: /adcs/trusted_publisher
    doc: >-
      If set, every node accepts inputs only from this publisher (e.g. /player for a replayed
      bag); "*" accepts any publisher (the fuzz test, to reach the content checks).
  failures:
    name: /adcs/failures
    doc: >-
      Why a node ended with an error: the node base sets <this>/<node> (a graph process also
      <this>/<process>) to the reason, where adcs_launch reads it for its last line.

# Each list holds one kind of entry: node keys (nodes), (topic key, node key) pairs
# (topic_nodes) or plain strings (strings).
lists:
  required_nodes:
    doc: >-
      The nodes the truth waits for (adcs/ready) before the first tick, unless the launch
      names others (~required_nodes).
    nodes: [gyro, star_tracker, estimator, mode_manager, allocator]
  tick_nodes:
    doc: The nodes of one tick, which adcs_graph runs unless ~nodes names others.
    nodes: [truth_dynamics, gyro, star_tracker, estimator, mode_manager, allocator]
  topic_publishers:
    doc: >-
      The node that publishes each per-tick input topic: a node accepts such an input only
      from it (unless params manager or trusted_publisher says otherwise).
    topic_nodes:
      - [truth_state, truth_dynamics]
      - [disturbances, truth_dynamics]
      - [wheels, truth_dynamics]
      - [applied_command, truth_dynamics]
      - [gyro, gyro]
      - [star_tracker, star_tracker]
      - [attitude, estimator]
      - [estimator_health, estimator]
      - [faults, estimator]
      - [torque_command, mode_manager]
      - [actuator_command, allocator]
      - [allocation, allocator]
  event_topic_publishers:
    doc: >-
      The other topics with one publisher (not per tick): the recorder keeps them only from
      it.
    topic_nodes:
      - [clock, truth_dynamics]
      - [mission_status, truth_dynamics]
      - [mode, mode_manager]
  plant_namespaces:
    doc: >-
      Configuration namespaces the plant side loads from the parameter server (config/*.yaml),
      and its override tree "plant" (optional).
    strings: [mission, orbit, environment, spacecraft, actuators, sensors]
  onboard_namespaces:
    doc: >-
      Configuration namespaces the flight software loads from the parameter server, and its
      override tree "onboard" (optional). The flight software never loads "plant".
    strings: [mission, orbit, environment, spacecraft, actuators, sensors, estimator, control,
              allocation]

numbers:
  tick_queue:
    doc: >-
      Publisher and subscriber queue of the per-tick topics (/tf and /diagnostics too: the
      node base advertises them with it, where tf2_ros and diagnostic_updater would keep 100
      and 1). The lockstep loop waits only for the allocator, so a subscriber in another
      process (recorder, test checker) can lag the graph by many ticks at 2,000x real time,
      and a burst of foreign messages (test_fuzz) can outrun a node for a moment; roscpp keeps
      up to this many messages per connection and subscriber (1,000 sim-s of ticks, a few MB)
      before it drops the oldest.
    value: 10000

# The flight software's modes and their numbers: msg/ModeStatus.msg's MODE_<name> constants
# and the core's enum adcs::Mode, whose modeName() spells them so. The bridge
# (src/bridge/msg_conversions.cpp) static_asserts that all three agree; test_msg_conversions
# checks modeName().
modes:
  DETUMBLE_COARSE: 0
  DETUMBLE_FINE: 1
  SLEW: 2
  SUN_POINTING: 3
  EARTH_POINTING: 4
  DESATURATION: 5
  SAFE: 6

# Sets of modes (names of modes:), the one list of each that the C++ (names.h mode::k<Set>,
# which adcs::isPointingMode reads) and the Python (adcs_names.POINTING_MODES, ...: the numbers)
# share.
mode_sets:
  pointing:
    doc: >-
      The modes with an attitude target (TorqueCommand.target != 0, an error angle):
      adcs::isPointingMode.
    modes: [SLEW, SUN_POINTING, EARTH_POINTING, DESATURATION]
  detumbling:
    doc: The rate-damping modes of the start, before the first SLEW.
    modes: [DETUMBLE_COARSE, DETUMBLE_FINE]
