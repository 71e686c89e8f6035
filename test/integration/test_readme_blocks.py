#!/usr/bin/env python3
"""README.md runs as printed (nosetest): every ```sh block of README.md in a fresh bash.

Each block runs as a script of `bash -eo pipefail` (any failing command fails it) from the
repository root, in an environment like a fresh login shell's: no ROS or catkin variables,
HOME, ROS_LOG_DIR and every path under /tmp/ of the README moved into a temporary
directory, and ROS_MASTER_URI exported to a private master's address on a free loopback port
(never 11311: a block that names port 11311 must be marked left out). A block must leave
the repository's `git status` as it found it.

An HTML comment on the line before a block marks it:
  <!-- readme-test: skip, long: REASON -->       left out (only long ones: 90-day runs,
                                                  big campaigns, make run / make test, several
                                                  hosts); the test prints which and why
  <!-- readme-test: background NAME -->          started in its own shell; must exit 0
  <!-- readme-test: alongside NAME, once PATH exists -->
                                                  a second shell while the background block
                                                  NAME runs, once PATH exists (a run
                                                  directory's ros_master_uri, say)
A ```yaml block whose first line is `# PATH` is written to PATH before the blocks run
(the README's own "write it into a YAML file").
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import unittest

from adcs_analysis.launching import ROOT, free_port

README = os.path.join(ROOT, "README.md")
MARKER = re.compile(r"^<!--\s*readme-test:\s*(.*?)\s*-->$")
SKIP = re.compile(r"^skip, long: (.+)$")
BACKGROUND = re.compile(r"^background (\w+)$")
ALONGSIDE = re.compile(r"^alongside (\w+), once (\S+) exists$")
TMP_PATH = re.compile(r"(?<![\w./-])/tmp/")
BLOCK_TIMEOUT_S = 600.0  # one block, or a background block with its second shells


class Block:
    def __init__(self, line, lang, code, marker):
        self.line, self.lang, self.code, self.marker = line, lang, code, marker

    def __str__(self):
        return "README.md:%d" % self.line


def readme_blocks(path=README):
    """Every fenced block of the README with its language and the marker line before it."""
    blocks, lines = [], open(path).read().splitlines()
    i = 0
    while i < len(lines):
        fence = re.match(r"^```(\w*)\s*$", lines[i])
        if not fence:
            i += 1
            continue
        start, i = i, i + 1
        while i < len(lines) and not lines[i].startswith("```"):
            i += 1
        before = lines[start - 1].strip() if start > 0 else ""
        marker = MARKER.match(before)
        blocks.append(Block(start + 1, fence.group(1), "\n".join(lines[start + 1:i]) + "\n",
                            marker.group(1) if marker else None))
        i += 1
    return blocks


class Plan:
    """The README's sh blocks sorted into: left out, run alone, and background groups."""

    def __init__(self, blocks):
        self.skipped, self.alone, self.groups, self.yaml_files = [], [], {}, []
        self.errors = []
        for b in blocks:
            if b.lang == "yaml" and b.code.startswith("# /"):
                self.yaml_files.append((b.code.splitlines()[0][2:].strip(), b.code))
            if b.lang != "sh":
                continue
            self._sort(b)
        for name, group in self.groups.items():
            if group["background"] is None:
                self.errors.append("alongside %s: no block is marked 'background %s'"
                                   % (name, name))

    def _sort(self, b):
        m = b.marker
        if m is None:
            self.alone.append(b)
        elif SKIP.match(m):
            self.skipped.append((b, SKIP.match(m).group(1)))
        elif BACKGROUND.match(m):
            self._group(BACKGROUND.match(m).group(1))["background"] = b
        elif ALONGSIDE.match(m):
            name, path = ALONGSIDE.match(m).groups()
            self._group(name)["alongside"].append((b, path))
        else:
            self.errors.append("%s: unknown marker 'readme-test: %s'" % (b, m))
        if m is None or not SKIP.match(m):
            if re.search(r"\b11311\b", b.code):
                self.errors.append("%s: uses port 11311 (mark it left out, or use another)" % b)

    def _group(self, name):
        return self.groups.setdefault(name, {"background": None, "alongside": []})


