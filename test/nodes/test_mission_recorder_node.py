#!/usr/bin/env python3
"""The mission recorder node alone (rostest mission_recorder_node.test): the test node is the
graph. It publishes the truth's state and applied command and the estimate for every tick of
the configured duration; the recorder's latched adcs/recorder_status says every truth tick up
to the final one is in the bag. A stray state (another caller id) is refused and an off-grid
estimate counted (its inputs diagnostics, next to its bag status). Stopped with SIGINT, the
recorder closes and indexes the bag: it starts with adcs/metadata, holds each state and
applied command once, the estimate at 1 Hz (the default profile: the whole seconds, and the
off-grid one as it came), no stray message, and ends with the CLOSED status that counts the
refused one."""
import os
import signal
import sys
import time
import unittest
import xmlrpc.client

import rosbag
import rosgraph
import rospy
import rostest
from cubesat_adcs.msg import ActuationRecord, AttitudeEstimate, RecorderStatus, TruthState

import adcs_names as names
import fsw_inputs as fi
import node_harness as nh
import plant_inputs

T = names.topic
STRAY_AT_TICK = 10


class MissionRecorderNodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("mission_recorder_node_test")
        cls.h = h = nh.NodeHarness(names.node.MISSION_RECORDER)
        h.drive_clock()
        for topic, cls_ in ((T.TRUTH_STATE, TruthState), (T.APPLIED_COMMAND, ActuationRecord),
                            (T.ATTITUDE, AttitudeEstimate)):
            h.input(topic, cls_)
        cls.status = []
        h.subs.append(rospy.Subscriber(nh.absolute(T.RECORDER_STATUS), RecorderStatus,
                                       cls.status.append, queue_size=nh.QUEUE))
        h.connect()
        cls.ticks = int(round(rospy.get_param("/mission/duration_s") / h.clock.dt_s))
        cls.bag = rospy.get_param("/%s/bag" % names.node.MISSION_RECORDER)

    @classmethod
    def tearDownClass(cls):
        if os.path.exists(cls.bag):
            os.remove(cls.bag)

    def state(self, k):
        return plant_inputs.truth_state(self.h.clock, k, fi.IDENTITY, [0.0, 0.0, 0.0],
                                        [0.0, 1.0, 0.0])

    def send_tick(self, k):
        c = self.h.clock
        self.h.tick_clock(k)
        self.h.send(T.TRUTH_STATE, self.state(k))
        self.h.send(T.ATTITUDE, fi.estimate(c, k, [0.0] * 3))
        if k < self.ticks:  # the final state has no command after it
            self.h.send(T.APPLIED_COMMAND, fi.command(c, k))

    def stop_recorder(self):
        """SIGINT to the recorder's process (as roslaunch stops it); wait until it is gone."""
        me = rospy.get_name()
        uri = rosgraph.Master(me).lookupNode("/" + names.node.MISSION_RECORDER)
        pid = xmlrpc.client.ServerProxy(uri).getPid(me)[2]
        os.kill(pid, signal.SIGINT)
        deadline = time.monotonic() + nh.TIMEOUT_S
        while os.path.exists("/proc/%d" % pid) and "Z" not in open(
                "/proc/%d/stat" % pid).read().split()[2]:
            self.assertLess(time.monotonic(), deadline, "the recorder does not stop")
            time.sleep(0.05)

    def test_mission_recorder_interface(self):
        h = self.h
        h.wait_until(lambda: self.status, "the recorder's first status")
        first = self.status[0]
        self.assertEqual((first.state, first.recorded_through, first.final_tick),
                         (RecorderStatus.RECORDING, -1, self.ticks))
        for k in range(STRAY_AT_TICK):
            self.send_tick(k)
        h.send(T.ATTITUDE, fi.off_grid(fi.estimate(h.clock, STRAY_AT_TICK, [0.0] * 3), h.clock,
                                       STRAY_AT_TICK))

        def the_rest():
            """The remaining ticks, paced until the diagnostics (at most one a sim second)
            count the off-grid and the stray message; returns their status."""
            counted = None
            for k in range(STRAY_AT_TICK, self.ticks + 1):
                self.send_tick(k)
                v = h.values("inputs") or {}
                if counted is None and (v.get("rejected messages"),
                                        v.get("untrusted messages")) == ("1", "1"):
                    counted = h.status[h.status_name("inputs")]
                if counted is None:
                    time.sleep(0.01)
            h.wait_until(lambda: self.status[-1].recorded_through == self.ticks,
                         "every tick in the bag")
            return counted
        inputs = h.stray(T.TRUTH_STATE, self.state(STRAY_AT_TICK), the_rest)
        self.assertIsNotNone(inputs, "the inputs diagnostics never counted 1 rejected and 1 "
                             "untrusted message: %s" % h.values("inputs"))
        self.assertEqual(inputs.hardware_id, "cubesat_adcs/" + names.node.MISSION_RECORDER)
        self.assertIsNotNone(h.values("bag"))
        self.assertEqual(self.status[-1].state, RecorderStatus.RECORDING)
        self.assertEqual(self.status[-1].bag, self.bag)
        self.stop_recorder()
        self.check_bag(self.bag)

    def check_bag(self, path):
        with rosbag.Bag(path) as bag:
            messages = [(topic, m) for topic, m, _ in bag.read_messages()]
        per_topic = {}
        for topic, m in messages:
            per_topic.setdefault(topic.lstrip("/"), []).append(m)
        self.assertEqual(messages[0][0].lstrip("/"), T.METADATA)
        self.assertEqual(messages[-1][0].lstrip("/"), T.RECORDER_STATUS)
        clock = self.h.clock
        self.assertEqual([m.tick for m in per_topic[T.TRUTH_STATE]], list(range(self.ticks + 1)))
        self.assertEqual([clock.tick(m.header.stamp) for m in per_topic[T.APPLIED_COMMAND]],
                         list(range(self.ticks)))
        whole_seconds = [k for k in range(self.ticks + 1)
                         if abs(k * clock.dt_s - round(k * clock.dt_s)) < 1e-9]
        attitude_ticks = sorted(clock.tick(m.header.stamp) for m in per_topic[T.ATTITUDE]
                                if clock.tick(m.header.stamp) is not None)
        self.assertEqual(attitude_ticks, whole_seconds)
        self.assertEqual(len(per_topic[T.ATTITUDE]), len(whole_seconds) + 1)  # and the off-grid
        final = messages[-1][1]
        self.assertEqual((final.state, final.recorded_through, final.messages_refused),
                         (RecorderStatus.CLOSED, self.ticks, 1), final)
        refused = dict(zip((t.lstrip("/") for t in final.topics), final.refused))
        self.assertEqual(refused[T.TRUTH_STATE], 1)


if __name__ == "__main__":
    rostest.rosrun("cubesat_adcs", "mission_recorder_node", MissionRecorderNodeTest, sys.argv)
