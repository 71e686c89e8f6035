#!/usr/bin/env python3
"""The star tracker node alone (rostest star_tracker_node.test): the test node is the truth.
For a known truth attitude each tick the node publishes one sensors/star_tracker sample with
the truth's stamp: valid with the Sun behind the boresight, three catalogue stars within the
field of view and measured directions s_B = A_BN v_N within the accuracy (from the
configuration); no valid sample during an injected blackout; malformed, stale and stray truth
states are counted and change nothing."""
import math
import sys
import unittest

import rospy
import rostest
from cubesat_adcs.msg import StarTrackerMeasurement, TruthState

import adcs_names as names
import node_harness as nh
import plant_inputs

A_BN = nh.rotation(nh.unit([1.0, 2.0, -1.0]), 0.7)
BLACKOUT_TICKS = range(5, 8)


class StarTrackerNodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("star_tracker_node_test")
        cls.h = nh.NodeHarness(names.node.STAR_TRACKER)
        cls.h.drive_clock()
        cls.h.input(names.topic.TRUTH_STATE, TruthState)
        cls.h.output(names.topic.STAR_TRACKER, StarTrackerMeasurement)
        cls.h.connect()
        st = rospy.get_param("/sensors")["star_tracker"]  # configuration
        a_b_s = st["a_b_s"]
        cls.boresight_B = [a_b_s[0], a_b_s[3], a_b_s[6]]  # sensor +x in BODY
        cls.boresight_N = nh.mat_t_vec(A_BN, cls.boresight_B)
        cls.half_fov_deg = st["fov_deg"] / 2.0
        cls.accuracy_deg = st["accuracy_deg"]

    def state(self, k):
        sun_N = [-x for x in self.boresight_N]  # the Sun behind the star tracker
        return plant_inputs.truth_state(self.h.clock, k, A_BN, [0.0, 0.0, 0.0], sun_N,
                                        blackout=k in BLACKOUT_TICKS)

    def send_tick(self, k):
        self.h.tick_clock(k)
        self.h.send(names.topic.TRUTH_STATE, self.state(k))

    def check_tick(self, k):
        m = self.h.one(names.topic.STAR_TRACKER, k)
        self.assertEqual(m.header.frame_id, names.frame.STAR_TRACKER)
        self.assertFalse(m.sun_in_fov)
        self.assertEqual(m.valid, k not in BLACKOUT_TICKS, k)
        if not m.valid:
            return
        for v, s in zip(m.v_N, m.s_B):
            self.assertLessEqual(nh.angle_deg(nh.xyz(v), self.boresight_N),
                                 self.half_fov_deg + 1e-9)
            # the error of one direction: two axes of 1-sigma accuracy; 8 sigma
            self.assertLess(nh.angle_deg(nh.xyz(s), nh.mat_vec(A_BN, nh.xyz(v))),
                            8.0 * math.sqrt(2.0) * self.accuracy_deg, k)

    def test_star_tracker_interface(self):
        h = self.h
        h.run(self, self.send_tick, self.check_tick,
              lambda k: plant_inputs.malformed_states(h.clock, k, self.state(k)),
              lambda k: (names.topic.TRUTH_STATE, self.state(k)))
        self.assertIsNotNone(h.values("availability"))


if __name__ == "__main__":
    rostest.rosrun("cubesat_adcs", "star_tracker_node", StarTrackerNodeTest, sys.argv)
