"""What a graph run produced, read from the bag its recorder wrote (rosbags, no ROS needed):
detector frames per sensor, tracker frames, the /diagnostics levels per sensor over time, and
CLEAR MOT against a scenario's ground truth.

Message times in such a bag are the recorder's ROS clock, with a played bag the sim clock: good for
ordering, not for latencies (the player stops advancing the clock while it publishes big messages);
latency_probe measures those on the wall clock.
"""
from collections import defaultdict
from dataclasses import dataclass, field


from ..harness import clear_mot, mot_files
from ..harness.evaluate import make_typestore, open_bag, tracks_from_bag

DETECTIONS_TOPIC = '/detector/output'
TRACKS_TOPIC = '/tracker/results'
DIAGNOSTICS_TOPIC = '/diagnostics'
DIAGNOSTIC_LEVELS = {0: 'OK', 1: 'WARN', 2: 'ERROR', 3: 'STALE'}


def _stamp_ns(stamp):
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


@dataclass
class Arrival:
    received_ns: int   # recorder's clock
    stamp_ns: int      # header stamp (the sensor frame's)
    size: int          # serialized bytes
    items: int         # detections or tracks in the message


@dataclass
class DiagnosticSample:
    received_ns: int
    level: str
    message: str


@dataclass
class RecordedRun:
    detections: dict = field(default_factory=lambda: defaultdict(list))  # sensor_frame -> [Arrival]
    tracks: list = field(default_factory=list)                            # [Arrival]
    diagnostics: dict = field(default_factory=lambda: defaultdict(list))  # hardware_id -> [DiagnosticSample]
    bag: str = ''

    def detection_frames(self, sensor_frame=None):
        if sensor_frame is not None:
            return len(self.detections.get(sensor_frame, []))
        return sum(len(v) for v in self.detections.values())

    def rate(self, arrivals):
        """Messages per second of ROS time between the first and the last arrival."""
        if len(arrivals) < 2:
            return 0.0
        span = (arrivals[-1].received_ns - arrivals[0].received_ns) * 1e-9
        return (len(arrivals) - 1) / span if span > 0 else 0.0

    def diagnostic_levels(self, hardware_id):
        return [s.level for s in self.diagnostics.get(hardware_id, [])]


def read_recorded_run(bag_path):
    store = make_typestore()
    run = RecordedRun(bag=str(bag_path))
    with open_bag(bag_path) as reader:
        for connection, received_ns, raw in reader.messages():
            if connection.topic == DETECTIONS_TOPIC:
                message = store.deserialize_ros1(raw, connection.msgtype)
                run.detections[message.sensor_frame].append(
                    Arrival(received_ns, _stamp_ns(message.header.stamp), len(raw), len(message.detections)))
            elif connection.topic == TRACKS_TOPIC:
                message = store.deserialize_ros1(raw, connection.msgtype)
                run.tracks.append(Arrival(received_ns, _stamp_ns(message.header.stamp), len(raw),
                                          len(message.tracks)))
            elif connection.topic == DIAGNOSTICS_TOPIC:
                message = store.deserialize_ros1(raw, connection.msgtype)
                for status in message.status:
                    level = status.level if isinstance(status.level, int) else int.from_bytes(status.level, 'little')
                    run.diagnostics[status.hardware_id].append(
                        DiagnosticSample(received_ns, DIAGNOSTIC_LEVELS.get(level, str(level)), status.message))
    for arrivals in list(run.detections.values()) + [run.tracks]:
        arrivals.sort(key=lambda a: a.received_ns)
    return run


def evaluate_tracking(scenario, results_bag):
    """CLEAR MOT (clear_mot.SequenceResult) of the /tracker/results recorded in results_bag against
    a RenderedScenario's ground truth."""
    frames = mot_files.read_frames_file(scenario.frames)
    rows = tracks_from_bag(results_bag, frames).rows
    return clear_mot.evaluate_sequence(mot_files.read_ground_truth(scenario.ground_truth), rows, name=scenario.name,
                                       frames=[f.frame for f in frames])
