#!/usr/bin/env python3
"""Malformed messages into every input topic of the graph (rostest): NaN and infinite
fields, non-orthonormal DCMs, non-unit vectors and quaternions, unknown enum values, and
stamps that are stale, far in the future, before the epoch or off the tick grid. Several
thousand of them, drawn from a seeded generator, while the mission runs.

Every one must be rejected and counted in the receiving nodes' diagnostics, the truth must
stay finite, the mission must run to its end, and, since nothing malformed got through, the
truth trajectory must be the headless runner's (adcs_sim, same seed) to the CSV's digits.

Wrong lengths of the per-unit arrays (one element per jet or per wheel: jet_on, h_dot_rw,
h_rw, the fault verdicts' arrays; variable length for issue 25) are sent too: the wire format
carries any length, so the receivers' conversions must refuse one that is not the
configuration's. The fixed-size arrays (A_BN, ...) are not: a wrong length of those is a
wire-format error that roscpp's deserialiser refuses before any callback."""
import copy
import csv
import math
import os
import random
import subprocess
import sys
import tempfile
import time
import unittest

import rospy
import rostest
import roslib.packages
from diagnostic_msgs.msg import DiagnosticArray
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu

import adcs_names as names
import graph_harness as gh
from cubesat_adcs.msg import (ActuationRecord, ActuatorCommand, AttitudeEstimate, FaultStatus,
                              StarTrackerMeasurement, TorqueCommand, TruthState, WheelMeasurement)

DURATION_S = 400.0
PER_TOPIC = 500  # 9 topics: 4,500 malformed messages
SEED = 20261213

# Each input topic (at the root namespace), its message and the nodes that read it.
_T, _N = names.topic, names.node
STATE_TOPIC = names.absolute(_T.TRUTH_STATE)
TOPICS = {
    STATE_TOPIC: (TruthState, [_N.GYRO, _N.STAR_TRACKER]),
    names.absolute(_T.GYRO): (Imu, [_N.ESTIMATOR]),
    names.absolute(_T.STAR_TRACKER): (StarTrackerMeasurement, [_N.ESTIMATOR]),
    names.absolute(_T.ACTUATOR_COMMAND): (ActuatorCommand, [_N.TRUTH_DYNAMICS]),
    names.absolute(_T.ALLOCATION): (ActuationRecord, [_N.ESTIMATOR]),
    names.absolute(_T.ATTITUDE): (AttitudeEstimate, [_N.MODE_MANAGER, _N.ALLOCATOR]),
    names.absolute(_T.FAULTS): (FaultStatus, [_N.MODE_MANAGER, _N.ALLOCATOR]),
    names.absolute(_T.WHEELS): (WheelMeasurement, [_N.ESTIMATOR, _N.MODE_MANAGER, _N.ALLOCATOR]),
    names.absolute(_T.TORQUE_COMMAND): (TorqueCommand, [_N.ALLOCATOR]),
}
BAD_NUMBERS = [float("nan"), float("inf"), float("-inf")]
# The per-unit arrays: one element per configured jet or wheel (4 each).
PER_UNIT = ("jet_on", "h_dot_rw", "h_rw", "jet_stuck_open", "jet_stuck_closed", "wheel_failed")
WRONG_LENGTHS = [0, 3, 5, 12]


def vector_fields(msg):
    """(object, attribute) of every float scalar or Vector3 component the message carries."""
    out = []
    for slot, typ in zip(msg.__slots__, msg._slot_types):
        if slot == "header":
            continue
        v = getattr(msg, slot)
        if typ == "float64":
            out.append((msg, slot))
        elif typ in ("geometry_msgs/Vector3", "geometry_msgs/Point", "geometry_msgs/Quaternion"):
            out += [(v, c) for c in v.__slots__]
        elif typ == "geometry_msgs/Vector3[3]":
            out += [(e, c) for e in v for c in e.__slots__]
    return out


def array_fields(msg):
    return [s for s, t in zip(msg.__slots__, msg._slot_types) if t.startswith("float64[")]


def unit_arrays(msg):
    return [s for s in msg.__slots__ if s in PER_UNIT]


