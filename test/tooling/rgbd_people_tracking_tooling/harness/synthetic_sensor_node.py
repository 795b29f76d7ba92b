"""rospy node `synthetic_sensor`: a simulated RGB-D sensor on a simulated robot, for closed-loop tests.

It renders a scenario's people and room (harness/renderer.py) from wherever the robot is, and owns
simulated time, so the real pipeline and the follower can drive the robot through a scenario:

    synthetic_sensor -> voxel_grid -> people_detector -> tracker -> person_follower -> diff_drive_sim
          ^                                                                                  |
          +------------------------ tf odom -> base_link ------------------------------------+

    rosrun rgbd_people_tracking synthetic_sensor _scenario:=follow_corridor _wait_for:="[/person_follower/status]"
    (the whole loop: rostest rgbd_people_tracking follower_closed_loop.test)

Every node needs /use_sim_time true. Lock step, frame k (scenario time k / rate):
  1. walk /clock to the frame's stamp in steps of at most ~max_clock_step (s of simulated time),
     pausing ~clock_step_wall_time (wall s) after each so the follower and the base act on it; with
     ~follower_status set, each step also waits (at most ~step_timeout wall s) until the base has
     published its pose at the new time and the follower's newest status is less than one control
     period old, so a busy machine slows the run down instead of leaving the robot's control behind;
  2. look up odom -> base_link at the stamp (stepping the clock on a little if the base has not
     published that far yet), render every sensor from that pose, publish the frame;
  3. wait (at most ~answer_timeout wall s) until ~answer_topic has a message with the frame's stamp
     from every sensor, then go on. Rendering slower than real time is fine; the follower never sees
     stale tracks because time only moves once the tracker is done.
Before frame 0 the clock runs at half real time until the graph is up (tf from the base, subscribers
on the sensor topics, a publisher on ~answer_topic, a first message on each topic in ~wait_for).
After the last frame the clock stops and ~summary is published.

Publishes, per scenario sensor <cam> (topics and frames as in a rendered bag, see bag_writer.py):
  <cam>/rgb/image_color            sensor_msgs/Image bgr8 (VGA)
  <cam>/rgb/camera_info            sensor_msgs/CameraInfo
  <cam>/depth_registered/points    sensor_msgs/PointCloud2, organized XYZRGB at the depth resolution
  <cam>/depth_registered/image_raw, <cam>/depth_registered/camera_info   (only while subscribed)
  /tf_static                       base_link -> <cam>_link -> <cam>_rgb_optical_frame (latched)
  /clock                           rosgraph_msgs/Clock
  ~people    rgbd_people_tracking/TrackArray, every frame: every person in the scene (in view or not),
             true floor position and velocity in ~fixed_frame; state VISIBLE when some sensor sees part
             of the body, else OCCLUDED; has_box when the body projects into an image; confidence =
             the fraction seen
  ~summary   std_msgs/String (latched), JSON at the end: frames, answered, timeouts, timings; or
             {"error": ...} when the run failed (e.g. the graph did not come up, the robot left the room)
Subscribes: ~answer_topic (rgbd_people_tracking/TrackArray), /tf.
Private parameters:
  scenario (required)   built-in name or yaml path; its robot.pose must match the base's start pose
  depth_resolution      vga | qvga | qqvga (default: the scenario's)
  frames                frames to run (default: the scenario's)
  answer_topic          tracker/results        answer_timeout        2.0 (wall s per frame)
  max_clock_step        0.01 (s)               clock_step_wall_time  0.002 (wall s)
  startup_timeout       60.0 (wall s)          wait_for              [] (topic names)
  fixed_frame           odom                   base_frame            base_link
  max_pose_lag          0.1 (s: how far past a frame's stamp the clock may go waiting for the base's
                        pose, at most half a frame period; then the newest pose is used, with a warning)
  follower_status       '' (the follower's ~status topic, JSON with its step's "time"; '' = no lock step
                        with a follower)
  follower_rate         the follower's control rate (Hz; default: the `rate` parameter of its node)
  step_timeout          1.0 (wall s a clock step waits for the base and the follower, then goes on)
"""
import json
import math
import threading
import time
from typing import NamedTuple

import rospy
import tf2_ros
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import CameraInfo, Image, PointCloud2
from std_msgs.msg import String

