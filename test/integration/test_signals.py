#!/usr/bin/env python3
"""Clean stops (nosetest): SIGINT or SIGTERM to adcs_launch, to `make run` (the make process
alone, or Ctrl-C: the whole process group) or make killed outright stops a recording mission
within STOP_LIMIT_S: the exit status is 130 / 143 (make dies of the signal itself), the bag is
closed and indexed (rosbag opens it without a reindex), the master's URI file is gone, and
no process of the run is left: none of those below the signalled one when the signal went
(the same pid and start time), and none whose command line holds the run's temporary
directory (every node and the master, through ROS_LOG_DIR)."""
import glob
import os
import shutil
import signal
import subprocess
import tempfile
import time
import unittest

import rosbag

import adcs_names as names
from adcs_analysis.launching import ROOT, ros_env

STOP_LIMIT_S = 10.0
START_TIMEOUT_S = 180.0  # until the mission ticks, on a loaded machine
LONG = "duration:=100000"  # never ends on its own during a test


def process_table():
    """pid: (parent pid, start time, command line) of every process."""
    table = {}
    for d in glob.glob("/proc/[0-9]*"):
        try:
            with open(d + "/stat") as f:
                stat = f.read()
            with open(d + "/cmdline", "rb") as f:
                cmdline = f.read().replace(b"\0", b" ").decode(errors="replace")
        except OSError:  # gone meanwhile
            continue
        fields = stat[stat.rindex(")") + 2:].split()  # after "pid (comm)"
        table[int(os.path.basename(d))] = (int(fields[1]), fields[19], cmdline)
    return table


def descendants(pid):
    """(pid, start time) of every process below pid."""
    table, found, stack = process_table(), set(), [pid]
    while stack:
        parent = stack.pop()
        for child, (ppid, start, _) in table.items():
            if ppid == parent:
                found.add((child, start))
                stack.append(child)
    return found


def leftovers(tree, marker):
    """pid: command line of each process of tree still running (same start time) and of any
    process whose command line holds marker (the run's directory)."""
    table = process_table()
    return {pid: cmd for pid, (_, start, cmd) in table.items()
            if (pid, start) in tree or (marker in cmd and pid != os.getpid())}


def wait_until(condition, timeout_s, what, poll_s=0.1):
    deadline = time.monotonic() + timeout_s
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError("timed out after %.0f s waiting for %s" % (timeout_s, what))
        time.sleep(poll_s)


def wait_for_ticks(uri_glob, env, timeout_s):
    """Waits until the run's master is up (its URI file) and the truth ticks (the latched
    sim/mission_status says RUNNING, not WAITING)."""
    deadline = time.monotonic() + timeout_s
    wait_until(lambda: glob.glob(uri_glob), timeout_s, "the master's URI file (%s)" % uri_glob)
    with open(glob.glob(uri_glob)[0]) as f:
        env = dict(env, ROS_MASTER_URI=f.read().strip())
    state = ""
    while state.split()[:1] != ["1"]:
        if time.monotonic() > deadline:
            raise AssertionError("sim/mission_status is not RUNNING: %s" % state)
        state_field = names.absolute(names.topic.MISSION_STATUS) + "/state"
        state = subprocess.run(["rostopic", "echo", "-n", "1", state_field],
                               env=env, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, timeout=timeout_s).stdout.decode()