class Fuzzer:
    def __init__(self, rng):
        self.rng = rng

    def content_defect(self, msg):
        """Break one field the receivers read; returns a description."""
        kind = self.rng.choice(["number", "array", "dcm", "enum", "length"])
        if kind == "dcm" and hasattr(msg, "A_BN") and not isinstance(msg, TorqueCommand):
            if isinstance(msg, AttitudeEstimate):
                msg.attitude_valid = True
            msg.A_BN = [x * 1.1 for x in msg.A_BN]
            return "A_BN not orthonormal"
        if kind == "dcm" and isinstance(msg, TorqueCommand):
            msg.A_TN = [1, 0, 0, 0, 1, 0, 0, 0, -1]  # det -1: a reflection
            return "A_TN a reflection"
        if kind == "enum" and isinstance(msg, AttitudeEstimate):
            msg.source = 9
            return "source 9"
        if kind == "enum" and isinstance(msg, TorqueCommand):
            setattr(msg, self.rng.choice(["actuators", "mode", "target"]), 42)
            return "enum 42"
        units = unit_arrays(msg)
        if kind == "length" and units:
            name = self.rng.choice(units)
            values = list(getattr(msg, name))
            n = self.rng.choice(WRONG_LENGTHS)
            setattr(msg, name, (values * 4)[:n])
            return "%s of %d elements" % (name, n)
        arrays = array_fields(msg)
        fields = vector_fields(msg)
        if (kind == "array" and arrays) or not fields:
            name = self.rng.choice(arrays)
            values = list(getattr(msg, name))
            values[self.rng.randrange(len(values))] = self.rng.choice(BAD_NUMBERS)
            setattr(msg, name, values)
            return "%s element non-finite" % name
        obj, attr = self.rng.choice(fields)
        # TorqueCommand.error_angle may be NaN ("no error known"): only infinities break it.
        bad = BAD_NUMBERS[1:] if attr == "error_angle" else BAD_NUMBERS
        setattr(obj, attr, self.rng.choice(bad))
        return "%s non-finite" % attr

    def stamp_defect(self, msg, now_tick):
        kind = self.rng.choice(["stale", "future", "epoch", "grid"])
        if kind == "stale":
            k = max(0, now_tick - self.rng.randint(20, 200))
        elif kind == "future":
            k = now_tick + self.rng.randint(10000, 100000)
        elif kind == "epoch":
            msg.header.stamp = rospy.Time(1000, 0)
            return "before the epoch"
        else:
            msg.header.stamp = rospy.Time.from_sec(gh.EPOCH_UNIX_S + now_tick * gh.DT_S + 0.05)
            return "off the tick grid"
        msg.header.stamp = rospy.Time.from_sec(gh.EPOCH_UNIX_S + k * gh.DT_S)
        if isinstance(msg, TruthState):
            msg.tick = k
        return kind


