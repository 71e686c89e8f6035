#!/usr/bin/env python3
"""A stray publisher cannot steer the spacecraft (rostest, issue 10 seam 7).

For every truth tick the stray node sends an actuator command stamped for exactly that
tick (all four jets open, finite, well-formed: it would be applied if accepted) and a gyro
sample stamped for it. The truth accepts commands only from /allocator and the estimator
gyro samples only from /gyro (the message event's caller id), so every stray message is
ignored and counted ("untrusted messages" in the nodes' input diagnostics) and the truth
trajectory is the headless runner's (adcs_sim, same seed and duration)."""
import csv
import os
import subprocess
import sys
import tempfile
import time
import unittest

import roslib.packages
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from sensor_msgs.msg import Imu

import adcs_names as names
import graph_harness as gh
from cubesat_adcs.msg import ActuationRecord, ActuatorCommand, TruthState

DURATION_S = 300.0
# The topics at the root namespace.
COMMAND, ALLOCATION, GYRO, STATE, READY = (names.absolute(t) for t in (
    names.topic.ACTUATOR_COMMAND, names.topic.ALLOCATION, names.topic.GYRO,
    names.topic.TRUTH_STATE, names.topic.READY))


class StrayPublisher(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("stray")
        cls.truth, cls.sent, cls.last = {}, {"command": 0, "gyro": 0}, {}
        cls.cmd_pub = rospy.Publisher(COMMAND, ActuatorCommand, queue_size=1000,
                                      tcp_nodelay=True)
        # ... and the flight software's own record of that command, which the estimator reads
        cls.allocation_pub = rospy.Publisher(ALLOCATION, ActuationRecord, queue_size=1000,
                                             tcp_nodelay=True)
        cls.gyro_pub = rospy.Publisher(GYRO, Imu, queue_size=1000, tcp_nodelay=True)
        cls.subs = [rospy.Subscriber(STATE, TruthState, cls.on_state, queue_size=gh.QUEUE,
                                     tcp_nodelay=True),
                    rospy.Subscriber(names.topic.DIAGNOSTICS, DiagnosticArray, cls.on_diag,
                                     queue_size=gh.QUEUE)]
        deadline = time.monotonic() + 60.0
        while not (all(s.get_num_connections() > 0 for s in cls.subs) and
                   cls.cmd_pub.get_num_connections() >= 1 and
                   cls.allocation_pub.get_num_connections() >= 1 and
                   cls.gyro_pub.get_num_connections() >= 1):
            assert time.monotonic() < deadline, "the graph's topics never connected"
            time.sleep(0.05)
        rospy.Publisher(READY, gh.String, queue_size=1, latch=True).publish(
            gh.String(data="stray"))
        cls.ready_time = time.monotonic()

    @classmethod
    def on_state(cls, m):
        cls.truth[m.tick] = m
        cmd = ActuatorCommand()
        cmd.header.stamp = m.header.stamp  # exactly the tick the truth waits for
        cmd.header.frame_id = names.frame.BODY
        cmd.jet_on = [True, True, True, True]
        cmd.h_dot_rw = [0.0] * 4
        cmd.latch_valve_open = True
        record = ActuationRecord(header=cmd.header, jet_on=cmd.jet_on, h_dot_rw=cmd.h_dot_rw,
                                 latch_valve_open=True, propellant_rate=4 * 3.399e-6)
        cls.cmd_pub.publish(cmd)
        cls.allocation_pub.publish(record)
        imu = Imu()
        imu.header.stamp = m.header.stamp
        imu.orientation_covariance[0] = -1.0
        imu.angular_velocity.x = 0.5  # rad/s: far from the truth
        cls.gyro_pub.publish(imu)
        cls.sent["command"] += 1
        cls.sent["gyro"] += 1

    @classmethod
    def on_diag(cls, msg):
        for s in msg.status:
            cls.last[s.name] = {kv.key: kv.value for kv in s.values}

    def untrusted(self, status, key):
        return int(self.last.get(status, {}).get(key, "0"))

    def test_stray_messages_change_nothing(self):
        ticks = int(round(DURATION_S / gh.DT_S))
        deadline = time.monotonic() + 400.0
        while ticks not in self.truth and time.monotonic() < deadline:
            time.sleep(0.1)
        time.sleep(2.0)  # the last diagnostics
        self.assertIn(ticks, self.truth, "the mission did not reach its end")
        self.assertGreater(self.sent["command"], ticks // 2)
        truth_untrusted = self.untrusted(names.node.TRUTH_DYNAMICS + ": lockstep",
                                        "untrusted commands")
        estimator_untrusted = self.untrusted(names.node.ESTIMATOR + ": inputs",
                                            "untrusted messages")
        rospy.loginfo("stray: %d commands and %d gyro samples sent; the truth ignored %d, the "
                      "estimator %d", self.sent["command"], self.sent["gyro"], truth_untrusted,
                      estimator_untrusted)
        # Diagnostics are published once per sim second: the last count lags by <= 10 ticks.
        self.assertGreater(truth_untrusted, 0.9 * self.sent["command"] - 20)
        self.assertGreater(estimator_untrusted, 0.9 * self.sent["command"])
        self.compare_with_headless(ticks)

    def compare_with_headless(self, ticks):
        out = os.path.join(tempfile.mkdtemp(prefix="adcs_stray_"), "sim.csv")
        sim = roslib.packages.find_node("cubesat_adcs", "adcs_sim")[0]
        subprocess.run([sim, "--quiet", "--duration", "%g" % DURATION_S, "--out", out],
                       check=True, stdout=subprocess.DEVNULL)
        compared = 0
        with open(out) as f:
            for row in csv.DictReader(f):
                k = int(round(float(row["t"]) / gh.DT_S))
                st = self.truth[k]
                # The CSV prints w with 10 significant digits and A_BN with 12 decimals.
                for a, name in zip((st.omega_BN_B.x, st.omega_BN_B.y, st.omega_BN_B.z),
                                   ("wx", "wy", "wz")):
                    b = float(row[name])
                    self.assertAlmostEqual(a, b, delta=1e-9 * max(1e-3, abs(b)),
                                           msg="tick %d %s" % (k, name))
                for i in range(9):
                    self.assertAlmostEqual(st.A_BN[i], float(row["a%d%d" % (i // 3 + 1, i % 3 + 1)]),
                                           delta=2e-12, msg="tick %d" % k)
                self.assertAlmostEqual(st.propellant_used * 1e3, float(row["propellant_g"]),
                                       delta=2e-9, msg="tick %d" % k)
                compared += 1
        self.assertEqual(compared, ticks)


if __name__ == "__main__":
    rostest.rosrun("cubesat_adcs", "stray_publisher", StrayPublisher, sys.argv)
