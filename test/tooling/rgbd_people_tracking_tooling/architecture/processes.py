"""Child processes of a ROS graph run (roscore, roslaunch, rosbag), each in its own process group
with its output in a log file, stopped the way roslaunch expects (SIGINT, then SIGKILL), and always
stopped: the group's close() runs on exit, on SIGTERM, and from `with`.

roslaunch starts every node in a session of its own, so a node whose roslaunch was killed would
survive a process-group kill. Every process started here therefore carries a marker in its
environment (inherited by everything it starts), and close() ends whatever still carries it. The
marker names the creating process, so a new group also ends what a killed (SIGKILL) run left behind.
"""
import atexit
import os
import signal
import socket
import subprocess
import sys
import time
import uuid
from pathlib import Path

MARKER_VARIABLE = 'RGBD_PT_PROCESS_GROUP'


def free_port():
    """A TCP port nobody listens on now (for a private ROS master)."""
    with socket.socket() as probe:
        probe.bind(('127.0.0.1', 0))
        return probe.getsockname()[1]


def ros_environment(master_uri, ros_ip, ros_home, base=None):
    """The environment of a ROS process on a host with address `ros_ip` (ROS_HOSTNAME would win over
    ROS_IP and may resolve to 127.0.0.1 elsewhere, so it is removed). /usr/bin stays ahead of any other
    Python so roslaunch and rosbag find Debian's ROS modules."""
    env = dict(os.environ if base is None else base)
    env.pop('ROS_HOSTNAME', None)
    env['ROS_MASTER_URI'] = master_uri
    env['ROS_IP'] = ros_ip
    env['ROS_HOME'] = str(ros_home)
    env['ROS_LOG_DIR'] = str(Path(ros_home) / 'log')
    env['PYTHONUNBUFFERED'] = '1'
    # C++ nodes print INFO to stdout, which into a log file is block-buffered: a process that dies
    # at shutdown (a nodelet manager once exited with SIGSEGV after SIGINT) would take its INFO lines
    # with it, and tests read them from the log. Line by line, they are there as they are printed.
    env['ROSCONSOLE_STDOUT_LINE_BUFFERED'] = '1'
    path = env.get('PATH', '').split(os.pathsep)
    in_venv = sys.prefix != sys.base_prefix  # the project's venv sees Debian's ROS modules too
    front = ([os.path.join(sys.prefix, 'bin')] if in_venv else []) + ['/usr/bin']
    env['PATH'] = os.pathsep.join(front + [p for p in path if p not in front])
    return env


class ManagedProcess:
    def __init__(self, name, popen, log_path):
        self.name, self.popen, self.log_path = name, popen, Path(log_path)

    @property
    def pid(self):
        return self.popen.pid

    def running(self):
        return self.popen.poll() is None

    def log_tail(self, lines=30):
        try:
            return '\n'.join(self.log_path.read_text(errors='replace').splitlines()[-lines:])
        except OSError:
            return ''

    def signal_group(self, sig):
        try:
            os.killpg(self.popen.pid, sig)
        except (ProcessLookupError, PermissionError):
            pass

    def group_alive(self):
        try:
            os.killpg(self.popen.pid, 0)
            return True
        except (ProcessLookupError, PermissionError):
            return False

    def stop(self, timeout=10.0):
        """SIGINT to the whole group (roslaunch shuts its nodes down cleanly; `rosbag record`'s recorder
        child closes its bag after its wrapper has exited), SIGKILL to what is left after `timeout`."""
        deadline = time.monotonic() + timeout
        if self.running():
            self.signal_group(signal.SIGINT)
        while (self.running() or self.group_alive()) and time.monotonic() < deadline:
            time.sleep(0.05)
        self.signal_group(signal.SIGKILL)
        try:
            self.popen.wait(timeout=5.0)
        except subprocess.TimeoutExpired:
            pass


