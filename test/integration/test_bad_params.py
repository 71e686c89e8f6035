#!/usr/bin/env python3
"""Bad configuration stops every node at start-up (rostest, its own master): table-driven.

Each case copies the configuration loaded by config.launch into a namespace of its own,
breaks one parameter (missing, non-finite, negative, out of range, wrong type) and starts
one of the six node executables in that namespace. The node must exit non-zero within a few
seconds and name the parameter. Every leaf key of the configuration is tested missing and,
when numeric, non-finite, each with one of the nodes that read it in turn: the simulator
nodes read the plant's view (mission ... sensors), the flight-software nodes the on-board
view (the epoch and tick of mission, orbit, the Sun keys of environment, spacecraft,
actuators, sensors, estimator, control, allocation). The curated cases add signs, ranges and
types. Control cases start each node with the intact copy, simulator nodes with a broken
flight-software key they never read and a flight-software node with a misspelt plant override,
and expect them to keep running, so the harness cannot pass vacuously.

Strict configuration: an unknown key or a misspelt override (an overrides file loaded as
roslaunch loads it) stops the nodes that own it, and one mistake of each kind (unknown, NaN,
wrong type, out of range, missing, bad list) gives the node exactly adcs_sim's message for the
same mistake (adcs_propagate and adcs_env refuse it too). adcs_launch, in all three layouts,
exits non-zero with that message on its last line."""
import copy
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import unittest

import roslib.packages
import rosparam  # noqa: F401 (yaml's rosparam constructors, as roslaunch loads files)
import rospy
import rostest
import yaml

import adcs_names as names

SECTIONS = ["mission", "orbit", "environment", "spacecraft", "actuators", "sensors",
            "estimator", "control", "allocation"]
PLANT_NODES = [names.node.TRUTH_DYNAMICS, names.node.GYRO, names.node.STAR_TRACKER]
FSW_NODES = [names.node.ESTIMATOR, names.node.MODE_MANAGER, names.node.ALLOCATOR]
NODES = PLANT_NODES + FSW_NODES
# What the flight software reads (OnboardConfig): its own sections, and of the others only
# these keys of mission and environment (the whole orbit, spacecraft, actuators, sensors).
ONBOARD_ONLY = ("estimator/", "control/", "allocation/")
ONBOARD_MISSION = {"mission/epoch_utc", "mission/control_period_s"}
ONBOARD_ENVIRONMENT = {"environment/sun_model", "environment/report_sun_lambda0_deg",
                       "environment/year_length_days", "environment/sun_ephemeris_knot_s",
                       "environment/eclipse_model", "environment/sun_radius_km"}


def readers(key):
    """The nodes that read (and so must refuse) a configuration key."""
    if key.startswith(ONBOARD_ONLY):
        return FSW_NODES
    if key.startswith("mission/"):
        return PLANT_NODES + (FSW_NODES if key in ONBOARD_MISSION else [])
    if key.startswith("environment/"):
        return PLANT_NODES + (FSW_NODES if key in ONBOARD_ENVIRONMENT else [])
    return NODES
# Keys the loaders treat as optional, with their documented default.
OPTIONAL = {"mission/faults", "environment/atmosphere/density_scale"}
EXIT_WITHIN_S = 20.0
PARALLEL = 4


def leaves(tree, prefix=""):
    for k, v in sorted(tree.items()):
        key = prefix + k
        if isinstance(v, dict):
            yield from leaves(v, key + "/")
        else:
            yield key, v


def without(tree, key):
    t = copy.deepcopy(tree)
    parts = key.split("/")
    node = t
    for p in parts[:-1]:
        node = node[p]
    del node[parts[-1]]
    return t


def replaced(tree, key, value):
    t = copy.deepcopy(tree)
    parts = key.split("/")
    node = t
    for p in parts[:-1]:
        node = node[p]
    node[parts[-1]] = value
    return t


def executable(node, suffix="_node"):
    paths = roslib.packages.find_node("cubesat_adcs", node + suffix)
    if not paths:
        raise RuntimeError("cannot find %s%s (build the workspace)" % (node, suffix))
    return paths[0]


