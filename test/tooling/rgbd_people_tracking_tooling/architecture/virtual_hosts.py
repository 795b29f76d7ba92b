"""Several hosts on one machine: Linux network namespaces joined by veth pairs to a bridge in a
hub namespace (platform.md, "Several hosts on one machine").

    with VirtualHosts(['sensor1', 'sensor2'], log_dir) as hosts:
        hosts.start('hub', 'roscore', ['roscore', '-p', '11311'], env=...)
        hosts.address('sensor1')  # '10.213.0.11'

The hub ('hub') is a host too (10.213.0.1). Namespaces are named rgbdpt<pid>-<host>, so they are
recognisably this process's; close() (also on exit and SIGTERM) kills every process inside them and
deletes them. Only namespaces this class created are ever touched, plus leftovers of the same naming
whose creating process no longer exists.
"""
import os
import re
import signal
import subprocess
import sys
import time

from .processes import ProcessGroup

HUB = 'hub'
_PREFIX = 'rgbdpt'
_NAME = re.compile(rf'^{_PREFIX}(\d+)-')


def _ip(*args, check=True):
    return subprocess.run(['ip', *args], capture_output=True, text=True, check=check, timeout=20)


def network_namespaces_available():
    """(True, '') when this process may create network namespaces, else (False, why)."""
    probe = f'{_PREFIX}{os.getpid()}-probe'
    try:
        created = _ip('netns', 'add', probe, check=False)
    except FileNotFoundError:
        return False, '`ip` (iproute2) is not installed'
    if created.returncode != 0:
        return False, f'`ip netns add` is not permitted here: {created.stderr.strip()}'
    try:
        bridge = _ip('-n', probe, 'link', 'add', 'probebr', 'type', 'bridge', check=False)
        if bridge.returncode != 0:
            return False, f'cannot create a bridge in a network namespace: {bridge.stderr.strip()}'
        return True, ''
    finally:
        _ip('netns', 'delete', probe, check=False)


def remove_orphaned_namespaces():
    """Delete namespaces of this naming whose creating process is gone (a run that was SIGKILLed)."""
    listing = _ip('netns', 'list', check=False).stdout.split('\n')
    for line in listing:
        name = line.split(' ')[0]
        match = _NAME.match(name)
        if match and not os.path.exists(f'/proc/{match.group(1)}'):
            _kill_namespace_processes(name)
            _ip('netns', 'delete', name, check=False)


def _kill_namespace_processes(namespace):
    for sig in (signal.SIGINT, signal.SIGKILL):
        pids = _ip('netns', 'pids', namespace, check=False).stdout.split()
        if not pids:
            return
        for pid in pids:
            try:
                os.kill(int(pid), sig)
            except (ProcessLookupError, ValueError):
                pass
        deadline = time.monotonic() + (3.0 if sig == signal.SIGINT else 1.0)
        while time.monotonic() < deadline and _ip('netns', 'pids', namespace, check=False).stdout.split():
            time.sleep(0.1)


class VirtualHosts:
    def __init__(self, hosts, log_dir, subnet='10.213.0'):
        if HUB in hosts:
            raise ValueError(f'host name {HUB!r} is reserved for the hub')
        self.hosts = list(hosts)
        self.subnet = subnet
        self.processes = ProcessGroup(log_dir)
        self._namespaces = []
        self._closed = False
        remove_orphaned_namespaces()
        try:
            self._create()
        except Exception:
            self.close()
            raise

    def namespace(self, host):
        return f'{_PREFIX}{os.getpid()}-{host}'

    def address(self, host):
        return f'{self.subnet}.1' if host == HUB else f'{self.subnet}.{11 + self.hosts.index(host)}'

    def _add_namespace(self, host):
        name = self.namespace(host)
        _ip('netns', 'add', name)
        self._namespaces.append(name)
        _ip('-n', name, 'link', 'set', 'lo', 'up')
        return name

    def _create(self):
        hub = self._add_namespace(HUB)
        _ip('-n', hub, 'link', 'add', 'br0', 'type', 'bridge')
        _ip('-n', hub, 'addr', 'add', f'{self.address(HUB)}/24', 'dev', 'br0')
        _ip('-n', hub, 'link', 'set', 'br0', 'up')
        for index, host in enumerate(self.hosts):
            name = self._add_namespace(host)
            # Both ends are created inside namespaces: nothing is added to this machine's own network.
            port, nic = f'port{index}', 'eth0'
            _ip('-n', hub, 'link', 'add', port, 'type', 'veth', 'peer', 'name', nic, 'netns', name)
            _ip('-n', hub, 'link', 'set', port, 'master', 'br0')
            _ip('-n', hub, 'link', 'set', port, 'up')
            _ip('-n', name, 'addr', 'add', f'{self.address(host)}/24', 'dev', nic)
            _ip('-n', name, 'link', 'set', nic, 'up')

    def prefix(self, host):
        return ['ip', 'netns', 'exec', self.namespace(host)]

    def start(self, host, name, argv, env=None):
        """Start `argv` on `host` (its output in LOG_DIR/NAME.log)."""
        return self.processes.start(name, argv, env, prefix=self.prefix(host))

    def run(self, host, name, argv, env=None, timeout=60.0):
        return self.processes.run(name, argv, env, prefix=self.prefix(host), timeout=timeout)

    def reachable(self, source, target):
        """Whether `target` answers TCP from `source` (a refused connection is an answer; no ping here)."""
        probe = ('import socket, sys\n'
                 'try:\n    socket.create_connection((sys.argv[1], 9), timeout=2).close()\n'
                 'except ConnectionRefusedError:\n    pass\n')
        return subprocess.run(self.prefix(source) + [sys.executable, '-c', probe, self.address(target)],
                              capture_output=True, timeout=10).returncode == 0

    def close(self):
        if self._closed:
            return
        self._closed = True
        self.processes.close()
        for name in reversed(self._namespaces):
            _kill_namespace_processes(name)
            _ip('netns', 'delete', name, check=False)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
