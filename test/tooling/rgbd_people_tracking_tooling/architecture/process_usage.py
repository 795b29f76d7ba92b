"""CPU time and resident memory of a running process, sampled from /proc (Linux).

    sampler = ProcessSampler(pid, interval=1.0)
    sampler.start(); ...; sampler.stop()
    sampler.cpu_percent()          # of one core, over the sampled span
    sampler.rss_mb_per_minute()    # least-squares slope of the resident set size
"""
import os
import threading
import time

import numpy as np

_TICKS = os.sysconf('SC_CLK_TCK')
_PAGE = os.sysconf('SC_PAGE_SIZE')


def _stat_fields(pid):
    with open(f'/proc/{pid}/stat') as stream:
        # The command name (field 2) may hold spaces: the fields go on after its closing parenthesis.
        return stream.read().rsplit(')', 1)[1].split()


def cpu_seconds(pid):
    """User + system CPU time of `pid` so far (its threads included)."""
    fields = _stat_fields(pid)
    return (int(fields[11]) + int(fields[12])) / _TICKS


def is_zombie(pid):
    """True when `pid` has ended but is not reaped yet: /proc still lists it, with no memory."""
    return _stat_fields(pid)[0] == 'Z'


def rss_mb(pid):
    with open(f'/proc/{pid}/statm') as stream:
        return int(stream.read().split()[1]) * _PAGE / 1e6


class ProcessSampler:
    """Samples (wall time, CPU seconds, RSS MB) of one process every `interval` seconds in a thread."""

    def __init__(self, pid, interval=1.0):
        self.pid, self.interval = pid, interval
        self.samples = []
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def _sample(self):
        try:
            if is_zombie(self.pid):  # ended: its RSS reads 0, which is no sample of it
                self._stop.set()
                return
            self.samples.append((time.monotonic(), cpu_seconds(self.pid), rss_mb(self.pid)))
        except (OSError, IndexError, ValueError):  # the process ended (or was restarted under another pid)
            self._stop.set()

    def _run(self):
        while not self._stop.is_set():
            self._sample()
            self._stop.wait(self.interval)

    def start(self):
        self._thread.start()
        return self

    def stop(self):
        self._sample()
        self._stop.set()
        self._thread.join(timeout=2 * self.interval + 1.0)

    def cpu_percent(self):
        """CPU used over the sampled span, in % of one core (200 % = both cores of this machine)."""
        if len(self.samples) < 2:
            return float('nan')
        (t0, c0, _), (t1, c1, _) = self.samples[0], self.samples[-1]
        return 100.0 * (c1 - c0) / (t1 - t0) if t1 > t0 else float('nan')

    def rss_mb_per_minute(self, skip_seconds=0.0):
        """Slope of the RSS over time (MB/min), ignoring the first `skip_seconds` (warm-up)."""
        start = self.samples[0][0] + skip_seconds if self.samples else 0.0
        points = [(t, rss) for t, _, rss in self.samples if t >= start]
        if len(points) < 3:
            return float('nan')
        t, rss = np.array(points).T
        return float(np.polyfit((t - t[0]) / 60.0, rss, 1)[0])

    def rss_range(self):
        values = [rss for _, _, rss in self.samples]
        return (min(values), max(values)) if values else (float('nan'), float('nan'))
