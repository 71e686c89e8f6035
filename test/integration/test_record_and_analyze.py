"""Record a short mission through the ROS graph (its own master on a free loopback port),
then run scripts/analyze on the bag and check its numbers against the run's own truth:
one truth state per tick with nothing dropped, propellant in the metrics equal to the final
propellant of the state topic, every figure written and not empty."""
import json
import os
import shutil
import socket
import subprocess
import tempfile
import unittest

import rosbag

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
DURATION_S = 300.0
DT_S = 0.1


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


class RecordAndAnalyze(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="adcs_record_")
        cls.bag = os.path.join(cls.dir, "mission.bag")
        port = free_port()
        env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % port, ROS_IP="127.0.0.1",
                   ROS_HOSTNAME="127.0.0.1", ROS_LOG_DIR=os.path.join(cls.dir, "log"))
        cls.launch = subprocess.run(
            ["roslaunch", "-p", str(port), "--no-summary",
             os.path.join(ROOT, "launch", "mission.launch"), "duration:=%g" % DURATION_S,
             "actuators:=jets", "record:=true", "bag:=" + cls.bag],
            env=env, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
            timeout=600)
        cls.analysis = subprocess.run(
            ["/usr/bin/python3", os.path.join(ROOT, "scripts", "analyze"), cls.bag, "--out",
             os.path.join(cls.dir, "analysis")],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=300)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def test_launch_ends_cleanly(self):
        self.assertEqual(self.launch.returncode, 0, self.launch.stdout.decode()[-3000:])

    def test_nothing_dropped(self):
        ticks = int(round(DURATION_S / DT_S))
        with rosbag.Bag(self.bag) as bag:
            states = [m.tick for _, m, _ in bag.read_messages(topics=["/sim/state"])]
            commands = bag.get_message_count("/actuators/command")
        # Ticks 0..N: the N applied states plus the final one.
        self.assertEqual(states, list(range(ticks + 1)))
        self.assertGreaterEqual(commands, ticks)

    def test_metrics_agree_with_the_truth(self):
        self.assertEqual(self.analysis.returncode, 0, self.analysis.stdout.decode()[-3000:])
        with rosbag.Bag(self.bag) as bag:
            last = None
            for _, m, _ in bag.read_messages(topics=["/sim/state"]):
                last = m
        with open(os.path.join(self.dir, "analysis", "metrics.json")) as f:
            metrics = json.load(f)["bags"][0]
        self.assertAlmostEqual(metrics["propellant_total_g"], last.propellant_used * 1e3, places=9)
        self.assertEqual(metrics["ticks"]["ticks_missing"], 0)
        self.assertGreater(last.propellant_used, 0.0)  # detumbling fires the jets

    def test_figures_exist_and_are_not_empty(self):
        out = os.path.join(self.dir, "analysis")
        pngs = [f for f in os.listdir(out) if f.endswith(".png")]
        self.assertGreaterEqual(len(pngs), 5, pngs)
        for f in pngs:
            self.assertGreater(os.path.getsize(os.path.join(out, f)), 5000, f)
        self.assertTrue(os.path.getsize(os.path.join(out, "summary.md")) > 0)


if __name__ == "__main__":
    unittest.main()
