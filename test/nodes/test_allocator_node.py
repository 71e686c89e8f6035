#!/usr/bin/env python3
"""The allocator node alone (rostest allocator_node.test): the test node is the mode manager,
the estimator and the truth's tachometers. For a known pointing torque command with the
wheels (a still spacecraft, empty wheels, no fault) each tick the node publishes one
actuators/command and the same fsw/allocation with the command's stamp: no jet open and the
wheel torques through the wheel geometry of the configuration (unit spin axes A) give
-A h_dot = T_c, the torque delivered; malformed, stale and stray inputs are counted and change
nothing."""
import math
import sys
import unittest

import rospy
import rostest
from cubesat_adcs.msg import (ActuationRecord, ActuatorCommand, AttitudeEstimate, FaultStatus,
                              TorqueCommand, WheelMeasurement)

import adcs_names as names
import fsw_inputs as fi
import node_harness as nh

T = names.topic
TORQUE_B = [2.0e-4, -1.0e-4, 5.0e-5]  # [N m], well inside the wheels' limits


class AllocatorNodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("allocator_node_test")
        cls.h = h = nh.NodeHarness(names.node.ALLOCATOR)
        h.drive_clock()
        for topic, cls_ in ((T.TORQUE_COMMAND, TorqueCommand), (T.ATTITUDE, AttitudeEstimate),
                            (T.WHEELS, WheelMeasurement), (T.FAULTS, FaultStatus)):
            h.input(topic, cls_)
        h.output(T.ACTUATOR_COMMAND, ActuatorCommand)
        h.output(T.ALLOCATION, ActuationRecord)
        h.connect()
        wheels = rospy.get_param("/actuators/wheels")
        cls.axes_B = [nh.unit(wheels["%s%d" % (names.frame.WHEEL_PREFIX, i)]["axis"])
                      for i in range(1, 5)]

    def torque(self, k):
        # a different torque each tick, so an output of another tick's input would show
        return [t * (1.0 + 0.1 * (k % 5)) for t in TORQUE_B]

    def send_tick(self, k):
        c = self.h.clock
        self.h.tick_clock(k)
        self.h.send(T.TORQUE_COMMAND,
                    fi.torque_command(c, k, self.torque(k), names.mode.SUN_POINTING))
        self.h.send(T.ATTITUDE, fi.estimate(c, k, [0.0, 0.0, 0.0]))
        self.h.send(T.WHEELS, fi.wheels(c, k))
        self.h.send(T.FAULTS, fi.faults(c, k))

    def check_tick(self, k):
        m, record = self.h.one(T.ACTUATOR_COMMAND, k), self.h.one(T.ALLOCATION, k)
        # The record carries the hardware command's fields unchanged.
        self.assertEqual((m.header, m.jet_on, m.h_dot_rw, m.latch_valve_open),
                         (record.header, record.jet_on, record.h_dot_rw, record.latch_valve_open))
        self.assertEqual(list(m.jet_on), [False] * nh.unit_counts()[0], k)
        self.assertEqual(nh.xyz(record.jet_torque_B), [0.0] * 3, k)
        self.assertEqual(record.propellant_rate, 0.0)
        wheel_torque_B = [-sum(a[i] * h for a, h in zip(self.axes_B, m.h_dot_rw))
                          for i in range(3)]
        for got, delivered, want in zip(wheel_torque_B, nh.xyz(record.delivered_torque_B),
                                        self.torque(k)):
            self.assertAlmostEqual(got, want, delta=1e-12, msg="tick %d" % k)
            self.assertAlmostEqual(delivered, want, delta=1e-12, msg="tick %d" % k)

    def bad(self, k):
        c = self.h.clock
        nan_torque = fi.torque_command(c, k, [0.0, math.nan, 0.0], names.mode.SUN_POINTING)
        no_mode = fi.torque_command(c, k, TORQUE_B, len(names.MODES))  # past the last mode
        return [(T.TORQUE_COMMAND, nan_torque), (T.TORQUE_COMMAND, no_mode),
                (T.ATTITUDE, fi.off_grid(fi.estimate(c, k, [0.0] * 3), c, k)),
                (T.FAULTS, fi.restamp(fi.faults(c, k), c, k - 1)),
                (T.WHEELS, fi.restamp(fi.wheels(c, k), c, k + nh.FAR_AHEAD_TICKS))]

    def test_allocator_interface(self):
        c = self.h.clock
        self.h.run(self, self.send_tick, self.check_tick, self.bad,
                   lambda k: (T.TORQUE_COMMAND,
                              fi.torque_command(c, k, [1e-3, 1e-3, 1e-3], names.mode.SUN_POINTING)))
        for task in ("propellant", "actuator health"):
            self.assertIsNotNone(self.h.values(task), task)


if __name__ == "__main__":
    rostest.rosrun("cubesat_adcs", "allocator_node", AllocatorNodeTest, sys.argv)
