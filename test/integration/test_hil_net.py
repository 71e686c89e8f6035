#!/usr/bin/env python3
"""The hardware-in-the-loop bench over a real network (nosetest): scripts/hil_net --quick
runs the README's HIL block in two network namespaces joined by a veth pair (lockstep bit
for bit, paced over a 1 Mbit/s link against loopback, a 5 s link outage ridden out and one
beyond the timeouts, the flight computer killed) and a Dask campaign across three
namespaces; every number of README "Hardware in the loop" is checked from its JSON, and no
namespace of the run is left. A run stopped by SIGINT removes its namespaces too. Skipped
when not root or without `ip netns`."""
import json
import os
import shutil
import signal
import subprocess
import tempfile
import time
import unittest

import adcs_names as names
from adcs_analysis.launching import ROOT

HIL_NET = os.path.join(ROOT, "scripts", "hil_net")


def netns_unavailable():
    if os.geteuid() != 0:
        return "needs root (network namespaces): run the test as root"
    if not shutil.which("ip"):
        return "no `ip` (Debian's iproute2)"
    p = subprocess.run(["ip", "netns", "list"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    if p.returncode != 0:
        return "`ip netns` unavailable: %s" % p.stdout.decode(errors="replace").strip()
    return None


def namespaces_of(pid):
    out = subprocess.run(["ip", "netns", "list"], stdout=subprocess.PIPE).stdout.decode()
    return [l.split()[0] for l in out.splitlines() if l.startswith("adcshil%d_" % pid)]


class HilNet(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        why = netns_unavailable()
        if why:
            raise unittest.SkipTest("hil_net: " + why)
        cls.dir = tempfile.mkdtemp(prefix="adcs_test_hil_net_")
        cls.json = os.path.join(cls.dir, "hil_net.json")
        env = dict(os.environ, PATH="/usr/bin:" + os.environ.get("PATH", "/bin"))
        p = subprocess.Popen(["/usr/bin/python3", HIL_NET, "--quick", "--out", cls.json],
                             env=env, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT)
        try:
            out, _ = p.communicate(timeout=600)
        except subprocess.TimeoutExpired:
            p.send_signal(signal.SIGINT)
            out, _ = p.communicate(timeout=120)
        cls.code, cls.out, cls.pid = p.returncode, out.decode(errors="replace"), p.pid
        with open(cls.json) as f:
            cls.r = json.load(f)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def case(self, name):
        self.assertIn(name, self.r, self.out[-3000:])
        self.assertNotIn("error", self.r[name], self.r[name].get("error"))
        return self.r[name]

    def test_a_every_case_reached_its_numbers_and_nothing_is_left(self):
        self.assertEqual(self.r["failed"], [], self.out[-4000:])
        self.assertEqual(self.code, 0, self.out[-4000:])
        self.assertEqual(self.r["namespaces_left"], [])
        self.assertEqual(namespaces_of(self.pid), [])

    def test_lockstep_over_the_link_is_the_headless_trajectory_bit_for_bit(self):
        r = self.case("lockstep")
        self.assertEqual((r["exit_code"], r["ticks_lost"], r["lockstep_max_deviation"]),
                         (0, 0, 0.0), r)
        self.assertEqual(r["ticks_compared"], 3000)
        self.assertIn("ROS_MASTER_URI=http://10.213.0.1:11311",
                      r["commands"]["flight computer (namespace fsw)"])

    def test_paced_over_a_slow_link_no_more_late_commands_than_loopback(self):
        for key in ("paced_1x", "paced_10x", "paced_1x_loopback", "paced_10x_loopback"):
            r = self.case(key)
            self.assertEqual(r["exit_code"], 0, r)
            for k in ("p50_us", "p99_us", "max_us", "late_ticks"):
                self.assertIn(k, r)
        self.assertLessEqual(self.r["paced_1x"]["late_ticks"],
                             self.r["paced_1x_loopback"]["late_ticks"])
        self.assertGreater(self.r["paced_1x"]["link_bytes_sim_to_fsw"], 0)

    def test_a_5_s_outage_is_ridden_out_with_the_same_trajectory(self):
        r = self.case("outage_5s")
        self.assertGreaterEqual(r["outage_s"], 5.0)
        self.assertEqual((r["exit_code"], r["ticks_lost"], r["lockstep_max_deviation"],
                          r["commands_held"]), (0, 0, 0.0, 0), r)

    def test_an_outage_beyond_the_timeout_aborts_with_the_reason(self):
        r = self.case("outage_beyond_timeout")
        self.assertEqual(r["exit_code"], 3, r)
        self.assertGreater(r["ticks_lost"], 0)
        self.assertIn("the flight software is lost", r["reason"])
        self.assertIn("mission/fsw_lost_timeout_s", r["reason"])

    def test_a_dead_flight_computer_is_named_within_10_s(self):
        r = self.case("fsw_host_lost")
        self.assertEqual(r["exit_code"], 3, r)
        self.assertLess(r["seconds_to_exit"], 10.0)
        self.assertIn("/" + names.node.ALLOCATOR, r["message"])
        self.assertIn("on the host 10.213.0.2", r["message"])

    def test_a_campaign_across_three_hosts_gives_the_local_pool_rows(self):
        r = self.case("campaign")
        self.assertEqual(r["dask_exit_code"], 0, r)
        self.assertEqual(r["runs_ok"], r["runs"])
        self.assertTrue(r["campaign_rows_identical"], r)
        self.assertGreater(r["campaign_runs_per_min"], 0)


class HilNetStopped(unittest.TestCase):
    def test_sigint_removes_every_namespace(self):
        why = netns_unavailable()
        if why:
            self.skipTest("hil_net: " + why)
        d = tempfile.mkdtemp(prefix="adcs_test_hil_net_stop_")
        try:
            p = subprocess.Popen(["/usr/bin/python3", HIL_NET, "--cases", "fsw_host_lost",
                                  "--out", os.path.join(d, "r.json")],
                                 stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                 stderr=subprocess.STDOUT)
            deadline = time.monotonic() + 60
            while len(namespaces_of(p.pid)) < 2:
                self.assertLess(time.monotonic(), deadline, "no namespaces made")
                self.assertIsNone(p.poll())
                time.sleep(0.1)
            time.sleep(2.0)  # the launches are starting in them
            p.send_signal(signal.SIGINT)
            out, _ = p.communicate(timeout=120)
            self.assertEqual(p.returncode, 130, out.decode(errors="replace"))
            self.assertEqual(namespaces_of(p.pid), [])
            with open(os.path.join(d, "r.json")) as f:
                self.assertEqual(json.load(f)["namespaces_left"], [])
        finally:
            shutil.rmtree(d, ignore_errors=True)


if __name__ == "__main__":
    unittest.main()
