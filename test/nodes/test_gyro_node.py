#!/usr/bin/env python3
"""The gyro node alone (rostest gyro_node.test): the test node is the truth. For a known truth
rate each tick the node publishes one sensors/gyro sample (sensor_msgs/Imu) with the truth's
stamp, within the gyro's noise of the truth (ARW / sqrt(t_s) per axis, from the
configuration, plus the initial bias), with that sigma in the covariance; malformed, stale
and stray truth states are counted and change nothing."""
import math
import sys
import unittest

import rospy
import rostest
from cubesat_adcs.msg import TruthState
from sensor_msgs.msg import Imu

import adcs_names as names
import node_harness as nh
import plant_inputs

OMEGA_B = [0.01, -0.02, 0.03]  # the truth's rate, BODY [rad/s]
SUN_N = [0.0, 1.0, 0.0]


class GyroNodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("gyro_node_test")
        cls.h = nh.NodeHarness(names.node.GYRO)
        cls.h.drive_clock()
        cls.h.input(names.topic.TRUTH_STATE, TruthState)
        cls.h.output(names.topic.GYRO, Imu)
        cls.h.connect()
        gyro = rospy.get_param("/sensors")["gyro"]  # the configuration, not the topic
        # sigma = ARW / sqrt(t_s): deg/sqrt(h) -> rad/sqrt(s), then per sample
        cls.sigma = math.radians(gyro["arw_deg_sqrt_h"]) / 60.0 * math.sqrt(
            gyro["sample_rate_hz"])
        cls.bias = max(abs(b) for b in gyro["initial_bias_deg_h"]) * math.pi / 180.0 / 3600.0

    def state(self, k):
        return plant_inputs.truth_state(self.h.clock, k, nh.rotation([0.0, 0.0, 1.0], 0.3),
                                        OMEGA_B, SUN_N)

    def send_tick(self, k):
        self.h.tick_clock(k)
        self.h.send(names.topic.TRUTH_STATE, self.state(k))

    def check_tick(self, k):
        m = self.h.one(names.topic.GYRO, k)
        self.assertEqual(m.header.frame_id, names.frame.BODY)
        for measured, truth in zip(nh.xyz(m.angular_velocity), OMEGA_B):
            # 6 sigma: no false alarm in the run's ~100 samples; the bias walks a little
            self.assertLess(abs(measured - truth), 6.0 * self.sigma + 2.0 * self.bias, k)
        for i in range(3):
            self.assertAlmostEqual(m.angular_velocity_covariance[4 * i] / self.sigma ** 2, 1.0,
                                   delta=1e-9)
        self.assertEqual(m.orientation_covariance[0], -1.0)  # REP 145: no orientation

    def test_gyro_interface(self):
        h = self.h
        last = h.run(self, self.send_tick, self.check_tick,
                     lambda k: plant_inputs.malformed_states(h.clock, k, self.state(k)),
                     lambda k: (names.topic.TRUTH_STATE, self.state(k)))
        # The noise is there: not every sample equals the truth.
        errors = [h.one(names.topic.GYRO, k).angular_velocity.x - OMEGA_B[0]
                  for k in range(last + 1)]
        self.assertGreater(max(errors) - min(errors), 0.5 * self.sigma)


if __name__ == "__main__":
    rostest.rosrun("cubesat_adcs", "gyro_node", GyroNodeTest, sys.argv)
