"""Shared by the whole-graph rostests: one observer node that records what the graph
publishes (keyed by sim time, so results do not depend on how fast the graph runs), joins
the start-up handshake, and drives the graph through its services."""
import math
import os
import signal
import threading
import time
import xmlrpc.client

import rosgraph
import rospy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from std_msgs.msg import String  # noqa: F401 (used by the tests)

from cubesat_adcs.msg import (ActuationRecord, ActuatorCommand, AttitudeEstimate, ModeStatus,
                              TorqueCommand, TruthState)
from cubesat_adcs.srv import InjectFault, InjectFaultRequest, SetMode

import adcs_names as names

EPOCH_UNIX_S = 1727009040.0  # mission/epoch_utc 2024-09-22T12:44:00 UTC
DT_S = 0.1
QUEUE = 100000  # rospy queues: nothing may be dropped while the test thread is busy


def sim_time(stamp):
    return round((stamp.to_sec() - EPOCH_UNIX_S) / DT_S) * DT_S


def angle_between(A, B):
    """Rotation angle of A B^T [deg] for row-major 9-element DCMs."""
    tr = sum(A[3 * i + j] * B[3 * i + j] for i in range(3) for j in range(3))
    return math.degrees(math.acos(max(-1.0, min(1.0, (tr - 1.0) / 2.0))))


class GraphObserver:
    """Subscribes to the graph's topics and keeps every message, keyed by tick."""

    def __init__(self, name, topics=("state", "attitude", "mode", "diagnostics")):
        self.lock = threading.Lock()
        self.states = {}       # tick -> TruthState
        self.attitudes = {}    # tick -> AttitudeEstimate
        self.torques = {}      # tick -> TorqueCommand
        self.commands = {}     # tick -> ActuatorCommand (allocator)
        self.applied = {}      # tick -> ActuationRecord (as the truth applied it)
        self.modes = []        # ModeStatus in arrival order
        self.diagnostics = []  # (wall time, DiagnosticStatus)
        self.subs = []
        root = names.absolute  # the recorded topics at the root namespace
        handlers = {
            "state": (root(names.topic.TRUTH_STATE), TruthState, self._state),
            "attitude": (root(names.topic.ATTITUDE), AttitudeEstimate, self._attitude),
            "torque": (root(names.topic.TORQUE_COMMAND), TorqueCommand, self._torque),
            "command": (root(names.topic.ACTUATOR_COMMAND), ActuatorCommand, self._command),
            "applied": (root(names.topic.APPLIED_COMMAND), ActuationRecord, self._applied),
            "mode": (root(names.topic.MODE), ModeStatus, self._mode),
            "diagnostics": (names.topic.DIAGNOSTICS, DiagnosticArray, self._diagnostics),
        }
        for t in topics:
            topic, cls, cb = handlers[t]
            self.subs.append(rospy.Subscriber(topic, cls, cb, queue_size=QUEUE, tcp_nodelay=True))
        self.name = name
        self.ready_pub = rospy.Publisher(names.absolute(names.topic.READY), String, queue_size=1,
                                         latch=True)

    # ---- callbacks
    def _tick(self, msg):
        return int(round((msg.header.stamp.to_sec() - EPOCH_UNIX_S) / DT_S))

    def _state(self, m):
        with self.lock:
            self.states[m.tick] = m

    def _attitude(self, m):
        with self.lock:
            self.attitudes[self._tick(m)] = m

    def _torque(self, m):
        with self.lock:
            self.torques[self._tick(m)] = m

    def _command(self, m):
        with self.lock:
            self.commands[self._tick(m)] = m

    def _applied(self, m):
        with self.lock:
            self.applied[self._tick(m)] = m

    def _mode(self, m):
        with self.lock:
            self.modes.append(m)

    def _diagnostics(self, m):
        now = time.monotonic()
        with self.lock:
            for s in m.status:
                self.diagnostics.append((now, s))

    # ---- handshake and waiting
    def announce_ready(self, timeout_s=60.0):
        """Join the truth's start-up handshake once every subscription is connected."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline and not rospy.is_shutdown():
            if all(s.get_num_connections() > 0 for s in self.subs):
                self.ready_pub.publish(String(data=self.name))
                return
            time.sleep(0.05)
        raise AssertionError("observer: the graph's topics never connected")

    def now(self):
        with self.lock:
            return max(self.states) * DT_S if self.states else -1.0

    def wait_until(self, predicate, what, wall_timeout_s=300.0):
        deadline = time.monotonic() + wall_timeout_s
        while time.monotonic() < deadline and not rospy.is_shutdown():
            with self.lock:
                if predicate():
                    return
            time.sleep(0.02)
        raise AssertionError("timed out (%.0f s wall) waiting for %s; sim time %.1f s"
                             % (wall_timeout_s, what, self.now()))

    def wait_ticks(self, table, ticks, wall_timeout_s=300.0):
        """Wait until the dict attribute `table` (e.g. "applied") holds every tick of `ticks`:
        each topic has its own connection, so one may arrive behind the truth's states."""
        ticks = list(ticks)
        self.wait_until(lambda: all(k in getattr(self, table) for k in ticks),
                        "%s of ticks %d..%d" % (table, ticks[0], ticks[-1]), wall_timeout_s)

    def wait_sim(self, t_s, wall_timeout_s=300.0):
        self.wait_until(lambda: self.states and max(self.states) * DT_S >= t_s,
                        "sim time %.1f s" % t_s, wall_timeout_s)

    # ---- queries
    def mode_at(self, t_s):
        with self.lock:
            mode = None
            for m in self.modes:
                if sim_time(m.header.stamp) <= t_s + 1e-9:
                    mode = m
            return mode

    def statuses(self, name_part, level=None):
        with self.lock:
            return [s for _, s in self.diagnostics
                    if name_part in s.name and (level is None or s.level == level)]

    def true_error_deg(self, k):
        """Truth attitude against the mode manager's target at tick k (None without one)."""
        with self.lock:
            tc, st = self.torques.get(k), self.states.get(k)
        if tc is None or st is None or tc.target == TorqueCommand.TARGET_NONE:
            return None
        return angle_between(st.A_BN, tc.A_TN)

    def estimation_error_deg(self, k):
        with self.lock:
            a, st = self.attitudes.get(k), self.states.get(k)
        if a is None or st is None or not a.attitude_valid:
            return None
        return angle_between(a.A_BN, st.A_BN)


