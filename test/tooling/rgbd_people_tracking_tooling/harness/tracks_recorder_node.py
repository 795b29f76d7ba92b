"""rospy node `record_tracks`: writes the live tracker's /tracker/results as NAME.tracks.txt for the
evaluator, while the pipeline runs.

    roslaunch rgbd_people_tracking tracking.launch bag:=DIR/NAME.bag tracks_file:=NAME.tracks.txt
    rosrun rgbd_people_tracking record_tracks _frames_file:=DIR/NAME.frames.txt _tracks_file:=NAME.tracks.txt

A row per confirmed track with a box per frame, the frame found by stamp in the scenario's
NAME.frames.txt, exactly as `evaluate_tracks --tracks-bag` converts a recorded bag
(evaluate.tracks_from_messages). The file is rewritten (atomically: a temporary file, then a
rename) at most once per ~write_period wall seconds while new rows come, and once more at shutdown,
so it is complete a moment after the last frame and never half written.

Private parameters:
  frames_file (required)  NAME.frames.txt of the bag being played
  tracks_file (required)  where to write
  topic                   default /tracker/results
  include_new             also unconfirmed tracks (default false)
  write_period            wall seconds between rewrites (default 1.0)
"""
import sys
import threading
import time

from . import evaluate, mot_files
from rgbd_people_tracking.node_help import exit_if_help


class TracksRecorder:
    """Tracker messages in, evaluator rows out; ROS-free apart from the messages it is given."""

    def __init__(self, frames_file, include_new=False):
        self.index = evaluate.FrameIndex.from_file(frames_file, evaluate.DEFAULT_STAMP_TOLERANCE)
        self.include_new = include_new
        self.rows = {}            # (frame, id) -> MotRow; a later message for the same frame replaces it
        self.unknown_frames = 0   # boxes whose stamp is in no frame of the frames file
        self.changed = False

    def add(self, stamp_ns, message):
        conversion = evaluate.tracks_from_messages([(stamp_ns, message)], self.index, include_new=self.include_new)
        self.unknown_frames += conversion.skipped_unknown_frame
        for row in conversion.rows:
            self.rows[(row.frame, row.id)] = row
        self.changed = self.changed or bool(conversion.rows)

    def write(self, path):
        mot_files.write_mot_file(path, list(self.rows.values()))
        self.changed = False


def main(argv=None):
    exit_if_help(__doc__, argv)
    import rospy
    from rgbd_people_tracking.msg import TrackArray

    rospy.init_node('record_tracks', argv=argv)
    frames_file, tracks_file = rospy.get_param('~frames_file', ''), rospy.get_param('~tracks_file', '')
    if not frames_file or not tracks_file:
        rospy.logfatal('record_tracks: set ~frames_file (the bag\'s NAME.frames.txt) and ~tracks_file')
        return 1
    try:
        recorder = TracksRecorder(frames_file, include_new=bool(rospy.get_param('~include_new', False)))
    except (OSError, ValueError) as error:
        rospy.logfatal(f'record_tracks: cannot read the frames file: {error}')
        return 1
    lock = threading.Lock()

    def on_tracks(message):
        with lock:
            recorder.add(message.header.stamp.to_nsec(), message)
            if recorder.unknown_frames:
                rospy.logwarn_throttle(10.0, f'record_tracks: {recorder.unknown_frames} track boxes match no frame '
                                             f'of {frames_file} (another bag?)')

    def write():
        with lock:
            if recorder.changed:
                try:
                    recorder.write(tracks_file)
                except OSError as error:
                    rospy.logerr_throttle(10.0, f'record_tracks: cannot write {tracks_file}: {error}')

    rospy.Subscriber(rospy.get_param('~topic', '/tracker/results'), TrackArray, on_tracks, queue_size=100)
    rospy.on_shutdown(write)
    rospy.loginfo(f'record_tracks: writing {tracks_file} (frames from {frames_file})')
    # Wall time, not rospy time: a played bag's clock stops with its last frame.
    period = max(float(rospy.get_param('~write_period', 1.0)), 0.05)
    while not rospy.is_shutdown():
        time.sleep(period)
        write()
    return 0


if __name__ == '__main__':
    sys.exit(main())
