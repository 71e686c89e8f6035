#!/usr/bin/env python3
"""The truth node alone (rostest truth_dynamics_node.test): the test node is the whole flight
software. It announces itself on adcs/ready (the truth's only required node here) and answers
each tick's state with an actuator command; the truth owns time. Checked: WAITING before the
announcement, then each tick's /clock, sim/state, sim/disturbances, sensors/wheels and /tf
with the tick's stamp, one each, and after each command exactly one sim/applied_command
stamped with it and the next tick; the wheel torques commanded integrate into the wheel
momenta (h_k+1 = h_k + h_dot dt, in the state and the tachometers); malformed, mis-stamped
and stray commands are refused, counted (inputs diagnostics and the final mission status) and
never applied (no jet ever fires); the run ends COMPLETE after its configured duration."""
import math
import sys
import unittest

import rospy
import rostest
from cubesat_adcs.msg import (ActuationRecord, ActuatorCommand, Disturbances, MissionStatus,
                              TruthState, WheelMeasurement)
from rosgraph_msgs.msg import Clock
from std_msgs.msg import String
from tf2_msgs.msg import TFMessage

import adcs_names as names
import fsw_inputs as fi
import node_harness as nh

T = names.topic
BAD_AT_TICK = 10
TICK_OUTPUTS = ((T.CLOCK, Clock), (T.TRUTH_STATE, TruthState), (T.DISTURBANCES, Disturbances),
                (T.WHEELS, WheelMeasurement), (T.TF, TFMessage))


def wheel_torques(k):
    """A different small wheel torque command each tick [N m]."""
    return [1.0e-4 * (1 + (k + i) % 3) * (-1) ** i for i in range(4)]


class TruthDynamicsNodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("truth_dynamics_node_test")
        cls.h = h = nh.NodeHarness(names.node.TRUTH_DYNAMICS)
        h.input(T.ACTUATOR_COMMAND, ActuatorCommand)
        for topic, cls_ in TICK_OUTPUTS + ((T.APPLIED_COMMAND, ActuationRecord),):
            h.output(topic, cls_)
        cls.status = []
        h.subs.append(rospy.Subscriber(nh.absolute(T.MISSION_STATUS), MissionStatus,
                                       cls.status.append, queue_size=nh.QUEUE))
        h.connect()
        cls.ready = rospy.Publisher(nh.absolute(T.READY), String, queue_size=1, latch=True)
        cls.ticks = int(round(rospy.get_param("/mission/duration_s") / h.clock.dt_s))

    def command(self, k):
        m = fi.command(self.h.clock, k, ActuatorCommand)
        m.h_dot_rw = wheel_torques(k)
        return m

    def step(self, k):
        """Answer tick k's state with its command; wait for tick k+1 (or the end)."""
        self.h.wait_outputs([k], [t for t, _ in TICK_OUTPUTS])
        self.h.send(T.ACTUATOR_COMMAND, self.command(k))
        self.h.wait_outputs([k], [T.APPLIED_COMMAND])

    def bad(self, k):
        c = self.h.clock
        nan = self.command(k)
        nan.h_dot_rw[2] = math.nan
        short = self.command(k)
        short.h_dot_rw = short.h_dot_rw[:-1]  # one wheel fewer than the configuration's
        return [nan, short, fi.restamp(self.command(k), c, k - 1),
                fi.off_grid(self.command(k), c, k),
                fi.restamp(self.command(k), c, k + nh.FAR_AHEAD_TICKS)]

    def test_truth_dynamics_interface(self):
        h = self.h
        advertised = h.advertised()
        for topic, cls_ in h.output_types.items():
            self.assertEqual(advertised.get(nh.absolute(topic)), cls_._type, topic)
        h.wait_until(lambda: self.status, "the WAITING status")
        self.assertEqual(self.status[0].state, MissionStatus.WAITING)
        self.assertEqual(h.outputs[T.TRUTH_STATE], {})  # no tick before the graph is ready
        self.ready.publish(String(data="truth_dynamics_node_test"))
        for k in range(BAD_AT_TICK):
            self.step(k)
        for m in self.bad(BAD_AT_TICK):
            h.send(T.ACTUATOR_COMMAND, m)
        stray = self.command(BAD_AT_TICK)
        stray.jet_on = [True] * 4  # it would fire every jet if applied
        counted = h.stray(T.ACTUATOR_COMMAND, stray, lambda: self.step_until_counted(BAD_AT_TICK))
        self.run_to_the_end(counted + 1)
        self.check_ticks()
        final = self.status[-1]
        self.assertEqual(final.state, MissionStatus.COMPLETE, final)
        self.assertEqual((final.ticks_done, final.ticks_total, final.commands_held),
                         (self.ticks, self.ticks, 0), final)
        self.assertEqual((final.commands_rejected, final.commands_untrusted),
                         (len(self.bad(BAD_AT_TICK)), 1), final)
        status = h.wait_counts(len(self.bad(BAD_AT_TICK)), 1)
        self.assertEqual(status.level, status.WARN, status)
        self.assertIn(nh.STRAY_NODE, h.values("inputs")["last untrusted publisher"])
        for task in ("lockstep", "faults"):
            self.assertIsNotNone(h.values(task), task)

    def step_until_counted(self, k):
        """Step ticks k, k+1, ... until the inputs diagnostics count every bad and the stray
        command (they update once a sim second); returns the last tick stepped."""
        rejected = str(len(self.bad(k)))
        while True:
            self.step(k)
            v = self.h.values("inputs") or {}
            if (v.get("rejected messages"), v.get("untrusted messages")) == (rejected, "1"):
                return k
            self.assertLess(k, self.ticks - 1, "not counted before the end: %s" % v)
            k += 1

    def run_to_the_end(self, k):
        for j in range(k, self.ticks):
            self.step(j)
        self.h.wait_outputs([self.ticks], [t for t, _ in TICK_OUTPUTS])  # the final state
        self.h.wait_until(lambda: self.status[-1].state != MissionStatus.RUNNING, "the end")

    def check_ticks(self):
        h, dt = self.h, self.h.clock.dt_s
        for topic, _ in TICK_OUTPUTS:
            self.assertEqual(sorted(h.outputs[topic]), list(range(self.ticks + 1)), topic)
            for k in range(self.ticks + 1):
                self.assertEqual(nh.stamp_of(h.one(topic, k)), h.clock.stamp(k), topic)
        self.assertEqual(sorted(h.outputs[T.APPLIED_COMMAND]), list(range(self.ticks)))
        for topic in h.output_types:
            self.assertEqual(h.off_grid[topic], [], topic)
        h_rw = [0.0] * nh.unit_counts()[1]
        for k in range(self.ticks + 1):
            state = h.one(T.TRUTH_STATE, k)
            self.assertEqual(state.tick, k)
            self.assertEqual(state.propellant_used, 0.0, k)
            for got, tach, want in zip(state.h_rw, h.one(T.WHEELS, k).h_rw, h_rw):
                self.assertAlmostEqual(got, want, delta=1e-15, msg="tick %d" % k)
                self.assertEqual(tach, got)
            if k == self.ticks:
                break
            applied = h.one(T.APPLIED_COMMAND, k)
            self.assertEqual(list(applied.h_dot_rw), wheel_torques(k), k)
            self.assertEqual(list(applied.jet_on), [False] * nh.unit_counts()[0], k)
            h_rw = [a + b * dt for a, b in zip(h_rw, wheel_torques(k))]
        frames = {t.child_frame_id for t in h.one(T.TF, 0).transforms}
        self.assertLessEqual({names.frame.BODY, names.frame.ECEF, names.frame.LVLH,
                              names.frame.SUN}, frames)


if __name__ == "__main__":
    rostest.rosrun("cubesat_adcs", "truth_dynamics_node", TruthDynamicsNodeTest, sys.argv)
