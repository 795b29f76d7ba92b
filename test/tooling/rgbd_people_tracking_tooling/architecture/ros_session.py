"""One run of a ROS graph from Python: a private master, roslaunch files, a recorder and a bag
player, on this machine (loopback, a free port) or on virtual hosts (VirtualHosts, the master on the
hub), always torn down when the session closes.

    with RosSession(work_dir) as ros:                       # or RosSession(work_dir, hosts=VirtualHosts(...))
        ros.launch('graph', 'multi_sensor.launch', {'use_sim_time': 'true'})
        ros.wait_for_subscriptions(['/detector/output'])
        ros.record('results', ['/tracker/results'], work_dir / 'results.bag')
        ros.play(bag)
        ros.stop_recorders()
"""
import os
import re
import subprocess
import sys
import time
from pathlib import Path

from . import master_client
from .processes import ProcessGroup, free_port, ros_environment
from .virtual_hosts import HUB

PACKAGE = 'rgbd_people_tracking'
# roslaunch's "process[NAME]: SIGINT killed with return value -11" and "process has died [pid N, exit code -11".
_DIED = re.compile(r'(?:killed with return value|exit code) (-?\d+)')
_CRASH_CODES = {-11, -6, -7, -4, -8}
_SOURCE_DIR = Path(__file__).resolve().parents[2]  # test/tooling, so tools run inside namespaces import this package


