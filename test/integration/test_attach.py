#!/usr/bin/env python3
"""Attaching (nosetest): `adcs_launch --attach` waits for the master with a timeout and says
so; RUN_DIR/ros_master_uri exists only while its master answers; `source scripts/ros_env`
keeps an exported ROS_MASTER_URI and refuses to attach to a run that has ended; rviz
without a display is refused before anything starts."""
import os
import shutil
import subprocess
import tempfile
import time
import unittest
import xmlrpc.client

from adcs_analysis.launching import ROOT, free_port, ros_env

LAUNCH = os.path.join(ROOT, "scripts", "adcs_launch")


def master_answers(uri):
    try:
        xmlrpc.client.ServerProxy(uri).getPid("/test_attach")
        return True
    except OSError:
        return False


def bash(script, env):
    """`bash -c script` from the repository root; (exit status, stdout, stderr)."""
    p = subprocess.run(["bash", "-c", script], cwd=ROOT, env=env, stdin=subprocess.DEVNULL,
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=120)
    return p.returncode, p.stdout.decode(), p.stderr.decode()


class Attach(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="adcs_attach_")
        self.port = free_port()
        self.env = ros_env(self.port, os.path.join(self.dir, "log"))

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def test_attach_without_a_master_times_out_with_the_reason(self):
        run_dir = os.path.join(self.dir, "fsw")
        t0 = time.monotonic()
        p = subprocess.run(["/usr/bin/python3", LAUNCH, "--attach", "--attach-timeout", "3",
                            "--run-dir", run_dir, "fsw.launch"], env=self.env,
                           stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, timeout=120)
        took, text = time.monotonic() - t0, p.stdout.decode()
        self.assertEqual(p.returncode, 1, text)
        self.assertIn("waiting up to 3 s for the ROS master at http://127.0.0.1:%d" % self.port,
                      text)
        self.assertIn("FAILED: no ROS master answered at http://127.0.0.1:%d within 3 s "
                      "(--attach-timeout)" % self.port, text.splitlines()[-1])
        self.assertGreaterEqual(took, 3.0)
        self.assertLess(took, 60.0)
        self.assertFalse(os.path.exists(os.path.join(run_dir, "ros_master_uri")))

    def test_uri_file_only_while_the_master_answers(self):
        # The flight software attaches first and waits; the simulator then starts the master
        # on that port. Neither URI file exists before the master answers, both are gone at
        # the end, and a late attach is refused.
        uri = "http://127.0.0.1:%d" % self.port
        sim_dir, fsw_dir = os.path.join(self.dir, "sim"), os.path.join(self.dir, "fsw")
        out = {name: open(os.path.join(self.dir, name + ".txt"), "w") for name in ("sim", "fsw")}
        fsw = self.launch(out["fsw"], "--attach", "--attach-timeout", "300", "--run-dir",
                          fsw_dir, "fsw.launch")
        deadline = time.monotonic() + 60
        while "waiting up to 300 s" not in self.read("fsw"):
            self.assertLess(time.monotonic(), deadline, self.read("fsw"))
            time.sleep(0.1)
        self.assertFalse(os.path.exists(os.path.join(fsw_dir, "ros_master_uri")))
        sim = self.launch(out["sim"], "--port", str(self.port), "--run-dir", sim_dir,
                          "sim.launch", "duration:=200")
        # The simulator's file names its own master: it must answer whenever the file is
        # there. The flight software's names a master it does not own: it must answer when
        # the file appears.
        seen = set()
        while sim.poll() is None or fsw.poll() is None:
            for d in (sim_dir, fsw_dir):
                there = os.path.exists(os.path.join(d, "ros_master_uri"))
                if there and (d == sim_dir or d not in seen):
                    self.assertTrue(master_answers(uri), "%s/ros_master_uri without a master" % d)
                    seen.add(d)
            time.sleep(0.05)
        for f in out.values():
            f.close()
        self.assertEqual((sim.returncode, fsw.returncode), (0, 0),
                         self.read("sim")[-2000:] + self.read("fsw")[-2000:])
        self.assertEqual(seen, {sim_dir, fsw_dir})
        for d in (sim_dir, fsw_dir):
            self.assertFalse(os.path.exists(os.path.join(d, "ros_master_uri")), d)
        code, _, err = bash("source scripts/ros_env --attach %s" % sim_dir, self.env)
        self.assertEqual(code, 1)
        self.assertIn("ros_env: --attach needs the run directory of a running mission", err)

    def launch(self, out, *argv):
        return subprocess.Popen(["/usr/bin/python3", LAUNCH] + list(argv), env=self.env,
                                stdin=subprocess.DEVNULL, stdout=out, stderr=subprocess.STDOUT)

    def read(self, name):
        with open(os.path.join(self.dir, name + ".txt")) as f:
            return f.read()

    def test_ros_env_refuses_a_uri_file_without_a_master(self):
        with open(os.path.join(self.dir, "ros_master_uri"), "w") as f:
            f.write("http://127.0.0.1:%d\n" % self.port)
        env = dict(self.env)
        env.pop("ROS_MASTER_URI")
        code, out, err = bash('source scripts/ros_env --attach %s; '
                              'echo "rc=$? uri=${ROS_MASTER_URI-unset}"' % self.dir, env)
        self.assertIn("ros_env: --attach: no ROS master answers at http://127.0.0.1:%d" % self.port,
                      err)
        self.assertEqual(out.strip(), "rc=1 uri=unset")

    def test_ros_env_keeps_an_exported_master_uri_unless_private(self):
        env = dict(self.env, ROS_MASTER_URI="http://10.1.2.3:4567")
        code, out, err = bash('source scripts/ros_env; echo "$ROS_MASTER_URI $ADCS_PORT"', env)
        self.assertEqual((code, out.strip()), (0, "http://10.1.2.3:4567 4567"), err)
        self.assertIn("ros_env: keeping ROS_MASTER_URI=http://10.1.2.3:4567 from your environment",
                      err)
        for option, env in (("--private", env), ("", dict(env, ROS_MASTER_URI=""))):
            code, out, err = bash('source scripts/ros_env %s; echo "$ROS_MASTER_URI $ADCS_PORT"'
                                  % option, env)
            uri, port = out.split()
            self.assertEqual((code, uri), (0, "http://127.0.0.1:" + port), option + err)
            self.assertNotEqual(port, "11311")
            self.assertNotIn("keeping", err)

    def test_rviz_without_a_display_is_refused_before_anything_starts(self):
        env = dict(self.env, RVIZ="1", RUNS_DIR=os.path.join(self.dir, "runs"))
        env.pop("DISPLAY", None)
        code, out, err = bash("scripts/run_default", env)
        self.assertEqual(code, 2, out + err)
        self.assertIn("run: RVIZ=1 needs a display: DISPLAY is not set", err)
        self.assertFalse(os.path.exists(env["RUNS_DIR"]))
        code, out, err = bash("/usr/bin/python3 scripts/adcs_launch mission.launch rviz:=true", env)
        self.assertEqual(code, 2, out + err)
        self.assertIn("adcs_launch: rviz:=true needs a display: DISPLAY is not set", err)


if __name__ == "__main__":
    unittest.main()
