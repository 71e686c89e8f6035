#!/usr/bin/env python3
"""Dead and restarted nodes (rostest): during pointing each flight-software process is
killed with SIGKILL in turn. The truth's lockstep timeout holds the last command (counted
in its diagnostics), roslaunch respawns the process, and the mission recovers: the
estimator re-initialises from the next star fix, the mode manager resumes a mode that fits
the current state instead of detumbling from scratch, the pointing error returns, and
nothing deadlocks. Last, the truth itself is killed: the flight software reports stale
inputs in its diagnostics and keeps running."""
import math
import sys
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticStatus

import adcs_names as names
import graph_harness as gh
from cubesat_adcs.msg import ModeStatus

POINTING = (ModeStatus.MODE_SUN_POINTING, ModeStatus.MODE_EARTH_POINTING)


class DeadNodes(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("dead_node_test")
        cls.obs = gh.GraphObserver("dead_node_test", topics=(
            "state", "attitude", "torque", "command", "mode", "diagnostics"))
        cls.obs.announce_ready()
        cls.t_pointing = gh.start_pointing(cls.obs)
        cls.obs.wait_sim(cls.t_pointing + 20.0)

    def late_commands(self):
        values = [s for s in self.obs.statuses(names.node.TRUTH_DYNAMICS + ": lockstep")]
        if not values:
            return 0
        return int({kv.key: kv.value for kv in values[-1].values}["late commands"])

    def kill_and_recover(self, node):
        obs = self.obs
        late_before = self.late_commands()
        t_kill = obs.now()
        old = gh.kill_node("/" + node)
        deadline = time.monotonic() + 120.0
        while time.monotonic() < deadline:
            pid = gh.node_pid("/" + node)
            if pid is not None and pid != old:
                break
            time.sleep(0.2)
        else:
            self.fail("%s was not respawned" % node)
        obs.wait_sim(t_kill + 90.0)
        # The truth waited out the command timeout while the process was gone, and counted it.
        self.assertGreater(self.late_commands(), late_before, "no held command counted")
        # Pointing again: true error below 1 deg from 60 s after the kill (nominal ~0.05 deg).
        k0 = int(round((t_kill + 60.0) / gh.DT_S))
        errors = [obs.true_error_deg(k) for k in range(k0, k0 + 300)]
        errors = [e for e in errors if e is not None]
        self.assertGreater(len(errors), 200, "no pointing after the restart")
        self.assertLess(max(errors), 1.0)
        return t_kill

    def test_a_estimator_restarts_from_the_next_star_fix(self):
        t_kill = self.kill_and_recover(names.node.ESTIMATOR)
        obs = self.obs
        with obs.lock:
            after = sorted(k for k in obs.attitudes if k * gh.DT_S > t_kill)
        self.assertTrue(after)
        # A fresh estimator's first output already holds an attitude (the Wahba solution of
        # the sample it starts with) and matches the truth like any star fix.
        first = obs.attitudes[after[0]]
        self.assertTrue(first.attitude_valid)
        self.assertLess(obs.estimation_error_deg(after[0]), 0.2)

    def test_b_mode_manager_resumes_pointing(self):
        t_kill = self.kill_and_recover(names.node.MODE_MANAGER)
        with self.obs.lock:
            resumed = [m for m in self.obs.modes
                       if gh.sim_time(m.header.stamp) > t_kill and "restarted" in m.reason]
        self.assertTrue(resumed, "no resume transition on " + names.topic.MODE)
        self.assertIn(resumed[0].mode, POINTING, resumed[0].reason)
        with self.obs.lock:
            detumble = [m for m in self.obs.modes if gh.sim_time(m.header.stamp) > t_kill and
                        m.mode == ModeStatus.MODE_DETUMBLE_COARSE]
        self.assertEqual(detumble, [], "detumbling started over")

    def test_c_allocator_restarts(self):
        self.kill_and_recover(names.node.ALLOCATOR)

    def test_d_dead_truth_makes_the_flight_software_report_stale_inputs(self):
        obs = self.obs
        pids = {n: gh.node_pid("/" + n) for n in (names.node.ESTIMATOR, names.node.MODE_MANAGER,
                                                  names.node.ALLOCATOR)}
        gh.kill_node("/" + names.node.TRUTH_DYNAMICS)
        t_kill = time.monotonic()
        for node in pids:
            obs.wait_until(lambda n=node: any(
                t > t_kill and s.name == n + ": inputs" and s.level == DiagnosticStatus.ERROR and
                "stale" in s.message for t, s in obs.diagnostics),
                "%s to report stale inputs" % node, wall_timeout_s=60.0)
        time.sleep(3.0)
        for node, pid in pids.items():
            self.assertTrue(gh.process_alive(pid), "%s died with the truth" % node)
            self.assertEqual(gh.node_pid("/" + node), pid, "%s restarted" % node)


if __name__ == "__main__":
    rostest.rosrun("cubesat_adcs", "dead_nodes", DeadNodes, sys.argv)
