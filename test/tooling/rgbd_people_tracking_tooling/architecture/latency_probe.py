"""Latency from the sensor to the tracker on the wall clock, for graphs fed by a bag:

    python -m rgbd_people_tracking_tooling.architecture.latency_probe --cameras cam1 cam2 --out arrivals.json

Records, for each message of /<cam>/rgb/camera_info, /detector/output and /tracker/results, its
header stamp and the wall time it arrived here. The player publishes a frame's camera_info with its
images, so the arrival of the camera_info with stamp s marks when frame s left the "sensor", and
latency(s) = arrival of the TrackArray stamped s - arrival of the camera_info stamped s, both on
this process's clock. (The recorder's sim clock is no substitute: the player stops advancing it
while it is busy publishing large messages.) Only the header is decoded (AnyMsg: every one of these
messages starts with a std_msgs/Header), so the probe stays cheap. Written on SIGINT / SIGTERM.
"""
import argparse
import json
import signal
import struct
import sys
import threading
import time

DETECTIONS_TOPIC = '/detector/output'
TRACKS_TOPIC = '/tracker/results'


def header_stamp_ns(serialized):
    """The stamp of a serialized message that starts with a std_msgs/Header (seq, secs, nsecs, ...)."""
    _, secs, nsecs = struct.unpack_from('<III', serialized, 0)
    return secs * 1_000_000_000 + nsecs


def latencies_ms(arrivals, cameras, topic=TRACKS_TOPIC):
    """Per message of `topic` whose frame's camera_info was seen: its latency in ms, in stamp order."""
    sent = {}
    for camera in cameras:
        for stamp, wall in arrivals.get(f'/{camera}/rgb/camera_info', []):
            sent.setdefault(stamp, wall)
    return [1e3 * (wall - sent[stamp]) * 1e-9 for stamp, wall in sorted(arrivals.get(topic, [])) if stamp in sent]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('--cameras', nargs='+', required=True)
    parser.add_argument('--out', required=True)
    args = parser.parse_args(argv)

    import rospy  # only here: latencies_ms and header_stamp_ns import without ROS
    rospy.init_node('latency_probe', anonymous=True, disable_signals=True)
    arrivals, lock, stop = {}, threading.Lock(), threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.set())

    def callback(message, topic):
        now = time.time_ns()
        with lock:
            arrivals.setdefault(topic, []).append((header_stamp_ns(message._buff), now))

    topics = [f'/{c}/rgb/camera_info' for c in args.cameras] + [DETECTIONS_TOPIC, TRACKS_TOPIC]
    subscribers = [rospy.Subscriber(t, rospy.AnyMsg, callback, callback_args=t, queue_size=200, tcp_nodelay=True)
                   for t in topics]
    stop.wait()
    for subscriber in subscribers:
        subscriber.unregister()
    with lock, open(args.out, 'w') as stream:
        json.dump(arrivals, stream)
    rospy.signal_shutdown('done')
    return 0


if __name__ == '__main__':
    sys.exit(main())