class RosSession:
    def __init__(self, work_dir, hosts=None, master_host=HUB, master_port=None):
        self.work_dir = Path(work_dir)
        self.work_dir.mkdir(parents=True, exist_ok=True)
        self.hosts = hosts
        self.master_host = master_host
        self.processes = ProcessGroup(self.work_dir / 'logs')
        if hosts is None:
            self.master_uri = f'http://127.0.0.1:{master_port or free_port()}'
        else:  # a namespace of our own: no one else's ports there
            self.master_uri = f'http://{hosts.address(master_host)}:{master_port or 11311}'
        self._recorders = []
        self._closed = False
        try:
            self._start_master()
        except Exception:
            self.close()
            raise

    # --- where and how processes run ---------------------------------------------------------------

    def address(self, host=None):
        return '127.0.0.1' if self.hosts is None else self.hosts.address(host or self.master_host)

    def env(self, host=None, extra=None):
        env = ros_environment(self.master_uri, self.address(host), self.work_dir / 'ros_home')
        # After the workspace's own entries: the devel space's package (with its generated .msg) must win.
        python_path = [p for p in env.get('PYTHONPATH', '').split(os.pathsep) if p] + [str(_SOURCE_DIR)]
        env['PYTHONPATH'] = os.pathsep.join(dict.fromkeys(python_path))
        env.update(extra or {})
        return env

    def _prefix(self, host):
        return [] if self.hosts is None else self.hosts.prefix(host or self.master_host)

    def start(self, name, argv, host=None, env=None):
        return self.processes.start(name, argv, env or self.env(host), prefix=self._prefix(host))

    def run(self, name, argv, host=None, timeout=60.0, env=None):
        return self.processes.run(name, argv, env or self.env(host), prefix=self._prefix(host), timeout=timeout)

    def master_tool(self, name, args, timeout=10.0):
        """master_client (its command line) run on the master's host, whose addresses this process may
        not reach; returns (exit code, output)."""
        code = self.run(name, [sys.executable, '-m', f'{__package__}.master_client', self.master_uri] + args,
                        host=self.master_host, timeout=timeout + 10)
        output = self.processes.log_dir / f'{name}.log'
        text = output.read_text(errors='replace') if output.is_file() else ''
        output.unlink(missing_ok=True)  # a fresh log per question
        return code, text.strip()

    def _start_master(self):
        port = self.master_uri.rsplit(':', 1)[1]
        self.master = self.start('roscore', ['roscore', '-p', port], host=self.master_host)
        deadline = time.monotonic() + 30.0
        while True:
            if not self.master.running():
                raise RuntimeError(f'roscore exited; log {self.master.log_path}:\n{self.master.log_tail()}')
            up = master_client.master_up(self.master_uri) if self.hosts is None else \
                self.master_tool('master_probe', ['wait', '/rosout'], 2.0)[0] == 0
            if up:
                return
            if time.monotonic() > deadline:
                raise TimeoutError(f'roscore did not come up in 30 s; log {self.master.log_path}')
            time.sleep(0.3)

    # --- the graph -----------------------------------------------------------------------------------

    def launch(self, name, launch_file, args=None, host=None, env_extra=None):
        """roslaunch PACKAGE LAUNCH_FILE arg:=value ... on `host` (env_extra: more environment)."""
        argv = ['roslaunch', '--wait', PACKAGE, launch_file] + [f'{k}:={v}' for k, v in (args or {}).items()]
        return self.start(name, argv, host=host, env=self.env(host, env_extra))

    def wait_for_subscriptions(self, topics, timeout=90.0, watch=(), node=None):
        """Until each topic has a subscriber (with `node`, on one host: that node); `watch`
        processes must stay up."""
        deadline = time.monotonic() + timeout
        while True:
            for process in watch:
                if not process.running():
                    raise RuntimeError(f'{process.name} exited; log {process.log_path}:\n{process.log_tail()}')
            if self.hosts is None:
                missing = master_client.missing_subscriptions(self.master_uri, topics, node=node)
                if not missing:
                    return
            else:
                code, text = self.master_tool('wait_subscriptions', ['wait', *topics, '--timeout', '2'], 2.0)
                if code == 0:
                    return
                missing = [text]
            if time.monotonic() > deadline:
                raise TimeoutError(f'after {timeout:.0f} s still waiting for subscribers: {missing}')
            time.sleep(0.5)

    def node_pid(self, node):
        if self.hosts is None:
            return master_client.node_pid(self.master_uri, node)
        code, text = self.master_tool('node_pid', ['pid', node], 5.0)
        if code != 0:
            raise LookupError(text)
        return int(text.split()[-1])

    def record(self, name, topics, bag_path, host=None, timeout=30.0):
        """rosbag record of `topics` into bag_path (message times: the ROS clock, sim time with a bag).
        Returns once the recorder subscribes to every topic (on one host), so nothing played after it
        is missed: a busy machine can take seconds to start it."""
        recorder = self.start(name, ['rosbag', 'record', '--quiet', '--tcpnodelay', '-O', str(bag_path), *topics,
                                     f'__name:={name}'], host=host)
        self._recorders.append((recorder, Path(bag_path)))
        if self.hosts is None:
            self.wait_for_subscriptions(topics, timeout=timeout, watch=[recorder], node=f'/{name}')
            time.sleep(0.3)  # its connections to the publishers
        return recorder

    def stop_recorders(self):
        """Stop every recorder cleanly (SIGINT) so its bag is closed and indexed."""
        for recorder, bag_path in self._recorders:
            recorder.stop(timeout=20.0)
            if not bag_path.is_file():
                raise RuntimeError(f'{recorder.name} wrote no {bag_path}; log:\n{recorder.log_tail()}')
        self._recorders = []

    def start_player(self, bag, host=None, rate=1.0, topics=None, delay=1.0, clock_hz=1000, name='player'):
        """rosbag play with the clock (at clock_hz, so recorded times resolve milliseconds); `topics`
        limits what is played. Returns the process; see play() to wait for the end."""
        argv = ['rosbag', 'play', '--clock', f'--hz={clock_hz}', '--quiet', f'--delay={delay}', f'--rate={rate}',
                str(bag), f'__name:={name}']
        if topics:
            argv += ['--topics', *topics]
        return self.start(name, argv, host=host)

    def wait_player(self, player, timeout=600.0):
        try:
            player.popen.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            player.stop(timeout=2.0)
            raise RuntimeError(f'rosbag play did not end within {timeout:.0f} s') from None
        if player.popen.returncode != 0:
            raise RuntimeError(f'rosbag play exited with {player.popen.returncode}; log {player.log_path}:\n'
                               f'{player.log_tail()}')

    def play(self, bag, host=None, rate=1.0, topics=None, delay=1.0, clock_hz=1000, timeout=600.0, name='player'):
        """Play to the end (see start_player)."""
        self.wait_player(self.start_player(bag, host, rate, topics, delay, clock_hz, name), timeout)

    def close(self):
        if self._closed:
            return
        self._closed = True
        for recorder, _ in self._recorders:
            recorder.stop(timeout=20.0)
        self.processes.close()

    def crashed_processes(self):
        """The lines of this session's roslaunch logs that say a node died of a crash signal (SIGSEGV,
        SIGABRT, SIGBUS, SIGILL, SIGFPE), while running or when stopped: complete once the session is
        closed. A crash at shutdown does not show in what a test records, only here."""
        crashes = []
        for log in sorted((self.work_dir / 'ros_home' / 'log').glob('*/roslaunch-*.log')):
            for line in log.read_text(errors='replace').splitlines():
                m = _DIED.search(line)
                if m and int(m.group(1)) in _CRASH_CODES:
                    crashes.append(line.strip())
        return crashes

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
