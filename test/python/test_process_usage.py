"""ProcessSampler (architecture/process_usage.py), which the architecture benchmark uses for the
manager's CPU use and the soak's memory growth: checked on a child process that burns one core, then
grows its memory at a known rate."""
import subprocess
import sys
import time

from rgbd_people_tracking_tooling.architecture.process_usage import ProcessSampler

BURN_THEN_GROW = '''
import time
end = time.monotonic() + 1.5
while time.monotonic() < end:
    pass
blocks = []
for _ in range(20):
    blocks.append(bytearray(5_000_000))  # 5 MB every 0.1 s: 3000 MB/min
    time.sleep(0.1)
time.sleep(5)
'''


def test_cpu_of_a_busy_process_and_the_memory_growth_of_a_growing_one():
    child = subprocess.Popen([sys.executable, '-c', BURN_THEN_GROW])
    try:
        busy = ProcessSampler(child.pid, interval=0.1).start()
        time.sleep(1.2)
        busy.stop()
        growing = ProcessSampler(child.pid, interval=0.1).start()
        time.sleep(1.5)
        growing.stop()
    finally:
        child.kill()
        child.wait()
    # A single-threaded process uses at most one core; busy it uses far more than asleep (how much of
    # the core it gets depends on what else this machine runs).
    assert 0.0 < busy.cpu_percent() <= 110.0, busy.cpu_percent()
    assert busy.cpu_percent() > 3 * growing.cpu_percent(), (busy.cpu_percent(), growing.cpu_percent())
    low, high = growing.rss_range()
    assert high - low >= 50.0, (low, high)
    assert growing.rss_mb_per_minute() > 1000.0, growing.rss_mb_per_minute()


def test_a_process_that_ends_stops_the_sampling_without_an_error():
    child = subprocess.Popen([sys.executable, '-c', 'import time; time.sleep(0.3)'])
    sampler = ProcessSampler(child.pid, interval=0.05).start()
    child.wait()
    time.sleep(0.3)
    sampler.stop()
    assert sampler.samples, 'sampled while it ran'
    assert sampler.rss_range()[0] > 0
