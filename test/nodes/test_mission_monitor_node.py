#!/usr/bin/env python3
"""The mission monitor node alone (rostest mission_monitor_node.test): the test node is the
graph. For every tick of the configured duration it publishes the truth, the torque command,
the estimate, the star-tracker sample and the actuator command; the monitor joins them and,
after the last tick, writes adcs_sim's summary to ~summary_file: every tick seen once, and the
propellant total that follows from the inputs (the last state's propellant used plus the last
command's rate over one tick). Malformed, mis-stamped and stray inputs are counted in its input
diagnostics (published by the watchdog once the inputs stop) and count no tick."""
import math
import os
import re
import sys
import time
import unittest

import rospy
import rostest
from cubesat_adcs.msg import (ActuationRecord, AttitudeEstimate, StarTrackerMeasurement,
                              TorqueCommand, TruthState)

import adcs_names as names
import fsw_inputs as fi
import node_harness as nh
import plant_inputs

T = names.topic
BAD_AT_TICK = 10
PROPELLANT_PER_TICK_KG = 1.0e-6
PROPELLANT_RATE_KG_S = 1.0e-5
STARS_N = ([0.0, -1.0, 0.05], [0.08, -1.0, 0.0], [-0.05, -1.0, -0.06])


class MissionMonitorNodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("mission_monitor_node_test")
        cls.h = h = nh.NodeHarness(names.node.MISSION_MONITOR)
        h.drive_clock()
        for topic, cls_ in ((T.TRUTH_STATE, TruthState), (T.TORQUE_COMMAND, TorqueCommand),
                            (T.ATTITUDE, AttitudeEstimate), (T.STAR_TRACKER, StarTrackerMeasurement),
                            (T.ALLOCATION, ActuationRecord)):
            h.input(topic, cls_)
        h.connect()
        cls.ticks = int(round(rospy.get_param("/mission/duration_s") / h.clock.dt_s))
        cls.summary_file = rospy.get_param("/%s/summary_file" % names.node.MISSION_MONITOR)

    @classmethod
    def tearDownClass(cls):
        if os.path.exists(cls.summary_file):
            os.remove(cls.summary_file)

    def state(self, k):
        m = plant_inputs.truth_state(self.h.clock, k, fi.IDENTITY, [0.0, 0.0, 0.0],
                                     [0.0, 1.0, 0.0])
        m.propellant_used = PROPELLANT_PER_TICK_KG * k
        return m

    def command(self, k):
        m = fi.command(self.h.clock, k)
        m.propellant_rate = PROPELLANT_RATE_KG_S
        return m

    def send_tick(self, k):
        c = self.h.clock
        self.h.tick_clock(k)
        self.h.send(T.TRUTH_STATE, self.state(k))
        self.h.send(T.TORQUE_COMMAND,
                    fi.torque_command(c, k, [0.0] * 3, names.mode.DETUMBLE_COARSE))
        self.h.send(T.ATTITUDE, fi.estimate(c, k, [0.0] * 3))
        self.h.send(T.STAR_TRACKER, fi.star_sample(c, k, fi.IDENTITY, STARS_N))
        self.h.send(T.ALLOCATION, self.command(k))

    def bad(self, k):
        c = self.h.clock
        nan = self.state(k)
        nan.A_BN[4] = math.nan
        negative = self.command(k)
        negative.propellant_rate = -1.0
        return [(T.TRUTH_STATE, nan), (T.ALLOCATION, negative),
                (T.ATTITUDE, fi.off_grid(fi.estimate(c, k, [0.0] * 3), c, k)),
                (T.TORQUE_COMMAND, fi.restamp(
                    fi.torque_command(c, k, [0.0] * 3, names.mode.DETUMBLE_COARSE), c, k - 1))]

    def summary(self):
        deadline = time.monotonic() + nh.TIMEOUT_S
        while not os.path.isfile(self.summary_file) or "ticks seen" not in open(
                self.summary_file).read():
            self.assertLess(time.monotonic(), deadline, "no summary in %s" % self.summary_file)
            time.sleep(0.05)
        with open(self.summary_file) as f:
            return f.read()

    def test_mission_monitor_interface(self):
        h = self.h
        self.assertEqual(self.ticks, 20)
        for k in range(BAD_AT_TICK):
            self.send_tick(k)
        for topic, m in self.bad(BAD_AT_TICK):
            h.send(topic, m)
        bad = len(self.bad(BAD_AT_TICK))
        stray = fi.torque_command(h.clock, BAD_AT_TICK, [0.0] * 3, names.mode.SAFE)

        def the_rest():
            for k in range(BAD_AT_TICK, self.ticks):
                self.send_tick(k)
            # Published at the diagnostics' rate while the ticks come, and by the stale-input
            # watchdog once they stop: wait for the status that has seen every tick.
            return h.wait_counts(bad, 1, accepted=self.ticks)
        status = h.stray(T.TORQUE_COMMAND, stray, the_rest)
        text = self.summary()
        rospy.loginfo("mission_monitor summary:\n%s", text)
        self.assertRegex(text, r"ticks seen by the monitor +%d of %d\n" % (self.ticks, self.ticks))
        total_g = (PROPELLANT_PER_TICK_KG * (self.ticks - 1) +
                   PROPELLANT_RATE_KG_S * h.clock.dt_s) * 1e3
        self.assertRegex(text, r"propellant total +%s g" % re.escape("%.4f" % total_g))
        v = {kv.key: kv.value for kv in status.values}
        self.assertEqual(v["accepted messages"], str(self.ticks))
        self.assertRegex(v["last untrusted publisher"],
                         "^/%s.* on %s$" % (nh.STRAY_NODE, T.TORQUE_COMMAND))
        self.assertEqual(status.hardware_id, "cubesat_adcs/" + names.node.MISSION_MONITOR)


if __name__ == "__main__":
    rostest.rosrun("cubesat_adcs", "mission_monitor_node", MissionMonitorNodeTest, sys.argv)