def fresh_env(tmp, port):
    """A fresh login shell's environment: no ROS, catkin or Python path variables."""
    workspace = os.path.join(ROOT, "catkin_ws")
    path = [p for p in os.environ.get("PATH", "/usr/bin:/bin").split(":")
            if p and not p.startswith(workspace) and not p.startswith("/opt/ros")]
    env = {k: os.environ[k] for k in ("LANG", "LC_ALL", "TERM", "USER", "LOGNAME", "TZ")
           if k in os.environ}
    env.update(PATH=":".join(path), HOME=os.path.join(tmp, "home"), SHELL="/bin/bash",
               ROS_LOG_DIR=os.path.join(tmp, "ros_log"),
               ROS_MASTER_URI="http://127.0.0.1:%d" % port)
    os.makedirs(env["HOME"], exist_ok=True)
    return env


def in_tmp(text, tmp):
    return TMP_PATH.sub(tmp + "/", text)


def start(block, tmp, port):
    script = os.path.join(tmp, "block_%d.sh" % block.line)
    with open(script, "w") as f:
        f.write(in_tmp(block.code, tmp))
    return subprocess.Popen(["bash", "-eo", "pipefail", script], cwd=ROOT,
                            env=fresh_env(tmp, port), stdin=subprocess.DEVNULL,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            start_new_session=True)


def finish(process, timeout_s):
    """(exit status, output); a block still running after timeout_s is killed."""
    try:
        out, _ = process.communicate(timeout=timeout_s)
    except subprocess.TimeoutExpired:
        os.killpg(process.pid, 9)
        out, _ = process.communicate()
        out += b"\n[killed after %.0f s]" % timeout_s
    return process.returncode, out.decode(errors="replace")


def say(line):
    """To the console and to the test's captured output (the xunit file)."""
    sys.stderr.write(line + "\n")
    print(line)


def git_status():
    return subprocess.run(["git", "status", "--porcelain", "--untracked-files=all"], cwd=ROOT,
                          stdout=subprocess.PIPE, check=True).stdout.decode()


class ReadmeBlocks(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.plan = Plan(readme_blocks())
        cls.tmp = tempfile.mkdtemp(prefix="adcs_readme_")
        cls.port = free_port()
        for path, code in cls.plan.yaml_files:
            path = in_tmp(path, cls.tmp)
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, "w") as f:
                f.write(code)
        cls.status_before = git_status()

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def run_alone(self, block):
        t0 = time.monotonic()
        code, out = finish(start(block, self.tmp, self.port), BLOCK_TIMEOUT_S)
        say("readme: %s ran in %.1f s" % (block, time.monotonic() - t0))
        self.assertEqual(code, 0, "%s exited %s:\n%s" % (block, code, out[-4000:]))
        self.assertEqual(git_status(), self.status_before,
                         "%s changed the repository's files" % block)

    def run_group(self, name, group):
        t0 = time.monotonic()
        background = start(group["background"], self.tmp, self.port)
        try:
            for block, path in group["alongside"]:
                path = in_tmp(path, self.tmp)
                while not os.path.exists(path):
                    self.assertIsNone(background.poll(), "%s ended before %s existed, so %s could "
                                      "not run beside it" % (group["background"], path, block))
                    self.assertLess(time.monotonic() - t0, BLOCK_TIMEOUT_S, "no %s" % path)
                    time.sleep(0.2)
                code, out = finish(start(block, self.tmp, self.port), BLOCK_TIMEOUT_S)
                self.assertEqual(code, 0, "%s (beside %s) exited %s:\n%s"
                                 % (block, group["background"], code, out[-4000:]))
        finally:
            code, out = finish(background, BLOCK_TIMEOUT_S)
        say("readme: %s with %d second shell(s) ran in %.1f s"
            % (group["background"], len(group["alongside"]), time.monotonic() - t0))
        self.assertEqual(code, 0, "%s exited %s:\n%s" % (group["background"], code, out[-4000:]))

    def test_markers_are_valid(self):
        self.assertEqual(self.plan.errors, [])

    def test_blocks_run_as_printed(self):
        for b, reason in self.plan.skipped:
            say("readme: %s left out (long: %s)" % (b, reason))
        failures = []
        for name, group in sorted(self.plan.groups.items()):
            if group["background"] is not None:
                failures += self.collect(self.run_group, name, group)
        for block in self.plan.alone:
            failures += self.collect(self.run_alone, block)
        self.assertEqual(failures, [], "\n\n".join(failures))

    @staticmethod
    def collect(check, *args):
        """Runs one check; its failure message, so that every block is tried."""
        try:
            check(*args)
            return []
        except AssertionError as e:
            return [str(e)]


if __name__ == "__main__":
    unittest.main()