class Fuzz(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("fuzz_test")
        cls.templates, cls.truth, cls.non_finite = {}, {}, 0
        cls.last = {}
        cls.now_tick = 0
        cls.subs = [rospy.Subscriber(t, c, cls.keep, callback_args=t, queue_size=gh.QUEUE)
                    for t, (c, _) in TOPICS.items()]
        cls.subs.append(rospy.Subscriber(names.topic.DIAGNOSTICS, DiagnosticArray, cls.on_diag,
                                         queue_size=gh.QUEUE))
        cls.pubs = {t: rospy.Publisher(t, c, queue_size=10000) for t, (c, _) in TOPICS.items()}
        cls.ready = rospy.Publisher(names.absolute(names.topic.READY), gh.String, queue_size=1,
                                    latch=True)
        deadline = time.monotonic() + 60.0
        while not all(s.get_num_connections() > 0 for s in cls.subs):
            assert time.monotonic() < deadline, "the graph's topics never connected"
            time.sleep(0.05)
        cls.ready.publish(gh.String(data="fuzz_test"))

    @classmethod
    def keep(cls, msg, topic):
        # Only what the graph itself published (the fuzzer's own messages come back here too).
        if msg._connection_header["callerid"] == rospy.get_name():
            return
        cls.templates[topic] = msg
        if topic == STATE_TOPIC:
            cls.now_tick = msg.tick
            cls.truth[msg.tick] = msg
            values = list(msg.A_BN) + [msg.omega_BN_B.x, msg.omega_BN_B.y, msg.omega_BN_B.z]
            if not all(math.isfinite(v) for v in values + list(msg.h_rw)):
                cls.non_finite += 1

    @classmethod
    def on_diag(cls, msg):
        for s in msg.status:
            cls.last[s.name] = {kv.key: kv.value for kv in s.values}

    def rejected(self, node):
        truth = node == names.node.TRUTH_DYNAMICS
        key = "rejected commands" if truth else "rejected messages"
        name = node + (": lockstep" if truth else ": inputs")
        return int(self.last.get(name, {}).get(key, "0"))

    def test_malformed_messages_are_rejected_counted_and_change_nothing(self):
        while not all(t in self.templates for t in TOPICS) or self.now_tick < 50:
            time.sleep(0.05)
        # rospy sends nothing to a subscriber whose connection to this publisher is not up yet
        # (the master tells each node of a new publisher asynchronously): wait for every reader.
        deadline = time.monotonic() + 60.0
        while not all(self.pubs[t].get_num_connections() >= len(nodes)
                      for t, (_, nodes) in TOPICS.items()):
            self.assertLess(time.monotonic(), deadline, "the fuzzer's publishers never connected")
            time.sleep(0.05)
        rng = random.Random(SEED)
        fuzz = Fuzzer(rng)
        sent = {n: 0 for _, nodes in TOPICS.values() for n in nodes}
        plan = [t for t in TOPICS for _ in range(PER_TOPIC)]
        rng.shuffle(plan)
        for i, topic in enumerate(plan):
            msg = copy.deepcopy(self.templates[topic])
            if rng.random() < 0.5:
                fuzz.content_defect(msg)
            else:
                fuzz.stamp_defect(msg, self.now_tick)
            self.pubs[topic].publish(msg)
            for n in TOPICS[topic][1]:
                sent[n] += 1
            if i % 50 == 49:
                time.sleep(0.02)  # ~2,000 messages per second: no subscriber queue overflows
        fuzz_end_tick = self.now_tick
        ticks = int(round(DURATION_S / gh.DT_S))
        deadline = time.monotonic() + 600.0
        while ticks not in self.truth and time.monotonic() < deadline:
            time.sleep(0.1)
        time.sleep(3.0)  # the last diagnostics
        self.assertIn(ticks, self.truth, "the mission did not reach its end")
        self.assertGreater(ticks, fuzz_end_tick, "the fuzzing outlasted the mission")
        self.assertEqual(self.non_finite, 0)
        self.assertEqual(sorted(self.truth), list(range(ticks + 1)), "truth ticks missing")
        for node, n in sorted(sent.items()):  # all counts in the log before any assertion
            rospy.loginfo("fuzz: %s rejected %d of %d (%s)", node, self.rejected(node), n,
                          self.last.get(node + ": inputs"))
        for node, n in sorted(sent.items()):
            got = self.rejected(node)
            # Every message that arrived was rejected; a subscriber queue may drop a few.
            self.assertGreaterEqual(got, int(0.95 * n), node)
            self.assertLessEqual(got, n, "%s rejected more than it was sent" % node)
        self.compare_with_headless(ticks)

    def compare_with_headless(self, ticks):
        out = os.path.join(tempfile.mkdtemp(prefix="adcs_fuzz_"), "sim.csv")
        sim = roslib.packages.find_node("cubesat_adcs", "adcs_sim")[0]
        subprocess.run([sim, "--quiet", "--duration", "%g" % DURATION_S, "--out", out,
                        "--out-every", "10"], check=True, stdout=subprocess.DEVNULL)
        compared = 0
        with open(out) as f:
            for row in csv.DictReader(f):
                k = int(round(float(row["t"]) / gh.DT_S))
                st = self.truth[k]
                w = [st.omega_BN_B.x, st.omega_BN_B.y, st.omega_BN_B.z]
                for a, b in zip(w, (float(row["wx"]), float(row["wy"]), float(row["wz"]))):
                    self.assertAlmostEqual(a, b, delta=1e-9 * max(1e-3, abs(b)), msg="tick %d" % k)
                for i in range(9):
                    self.assertAlmostEqual(st.A_BN[i], float(row["a%d%d" % (i // 3 + 1, i % 3 + 1)]),
                                           delta=2e-12, msg="tick %d" % k)
                compared += 1
        self.assertGreater(compared, ticks // 100 - 1)


if __name__ == "__main__":
    rostest.rosrun("cubesat_adcs", "fuzz", Fuzz, sys.argv)
