"""Bandwidth of every topic of a running graph, counted the way `rostopic bw` does (a subscriber of
raw bytes), for all topics at once:

    python -m rgbd_people_tracking_tooling.architecture.topic_bandwidth --out traffic.json [--exclude /clock]

Subscribes to each topic as soon as it is published (checking every second) and, on SIGINT or
SIGTERM, writes per topic: messages, bytes, first and last arrival (wall s). Subscribing forces a
nodelet to serialize what it otherwise passes by pointer, so measure in a run of its own.
TopicTraffic and TrafficCounter are the ROS-free bookkeeping.
"""
import argparse
import json
import signal
import sys
import threading
import time
from dataclasses import asdict, dataclass


@dataclass
class TopicTraffic:
    topic: str
    msgtype: str = ''
    messages: int = 0
    bytes: int = 0
    first: float = 0.0
    last: float = 0.0

    @property
    def rate(self):
        """Messages per second between the first and the last arrival."""
        span = self.last - self.first
        return (self.messages - 1) / span if self.messages > 1 and span > 0 else 0.0

    @property
    def mean_size(self):
        return self.bytes / self.messages if self.messages else 0.0

    @property
    def bandwidth(self):
        """Bytes per second at the measured rate."""
        return self.mean_size * self.rate


class TrafficCounter:
    def __init__(self):
        self.topics = {}
        self._lock = threading.Lock()

    def add(self, topic, size, arrival, msgtype=''):
        with self._lock:
            traffic = self.topics.setdefault(topic, TopicTraffic(topic, msgtype, first=arrival))
            traffic.messages += 1
            traffic.bytes += size
            traffic.last = arrival

    def to_json(self):
        with self._lock:
            return json.dumps([asdict(t) for t in sorted(self.topics.values(), key=lambda t: t.topic)], indent=1)

    @staticmethod
    def from_json(text):
        return {item['topic']: TopicTraffic(**item) for item in json.loads(text)}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--out', required=True, help='JSON file written on SIGINT / SIGTERM')
    parser.add_argument('--exclude', nargs='*', default=['/clock'], help='topics not to subscribe to')
    args = parser.parse_args(argv)

    import rospy  # only here: the module's bookkeeping imports without ROS
    rospy.init_node('topic_bandwidth', anonymous=True, disable_signals=True)
    counter, subscribers = TrafficCounter(), {}
    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.set())

    def callback(message, topic_and_type):
        counter.add(topic_and_type[0], len(message._buff), time.time(), topic_and_type[1])

    while not stop.is_set():
        for topic, msgtype in rospy.get_published_topics():
            if topic not in subscribers and topic not in args.exclude:
                subscribers[topic] = rospy.Subscriber(topic, rospy.AnyMsg, callback, callback_args=(topic, msgtype),
                                                      queue_size=100, tcp_nodelay=True)
        stop.wait(1.0)
    with open(args.out, 'w') as stream:
        stream.write(counter.to_json())
    rospy.signal_shutdown('done')
    return 0


if __name__ == '__main__':
    sys.exit(main())