def set_mode(mode, timeout_s=30.0):
    rospy.wait_for_service(names.absolute(names.service.SET_MODE), timeout=timeout_s)
    return rospy.ServiceProxy(names.absolute(names.service.SET_MODE), SetMode)(mode)


def inject(kind, start_s, duration_s=0.0, unit=0, bias_rad_s=(0.0, 0.0, 0.0)):
    rospy.wait_for_service(names.absolute(names.service.INJECT_FAULT), timeout=30.0)
    req = InjectFaultRequest(kind=kind, unit=unit, start=start_s, duration=duration_s)
    req.gyro_bias.x, req.gyro_bias.y, req.gyro_bias.z = bias_rad_s
    return rospy.ServiceProxy(names.absolute(names.service.INJECT_FAULT), InjectFault)(req)


def start_pointing(obs, wall_timeout_s=300.0):
    """From a slow initial rate: command SLEW once the attitude is valid, then wait for Sun
    or Earth pointing. Returns the sim time pointing began."""
    obs.wait_until(lambda: any(a.attitude_valid for a in obs.attitudes.values()),
                   "a valid attitude", wall_timeout_s)
    res = set_mode(ModeStatus.MODE_SLEW)
    assert res.accepted, res.reason
    pointing = (ModeStatus.MODE_SUN_POINTING, ModeStatus.MODE_EARTH_POINTING)
    obs.wait_until(lambda: any(m.mode in pointing for m in obs.modes), "Sun or Earth pointing",
                   wall_timeout_s)
    with obs.lock:
        return min(sim_time(m.header.stamp) for m in obs.modes if m.mode in pointing)


def node_pid(node):
    """Process id of a running node, from its own XML-RPC API (None when it is gone)."""
    try:
        uri = rosgraph.Master("/graph_harness").lookupNode(node)
        code, _, pid = xmlrpc.client.ServerProxy(uri).getPid("/graph_harness")
        return pid if code == 1 else None
    except Exception:  # noqa: BLE001 - any failure means "not reachable"
        return None


def kill_node(node):
    """SIGKILL a node's process (a crash, not a clean shutdown); returns the old pid."""
    pid = node_pid(node)
    assert pid is not None, "%s is not running" % node
    os.kill(pid, signal.SIGKILL)
    return pid


def process_alive(pid):
    try:
        os.kill(pid, 0)
        return True
    except OSError:
        return False


LEVELS = {DiagnosticStatus.OK: "OK", DiagnosticStatus.WARN: "WARN",
          DiagnosticStatus.ERROR: "ERROR", DiagnosticStatus.STALE: "STALE"}
