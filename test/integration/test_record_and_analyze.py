"""Record the full default mission through the ROS graph (its own master on a free loopback
port), then run scripts/analyze on the bag and check its numbers against the run's own
truth: one truth state per tick and every actuator command the truth applied, nothing
dropped; propellant in the metrics equal to the final propellant of the state topic; the
bag's mission metrics equal, key by key, to adcs_sim's summary of the same mission (the graph
is adcs_sim bit for bit, graph_matches_sim, and both score ticks with MissionStatistics);
every figure written and not empty. A second, short recorded run with injected faults checks
that the faults and the flight software's reactions are in the bag."""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import rosbag

import adcs_names as names
# catkin runs nosetests from elsewhere: the shared helper sits next to this file.
from adcs_analysis.launching import ROOT, record_mission
from adcs_campaign.paths import find_adcs_sim

# The topics at the root namespace, as the bag holds them.
_T = names.topic
STATE, COMMAND, APPLIED, ATTITUDE, HEALTH, MODE, METADATA = (names.absolute(t) for t in (
    _T.TRUTH_STATE, _T.ACTUATOR_COMMAND, _T.APPLIED_COMMAND, _T.ATTITUDE, _T.ESTIMATOR_HEALTH,
    _T.MODE, _T.METADATA))
DIAGNOSTICS = _T.DIAGNOSTICS
# Diagnostic statuses ("<node>: <what>").
TRUTH_FAULTS = names.node.TRUTH_DYNAMICS + ": faults"
ESTIMATOR_ATTITUDE = names.node.ESTIMATOR + ": attitude"
ACTUATOR_HEALTH = names.node.ALLOCATOR + ": actuator health"
DT_S = 0.1
DEFAULT_TICKS = 139140  # detumbling (2500 + 60 s) plus two orbits of 5676.98 s, in 0.1 s ticks


def tick_of(msg):
    return int(round((msg.header.stamp.to_sec() - 1727009040.0) / DT_S))


class RecordAndAnalyze(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="adcs_record_")
        cls.bag, cls.launch = record_mission(cls.dir, "monitor:=false", "record_profile:=full")
        cls.analysis = subprocess.run(
            ["/usr/bin/python3", os.path.join(ROOT, "scripts", "analyze"), cls.bag, "--out",
             os.path.join(cls.dir, "analysis")],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=300)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def test_launch_ends_cleanly(self):
        self.assertEqual(self.launch.returncode, 0, self.launch.stdout.decode()[-3000:])

    def test_nothing_dropped(self):
        ticks = DEFAULT_TICKS
        commanded, applied = {}, {}
        with rosbag.Bag(self.bag) as bag:
            states = [m.tick for _, m, _ in bag.read_messages(topics=[STATE])]
            for topic, m, _ in bag.read_messages(topics=[COMMAND, APPLIED]):
                (commanded if topic == COMMAND else applied)[tick_of(m)] = m
        # Ticks 0..N: the N integrated states plus the final one.
        self.assertEqual(states, list(range(ticks + 1)))
        # One applied command per integrated tick, each the allocator's command of that tick
        # (no faults, and no tick waited out the command timeout).
        self.assertEqual(sorted(applied), list(range(ticks)))
        # The flight software also answers the final state (tick N); the run ends there.
        self.assertEqual(sorted(commanded), list(range(ticks + 1)))
        for k in range(ticks):
            self.assertEqual(list(applied[k].jet_on), list(commanded[k].jet_on), k)
            self.assertEqual(list(applied[k].h_dot_rw), list(commanded[k].h_dot_rw), k)

    def test_metrics_agree_with_the_truth(self):
        self.assertEqual(self.analysis.returncode, 0, self.analysis.stdout.decode()[-3000:])
        with rosbag.Bag(self.bag) as bag:
            last = None
            for _, m, _ in bag.read_messages(topics=[STATE]):
                last = m
        with open(os.path.join(self.dir, "analysis", "metrics.json")) as f:
            metrics = json.load(f)["bags"][0]
        # after the run's last tick (the final state's), to the summary's 9 significant digits
        self.assertAlmostEqual(metrics["propellant_total_g"], last.propellant_used * 1e3,
                               delta=1e-8 * last.propellant_used * 1e3)
        self.assertEqual(metrics["ticks"]["ticks_missing"], 0)
        self.assertGreater(last.propellant_used, 0.0)  # detumbling fires the jets

    def test_metrics_are_adcs_sims_summary(self):
        # adcs_sim with the same configuration (the default one: seed, duration, actuators)
        summary = os.path.join(self.dir, "adcs_sim_summary.json")
        sim = subprocess.run([find_adcs_sim(), "--quiet", "--summary-json", summary],
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=600)
        self.assertEqual(sim.returncode, 0, sim.stdout.decode()[-3000:])
        with open(summary) as f:
            expected = json.load(f)
        with open(os.path.join(self.dir, "analysis", "metrics.json")) as f:
            metrics = json.load(f)["bags"][0]
        self.assertGreater(len(expected), 40)
        for key, value in expected.items():
            self.assertIn(key, metrics)
            self.assertEqual(metrics[key], value, key)

    def test_figures_exist_and_are_not_empty(self):
        out = os.path.join(self.dir, "analysis")
        pngs = [f for f in os.listdir(out) if f.endswith(".png")]
        self.assertGreaterEqual(len(pngs), 5, pngs)
        for f in pngs:
            self.assertGreater(os.path.getsize(os.path.join(out, f)), 5000, f)
        self.assertTrue(os.path.getsize(os.path.join(out, "summary.md")) > 0)


