#!/usr/bin/env python3
"""The mode manager node alone (rostest mode_manager_node.test): the test node is the
estimator and the truth's tachometers. From its initial mode (DETUMBLE_COARSE, announced on the
latched fsw/mode with the first tick) the node damps the known estimated rate: each tick one
fsw/torque_command with the estimate's stamp, T_c = -k_w1 (x) omega_gyro (the coarse gain and
axis weights of the configuration), and none below the coarse cutoff rate; malformed, stale
and stray inputs are counted and change nothing."""
import math
import sys
import unittest

import rospy
import rostest
from cubesat_adcs.msg import (AttitudeEstimate, FaultStatus, ModeStatus, TorqueCommand,
                              WheelMeasurement)

import adcs_names as names
import fsw_inputs as fi
import node_harness as nh

T = names.topic
FAST_B = [0.05, -0.04, 0.03]     # above the coarse cutoff [rad/s]
SLOW_B = [0.004, 0.003, -0.002]  # below it
SLOW_TICKS = range(8, 12)


class ModeManagerNodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("mode_manager_node_test")
        cls.h = h = nh.NodeHarness(names.node.MODE_MANAGER)
        h.drive_clock()
        for topic, cls_ in ((T.ATTITUDE, AttitudeEstimate), (T.WHEELS, WheelMeasurement),
                            (T.FAULTS, FaultStatus)):
            h.input(topic, cls_)
        h.output(T.TORQUE_COMMAND, TorqueCommand)
        cls.modes = []
        h.subs.append(rospy.Subscriber(nh.absolute(T.MODE), ModeStatus, cls.modes.append,
                                       queue_size=nh.QUEUE))
        h.connect()
        d = rospy.get_param("/control/detumble")
        cls.gain = [d["coarse_gain_nms"] * w for w in d["coarse_axis_weights"]]
        cls.cutoff = d["coarse_cutoff_rad_s"]
        assert nh.norm(SLOW_B) < cls.cutoff < nh.norm(FAST_B)

    def rate(self, k):
        return SLOW_B if k in SLOW_TICKS else FAST_B

    def send_tick(self, k):
        c = self.h.clock
        self.h.tick_clock(k)
        self.h.send(T.ATTITUDE, fi.estimate(c, k, self.rate(k)))
        self.h.send(T.WHEELS, fi.wheels(c, k))
        self.h.send(T.FAULTS, fi.faults(c, k))

    def check_tick(self, k):
        m = self.h.one(T.TORQUE_COMMAND, k)
        self.assertEqual(m.mode, names.mode.DETUMBLE_COARSE, k)
        expected = [0.0] * 3 if k in SLOW_TICKS else [-g * w for g, w in zip(self.gain,
                                                                                self.rate(k))]
        for got, want in zip(nh.xyz(m.torque_B), expected):
            self.assertAlmostEqual(got, want, delta=1e-12, msg="tick %d" % k)

    def bad(self, k):
        c = self.h.clock
        nan_rate = fi.estimate(c, k, [math.nan, 0.0, 0.0])
        not_rotation = fi.estimate(c, k, FAST_B)
        not_rotation.A_BN[0] = 2.0
        negative = fi.faults(c, k)
        negative.residual = -1.0
        return [(T.ATTITUDE, nan_rate), (T.ATTITUDE, not_rotation), (T.FAULTS, negative),
                (T.WHEELS, fi.restamp(fi.wheels(c, k), c, k - 1)),
                (T.FAULTS, fi.off_grid(fi.faults(c, k), c, k)),
                (T.ATTITUDE, fi.restamp(fi.estimate(c, k, FAST_B), c, k + nh.FAR_AHEAD_TICKS))]

    def test_mode_manager_interface(self):
        c = self.h.clock
        self.h.run(self, self.send_tick, self.check_tick, self.bad,
                   lambda k: (T.ATTITUDE, fi.estimate(c, k, [1.0, 1.0, 1.0])))
        self.assertEqual(self.h.advertised().get(nh.absolute(T.MODE)), ModeStatus._type)
        self.assertEqual([(m.mode, m.header.stamp) for m in self.modes],
                         [(names.mode.DETUMBLE_COARSE, c.stamp(0))])
        self.assertEqual(self.modes[0].mode_name, names.MODES[names.mode.DETUMBLE_COARSE])
        self.assertIsNotNone(self.h.values("mode"))


if __name__ == "__main__":
    rostest.rosrun("cubesat_adcs", "mode_manager_node", ModeManagerNodeTest, sys.argv)