from rgbd_people_tracking.follower.geometry import yaw_from_quaternion
from . import frame_messages
from .lockstep import STAMP_RESOLUTION_NS, LockstepClock, people_states
from .renderer import ScenarioRenderer
from .scenario import ScenarioError, load_scenario
from rgbd_people_tracking.node_help import exit_if_help

WARMUP_STEP_NS = 10_000_000  # simulated time per /clock message while waiting for the graph (10 ms)
WARMUP_WALL_PERIOD = 0.02  # wall s between them (half real time)
POSE_WAIT = 0.05           # wall s to wait for the base's transform at one clock value


class FollowerLockstep(NamedTuple):
    subscriber: rospy.Subscriber  # the follower's ~status
    period: float                 # s between its control steps
    timeout: float                # wall s a clock step waits for it (and the base)


def _time(ns):
    return rospy.Time(ns // 1_000_000_000, ns % 1_000_000_000)


class SyntheticSensorNode:
    def __init__(self, summary_pub):
        self._summary_pub = summary_pub
        from rgbd_people_tracking.msg import Track, TrackArray
        self._Track, self._TrackArray = Track, TrackArray
        if not rospy.has_param('~scenario'):
            raise ValueError('~scenario is required (a built-in scenario name or a yaml file)')
        try:
            scenario = load_scenario(rospy.get_param('~scenario'))
        except ScenarioError as error:
            raise ValueError(str(error)) from None
        frames = int(rospy.get_param('~frames', scenario.frames))
        if frames < 1:
            raise ValueError(f'~frames must be at least 1, got {frames}')
        self.frames = min(frames, scenario.frames)
        self.renderer = ScenarioRenderer(scenario, depth_resolution=rospy.get_param('~depth_resolution', None))
        self.scene = self.renderer.scene
        self.scenario = scenario
        if scenario.robot.path:
            rospy.logwarn('%s: %s has a robot path; it is ignored, the robot goes where cmd_vel takes it',
                          rospy.get_name(), scenario.source)
        self.fixed_frame = rospy.get_param('~fixed_frame', 'odom')
        self.base_frame = rospy.get_param('~base_frame', 'base_link')
        self.answer_timeout = float(rospy.get_param('~answer_timeout', 2.0))
        self.step_wall_time = float(rospy.get_param('~clock_step_wall_time', 0.002))
        self.startup_timeout = float(rospy.get_param('~startup_timeout', 60.0))
        self.max_pose_lag = float(rospy.get_param('~max_pose_lag', 0.1))
        max_step = float(rospy.get_param('~max_clock_step', 0.01))
        for name, value in (('answer_timeout', self.answer_timeout), ('startup_timeout', self.startup_timeout),
                            ('max_clock_step', max_step), ('max_pose_lag', self.max_pose_lag)):
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f'~{name} must be a positive number, got {value!r}')
        self._max_step = max_step
        self.wait_for = list(rospy.get_param('~wait_for', []))
        self._follower = self._follower_lockstep()

        self._clock_ns = int(round(scenario.start_stamp * 1e9))
        self._clock_pub = rospy.Publisher('/clock', Clock, queue_size=10)
        self._static_broadcaster = tf2_ros.StaticTransformBroadcaster()
        self._tf_buffer = tf2_ros.Buffer(cache_time=rospy.Duration(30.0))
        self._tf_listener = tf2_ros.TransformListener(self._tf_buffer)
        self._sensor_pubs = []
        for sensor in self.scene.sensors:
            ns = sensor.name
            self._sensor_pubs.append({
                'image': rospy.Publisher(f'{ns}/rgb/image_color', Image, queue_size=2),
                'info': rospy.Publisher(f'{ns}/rgb/camera_info', CameraInfo, queue_size=2),
                'cloud': rospy.Publisher(f'{ns}/depth_registered/points', PointCloud2, queue_size=2),
                'depth': rospy.Publisher(f'{ns}/depth_registered/image_raw', Image, queue_size=2),
                'depth_info': rospy.Publisher(f'{ns}/depth_registered/camera_info', CameraInfo, queue_size=2),
            })
        self._people_pub = rospy.Publisher('~people', TrackArray, queue_size=10)

        self._answers = threading.Condition()
        self._expected_stamp = None
        self._answer_count = 0
        answer_topic = rospy.get_param('~answer_topic', 'tracker/results')
        self._answer_sub = rospy.Subscriber(answer_topic, TrackArray, self._on_answer, queue_size=10)
        self._seen = {topic: False for topic in self.wait_for}
        self._wait_subs = [rospy.Subscriber(topic, rospy.AnyMsg, self._on_wait_for, callback_args=topic,
                                            queue_size=1) for topic in self.wait_for]

    def _follower_lockstep(self):
        """The follower to keep in step with (FollowerLockstep), or None."""
        topic = rospy.get_param('~follower_status', '')
        if not topic:
            return None
        resolved = rospy.resolve_name(topic)
        rate_key = resolved.rsplit('/', 1)[0] + '/rate'
        rate = float(rospy.get_param('~follower_rate', rospy.get_param(rate_key, float('nan'))))
        timeout = float(rospy.get_param('~step_timeout', 1.0))
        for name, value in (('follower_rate', rate), ('step_timeout', timeout)):
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f'~{name} must be a positive number, got {value!r} (~follower_rate defaults to '
                                 f'{rate_key})')
        self._follower_time = None
        self._follower_changed = threading.Condition()
        subscriber = rospy.Subscriber(resolved, String, self._on_follower_status, queue_size=10)
        return FollowerLockstep(subscriber, 1.0 / rate, timeout)

    # Callbacks -----------------------------------------------------------------------------------

    def _on_follower_status(self, message):
        try:
            step_time = float(json.loads(message.data)['time'])
        except (ValueError, KeyError, TypeError):
            rospy.logwarn_throttle(5.0, f'{rospy.get_name()}: a status on {self._follower.subscriber.resolved_name} '
                                        f'without a "time": cannot keep in step with the follower')
            return
        with self._follower_changed:
            self._follower_time = step_time
            self._follower_changed.notify_all()

    def _on_answer(self, message):
        with self._answers:
            # Within a microsecond: the stamp went through a PCL cloud header on its way.
            if self._expected_stamp is not None and \
                    abs((message.header.stamp - self._expected_stamp).to_nsec()) < STAMP_RESOLUTION_NS:
                self._answer_count += 1
                self._answers.notify_all()

    def _on_wait_for(self, _message, topic):
        self._seen[topic] = True

    # Clock -----------------------------------------------------------------------------------------

    def _set_clock(self, ns):
        self._clock_ns = ns
        self._clock_pub.publish(Clock(clock=_time(ns)))

    def _walk_clock(self, end_ns, clock, stats):
        for ns in clock.steps(self._clock_ns, end_ns):
            self._set_clock(ns)
            time.sleep(self.step_wall_time)
            if self._follower is not None and not self._caught_up(ns):
                stats['step_timeouts'] += 1
                rospy.logwarn_throttle(5.0, f'{rospy.get_name()}: the base or the follower did not act on the '
                                            f'clock at {ns * 1e-9:.3f} within {self._follower.timeout:g} wall s; '
                                            'going on')

    def _caught_up(self, ns):
        """Waits until the base's pose at `ns` is known and the follower has made the control step due
        by then (its newest status is less than one period old): True, or False after the timeout."""
        deadline = time.monotonic() + self._follower.timeout
        now = ns * 1e-9
        if not self._base_pose_known(_time(ns), deadline):
            return False
        with self._follower_changed:
            while self._follower_time is None or self._follower_time <= now - self._follower.period:
                remaining = deadline - time.monotonic()
                if remaining <= 0 or rospy.is_shutdown():
                    return False
                self._follower_changed.wait(min(remaining, 0.05))
        return True

    def _base_pose_known(self, stamp, deadline):
        """Waits (until the monotonic `deadline`) for the base's transform at `stamp`: whether it came."""
        while not self._tf_buffer.can_transform(self.fixed_frame, self.base_frame, stamp):
            if time.monotonic() >= deadline or rospy.is_shutdown():
                return False
            time.sleep(0.001)
        return True

    def _missing_for_start(self):
        """What the graph still lacks before frame 0 (empty when ready)."""
        missing = []
        if not self._tf_buffer.can_transform(self.fixed_frame, self.base_frame, rospy.Time(0)):
            missing.append(f'transform {self.fixed_frame} -> {self.base_frame}')
        for sensor, pubs in zip(self.scene.sensors, self._sensor_pubs):
            for key in ('image', 'info'):
                if pubs[key].get_num_connections() == 0:
                    missing.append(f'a subscriber to {pubs[key].resolved_name}')
            if pubs['cloud'].get_num_connections() == 0 and pubs['depth'].get_num_connections() == 0:
                missing.append(f"a subscriber to {pubs['cloud'].resolved_name} or {pubs['depth'].resolved_name}")
        if self._answer_sub.get_num_connections() == 0:
            missing.append(f'a publisher on {self._answer_sub.resolved_name}')
        missing += [f'a message on {topic}' for topic, seen in self._seen.items() if not seen]
        return missing

    def wait_for_graph(self):
        """Publishes /tf_static, then runs the clock at half real time until the graph is up."""
        self._set_clock(self._clock_ns)
        self._static_broadcaster.sendTransform(
            frame_messages.static_transforms(self.scene.sensors, _time(self._clock_ns)))
        deadline = time.monotonic() + self.startup_timeout
        while not rospy.is_shutdown():
            missing = self._missing_for_start()
            if not missing:
                break
            if time.monotonic() > deadline:
                raise RuntimeError(f'the graph was not up after {self.startup_timeout:g} s: still no '
                                   + ', '.join(missing))
            self._set_clock(self._clock_ns + WARMUP_STEP_NS)
            time.sleep(WARMUP_WALL_PERIOD)
        pose = self._latest_pose()
        expected = self.scenario.robot.pose
        if pose is not None and math.hypot(pose[0] - expected[0], pose[1] - expected[1]) > 0.01:
            rospy.logwarn('%s: the robot starts at (%.2f, %.2f), the scenario expects (%.2f, %.2f): the people '
                          'will not be where the scenario puts them relative to it', rospy.get_name(),
                          pose[0], pose[1], expected[0], expected[1])

    # Robot pose ----------------------------------------------------------------------------------

    def _lookup(self, stamp):
        transform = self._tf_buffer.lookup_transform(self.fixed_frame, self.base_frame, stamp)
        t, q = transform.transform.translation, transform.transform.rotation
        return (t.x, t.y, yaw_from_quaternion(q.x, q.y, q.z, q.w))

    def _latest_pose(self):
        try:
            return self._lookup(rospy.Time(0))
        except tf2_ros.TransformException:
            return None

    def _pose_at(self, stamp_ns, last_ns, clock):
        """The base's pose at the stamp; the clock moves on (up to last_ns) until the base has
        published that far. Returns (pose, exact)."""
        stamp = _time(stamp_ns)
        while not rospy.is_shutdown():
            if self._base_pose_known(stamp, time.monotonic() + POSE_WAIT):
                return self._lookup(stamp), True
            if self._clock_ns + clock.max_step_ns > last_ns:
                break
            self._set_clock(self._clock_ns + clock.max_step_ns)
        return self._latest_pose(), False

    # Frames --------------------------------------------------------------------------------------

    def _publish_frame(self, k, stamp, frames):
        for sensor, pubs, frame in zip(self.scene.sensors, self._sensor_pubs, frames):
            header = frame_messages.header(stamp, sensor.optical_frame, seq=k + 1)
            pubs['info'].publish(frame_messages.camera_info(header, frame.rgb_camera))
            pubs['image'].publish(frame_messages.image(header, frame.rgb, 'bgr8'))
            if pubs['depth'].get_num_connections():
                pubs['depth_info'].publish(frame_messages.camera_info(header, frame.depth_camera))
                pubs['depth'].publish(frame_messages.depth_image(header, frame))
            pubs['cloud'].publish(frame_messages.organized_cloud(header, frame))

    def _publish_people(self, stamp, t, frames):
        message = self._TrackArray()
        message.header = frame_messages.header(stamp, self.fixed_frame)
        for person in people_states(self.scene, t, frames):
            track = self._Track()
            track.id = person.id
            track.state = track.VISIBLE if person.visibility > 0.0 else track.OCCLUDED
            track.position.x, track.position.y = person.x, person.y
            track.velocity.x, track.velocity.y = person.vx, person.vy
            track.confidence = person.visibility
            track.has_box = person.in_view
            message.tracks.append(track)
        self._people_pub.publish(message)

    def _wait_for_answers(self, stamp):
        deadline = time.monotonic() + self.answer_timeout
        with self._answers:
            while self._answer_count < len(self.scene.sensors) and not rospy.is_shutdown():
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    return False
                self._answers.wait(min(remaining, 0.1))
            return self._answer_count >= len(self.scene.sensors)

    def run(self):
        self.wait_for_graph()
        clock = LockstepClock(self._clock_ns + int(self._max_step * 1e9), self.scenario.rate, self._max_step)
        stats = {'frames': 0, 'answered': 0, 'timeouts': 0, 'pose_late': 0, 'step_timeouts': 0, 'render_s': 0.0,
                 'answer_s': 0.0}
        wall_start = time.monotonic()
        last_log = wall_start
        for k in range(self.frames):
            if rospy.is_shutdown():
                break
            stamp_ns = clock.frame_stamp_ns(k)
            self._walk_clock(stamp_ns, clock, stats)
            # Never past half-way to the next frame, so frames stay ahead of the clock.
            last_ns = min(stamp_ns + int(self.max_pose_lag * 1e9), (stamp_ns + clock.frame_stamp_ns(k + 1)) // 2)
            pose, exact = self._pose_at(stamp_ns, last_ns, clock)
            if pose is None:
                raise RuntimeError(f'no transform {self.fixed_frame} -> {self.base_frame} at frame {k}')
            if not exact:
                stats['pose_late'] += 1
                rospy.logwarn_throttle(5.0, f'{rospy.get_name()}: no {self.fixed_frame} -> {self.base_frame} '
                                            f'transform at the frame stamp {stamp_ns * 1e-9:.3f}; using the newest')
            tick = time.monotonic()
            t = clock.scenario_time(k)
            frames = [self.renderer.render(t, pose, sensor) for sensor in self.scene.sensors]
            stats['render_s'] += time.monotonic() - tick
            stamp = _time(stamp_ns)
            with self._answers:
                self._expected_stamp, self._answer_count = stamp, 0
            tick = time.monotonic()
            self._publish_frame(k, stamp, frames)
            self._publish_people(stamp, t, frames)
            answered = self._wait_for_answers(stamp)
            stats['answer_s'] += time.monotonic() - tick
            stats['frames'] += 1
            stats['answered' if answered else 'timeouts'] += 1
            if not answered:
                rospy.logwarn(f'{rospy.get_name()}: frame {k} (stamp {stamp_ns * 1e-9:.3f}) not answered on '
                              f'{self._answer_sub.resolved_name} within {self.answer_timeout:g} s')
            if time.monotonic() - last_log > 10.0:
                last_log = time.monotonic()
                rospy.loginfo(f'{rospy.get_name()}: frame {k + 1}/{self.frames}, scenario time {t:.1f} s, '
                              f'{(k + 1) / (last_log - wall_start):.1f} frames per wall second')
        wall = time.monotonic() - wall_start
        n = max(stats['frames'], 1)
        summary = {'scenario': self.scenario.name, 'frames': stats['frames'], 'answered': stats['answered'],
                   'timeouts': stats['timeouts'], 'pose_late': stats['pose_late'],
                   'step_timeouts': stats['step_timeouts'], 'rate': self.scenario.rate,
                   'origin': clock.origin_ns * 1e-9, 'last_stamp': self._clock_ns * 1e-9,
                   'wall_seconds': round(wall, 2),
                   'render_ms': round(1000 * stats['render_s'] / n, 1),
                   'answer_ms': round(1000 * stats['answer_s'] / n, 1),
                   'depth_resolution': self.renderer.depth_resolution}
        self._summary_pub.publish(String(data=json.dumps(summary, sort_keys=True)))
        rospy.loginfo(f'{rospy.get_name()}: done: {json.dumps(summary, sort_keys=True)}')


def main(argv=None):
    exit_if_help(__doc__, argv)
    rospy.init_node('synthetic_sensor', argv=argv)
    summary_pub = rospy.Publisher('~summary', String, queue_size=1, latch=True)
    try:
        SyntheticSensorNode(summary_pub).run()
    except (ImportError, ValueError, RuntimeError) as error:
        hint = ': build the catkin workspace and source devel/setup.bash' if isinstance(error, ImportError) else ''
        rospy.logfatal('%s: %s%s', rospy.get_name(), error, hint)
        # Tell a test waiting on ~summary (latched) before leaving, so it fails now, not at its timeout.
        summary_pub.publish(String(data=json.dumps({'error': f'{error}{hint}'})))
        deadline = time.monotonic() + 10.0
        while summary_pub.get_num_connections() == 0 and time.monotonic() < deadline and not rospy.is_shutdown():
            time.sleep(0.1)
        time.sleep(0.5)
        raise SystemExit(1)
    rospy.spin()  # keep the latched ~summary and /tf_static available
