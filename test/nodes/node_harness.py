"""Shared by the node-level rostests (test/nodes/*.test): each starts ONE graph node with
launch/config.launch's parameters, and a test node plays every neighbour of it. The test node
is the node's trusted publisher (/adcs/trusted_publisher in the .test), drives /clock for a
node that does not own time, publishes the node's inputs tick by tick with the registry's
topics and types, and records what the node publishes, keyed by tick.

A second process, the stray (this file run as a script), publishes one well-formed message
from another caller id: the node must ignore and count it."""
import calendar
import datetime
import functools
import io
import math
import subprocess
import sys
import threading
import time

import rosgraph
import rospy
from diagnostic_msgs.msg import DiagnosticArray
from rosgraph_msgs.msg import Clock

import adcs_names as names

QUEUE = 100000        # rospy queues: nothing may be dropped while the test thread is busy
TIMEOUT_S = 30.0      # wall-clock wait for any condition (a loaded 2-core machine)
STRAY_NODE = "stray"  # the caller id of the stray publisher (no graph node)
FAR_AHEAD_TICKS = 100000  # beyond the TickGate's kMaxLead: "in the future"


@functools.lru_cache(maxsize=None)
def unit_counts():
    """(jets, wheels) of the configuration on the parameter server (actuators/jets/jet_<i>,
    actuators/wheels/rw_<i>): the lengths of every per-unit array. Read once: the
    configuration is loaded before the test starts and every message builder asks."""
    actuators = rospy.get_param("/actuators")
    count = lambda group, prefix: sum(1 for key in actuators[group] if key.startswith(prefix))
    return count("jets", names.frame.JET_PREFIX), count("wheels", names.frame.WHEEL_PREFIX)


def absolute(topic):
    """The registry's (relative) topic at the root, where the node under test runs."""
    return names.absolute(topic)


