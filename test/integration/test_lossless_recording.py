"""No data lost without a word: recorded missions under load, a full disk, stray commands.

- Under load (two CPU hogs, `stress-ng --cpu 2`, and a disk writer, `dd ... conv=fsync` in a
  loop, on this 2-core machine): three 3000 s missions in the one-process layout recorded
  with the full profile and one in the standalone layout with the default profile. Every bag
  holds every truth tick (30,001 states, 30,000 applied commands) and every per-tick message
  of its profile, the recorder's final status says CLOSED with nothing missing, and the
  analysis calls it complete. Before the recorder took part in the lockstep such a run kept
  1,590 of 30,001 states (measured with the same load).
- A full disk (a 20 MB tmpfs): the mission aborts (exit 3) naming the bag, the bag is closed
  and indexed (rosbag opens it), its last recorder status says FAILED, and the analysis exits
  4 calling it incomplete.
- Stray actuator commands from a foreign node (NaN and 1e9 among them): none is in the bag,
  and the recorder's final status counts them.
"""
import math
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import rosbag

import adcs_names as names
from adcs_analysis.launching import ROOT, free_port, record_mission, ros_env

DURATION_S = 3000
TICKS = int(DURATION_S / 0.1)  # the final tick; ticks 0..TICKS are states
CLOSED, FAILED = 2, 1  # msg/RecorderStatus.msg
# What each profile records at every tick (src/bridge/record_plan.cpp).
# The topics at the root namespace, as the bag holds them.
STATE, APPLIED, COMMAND, RECORDER_STATUS = (names.absolute(t) for t in (
    names.topic.TRUTH_STATE, names.topic.APPLIED_COMMAND, names.topic.ACTUATOR_COMMAND,
    names.topic.RECORDER_STATUS))
EVERY_TICK = {
    "full": [names.absolute(t) for t in (
        names.topic.TRUTH_STATE, names.topic.DISTURBANCES, names.topic.WHEELS, names.topic.GYRO,
        names.topic.STAR_TRACKER, names.topic.ATTITUDE, names.topic.TORQUE_COMMAND,
        names.topic.ACTUATOR_COMMAND, names.topic.CLOCK)],
    "default": [STATE],
}