class RecordDefaultProfile(unittest.TestCase):
    """The default profile (make run): every truth state and applied command, the flight
    software's outputs at 1 Hz, no /tf or /clock, and what the analysis needs."""

    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="adcs_record_default_")
        cls.bag, cls.launch = record_mission(cls.dir, "duration:=300", "monitor:=false")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def test_every_truth_tick_and_applied_command_the_rest_at_1_hz(self):
        self.assertEqual(self.launch.returncode, 0, self.launch.stdout.decode()[-3000:])
        with rosbag.Bag(self.bag) as bag:
            topics = bag.get_type_and_topic_info().topics
            states = [m.tick for _, m, _ in bag.read_messages(topics=[STATE])]
            applied = [tick_of(m) for _, m, _ in bag.read_messages(topics=[APPLIED])]
            attitude = [tick_of(m) for _, m, _ in bag.read_messages(topics=[ATTITUDE])]
            meta = [m for _, m, _ in bag.read_messages(topics=[METADATA])]
        self.assertEqual(states, list(range(3001)))
        self.assertEqual(applied, list(range(3000)))
        self.assertEqual(attitude, list(range(0, 3001, 10)))
        for absent in (_T.TF, _T.CLOCK, names.absolute(_T.GYRO), _T.ROSOUT_AGG):
            self.assertNotIn(absent, topics)
        self.assertEqual(len(meta), 1)
        self.assertEqual(meta[0].actuators, "wheels_and_jets")
        analysis = subprocess.run(
            ["/usr/bin/python3", os.path.join(ROOT, "scripts", "analyze"), self.bag, "--out",
             os.path.join(self.dir, "analysis")],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=300)
        self.assertEqual(analysis.returncode, 0, analysis.stdout.decode()[-3000:])

    def test_estimator_health_at_1_hz(self):
        # fsw/estimator_health beside fsw/attitude: the shipped MEKF, its 6-dof 0.9999 gate
        # (27.86, chi-square tables) and, after the first fix initialised it, at most one
        # tested star sample per tick, each counted as accepted or rejected.
        self.assertEqual(self.launch.returncode, 0, self.launch.stdout.decode()[-3000:])
        with rosbag.Bag(self.bag) as bag:
            health = [m for _, m, _ in bag.read_messages(topics=[HEALTH])]
        self.assertEqual([tick_of(m) for m in health], list(range(0, 3001, 10)))
        last = health[-1]
        self.assertEqual(last.estimator_type, last.TYPE_MEKF)
        self.assertAlmostEqual(last.nis_threshold, 27.86, delta=0.01)
        self.assertGreater(last.accepted_samples, 0)
        self.assertLessEqual(last.accepted_samples + last.rejected_samples, 3000)
        self.assertTrue(all(m.nis >= 0.0 for m in health))