class ProcessGroup:
    """Processes started together and stopped together (in reverse order)."""

    def __init__(self, log_dir):
        self.log_dir = Path(log_dir)
        self.log_dir.mkdir(parents=True, exist_ok=True)
        self.marker = f'{os.getpid()}-{uuid.uuid4().hex}'
        self.processes = []
        end_orphaned_processes()
        self._closed = False
        atexit.register(self.close)
        self._previous_sigterm = None
        try:  # a SIGTERM (CI timeout) should still run the cleanup
            self._previous_sigterm = signal.signal(signal.SIGTERM, self._on_sigterm)
        except ValueError:  # not the main thread
            pass

    def _on_sigterm(self, signum, frame):
        self.close()
        raise SystemExit(128 + signum)

    def start(self, name, argv, env=None, prefix=()):
        """Start `argv` (after `prefix`, e.g. `ip netns exec NS`) with its output in LOG_DIR/NAME.log."""
        log_path = self.log_dir / f'{name}.log'
        env = dict(os.environ if env is None else env)
        env[MARKER_VARIABLE] = self.marker
        log = open(log_path, 'ab')
        try:
            popen = subprocess.Popen(list(prefix) + [str(a) for a in argv], env=env, stdout=log,
                                     stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL, start_new_session=True)
        finally:
            log.close()
        process = ManagedProcess(name, popen, log_path)
        self.processes.append(process)
        return process

    def run(self, name, argv, env=None, prefix=(), timeout=60.0):
        """Run to completion; returns the CompletedProcess (output in the log); kills it on timeout."""
        process = self.start(name, argv, env, prefix)
        try:
            process.popen.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            process.stop(timeout=2.0)
            raise RuntimeError(f'{name} did not finish within {timeout:.0f} s; log {process.log_path}:\n'
                               f'{process.log_tail()}') from None
        return process.popen.returncode

    def close(self):
        if self._closed:
            return
        self._closed = True
        for process in reversed(self.processes):
            process.stop()
        end_marked_processes(self.marker)
        atexit.unregister(self.close)
        if self._previous_sigterm is not None:
            try:
                signal.signal(signal.SIGTERM, self._previous_sigterm)
            except ValueError:
                pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def wait_until(condition, timeout, interval=0.2, what='condition'):
    """Poll `condition()` until it is truthy; returns its value or raises TimeoutError naming `what`."""
    deadline = time.monotonic() + timeout
    while True:
        value = condition()
        if value:
            return value
        if time.monotonic() > deadline:
            raise TimeoutError(f'timed out after {timeout:.0f} s waiting for {what}')
        time.sleep(interval)


def marked_processes(marker):
    """Pids of live processes whose environment holds MARKER_VARIABLE=marker."""
    needle = f'{MARKER_VARIABLE}={marker}'.encode()
    pids = []
    for entry in os.listdir('/proc'):
        if not entry.isdigit() or int(entry) == os.getpid():
            continue
        try:
            with open(f'/proc/{entry}/environ', 'rb') as stream:
                if needle in stream.read().split(b'\0'):
                    pids.append(int(entry))
        except OSError:  # gone, or not ours to read
            continue
    return pids


def end_orphaned_processes():
    """End marked processes whose creating process (the marker's pid) no longer exists."""
    prefix = f'{MARKER_VARIABLE}='.encode()
    orphaned = set()
    for entry in os.listdir('/proc'):
        if not entry.isdigit():
            continue
        try:
            with open(f'/proc/{entry}/environ', 'rb') as stream:
                variables = stream.read().split(b'\0')
        except OSError:
            continue
        for variable in variables:
            if variable.startswith(prefix):
                marker = variable[len(prefix):].decode(errors='replace')
                creator = marker.split('-', 1)[0]
                if creator.isdigit() and not os.path.exists(f'/proc/{creator}'):
                    orphaned.add(marker)
    for marker in orphaned:
        end_marked_processes(marker)


def end_marked_processes(marker, grace=3.0):
    """SIGINT, then SIGKILL after `grace` s, to every process still carrying the marker."""
    for sig, wait in ((signal.SIGINT, grace), (signal.SIGKILL, 1.0)):
        pids = marked_processes(marker)
        if not pids:
            return
        for pid in pids:
            try:
                os.kill(pid, sig)
            except (ProcessLookupError, PermissionError):
                pass
        deadline = time.monotonic() + wait
        while time.monotonic() < deadline and any(_alive(pid) for pid in pids):
            time.sleep(0.1)


def _alive(pid):
    try:
        with open(f'/proc/{pid}/stat') as stream:
            return stream.read().split(') ')[-1][:1] != 'Z'
    except OSError:
        return False
