"""The progress line on stderr: runs stored / total, failures, runs that did not run (engine
failures), throughput, ETA.

On a terminal the line is rewritten in place; otherwise (logs, CI) a line is printed every
few seconds and at the end.
"""

import sys
import time


def _hms(seconds):
    seconds = int(round(seconds))
    return '%d:%02d:%02d' % (seconds // 3600, seconds // 60 % 60, seconds % 60)


class Progress(object):
    def __init__(self, total, already_done=0, already_failed=0, stream=None, every_s=5.0,
                 quiet=False):
        self.total, self.done, self.failed = total, already_done, already_failed
        self.not_run = 0
        self.start_done = already_done
        self.stream = stream or sys.stderr
        self.tty = hasattr(self.stream, 'isatty') and self.stream.isatty()
        self.every_s, self.quiet = every_s, quiet
        self.t0 = time.monotonic()
        self._last = 0.0

    def line(self):
        elapsed = time.monotonic() - self.t0
        new = self.done - self.start_done
        text = 'adcs_campaign: %d/%d runs stored, %d failed' % (self.done, self.total, self.failed)
        if self.not_run:
            text += ', %d did not run (engine failure)' % self.not_run
        if new > 0 and elapsed > 0:
            rate = new / elapsed
            text += ', %.1f runs/min, elapsed %s, ETA %s' % (
                60.0 * rate, _hms(elapsed), _hms((self.total - self.done) / rate))
        return text

    def update(self, failed=False, not_run=False, force=False):
        self.done += 1
        self.failed += int(bool(failed))
        self.not_run += int(bool(not_run))
        self.show(force or self.done == self.total)

    def show(self, force=False):
        if self.quiet:
            return
        now = time.monotonic()
        if self.tty:
            self.stream.write('\r' + self.line() + '\033[K')
            if force and self.done == self.total:
                self.stream.write('\n')
        elif force or now - self._last >= self.every_s:
            self.stream.write(self.line() + '\n')
            self._last = now
        self.stream.flush()

    def finish(self):
        if not self.quiet and self.tty and self.done != self.total:
            self.stream.write('\n')
            self.stream.flush()