class Load(object):
    """Two CPU hogs and a disk writer (64 MB written and synced, again and again, in dir)."""

    def __init__(self, directory):
        self.stop = threading.Event()
        self.hogs = subprocess.Popen(["stress-ng", "--cpu", "2", "--quiet"],
                                     stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        self.path = os.path.join(directory, "disk_writer.bin")
        self.writer = threading.Thread(target=self.write, daemon=True)
        self.writer.start()

    def write(self):
        while not self.stop.is_set():
            subprocess.run(["dd", "if=/dev/zero", "of=" + self.path, "bs=1M", "count=64",
                            "conv=fsync"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    def end(self):
        self.stop.set()
        self.hogs.terminate()
        self.hogs.wait(timeout=30)
        self.writer.join(timeout=60)
        if os.path.exists(self.path):
            os.remove(self.path)


def final_recorder_status(bag):
    last = None
    for _, m, _ in bag.read_messages(topics=[RECORDER_STATUS]):
        last = m
    return last


def analyse(bag_path, out):
    return subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts", "analyze"),
                           bag_path, "--out", out, "--jobs", "1"],
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=600)


class LosslessUnderLoad(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="adcs_lossless_")
        cls.load = Load(cls.dir)

    @classmethod
    def tearDownClass(cls):
        cls.load.end()
        shutil.rmtree(cls.dir, ignore_errors=True)

    def check_whole(self, name, profile, *args):
        run_dir = os.path.join(self.dir, name)
        os.makedirs(run_dir)
        started = time.monotonic()
        bag_path, launch = record_mission(run_dir, "monitor:=false", "duration:=%d" % DURATION_S,
                                          "record_profile:=" + profile, *args)
        out = launch.stdout.decode()
        self.assertEqual(launch.returncode, 0, out[-3000:])
        with rosbag.Bag(bag_path) as bag:  # indexed: opens without reindexing
            counts = dict((t, i.message_count)
                          for t, i in bag.get_type_and_topic_info().topics.items())
            status = final_recorder_status(bag)
        print("%s: %.0f s wall; %s" % (name, time.monotonic() - started, out.splitlines()[-1]))
        for topic in EVERY_TICK[profile]:
            self.assertEqual(counts.get(topic), TICKS + 1, "%s %s" % (name, topic))
        self.assertEqual(counts.get(APPLIED), TICKS, name)
        self.assertEqual(status.state, CLOSED, name)
        self.assertEqual(status.recorded_through, TICKS, name)
        self.assertEqual(sum(status.ticks_missing), 0, list(zip(status.topics,
                                                                status.ticks_missing)))
        self.assertEqual(status.messages_refused, 0, name)
        return bag_path

    def test_one_process_full_profile(self):
        for seed in (1, 2, 3):
            bag = self.check_whole("one_process_seed%d" % seed, "full", "one_process:=true",
                                   "seed:=%d" % seed)
        analysis = analyse(bag, os.path.join(self.dir, "analysis"))
        self.assertEqual(analysis.returncode, 0, analysis.stdout.decode()[-3000:])

    def test_standalone_default_profile(self):
        self.check_whole("standalone", "default")


class FullDisk(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="adcs_full_disk_")
        self.disk = os.path.join(self.dir, "disk")
        os.makedirs(self.disk)
        mount = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=20m", "tmpfs", self.disk],
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
        self.assertEqual(mount.returncode, 0, "this test mounts a 20 MB tmpfs and needs root: %s"
                         % mount.stdout.decode())

    def tearDown(self):
        subprocess.run(["umount", self.disk])
        shutil.rmtree(self.dir, ignore_errors=True)

    def test_a_full_disk_aborts_the_mission_with_an_indexed_bag(self):
        run_dir = os.path.join(self.disk, "run")
        os.makedirs(run_dir)
        bag_path, launch = record_mission(run_dir, "monitor:=false", "one_process:=true",
                                          "duration:=%d" % DURATION_S, "record_profile:=full")
        last = launch.stdout.decode().strip().splitlines()[-1]
        self.assertEqual(launch.returncode, 3, launch.stdout.decode()[-3000:])  # aborted
        self.assertIn("cannot write the bag %s: its file system is full" % bag_path, last)
        with rosbag.Bag(bag_path) as bag:  # closed and indexed: no reindex needed
            status = final_recorder_status(bag)
            states = bag.get_type_and_topic_info().topics[STATE].message_count
        self.assertEqual(status.state, FAILED)
        # What it says it holds is there: every tick 0..recorded_through (the states of a few
        # later ticks may have gone in before the other topics of those ticks).
        self.assertGreaterEqual(states, status.recorded_through + 1)
        self.assertLess(states, status.recorded_through + 1 + 2000)  # the record window
        self.assertGreater(status.recorded_through, 1000)
        # Everything the disk could hold is analysed, and called incomplete.
        analysis = analyse(bag_path, os.path.join(self.dir, "analysis"))
        text = analysis.stdout.decode()
        self.assertEqual(analysis.returncode, 4, text[-3000:])
        self.assertIn("INCOMPLETE BAG %s" % bag_path, text)
        self.assertIn("the recording failed: cannot write the bag", text)


STRAY = """
import sys, time
import rospy
from cubesat_adcs.msg import ActuatorCommand
rospy.init_node("stray", anonymous=True)
pub = rospy.Publisher(sys.argv[2], ActuatorCommand, queue_size=1000)
sent = 0
while not rospy.is_shutdown() and sent < int(sys.argv[1]):
    m = ActuatorCommand()
    m.header.stamp = rospy.Time.now()  # the tick the graph is on, as well as it can
    m.header.frame_id = "body"
    m.h_dot_rw = [(float("nan"), 1e9, 0.0)[sent % 3]] * 4
    m.jet_on = [True] * 4
    if pub.get_num_connections() >= 2:  # the truth and the recorder
        pub.publish(m)
        sent += 1
    time.sleep(0.002)
print(sent)
"""


class StrayCommands(unittest.TestCase):
    def test_stray_commands_are_counted_and_never_recorded(self):
        tmp = tempfile.mkdtemp(prefix="adcs_stray_")
        port = free_port()
        try:
            box = {}
            # Paced at 15x (20 s of wall time) so that the stray node has time to join.
            mission = threading.Thread(target=lambda: box.update(result=record_mission(
                tmp, "monitor:=false", "duration:=300", "realtime_factor:=15",
                "record_profile:=full", port=port)))
            mission.start()
            stray = subprocess.run(["/usr/bin/python3", "-c", STRAY, "941", COMMAND],
                                   env=ros_env(port, os.path.join(tmp, "log")),
                                   stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=300)
            mission.join()
            bag_path, launch = box["result"]
            self.assertEqual(stray.stdout.decode().split()[-1], "941", stray.stdout.decode())
            self.assertEqual(launch.returncode, 0, launch.stdout.decode()[-3000:])
            with rosbag.Bag(bag_path) as bag:
                commands = [m for _, m, _ in bag.read_messages(topics=[COMMAND])]
                status = final_recorder_status(bag)
            refused = dict(zip(status.topics, status.refused))
            print("stray commands sent 941, refused by the recorder: %s" % refused)
            # Every one the recorder received is refused; none is in the bag, which holds the
            # allocator's command of each tick, 0..3000.
            self.assertGreater(refused.get(COMMAND, 0), 800, refused)
            self.assertLessEqual(refused.get(COMMAND, 0), 941, refused)
            self.assertEqual(len(commands), 3001)
            self.assertTrue(all(math.isfinite(x) and abs(x) < 1.0
                                for m in commands for x in m.h_dot_rw))
        finally:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    unittest.main()