def yaml_leaves(text):
    """The leaves of an overrides file as roslaunch's <rosparam command="load"> sets them."""
    return dict(leaves(yaml.safe_load(text) or {}))


# One mistake of each kind as an overrides file, the node that must refuse it, and the message
# (adcs_sim's, which the node must give word for word).
UNKNOWN = ": unknown key (did you mean %s?)"
SAME_MESSAGE = [
    (names.node.TRUTH_DYNAMICS, "plant: {spacecraft: {mass_kgg: 8.4}}\n",
     "plant/spacecraft/mass_kgg" + UNKNOWN % "plant/spacecraft/mass_kg"),
    (names.node.GYRO, "spacecraft: {drag_coefficent: 2.2}\n",
     "spacecraft/drag_coefficent" + UNKNOWN % "spacecraft/drag_coefficient"),
    (names.node.ESTIMATOR, "onboard: {estimator: {k_a_1s: 0.1}}\n",
     "onboard/estimator/k_a_1s" + UNKNOWN % "onboard/estimator/k_a_1_s"),
    (names.node.MODE_MANAGER, "control: {modes: {slew_done_dg: 3.0}}\n",
     "control/modes/slew_done_dg" + UNKNOWN % "control/modes/slew_done_deg"),
    (names.node.TRUTH_DYNAMICS, "plant: {spacecraft: {mass_kg: .nan}}\n",
     "plant/spacecraft/mass_kg: must be a finite number"),
    (names.node.STAR_TRACKER, "spacecraft: {mass_kg: heavy}\n",
     "spacecraft/mass_kg: must be a number, got 'heavy'"),
    (names.node.ALLOCATOR, "mission: {control_period_s: yes}\n",
     "mission/control_period_s: must be a number, got true"),
    (names.node.TRUTH_DYNAMICS, "mission: {physics_substeps: 0}\n",
     "mission/physics_substeps: must be an integer in [1, 1000], got 0"),
    (names.node.ESTIMATOR, "estimator: {wahba_weights: [0.5, a, 0.5]}\n",
     "estimator/wahba_weights: a list must hold only numbers or only strings"),
]
MISSING = (names.node.TRUTH_DYNAMICS, "orbit/mu_km3_s2",
           "orbit/mu_km3_s2: missing (expected a number)")
ANSI = re.compile(r"\x1b\[[0-9;]*m")


def startup_failure(output):
    """The reason a node gave for not starting (reportStartupFailure's FATAL line)."""
    for line in ANSI.sub("", output).splitlines():
        if "cannot start: " in line:
            return line.split("cannot start: ", 1)[1].strip()
    return None


# Each tool that loads a configuration: (command, flags) of a short run.
TOOLS = {"adcs_sim": ([], ["--duration", "1", "--quiet"]),
         "adcs_propagate": ([], ["--duration", "1", "--out", os.devnull]),
         "adcs_env": (["gmst", "2024-09-22T12:44:00"], [])}


def tool_message(config_dir, overrides=None, section_files=None, tool="adcs_sim"):
    """A tool's exit status and first "<tool>: " line of stderr (its error when it fails) on
    a copy of config_dir with an overrides file or some sections rewritten ({section: tree})."""
    scratch = tempfile.mkdtemp(prefix="adcs_bad_params_")
    try:
        shutil.copytree(config_dir, scratch, dirs_exist_ok=True)
        if overrides is not None:
            with open(os.path.join(scratch, "zz_overrides.yaml"), "w") as f:
                f.write(overrides)
        for section, tree in (section_files or {}).items():
            with open(os.path.join(scratch, section + ".yaml"), "w") as f:
                yaml.safe_dump({section: tree}, f)
        command, flags = TOOLS[tool]
        run = subprocess.run([executable(tool, suffix="")] + command + ["--config", scratch]
                             + flags, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=120)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    prefix = tool + ": "
    lines = [ln for ln in run.stderr.decode(errors="replace").splitlines()
             if ln.startswith(prefix)]
    return run.returncode, lines[0][len(prefix):] if lines else None


