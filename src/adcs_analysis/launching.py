"""Running missions from Python: a free loopback port for a private ROS master, the
environment of a graph on it, and a recorded mission through adcs_launch (used by the tests
that launch whole missions themselves, and by scripts/adcs_launch)."""
import os
import socket
import subprocess

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", ".."))


def free_port():
    """A TCP port on 127.0.0.1 that nothing listens on (the OS picks it)."""
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def ros_env(port, log_dir):
    """The environment of a graph on its own master at 127.0.0.1:port (ROS_HOSTNAME unset:
    it would take precedence over ROS_IP)."""
    env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:%d" % port, ROS_IP="127.0.0.1",
               ROS_LOG_DIR=log_dir)
    env.pop("ROS_HOSTNAME", None)
    return env


def record_mission(directory, *args, timeout_s=2400, port=0):
    """mission.launch with recording (extra launch args `args`) through adcs_launch on a fresh
    private master (on `port`, 0: a free one); returns the bag path and the finished process
    (its returncode is the mission's status)."""
    bag = os.path.join(directory, "mission.bag")
    launch = subprocess.run(
        ["/usr/bin/python3", os.path.join(ROOT, "scripts", "adcs_launch"), "--port", str(port),
         "mission.launch", "record:=true", "bag:=" + bag] + list(args),
        env=dict(ros_env(0, os.path.join(directory, "log")), ROS_MASTER_URI=""),
        stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
        timeout=timeout_s)
    return bag, launch