class TickClock:
    """The graph's tick clock from the parameter server: ROS time = epoch + k dt (integer ns)."""

    def __init__(self):
        epoch = datetime.datetime.strptime(rospy.get_param("/mission/epoch_utc"),
                                           "%Y-%m-%dT%H:%M:%S")
        self.epoch_s = calendar.timegm(epoch.timetuple())
        self.dt_s = float(rospy.get_param("/mission/control_period_s"))
        self.dt_ns = int(round(self.dt_s * 1e9))

    def stamp(self, k, offset_ns=0):
        ns = k * self.dt_ns + offset_ns
        return rospy.Time(self.epoch_s + ns // 10**9, ns % 10**9)

    def tick(self, stamp):
        """The tick of a stamp on the grid (None off it)."""
        ns = (stamp.secs - self.epoch_s) * 10**9 + stamp.nsecs
        return ns // self.dt_ns if ns % self.dt_ns == 0 else None


class NodeHarness:
    """The neighbours of one node: its inputs, its outputs, /clock and /diagnostics."""

    def __init__(self, node):
        self.node = node
        self.lock = threading.Lock()
        self.clock = TickClock()
        self.inputs = {}        # topic -> rospy.Publisher
        self.outputs = {}       # topic -> {tick: [message, ...]}
        self.output_types = {}  # topic -> message class
        self.off_grid = {}      # topic -> messages whose stamp is off the tick grid
        self.status = {}        # diagnostic status name -> DiagnosticStatus (the latest)
        self.subs = [rospy.Subscriber(names.topic.DIAGNOSTICS, DiagnosticArray,
                                      self._diagnostics, queue_size=QUEUE)]
        self.clock_pub = None

    # ---- wiring
    def drive_clock(self):
        self.clock_pub = rospy.Publisher(names.topic.CLOCK, Clock, queue_size=QUEUE,
                                         tcp_nodelay=True)
        self.inputs[names.topic.CLOCK] = self.clock_pub

    def input(self, topic, cls):
        pub = rospy.Publisher(absolute(topic), cls, queue_size=QUEUE, tcp_nodelay=True)
        self.inputs[topic] = pub
        return pub

    def output(self, topic, cls):
        self.output_types[topic] = cls
        self.outputs[topic], self.off_grid[topic] = {}, []
        self.subs.append(rospy.Subscriber(absolute(topic), cls, self._output, callback_args=topic,
                                          queue_size=QUEUE, tcp_nodelay=True))

    def _output(self, m, topic):
        with self.lock:
            k = self.clock.tick(stamp_of(m))
            if k is None:
                self.off_grid[topic].append(m)
            else:
                self.outputs[topic].setdefault(k, []).append(m)

    def _diagnostics(self, m):
        with self.lock:
            for s in m.status:
                self.status[s.name] = s

    def connect(self):
        """Wait until the node subscribes to every input and publishes every output."""
        self.wait_until(lambda: all(p.get_num_connections() > 0 for p in self.inputs.values())
                        and all(s.get_num_connections() > 0 for s in self.subs),
                        "the node's inputs and outputs to connect")

    def advertised(self):
        """{absolute topic: type} of what the node publishes, from the master."""
        master = rosgraph.Master(rospy.get_name())
        types = dict(master.getTopicTypes())
        publishers = master.getSystemState()[0]
        me = "/" + self.node
        return {t: types.get(t) for t, nodes in publishers if me in nodes}

    # ---- waiting and reading
    def wait_until(self, predicate, what, timeout_s=TIMEOUT_S):
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline and not rospy.is_shutdown():
            with self.lock:
                if predicate():
                    return
            time.sleep(0.01)
        raise AssertionError("timed out (%.0f s wall) waiting for %s" % (timeout_s, what))

    def wait_outputs(self, ticks, topics=None):
        topics = list(self.outputs) if topics is None else topics
        self.wait_until(lambda: all(k in self.outputs[t] for t in topics for k in ticks),
                        "%s of ticks %s" % (topics, list(ticks)))

    def one(self, topic, k):
        with self.lock:
            got = list(self.outputs[topic].get(k, []))
        assert len(got) == 1, "%s: %d messages of tick %d, expected one" % (topic, len(got), k)
        return got[0]

    def status_name(self, task):
        return "%s: %s" % (self.node, task)

    def values(self, task):
        with self.lock:
            s = self.status.get(self.status_name(task))
            return None if s is None else {kv.key: kv.value for kv in s.values}

    def wait_counts(self, rejected, untrusted, task="inputs", accepted=None):
        """Wait for the node's input diagnostics to count exactly these rejections (and, if
        given, this many accepted messages)."""
        def counted():
            s = self.status.get(self.status_name(task))
            v = {} if s is None else {kv.key: kv.value for kv in s.values}
            return (v.get("rejected messages") == str(rejected) and
                    v.get("untrusted messages") == str(untrusted) and
                    (accepted is None or v.get("accepted messages") == str(accepted)))
        try:
            self.wait_until(counted, "%s to count %d rejected and %d untrusted messages"
                            % (self.status_name(task), rejected, untrusted))
        except AssertionError as e:
            raise AssertionError("%s (last: %s)" % (e, self.values(task)))
        with self.lock:
            return self.status[self.status_name(task)]

    # ---- the test of a node with per-tick outputs that does not own time (the truth does;
    # the monitor and the recorder have no per-tick outputs: their tests have their own flow)
    def run(self, test, send_tick, check_tick, bad, stray, good_ticks=20):
        """send_tick(k) publishes /clock and every input of tick k; check_tick(k) checks the
        outputs of tick k against numbers that follow from the inputs. bad(k): [(topic,
        message)] malformed or mis-stamped inputs sent before tick k's good ones; stray(k):
        (topic, message), a well-formed input of tick k from another caller id. Checks the
        advertised outputs, one output per topic and tick with the input's stamp, that every
        bad and stray message is counted in the node's input diagnostics and changes nothing,
        and the diagnostics themselves."""
        advertised = self.advertised()
        for topic, cls in self.output_types.items():
            test.assertEqual(advertised.get(absolute(topic)), cls._type,
                             "%s: %s not advertised as %s (%s)" % (self.node, topic, cls._type,
                                                                  advertised))
        for k in range(good_ticks):
            send_tick(k)
            self.wait_outputs([k])  # paced by the node: no queue grows
        for k in range(good_ticks):
            for topic in self.output_types:
                test.assertEqual(stamp_of(self.one(topic, k)), self.clock.stamp(k), topic)
            check_tick(k)
        # Bad inputs of tick k = good_ticks, a stray one, then the good ones: one output.
        k, malformed = good_ticks, bad(good_ticks)
        for topic, m in malformed:
            self.send(topic, m)
        stray_topic, stray_msg = stray(k)
        last = self.stray(stray_topic, stray_msg,
                          lambda: self.tick_until_counted(send_tick, k, len(malformed), 1))
        for j in range(good_ticks, last + 1):
            for topic in self.output_types:
                test.assertEqual(stamp_of(self.one(topic, j)), self.clock.stamp(j), topic)
            check_tick(j)
        for topic in self.output_types:
            for j in range(last + 1):  # still one each: the stale inputs made no second one
                self.one(topic, j)
            test.assertEqual(self.off_grid[topic], [], "%s: off-grid output" % topic)
            test.assertEqual(sorted(self.outputs[topic]), list(range(last + 1)), topic)
        status = self.status[self.status_name("inputs")]
        test.assertEqual(status.level, status.WARN, status)
        test.assertEqual(status.hardware_id, "cubesat_adcs/" + self.node)
        v = self.values("inputs")
        test.assertRegex(v["last untrusted publisher"], "^/%s.* on %s$" % (STRAY_NODE, stray_topic))
        rospy.loginfo("%s: %d ticks, %d malformed and 1 stray input counted: %s", self.node,
                      last + 1, len(malformed), v)
        return last

    def tick_until_counted(self, send_tick, k, rejected, untrusted):
        """Send ticks k, k+1, ... (each once the last one's outputs came) until the input
        diagnostics count these rejections; returns the last tick sent."""
        deadline = time.monotonic() + TIMEOUT_S
        while True:
            send_tick(k)
            self.wait_outputs([k])
            v = self.values("inputs") or {}
            if (v.get("rejected messages") == str(rejected) and
                    v.get("untrusted messages") == str(untrusted)):
                return k
            assert time.monotonic() < deadline, (
                "%s: the input diagnostics never counted %d rejected and %d untrusted "
                "messages (last: %s)" % (self.node, rejected, untrusted, v))
            k += 1

    # ---- publishing
    def tick_clock(self, k):
        self.clock_pub.publish(Clock(clock=self.clock.stamp(k)))

    def send(self, topic, msg):
        self.inputs[topic].publish(msg)

    def stray(self, topic, msg, until):
        """Publish msg on topic from another node (STRAY_NODE), which lives until `until()`
        (a wait for the node to have counted it) returns."""
        buf = io.BytesIO()
        msg.serialize(buf)
        proc = subprocess.Popen([sys.executable, __file__, absolute(topic), msg._type],
                                stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT)
        try:
            proc.stdin.write(buf.getvalue().hex().encode() + b"\n")
            proc.stdin.flush()
            while proc.stdout.readline().strip() not in (b"sent", b""):
                pass  # its log lines
            return until()
        finally:
            proc.stdin.close()
            proc.wait(timeout=TIMEOUT_S)
            out = proc.stdout.read().decode()
            proc.stdout.close()
            assert proc.returncode == 0, "stray: exit status %d: %s" % (proc.returncode, out)


def stamp_of(m):
    """The stamp of an output: its header's, /clock's value, or its first transform's (/tf)."""
    if hasattr(m, "header"):
        return m.header.stamp
    if hasattr(m, "clock"):
        return m.clock
    return m.transforms[0].header.stamp


# ---- small vector algebra for the independent numbers (row-major 9-element DCMs)
def mat_vec(A, v):
    return [sum(A[3 * i + j] * v[j] for j in range(3)) for i in range(3)]


def mat_t_vec(A, v):
    return [sum(A[3 * j + i] * v[j] for j in range(3)) for i in range(3)]


def rotation(axis, angle_rad):
    """DCM of a rotation by angle about a unit axis (passive: frame rotation), row-major."""
    x, y, z = axis
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    C = 1.0 - c
    return [c + x * x * C, x * y * C + z * s, x * z * C - y * s,
            y * x * C - z * s, c + y * y * C, y * z * C + x * s,
            z * x * C + y * s, z * y * C - x * s, c + z * z * C]


def angle_deg(u, v):
    dot = sum(a * b for a, b in zip(u, v)) / (norm(u) * norm(v))
    return math.degrees(math.acos(max(-1.0, min(1.0, dot))))


def dcm_angle_deg(A, B):
    tr = sum(A[i] * B[i] for i in range(9))
    return math.degrees(math.acos(max(-1.0, min(1.0, (tr - 1.0) / 2.0))))


def quaternion_w(A):
    """|w| of the rotation quaternion of a row-major DCM (the same for A and its transpose)."""
    return math.sqrt(max(0.0, 1.0 + A[0] + A[4] + A[8])) / 2.0


def norm(v):
    return math.sqrt(sum(a * a for a in v))


def unit(v):
    n = norm(v)
    return [a / n for a in v]


def xyz(v):
    return [v.x, v.y, v.z]


def set_xyz(m, v):
    m.x, m.y, m.z = v
    return m


def _stray_main(topic, type_name):
    """The stray publisher: one message (hex of its serialisation on stdin) on topic."""
    import roslib.message
    cls = roslib.message.get_message_class(type_name)
    msg = cls()
    msg.deserialize(bytes.fromhex(sys.stdin.readline().strip()))
    rospy.init_node(STRAY_NODE, anonymous=True, disable_signals=True)
    pub = rospy.Publisher(topic, cls, queue_size=10, tcp_nodelay=True)
    deadline = time.monotonic() + TIMEOUT_S
    while pub.get_num_connections() == 0:
        assert time.monotonic() < deadline, "stray: nobody subscribes to %s" % topic
        time.sleep(0.01)
    pub.publish(msg)
    print("sent", flush=True)
    sys.stdin.read()  # until the test has seen the node count it

if __name__ == "__main__":
    _stray_main(sys.argv[1], sys.argv[2])
