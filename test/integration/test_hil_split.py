#!/usr/bin/env python3
"""The hardware-in-the-loop recipe of the README, on loopback (nosetest): the simulator side
(`adcs_launch --run-dir DIR sim.launch`, which starts the master and loads the configuration)
and the flight software (`adcs_launch --attach fsw.launch`, attached through
`DIR/ros_master_uri` as `source scripts/ros_env --attach DIR` does) as two launches against
one master. The mission must complete, the simulator side must print its progress and
summary, the flight software must end when the simulator ends, and both must exit 0."""
import os
import shutil
import subprocess
import tempfile
import time
import unittest

from adcs_analysis.launching import ROOT, ros_env

DURATION_S = 200


class HilSplit(unittest.TestCase):
    def test_sim_and_fsw_launches_against_one_master(self):
        d = tempfile.mkdtemp(prefix="adcs_hil_")
        try:
            env = ros_env(0, os.path.join(d, "log"))
            env.pop("ROS_MASTER_URI", None)
            launch = os.path.join(ROOT, "scripts", "adcs_launch")
            sim = subprocess.Popen(["/usr/bin/python3", launch, "--run-dir", d, "sim.launch",
                                    "duration:=%d" % DURATION_S], env=env,
                                   stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                   stdin=subprocess.DEVNULL)
            uri_file = os.path.join(d, "ros_master_uri")
            deadline = time.monotonic() + 120.0
            while not os.path.exists(uri_file):
                self.assertLess(time.monotonic(), deadline, "the simulator side wrote no URI")
                self.assertIsNone(sim.poll(), "the simulator side ended before the flight software")
                time.sleep(0.1)
            with open(uri_file) as f:
                fsw_env = dict(env, ROS_MASTER_URI=f.read().strip())
            fsw = subprocess.run(["/usr/bin/python3", launch, "--attach", "fsw.launch",
                                  "actuators:=wheels_and_jets"], env=fsw_env,
                                 stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                 stdin=subprocess.DEVNULL, timeout=900)
            sim_out, _ = sim.communicate(timeout=300)
            sim_text, fsw_text = sim_out.decode(errors="replace"), fsw.stdout.decode(errors="replace")
            self.assertEqual(sim.returncode, 0, sim_text[-3000:])
            self.assertEqual(fsw.returncode, 0, fsw_text[-3000:])
            self.assertIn("mission complete: %d ticks" % (DURATION_S * 10), sim_text)
            self.assertIn("== simulator, seed 1 ==", sim_text)  # the summary
            self.assertIn("mission complete", fsw_text.splitlines()[-1])
        finally:
            shutil.rmtree(d, ignore_errors=True)


if __name__ == "__main__":
    unittest.main()
