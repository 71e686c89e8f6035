"""Replay: record a short mission, play its sensor and actuator topics into a fresh
estimator (launch/replay.launch) and check that, with nothing changed, the replayed
estimate equals the recorded one at every tick."""
import os
import shutil
import subprocess
import sys
import tempfile
import time
import unittest

import rosbag

import adcs_names as names
# catkin runs nosetests from elsewhere: the shared helper sits next to this file.
from adcs_analysis.launching import ROOT, free_port, record_mission, ros_env

DURATION_S = 200.0


class Replay(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="adcs_replay_")
        log = os.path.join(cls.dir, "log")
        cls.bag, cls.record = record_mission(cls.dir, "duration:=%g" % DURATION_S, "monitor:=false",
                                             "record_profile:=full",
                                             timeout_s=600)
        # Replay through adcs_launch (as the README shows) on a fresh master at a known port;
        # this test process listens to replay/attitude there.
        port = free_port()
        os.environ.update(ros_env(port, log))
        replay = subprocess.Popen(
            ["/usr/bin/python3", os.path.join(ROOT, "scripts", "adcs_launch"), "--port", str(port),
             "replay.launch", "bag:=" + cls.bag, "rate:=10"],
            env=ros_env(port, log), stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT)
        import rospy
        from cubesat_adcs.msg import AttitudeEstimate

        cls.replayed = {}
        deadline = time.time() + 60
        while time.time() < deadline:
            try:
                rospy.get_master().getSystemState()
                break
            except Exception:  # master not up yet
                time.sleep(0.2)
        rospy.init_node("replay_check", anonymous=True)
        rospy.Subscriber("/replay/attitude", AttitudeEstimate,
                         lambda m: cls.replayed.__setitem__(m.header.stamp.to_nsec(), m), queue_size=10000)
        cls.replay_output = replay.communicate(timeout=600)[0]
        cls.replay_code = replay.returncode
        time.sleep(1.0)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.dir, ignore_errors=True)

    def test_recording_worked(self):
        self.assertEqual(self.record.returncode, 0, self.record.stdout.decode()[-3000:])

    def test_replay_ends_without_error_lines(self):
        text = self.replay_output.decode(errors="replace")
        self.assertEqual(self.replay_code, 0, text[-3000:])
        errors = [l for l in text.splitlines() if "[ERROR]" in l or "REQUIRED process" in l
                  or "has died" in l]
        self.assertEqual(errors, [], text[-3000:])
        self.assertEqual(text.splitlines()[-1],
                         "adcs_launch: replay complete: the player has played the bag")

    def test_replayed_estimate_equals_the_recorded_one(self):
        self.assertEqual(self.replay_code, 0, self.replay_output.decode()[-3000:])
        with rosbag.Bag(self.bag) as bag:
            recorded = {m.header.stamp.to_nsec(): m for _, m, _ in bag.read_messages(
                topics=[names.absolute(names.topic.ATTITUDE)])}
        self.assertGreater(len(recorded), DURATION_S / 0.1)
        # Every tick replayed (the subscriber may join a few ticks late, never drop one after).
        common = sorted(set(recorded) & set(self.replayed))
        self.assertGreater(len(common), 0.95 * len(recorded))
        first = min(recorded)
        for stamp in common:
            a, b = recorded[stamp], self.replayed[stamp]
            tick = (stamp - first) // 100000000
            self.assertEqual(a.attitude_valid, b.attitude_valid)
            self.assertEqual(a.source, b.source)
            self.assertEqual(list(a.A_BN), list(b.A_BN), "tick %d" % tick)
            self.assertEqual((a.omega_BN_B.x, a.omega_BN_B.y, a.omega_BN_B.z),
                             (b.omega_BN_B.x, b.omega_BN_B.y, b.omega_BN_B.z), "tick %d of %d, first replayed %d" % (tick, len(recorded), (min(self.replayed) - first) // 100000000))
            self.assertEqual((a.disturbance_B.x, a.disturbance_B.y, a.disturbance_B.z),
                             (b.disturbance_B.x, b.disturbance_B.y, b.disturbance_B.z))


if __name__ == "__main__":
    unittest.main()
