"""Questions to a ROS master over its XML-RPC API (standard library only, no rospy), also as a
command line, so that they can be asked from inside a network namespace:

    python -m rgbd_people_tracking_tooling.architecture.master_client URI wait TOPIC... [--timeout S]
    python -m rgbd_people_tracking_tooling.architecture.master_client URI pid NODE
    python -m rgbd_people_tracking_tooling.architecture.master_client URI publishers TOPIC   (their hosts)
"""
import argparse
import sys
import time
import urllib.parse
import xmlrpc.client

CALLER = '/rgbd_pt_master_client'


def _master(uri):
    return xmlrpc.client.ServerProxy(uri)


def system_state(uri):
    """(publishers, subscribers) as {topic: [node, ...]}; raises OSError when the master is not up."""
    code, message, (publishers, subscribers, _) = _master(uri).getSystemState(CALLER)
    if code != 1:
        raise RuntimeError(f'master {uri}: getSystemState failed: {message}')
    return dict(publishers), dict(subscribers)


def master_up(uri):
    try:
        system_state(uri)
        return True
    except (OSError, xmlrpc.client.Error):
        return False


def missing_subscriptions(uri, topics, node=None):
    """The topics of `topics` that nobody (or, with `node`, not that node) subscribes to yet."""
    _, subscribers = system_state(uri)
    return [topic for topic in topics if not subscribers.get(topic) or (node and node not in subscribers[topic])]


def wait_for_subscriptions(uri, topics, timeout=60.0):
    deadline = time.monotonic() + timeout
    while True:
        try:
            missing = missing_subscriptions(uri, topics)
        except (OSError, xmlrpc.client.Error) as err:
            missing = [f'(master not reachable: {err})']
        if not missing:
            return
        if time.monotonic() > deadline:
            raise TimeoutError(f'after {timeout:.0f} s nobody subscribes to {", ".join(missing)} on {uri}')
        time.sleep(0.3)


def node_pid(uri, node):
    code, message, node_uri = _master(uri).lookupNode(CALLER, node)
    if code != 1:
        raise LookupError(f'node {node} is not registered with {uri}: {message}')
    code, message, pid = xmlrpc.client.ServerProxy(node_uri).getPid(CALLER)
    if code != 1:
        raise LookupError(f'node {node} did not tell its pid: {message}')
    return int(pid)


def publisher_hosts(uri, topic):
    """The host part of the XML-RPC URI of every node publishing `topic`."""
    publishers, _ = system_state(uri)
    hosts = []
    for node in publishers.get(topic, []):
        code, message, node_uri = _master(uri).lookupNode(CALLER, node)
        if code == 1:
            hosts.append(urllib.parse.urlparse(node_uri).hostname)
    return hosts


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('uri')
    commands = parser.add_subparsers(dest='command', required=True)
    wait = commands.add_parser('wait', help='wait until every TOPIC has a subscriber')
    wait.add_argument('topics', nargs='+')
    wait.add_argument('--timeout', type=float, default=60.0)
    pid = commands.add_parser('pid', help='print the pid of NODE')
    pid.add_argument('node')
    publishers = commands.add_parser('publishers', help='print the host of each publisher of TOPIC')
    publishers.add_argument('topic')
    args = parser.parse_args(argv)
    try:
        if args.command == 'wait':
            wait_for_subscriptions(args.uri, args.topics, args.timeout)
        elif args.command == 'pid':
            print(node_pid(args.uri, args.node))
        else:
            print('\n'.join(publisher_hosts(args.uri, args.topic)))
    except (TimeoutError, LookupError, OSError, RuntimeError) as err:
        print(f'master_client: {err}', file=sys.stderr)
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
