#!/usr/bin/env python3
"""The estimator node alone (rostest estimator_node.test): the test node is the gyro, the
star tracker, the truth's tachometers and the allocator. Fed a still spacecraft at a known
attitude (noise-free star samples s_B = A_BN v_N, a zero gyro rate, zero wheel momenta and no
actuation), each tick the node publishes one estimate, fault status, estimator health and
body_est frame with the sensors' stamp; the estimate is that attitude within the star
tracker's accuracy; malformed, stale and stray inputs are counted and change nothing."""
import math
import sys
import unittest

import rospy
import rostest
from cubesat_adcs.msg import (ActuationRecord, AttitudeEstimate, EstimatorHealth, FaultStatus,
                              StarTrackerMeasurement, WheelMeasurement)
from sensor_msgs.msg import Imu
from tf2_msgs.msg import TFMessage

import adcs_names as names
import fsw_inputs as fi
import node_harness as nh

A_BN = nh.rotation(nh.unit([0.3, -1.0, 0.5]), 1.1)
STARS_N = ([0.0, -1.0, 0.05], [0.08, -1.0, 0.0], [-0.05, -1.0, -0.06])
T = names.topic


class EstimatorNodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("estimator_node_test")
        cls.h = h = nh.NodeHarness(names.node.ESTIMATOR)
        h.drive_clock()
        for topic, cls_ in ((T.GYRO, Imu), (T.STAR_TRACKER, StarTrackerMeasurement),
                            (T.WHEELS, WheelMeasurement), (T.ALLOCATION, ActuationRecord)):
            h.input(topic, cls_)
        for topic, cls_ in ((T.ATTITUDE, AttitudeEstimate), (T.FAULTS, FaultStatus),
                            (T.ESTIMATOR_HEALTH, EstimatorHealth), (T.TF, TFMessage)):
            h.output(topic, cls_)
        h.connect()
        cls.accuracy_deg = rospy.get_param("/sensors/star_tracker/accuracy_deg")

    def send_tick(self, k):
        c = self.h.clock
        self.h.tick_clock(k)
        self.h.send(T.GYRO, fi.gyro(c, k, [0.0, 0.0, 0.0]))
        self.h.send(T.STAR_TRACKER, fi.star_sample(c, k, A_BN, STARS_N))
        self.h.send(T.WHEELS, fi.wheels(c, k))
        self.h.send(T.ALLOCATION, fi.command(c, k))  # the allocator's record of tick k

    def check_tick(self, k):
        e = self.h.one(T.ATTITUDE, k)
        self.assertTrue(e.attitude_valid, k)
        self.assertEqual(e.header.frame_id, names.frame.ECI)
        self.assertLess(nh.dcm_angle_deg(e.A_BN, A_BN), self.accuracy_deg, k)
        self.assertEqual(nh.xyz(e.omega_gyro_B), [0.0, 0.0, 0.0], k)  # this tick's gyro sample
        self.assertLess(nh.norm(nh.xyz(e.omega_BN_B)), 1e-6, k)
        f = self.h.one(T.FAULTS, k)
        self.assertFalse(f.jet_fault_detected or any(f.wheel_failed) or f.declared, k)
        tf = self.h.one(T.TF, k).transforms
        self.assertEqual([(t.header.frame_id, t.child_frame_id) for t in tf],
                         [(names.frame.ECI, names.frame.BODY_ESTIMATE)])
        q = tf[0].transform.rotation  # body_est in eci: A_BN^T
        self.assertAlmostEqual(abs(q.w), abs(nh.quaternion_w(A_BN)), delta=1e-4)

    def bad(self, k):
        c = self.h.clock
        nan_gyro = fi.gyro(c, k, [0.0, math.nan, 0.0])
        bent_star = fi.star_sample(c, k, A_BN, STARS_N)
        bent_star.s_B[1].x += 0.1  # not a unit vector
        return [(T.GYRO, nan_gyro), (T.STAR_TRACKER, bent_star),
                (T.WHEELS, fi.off_grid(fi.wheels(c, k), c, k)),
                (T.ALLOCATION, fi.restamp(fi.command(c, k), c, k - 1)),
                (T.STAR_TRACKER,
                 fi.restamp(fi.star_sample(c, k, A_BN, STARS_N), c, k + nh.FAR_AHEAD_TICKS))]

    def test_estimator_interface(self):
        c = self.h.clock
        self.h.run(self, self.send_tick, self.check_tick, self.bad,
                   lambda k: (T.GYRO, fi.gyro(c, k, [0.5, 0.0, 0.0])))  # far from the truth
        for task in ("attitude", "fault detection"):
            self.assertIsNotNone(self.h.values(task), task)


if __name__ == "__main__":
    rostest.rosrun("cubesat_adcs", "estimator_node", EstimatorNodeTest, sys.argv)
