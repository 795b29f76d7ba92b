"""A listener for test_supervision.py, run as its own ROS process: one JSON line per /tracker/results
message (wall arrival time, ids) and per /diagnostics message (wall time, [hardware_id, level,
message] per status), each with the ROS (sim) time then, flushed at once so the test can follow the run
while it happens.

    python supervision_probe.py OUT.jsonl
"""
import json
import sys
import threading
import time


def main(out_path):
    import rospy
    from diagnostic_msgs.msg import DiagnosticArray
    from rgbd_people_tracking.msg import TrackArray

    rospy.init_node('supervision_probe', disable_signals=False)
    lock = threading.Lock()
    stream = open(out_path, 'w', encoding='utf-8')

    def emit(record):
        record['sim'] = rospy.get_rostime().to_sec()  # the player's clock, to tell a stuck player from a dead graph
        with lock:
            stream.write(json.dumps(record) + '\n')
            stream.flush()

    rospy.Subscriber('/tracker/results', TrackArray, queue_size=100, tcp_nodelay=True,
                     callback=lambda m: emit({'wall': time.time(), 'tracks': [t.id for t in m.tracks]}))
    rospy.Subscriber('/diagnostics', DiagnosticArray, queue_size=100,
                     callback=lambda m: emit({'wall': time.time(),
                                              'status': [[s.hardware_id, int(s.level), s.message] for s in m.status]}))
    rospy.spin()
    stream.close()
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1]))