class Case:
    def __init__(self, name, node, config, expect, private=None, overrides=None, exact=False):
        self.name, self.node, self.config, self.expect = name, node, config, expect
        self.private = private or {}
        self.overrides = overrides  # YAML text loaded on top, as launch's overrides:=
        self.exact = exact  # expect is the whole reason the node gives, not a part of it


class BadParameters(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("bad_params", anonymous=True)
        cls.config = {s: rospy.get_param("/" + s) for s in SECTIONS}

    def cases(self):
        full = {}
        for section in SECTIONS:
            for key, value in leaves(self.config[section], section + "/"):
                full[key] = value
        out = []
        i = 0
        siblings = {}
        for key in full:
            parent = key.rsplit("/", 1)[0]
            siblings[parent] = siblings.get(parent, 0) + 1
        for key, value in sorted(full.items()):
            if key in OPTIONAL:
                continue
            # A key that is its map's only entry takes the map with it (rw_1: {axis}); the
            # loader then names the map's parent ("actuators/wheels: must contain exactly 4").
            parent = key.rsplit("/", 1)[0]
            expect = key if siblings[parent] > 1 else parent.rsplit("/", 1)[0]
            nodes = readers(key)
            out.append(Case("missing " + key, nodes[i % len(nodes)], ("del", key), expect))
            i += 1
            if isinstance(value, bool) or isinstance(value, str):
                continue
            if isinstance(value, (int, float)):
                bad = float("nan") if i % 2 else float("inf")
            elif isinstance(value, list) and value and isinstance(value[0], (int, float)):
                bad = [float("nan")] + list(value[1:])
            else:
                continue
            out.append(Case("non-finite " + key, nodes[i % len(nodes)], ("set", key, bad), key))
            i += 1
        curated = [
            ("negative", "mission/control_period_s", -0.1),
            ("negative", "mission/duration_s", -5.0),
            ("negative", "actuators/jets/thrust_n", -0.005),
            ("negative", "actuators/wheels/max_momentum_nms", -0.02),
            ("negative", "sensors/star_tracker/fov_deg", -20.0),
            ("negative", "sensors/gyro/arw_deg_sqrt_h", -0.15),
            ("negative", "allocation/desaturation_tau_s", -5.0),
            ("negative", "control/modes/detumble_fine_duration_s", -60.0),
            ("out of range", "mission/physics_substeps", 0),
            ("out of range", "mission/control_period_s", 100.0),
            ("out of range", "sensors/star_tracker/stars_per_sample", 4),
            ("out of range", "sensors/gyro/sample_rate_hz", 15.0),
            ("out of range", "allocation/fault_detection/stuck_jet_torque_fraction", 2.0),
            ("out of range", "spacecraft/inertia_kgm2", [1, 0, 0, 0, -1, 0, 0, 0, 1]),
            ("out of range", "mission/initial_attitude_A_BN", [1, 0, 0, 0, 1, 0, 0, 0, 2]),
            ("wrong type", "mission/epoch_utc", "yesterday"),
            ("wrong type", "mission/seed", "one"),
            ("wrong type", "mission/initial_rate_deg_s", [1.0, 2.0]),
            ("wrong type", "mission/faults", ["jet_stuck_on start=3"]),
        ]
        for j, (what, key, value) in enumerate(curated):
            expect = "mission/faults" if key == "mission/faults" else key
            nodes = readers(key)
            out.append(Case("%s %s" % (what, key), nodes[j % len(nodes)], ("set", key, value),
                            expect))
        out += [
            Case("bad ~actuators", names.node.MODE_MANAGER, None, "actuators",
                 {"actuators": "rockets"}),
            Case("negative ~command_wait_ticks", names.node.ESTIMATOR, None, "command_wait_ticks",
                 {"command_wait_ticks": -1}),
            Case("missing ~bag", names.node.MISSION_RECORDER, None, "bag", {}),
            Case("bad recorder ~actuators", names.node.MISSION_RECORDER, None, "actuators",
                 {"bag": "/tmp/adcs_bad_params_never_written.bag", "actuators": "rockets"}),
            Case("bad ~profile", names.node.MISSION_RECORDER, None, "profile",
                 {"bag": "/tmp/adcs_bad_params_never_written.bag", "profile": "everything"}),
        ]
        out += [Case("negative ~stale_after_s", n, None, "stale_after_s", {"stale_after_s": -1.0})
                for n in NODES if n != names.node.TRUTH_DYNAMICS]
        return out

    def start(self, index, case):
        ns = "/bad_%d" % index
        config = copy.deepcopy(self.config)
        if case.config is not None:
            op, key = case.config[0], case.config[1]
            section, rest = key.split("/", 1)
            config[section] = (without(config[section], rest) if op == "del"
                               else replaced(config[section], rest, case.config[2]))
        for section, tree in config.items():
            rospy.set_param(ns + "/" + section, tree)
        for key, value in yaml_leaves(case.overrides or "").items():
            rospy.set_param(ns + "/" + key, value)
        for k, v in case.private.items():
            rospy.set_param(ns + "/" + case.node + "/" + k, v)
        return subprocess.Popen([executable(case.node), "__ns:=" + ns, "__name:=" + case.node],
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                stdin=subprocess.DEVNULL)

    def run_cases(self, cases, first_index=0):
        """Start every case's node (PARALLEL at a time); (case, exit status or None when it was
        still running after EXIT_WITHIN_S, output) for each."""
        results, running = [], []
        pending = list(enumerate(cases, first_index))
        while pending or running:
            while pending and len(running) < PARALLEL:
                index, case = pending.pop(0)
                running.append((case, self.start(index, case), time.monotonic()))
            time.sleep(0.05)
            still = []
            for case, proc, t0 in running:
                code = proc.poll()
                if code is None and time.monotonic() - t0 < EXIT_WITHIN_S:
                    still.append((case, proc, t0))
                    continue
                if code is None:
                    proc.kill()
                    proc.wait()
                results.append((case, code, proc.stdout.read().decode(errors="replace")))
            running = still
        return results

    @staticmethod
    def refusal_failures(results):
        failures = []
        for case, code, out in results:
            reason = startup_failure(out)
            if code is None:
                failures.append("%s (%s): still running after %.0f s" % (
                    case.name, case.node, EXIT_WITHIN_S))
            elif code == 0:
                failures.append("%s (%s): exit status 0" % (case.name, case.node))
            elif case.exact and reason != case.expect:
                failures.append("%s (%s): reason %r, adcs_sim says %r" % (
                    case.name, case.node, reason, case.expect))
            elif case.expect not in out:
                failures.append("%s (%s): message does not name %s: %s" % (
                    case.name, case.node, case.expect, out.strip()[-300:]))
        return failures

    def test_every_node_refuses_every_bad_parameter(self):
        cases = self.cases()
        self.assertGreater(len(cases), 100)
        failures = self.refusal_failures(self.run_cases(cases))
        self.assertEqual(failures, [], "\n".join(failures))
        rospy.loginfo("bad_params: %d cases, every node refused every one", len(cases))

    def test_unknown_keys_and_every_kind_of_error_read_as_adcs_sim_reads_them(self):
        config_dir = rospy.get_param(names.param.CONFIG_DIR)
        cases = []
        for node, overrides, message in SAME_MESSAGE:
            code, sim = tool_message(config_dir, overrides=overrides)
            self.assertEqual((code, sim), (1, message), overrides)
            cases.append(Case("overrides " + overrides.strip(), node, None, message,
                              overrides=overrides, exact=True))
        node, key, message = MISSING
        section, rest = key.split("/", 1)
        code, sim = tool_message(
            config_dir, section_files={section: without(self.config[section], rest)})
        self.assertEqual((code, sim), (1, message), key)
        cases.append(Case("missing " + key, node, ("del", key), message, exact=True))
        # Every simulator node refuses a misspelt override; a flight-software node is not
        # concerned with the plant's overrides.
        misspelt = SAME_MESSAGE[0]
        cases += [Case("misspelt override", n, None, misspelt[2], overrides=misspelt[1],
                       exact=True) for n in PLANT_NODES + [names.node.MISSION_MONITOR]]
        failures = self.refusal_failures(self.run_cases(cases, first_index=2000))
        self.assertEqual(failures, [], "\n".join(failures))
        # A misspelt top level of an overrides file: adcs_sim reads the whole file; on the
        # parameter server it is a namespace of its own, which the nodes do not read.
        code, sim = tool_message(config_dir, overrides="plnt: {spacecraft: {mass_kg: 8.4}}\n")
        self.assertEqual((code, sim), (1, "plnt/spacecraft/mass_kg" + UNKNOWN
                                       % "plant/spacecraft/mass_kg"))
        # The other tools check the configuration as adcs_sim does, and run on the intact one.
        for tool in ("adcs_propagate", "adcs_env"):
            self.assertEqual(tool_message(config_dir, overrides=SAME_MESSAGE[0][1],
                                              tool=tool), (1, SAME_MESSAGE[0][2]), tool)
            self.assertEqual(tool_message(config_dir, tool=tool)[0], 0, tool)

    def test_adcs_launch_stops_on_a_misspelt_override_in_every_layout(self):
        _, overrides, message = SAME_MESSAGE[0]
        self.check_adcs_launch(overrides, message,
                               ([], ["one_process:=true"], ["in_process:=true"]))

    def test_adcs_launch_stops_on_a_misspelt_top_level_name(self):
        # The simulator side reads the overrides file's top-level names (config.launch sets
        # /adcs/overrides_file): the same message as adcs_sim's above.
        self.check_adcs_launch("plnt: {spacecraft: {mass_kg: 8.4}}\n",
                               "plnt/spacecraft/mass_kg" + UNKNOWN % "plant/spacecraft/mass_kg",
                               ([],))

    def check_adcs_launch(self, overrides, message, layouts):
        launcher = os.path.join(roslib.packages.get_pkg_dir("cubesat_adcs"), "scripts",
                                "adcs_launch")
        with tempfile.NamedTemporaryFile("w", suffix=".yaml") as f:
            f.write(overrides)
            f.flush()
            for layout in layouts:
                run = subprocess.run(
                    [sys.executable, launcher, "--timeout", "150", "mission.launch",
                     "overrides:=" + f.name, "duration:=10"] + layout,
                    stdout=subprocess.PIPE, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                    timeout=300)
                out = ANSI.sub("", run.stdout.decode(errors="replace")).strip()
                last = out.splitlines()[-1] if out else ""
                self.assertEqual(run.returncode, 1, "%s: %s" % (layout, out[-800:]))
                self.assertTrue(last.startswith("adcs_launch: FAILED: ") and
                                last.endswith(": " + message), "%s: %s" % (layout, last))

    def test_control_intact_configuration_keeps_each_node_running(self):
        procs = [(n, self.start(1000 + i, Case("control", n, None, ""))) for i, n in
                 enumerate(NODES)]
        # The simulator never reads the flight software's tuning: a broken one leaves it be.
        for i, (n, key) in enumerate([
                (names.node.TRUTH_DYNAMICS, "control/modes/slew_done_deg"),
                (names.node.GYRO, "estimator/k_a_1_s"),
                (names.node.STAR_TRACKER, "allocation/desaturation_tau_s")]):
            procs.append((n + " with a broken " + key,
                          self.start(1100 + i, Case("ignored", n, ("set", key, float("nan")), ""))))
        # Nor does the flight software own the plant's overrides (the simulator refuses them).
        procs.append(("allocator with a misspelt plant override", self.start(1200, Case(
            "ignored", names.node.ALLOCATOR, None, "", overrides=SAME_MESSAGE[0][1]))))
        time.sleep(5.0)
        try:
            for n, p in procs:
                self.assertIsNone(p.poll(), "%s exited with the intact configuration: %s" % (
                    n, p.stdout.read().decode(errors="replace")[-500:] if p.poll() is not None else ""))
        finally:
            for _, p in procs:
                p.kill()
                p.wait()


if __name__ == "__main__":
    rostest.rosrun("cubesat_adcs", "bad_params", BadParameters, sys.argv)
