#!/usr/bin/env python3
"""Fault injection through the whole graph (rostest): each fault is requested from
sim/inject_fault during Sun pointing, and the test checks that the simulator applies it and
the flight software reacts as documented, in the data and in /diagnostics.

One mission carries the faults one after another (a blackout, a gyro bias step, a failed
wheel, a jet stuck open), each well clear of the one before; all checks are on sim time, so
they hold at any speed the machine manages. A jet stuck closed shows only while the jets fire,
which in pointing on the wheels they do not: test_record_and_analyze injects it during
detumbling."""
import math
import sys
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticStatus

import graph_harness as gh
from cubesat_adcs.msg import AttitudeEstimate, ModeStatus
from cubesat_adcs.srv import InjectFaultRequest as F

# Gyro (config/sensors.yaml): bias sqrt(3) deg/h, ARW 0.15 deg/sqrt(h). Over a blackout of T
# the attitude error grows at most |b| T + 3 ARW sqrt(T), plus the ~0.05 deg (p95) of the
# last star fix.
BIAS_DEG_S = math.sqrt(3.0) / 3600.0
ARW_DEG_SQRT_S = 0.15 / 60.0


class FaultsThroughTheGraph(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("fault_test")
        cls.obs = gh.GraphObserver("fault_test", topics=(
            "state", "attitude", "torque", "command", "applied", "mode", "diagnostics"))
        cls.obs.announce_ready()
        cls.t_pointing = gh.start_pointing(cls.obs)

    def schedule(self, kind, start, duration=0.0, unit=0, bias=(0.0, 0.0, 0.0)):
        res = gh.inject(kind, start, duration, unit, bias)
        self.assertTrue(res.accepted, res.reason)
        return res.start

    def ticks(self, t0, t1):
        return range(int(round(t0 / gh.DT_S)), int(round(t1 / gh.DT_S)))

    def test_a_star_tracker_blackout_propagates_on_the_gyro_and_recovers(self):
        obs = self.obs
        T = 100.0
        t0 = self.schedule(F.STAR_TRACKER_BLACKOUT, max(obs.now(), self.t_pointing) + 20.0, T)
        obs.wait_sim(t0 + T + 30.0)
        obs.wait_ticks("attitudes", self.ticks(t0, t0 + T + 30.0))
        worst = 0.0
        for k in self.ticks(t0, t0 + T):
            a = obs.attitudes[k]
            self.assertEqual(a.source, AttitudeEstimate.SOURCE_GYRO_PROPAGATION, "tick %d" % k)
            worst = max(worst, obs.estimation_error_deg(k))
        bound = BIAS_DEG_S * T + 3.0 * ARW_DEG_SQRT_S * math.sqrt(T) + 0.05
        self.assertLess(worst, bound)
        for k in self.ticks(t0 + T + 0.1, t0 + T + 30.0):
            self.assertEqual(obs.attitudes[k].source, AttitudeEstimate.SOURCE_STAR_TRACKER, k)
        # The truth owns the fault schedule (sensor faults travel with sim/state).
        self.assertTrue([s for s in obs.statuses("truth_dynamics: faults", DiagnosticStatus.WARN)
                         if "star_tracker_blackout" in s.message],
                        "no star tracker fault in /diagnostics")
        self.assertTrue([s for s in obs.statuses("estimator: attitude")
                         if s.message == "gyro propagation"], "estimator never reported it")
        for k in self.ticks(t0, t0 + T + 30.0):  # pointing goes on through it
            self.assertIn(obs.torques[k].mode, (ModeStatus.MODE_SUN_POINTING,
                                                ModeStatus.MODE_EARTH_POINTING), k)

    def test_b_gyro_bias_step_shows_in_the_gyro_output(self):
        obs = self.obs
        bias = (math.radians(0.05), 0.0, 0.0)
        t0 = self.schedule(F.GYRO_BIAS_STEP, obs.now() + 20.0, 60.0, bias=bias)
        obs.wait_sim(t0 + 61.0)
        # Mean gyro - truth over the step: the bias plus noise of ARW / sqrt(dt) / sqrt(600)
        # = 3.2e-4 deg/s, plus the drifting in-run bias (< 5e-4 deg/s); 0.005 deg/s tolerance.
        diffs = [obs.attitudes[k].omega_gyro_B.x - obs.states[k].omega_BN_B.x
                 for k in self.ticks(t0, t0 + 60.0)]
        self.assertAlmostEqual(math.degrees(sum(diffs) / len(diffs)), 0.05, delta=0.005)
        self.assertTrue([s for s in obs.statuses("truth_dynamics: faults", DiagnosticStatus.WARN)
                         if "gyro_bias_step" in s.message])

    def test_c_failed_wheel_is_found_and_the_others_take_over(self):
        # A failed wheel shows only when it is asked for torque (wheel_min_torque_nm); in
        # steady pointing the wheel commands are below it (adcs_sim: a failure at 3000 s of
        # the default mission is not declared within 200 s, one before the eclipse switch at
        # 4617 s within 1.2 s of it). So the test forces the other target right after the
        # failure: the re-pointing uses every wheel.
        obs = self.obs
        t0 = self.schedule(F.WHEEL_FAILED, obs.now() + 20.0, unit=3)
        obs.wait_sim(t0 + 1.0)
        with obs.lock:
            now_mode = obs.modes[-1].mode
        other = (ModeStatus.MODE_EARTH_POINTING if now_mode == ModeStatus.MODE_SUN_POINTING
                 else ModeStatus.MODE_SUN_POINTING)
        res = gh.set_mode(other)
        self.assertTrue(res.accepted, res.reason)
        obs.wait_sim(t0 + 300.0)
        h3 = obs.states[int(round(t0 / gh.DT_S))].h_rw[2]
        for k in self.ticks(t0, t0 + 300.0):
            self.assertEqual(obs.states[k].h_rw[2], h3, "wheel 3 moved at tick %d" % k)
            self.assertEqual(obs.applied[k].h_dot_rw[2], 0.0)
        found = [s for s in obs.statuses("allocator: actuator health", DiagnosticStatus.WARN)
                 if "rw_3" in s.message]
        self.assertTrue(found, "allocator never reported rw_3")
        # After the reallocation the allocator no longer commands wheel 3 ...
        declared = [k for k in self.ticks(t0, t0 + 300.0) if obs.commands[k].h_dot_rw[2] != 0.0]
        last_cmd = max(declared) if declared else int(round(t0 / gh.DT_S))
        self.assertLess(last_cmd * gh.DT_S, t0 + 60.0, "rw_3 still commanded after 60 s")
        # ... and the three others finish the ~110 deg re-pointing and hold the new target
        # (adcs_sim: the switch to Earth pointing settles below 0.1 deg within 143 s on four
        # wheels; bound 0.3 deg from 200 s after the fault).
        for k in self.ticks(t0 + 200.0, t0 + 300.0):
            e = obs.true_error_deg(k)
            if e is not None:
                self.assertLess(e, 0.3, "tick %d" % k)

    def test_d_stuck_open_jet_goes_safe_and_closes_the_latch_valve(self):
        obs = self.obs
        t0 = self.schedule(F.JET_STUCK_ON, obs.now() + 20.0, unit=1)
        obs.wait_sim(t0 + 260.0)
        obs.wait_ticks("applied", self.ticks(t0, t0 + 260.0))
        # Open from the fault until the valve closes: the residual's 0.5 s lag and 1 s of
        # persistence (MissionFaults.StuckOpenJetGoesSafeClosesTheValveAndPointsAtTheSun:
        # isolated 1.5 s after the fault); then no jet fires, the stuck one included.
        for k in self.ticks(t0, t0 + 1.0):
            self.assertTrue(obs.applied[k].jet_on[0], "jet_1 closed at tick %d" % k)
        for k in self.ticks(t0 + 3.0, t0 + 260.0):
            self.assertFalse(obs.applied[k].latch_valve_open, "valve open at tick %d" % k)
            self.assertFalse(any(obs.applied[k].jet_on), "a jet fired at tick %d" % k)
        safe = [m for m in obs.modes if m.mode == ModeStatus.MODE_SAFE]
        self.assertTrue(safe, "never went SAFE")
        t_safe = gh.sim_time(safe[0].header.stamp)
        self.assertGreater(t_safe, t0)
        self.assertLess(t_safe, t0 + 10.0)
        self.assertIn("actuator fault", safe[0].reason)
        self.assertTrue([s for s in obs.statuses("allocator: actuator health")
                         if "stuck open: jet_1" in s.message],
                        "allocator never isolated jet_1")
        # The wheels damp the rate and hold the Sun (the same test: Sun within 1 deg from
        # 300 s after the fault; here 0.1 deg/s from 200 s after SAFE).
        for k in self.ticks(t_safe + 200.0, t0 + 260.0):
            w = obs.states[k].omega_BN_B
            self.assertLess(math.degrees(math.sqrt(w.x ** 2 + w.y ** 2 + w.z ** 2)), 0.1, k)

    def test_e_bad_requests_are_refused_naming_the_field(self):
        res = gh.inject(F.WHEEL_FAILED, self.obs.now() + 10.0, unit=9)
        self.assertFalse(res.accepted)
        self.assertIn("unit", res.reason)
        res = gh.inject(17, self.obs.now() + 10.0)
        self.assertFalse(res.accepted)
        self.assertIn("kind", res.reason)


if __name__ == "__main__":
    rostest.rosrun("cubesat_adcs", "faults_graph", FaultsThroughTheGraph, sys.argv)