class RecordFaults(unittest.TestCase):
    """Faults from the configuration during detumbling: a star tracker blackout, a jet stuck
    closed while the jets fire, then a jet stuck open. The bag must hold the faults as
    applied and the flight software's reactions."""

    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="adcs_record_faults_")
        cls.bag, cls.launch = record_mission(
            cls.dir, "duration:=300", "monitor:=false", "record_profile:=full",
            "faults:=[star_tracker_blackout start=50 duration=40, "
            "jet_stuck_off unit=2 start=100 duration=20, jet_stuck_on unit=1 start=150]")
        cls.diag = []
        cls.modes, cls.attitude, cls.applied, cls.commanded = [], {}, {}, {}
        with rosbag.Bag(cls.bag) as bag:
            for topic, m, _ in bag.read_messages(topics=[
                    DIAGNOSTICS, MODE, ATTITUDE, APPLIED, COMMAND]):
                if topic == DIAGNOSTICS:
                    cls.diag.extend(m.status)
                elif topic == MODE:
                    cls.modes.append(m)
                elif topic == ATTITUDE:
                    cls.attitude[tick_of(m)] = m
                elif topic == COMMAND:
                    cls.commanded[tick_of(m)] = m
                else:
                    cls.applied[tick_of(m)] = m

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def messages(self, name):
        return [s.message for s in self.diag if s.name == name]

    def test_launch_ends_cleanly(self):
        self.assertEqual(self.launch.returncode, 0, self.launch.stdout.decode()[-3000:])

    def test_blackout_and_gyro_propagation_are_in_the_bag(self):
        # The truth owns the fault schedule; the sensor faults travel with sim/state.
        self.assertTrue(any("star_tracker_blackout" in m
                            for m in self.messages(TRUTH_FAULTS)))
        self.assertIn("gyro propagation", self.messages(ESTIMATOR_ATTITUDE))
        for k in range(500, 900):
            self.assertEqual(self.attitude[k].source, 2, k)  # SOURCE_GYRO_PROPAGATION
        self.assertEqual(self.attitude[905].source, 1)  # SOURCE_STAR_TRACKER again

    def test_stuck_closed_jet_is_applied_and_isolated(self):
        # Jet 2 commanded during coarse detumbling (adcs_sim, same faults: the momentum
        # residual detects the missing torque 1.2 s after the fault, SAFE stops the jets and
        # the hypotheses part: jet_2 isolated as stuck closed at 101.9 s; the look-alike, jet 4
        # stuck open, is not).
        refused = 0
        for k in range(1000, 1200):
            self.assertFalse(self.applied[k].jet_on[1], k)
            refused += self.commanded[k].jet_on[1]
        self.assertGreater(refused, 0, "jet_2 was never commanded during the fault")
        self.assertTrue(any("jet_stuck_off jet_2" in m for m in self.messages(TRUTH_FAULTS)))
        health = self.messages(ACTUATOR_HEALTH)
        self.assertTrue(any("stuck closed: jet_2" in m for m in health), set(health))
        self.assertFalse(any("jet_4" in m for m in health))
        for k in range(1030, 1500):  # never selected again; the latch valve stays open
            self.assertFalse(self.commanded[k].jet_on[1], k)
            self.assertTrue(self.commanded[k].latch_valve_open, k)

    def test_stuck_open_jet_closes_the_latch_valve_and_safe_mode_is_in_the_bag(self):
        # Jet 1 open from the fault (tick 1500) until the valve closes: isolated within 2 s
        # (adcs_sim: 151.4 s); from then on no jet fires, the stuck one included.
        for k in range(1500, 1510):
            self.assertTrue(self.applied[k].jet_on[0], k)
        for k in range(1520, 3000):
            self.assertFalse(self.commanded[k].latch_valve_open, k)
            self.assertFalse(any(self.applied[k].jet_on), k)
        self.assertTrue(any("jet_stuck_on jet_1" in m for m in self.messages(TRUTH_FAULTS)))
        self.assertTrue(any("stuck open: jet_1" in m for m in self.messages(ACTUATOR_HEALTH)))
        safe = [m for m in self.modes if m.mode_name == names.MODES[names.mode.SAFE]]
        self.assertTrue(safe)
        self.assertIn("actuator fault", safe[0].reason)


if __name__ == "__main__":
    unittest.main()
