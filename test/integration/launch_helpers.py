"""Shared by the nosetests that launch whole missions themselves (record_and_analyze,
replay): a private ROS master on a free loopback port, and a recorded mission run."""
import os
import socket
import subprocess

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def ros_env(port, log_dir):
    """The environment of a graph on its own master at 127.0.0.1:port."""
    return dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % port, ROS_IP="127.0.0.1",
                ROS_HOSTNAME="127.0.0.1", ROS_LOG_DIR=log_dir)


def record_mission(directory, *args, timeout_s=2400):
    """roslaunch mission.launch with recording (extra launch args `args`) on a fresh master;
    returns the bag path and the finished process."""
    bag = os.path.join(directory, "mission.bag")
    port = free_port()
    launch = subprocess.run(
        ["roslaunch", "-p", str(port), "--no-summary",
         os.path.join(ROOT, "launch", "mission.launch"), "record:=true", "bag:=" + bag] + list(args),
        env=ros_env(port, os.path.join(directory, "log")), stdin=subprocess.DEVNULL,
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, timeout=timeout_s)
    return bag, launch