def terminal_signals():
    """SIGINT and SIGQUIT as in a terminal's foreground job. A shell without job control starts
    a background job (`make test &`, nohup) with both ignored, and the ignoring is inherited:
    make would then never see the Ctrl-C this test sends (exit 2 instead of -SIGINT)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.signal(signal.SIGQUIT, signal.SIG_DFL)


class StopCase(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="adcs_signals_")
        self.env = ros_env(0, os.path.join(self.dir, "log"))
        for name in ("ROS_MASTER_URI", "MAKEFLAGS", "MAKELEVEL", "MFLAGS", "MAKEOVERRIDES"):
            self.env.pop(name, None)  # a private master; no jobserver of an outer make

        self.tree = set()

    def tearDown(self):
        for pid in leftovers(self.tree, self.dir):  # only if a test failed: leave nothing
            try:
                os.kill(pid, signal.SIGKILL)
            except OSError:
                pass
        shutil.rmtree(self.dir, ignore_errors=True)

    def start(self, argv):
        self.out = os.path.join(self.dir, "out.txt")
        with open(self.out, "w") as out:
            return subprocess.Popen(argv, env=self.env, stdin=subprocess.DEVNULL, stdout=out,
                                    stderr=subprocess.STDOUT, start_new_session=True,
                                    preexec_fn=terminal_signals)

    def output(self):
        with open(self.out, errors="replace") as f:
            return f.read()

    def stop(self, process, send, uri_glob):
        """Waits until the mission ticks, calls send(); returns the seconds until the top
        process ended."""
        wait_for_ticks(uri_glob, self.env, START_TIMEOUT_S)
        self.assertIsNone(process.poll(), self.output()[-3000:])
        self.tree = descendants(process.pid)
        t0 = time.monotonic()
        send()
        try:
            process.wait(timeout=60)
        except subprocess.TimeoutExpired:
            self.fail("still running 60 s after the signal:\n" + self.output()[-3000:])
        return time.monotonic() - t0

    def assert_clean_end(self, bag_glob, uri_glob):
        wait_until(lambda: not leftovers(self.tree, self.dir), STOP_LIMIT_S,
                   "the run's processes to end: %s" % leftovers(self.tree, self.dir))
        self.assertEqual(glob.glob(uri_glob), [], "the master's URI file is left")
        bags = glob.glob(bag_glob)
        self.assertEqual(len(bags), 1, bags)
        with rosbag.Bag(bags[0]) as bag:  # raises ROSBagUnindexedException if not indexed
            self.assertGreater(bag.get_message_count(), 0)
            self.assertGreater(bag.get_end_time(), bag.get_start_time())


class AdcsLaunchStops(StopCase):
    """A signal to adcs_launch."""

    def run_and_stop(self, sig, *layout):
        bag = os.path.join(self.dir, "m.bag")
        uri = os.path.join(self.dir, "run", "ros_master_uri")
        p = self.start(["/usr/bin/python3", os.path.join(ROOT, "scripts", "adcs_launch"),
                        "--run-dir", os.path.dirname(uri), "mission.launch", LONG,
                        "record:=true", "bag:=" + bag] + list(layout))
        took = self.stop(p, lambda: p.send_signal(sig), uri)
        text = self.output()
        self.assertEqual(p.returncode, 128 + sig, text[-3000:])
        self.assertLess(took, STOP_LIMIT_S, text[-3000:])
        self.assertEqual(text.splitlines()[-1], "adcs_launch: STOPPED by %s before the mission "
                         "ended" % signal.Signals(sig).name)
        self.assert_clean_end(bag, uri)
        print("adcs_launch %s: exit %d after %.1f s"
              % (signal.Signals(sig).name, p.returncode, took))

    def test_sigint_standalone(self):
        self.run_and_stop(signal.SIGINT)

    def test_sigterm_one_process(self):
        self.run_and_stop(signal.SIGTERM, "one_process:=true")


class MakeRunStops(StopCase):
    """A signal to `make run` (its run target only: -o build -o setup)."""

    def run_and_stop(self, send, expected_returncode, expected_signal):
        runs = os.path.join(self.dir, "runs")
        self.env.update(RUNS_DIR=runs, DURATION="100000")
        p = self.start(["make", "-s", "-C", ROOT, "-o", "build", "-o", "setup", "run"])
        bag = os.path.join(runs, "*", "wheels_and_jets.bag")
        uri = os.path.join(runs, "*", "ros_master_uri")
        took = self.stop(p, lambda: send(p), uri)
        t0 = time.monotonic()
        self.assert_clean_end(bag, uri)
        took += time.monotonic() - t0
        text = self.output()
        self.assertEqual(p.returncode, expected_returncode, text[-3000:])
        self.assertIn("run: STOPPED by %s (the wheels_and_jets mission was stopped)"
                      % expected_signal, text)
        self.assertLess(took, STOP_LIMIT_S, text[-3000:])
        print("make run: returncode %d, everything stopped after %.1f s" % (p.returncode, took))

    def test_sigterm_to_make(self):
        self.run_and_stop(lambda p: p.send_signal(signal.SIGTERM), -signal.SIGTERM, "SIGTERM")

    def test_sigint_to_make_alone(self):
        # make does not pass SIGINT on: run_default sees make handling it (ADCS_WATCH_PID).
        self.run_and_stop(lambda p: p.send_signal(signal.SIGINT), -signal.SIGINT, "SIGINT")

    def test_ctrl_c(self):
        # Ctrl-C in a terminal: SIGINT to the whole foreground process group.
        self.run_and_stop(lambda p: os.killpg(p.pid, signal.SIGINT), -signal.SIGINT, "SIGINT")

    def test_make_killed(self):
        # Nothing can pass SIGKILL on: run_default runs under pdeathsig TERM.
        self.run_and_stop(lambda p: p.send_signal(signal.SIGKILL), -signal.SIGKILL, "SIGTERM")


if __name__ == "__main__":
    unittest.main()
