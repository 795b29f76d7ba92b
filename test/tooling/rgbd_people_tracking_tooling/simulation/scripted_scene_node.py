"""rospy node `scripted_scene`: plays a scripted scene to the follower, with ground-truth tracks.

It stands in for the renderer, detector and tracker so the follower node and the simulated base can
be tested on a ROS graph alone:

  python3 -m rgbd_people_tracking_tooling.simulation.scripted_scene_node _scene:=straight _speed:=2 _output:=run.json

- Publishes /clock (every other node needs /use_sim_time true), advancing ~speed times faster than
  real time in 5 ms steps, from 1 s (so ROS time is never zero) until the scene's duration.
- Publishes tracker/results (rgbd_people_tracking/TrackArray, frame ~fixed_frame) at ~tracker_rate:
  GroundTruthTracker's tracks of the scene's people, seen from the robot pose on `odom`.
- Publishes std_msgs/Int32 on ~target_topic at the scene times listed in ~target_requests
  ([[time, id], ...]), to change the follower's target at run time.
- Records, at every message on ~status_topic, the robot pose and velocity (odom), the target's true
  position and the follower's status; writes them to ~output as JSON (see follow_metrics.FollowSample)
  and exits.
"""
import json
import time

import rospy
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from std_msgs.msg import Int32, String

from rgbd_people_tracking.follower.geometry import Pose2D, yaw_from_quaternion
from .scripted_people import SCENES, GroundTruthTracker

CLOCK_STEP = 0.005   # s of simulated time per /clock message
START_TIME = 1.0     # s: first ROS time published (never zero: zero means "no time yet" to rospy)


class ScriptedSceneNode:
    def __init__(self):
        from rgbd_people_tracking.msg import Track, TrackArray
        self._Track, self._TrackArray = Track, TrackArray
        scene_name = rospy.get_param("~scene", "straight")
        if scene_name not in SCENES:
            raise ValueError(f"~scene '{scene_name}' is not one of {sorted(SCENES)}")
        self.scene = SCENES[scene_name]()
        self.scene_name = scene_name
        self.speed = float(rospy.get_param("~speed", 1.0))
        if not self.speed > 0:
            raise ValueError(f"~speed must be > 0, got {self.speed}")
        self.tracker_rate = float(rospy.get_param("~tracker_rate", 30.0))
        self.fixed_frame = rospy.get_param("~fixed_frame", "odom")
        self.output = rospy.get_param("~output", "")
        self.startup_timeout = float(rospy.get_param("~startup_timeout", 30.0))
        self.target_requests = sorted((float(t), int(i)) for t, i in rospy.get_param("~target_requests", []))
        self.tracker = GroundTruthTracker(self.scene.people)

        self._sim_time = START_TIME
        self._scene_start = START_TIME   # ROS time of scene time 0, set when the graph is up
        self._robot_pose = None
        self._robot_velocity = (0.0, 0.0)
        self.samples = []
        self._clock_pub = rospy.Publisher("/clock", Clock, queue_size=10)
        self._tracks_pub = rospy.Publisher("tracker/results", TrackArray, queue_size=10)
        self._target_pub = rospy.Publisher(rospy.get_param("~target_topic", "/person_follower/target_id"),
                                           Int32, queue_size=10, latch=True)
        rospy.Subscriber("odom", Odometry, self._on_odom, queue_size=10)
        rospy.Subscriber(rospy.get_param("~status_topic", "/person_follower/status"), String,
                         self._on_status, queue_size=50)
        self._status_seen = False

    def _on_odom(self, message):
        p, q = message.pose.pose.position, message.pose.pose.orientation
        self._robot_pose = Pose2D(p.x, p.y, yaw_from_quaternion(q.x, q.y, q.z, q.w))
        self._robot_velocity = (message.twist.twist.linear.x, message.twist.twist.angular.z)

    def _on_status(self, message):
        self._status_seen = True
        if self._robot_pose is None:
            return
        status = json.loads(message.data)
        t = self._sim_time - self._scene_start
        target = next((p for p in self.scene.people if p.track_id == self.scene.target_id), None)
        target_xy = list(target.position(t)) if target is not None and target.present(t) else None
        self.samples.append({
            "time": round(t, 4), "x": self._robot_pose.x, "y": self._robot_pose.y, "yaw": self._robot_pose.yaw,
            "target_xy": target_xy, "linear": self._robot_velocity[0], "angular": self._robot_velocity[1],
            "followed_id": status["target_id"], "reason": status["reason"]})

    def _publish_clock(self):
        self._clock_pub.publish(Clock(clock=rospy.Time.from_sec(self._sim_time)))

    def _publish_tracks(self, scene_time):
        message = self._TrackArray()
        message.header.stamp = rospy.Time.from_sec(self._sim_time)
        message.header.frame_id = self.fixed_frame
        for person in self.tracker.tracks(scene_time, self._robot_pose):
            track = self._Track()
            track.id = person.track_id
            track.state = int(person.state)
            track.position.x, track.position.y = person.x, person.y
            track.velocity.x, track.velocity.y = person.vx, person.vy
            track.height = 1.75
            track.time_since_detection = person.time_since_detection
            track.confidence = 1.0
            track.has_box = False
            message.tracks.append(track)
        self._tracks_pub.publish(message)

    def wait_for_graph(self):
        """Runs the clock slowly (rospy nodes sleep until time moves) until the base publishes
        odometry and the follower listens to the tracks and publishes its status."""
        deadline = time.monotonic() + self.startup_timeout
        while not rospy.is_shutdown():
            self._publish_clock()
            if (self._robot_pose is not None and self._status_seen
                    and self._tracks_pub.get_num_connections() > 0):
                self._scene_start = self._sim_time
                return
            self._sim_time += CLOCK_STEP
            if time.monotonic() > deadline:
                raise RuntimeError(
                    f"after {self.startup_timeout:.0f} s: odometry {'seen' if self._robot_pose else 'missing'}, "
                    f"follower status {'seen' if self._status_seen else 'missing'}, "
                    f"{self._tracks_pub.get_num_connections()} subscriber(s) to tracker/results")
            time.sleep(0.05)

    def run(self):
        self.wait_for_graph()
        self.samples.clear()
        tracks_every = max(1, round(1.0 / (self.tracker_rate * CLOCK_STEP)))
        requests = list(self.target_requests)
        step = 0
        wall_start = time.monotonic()
        while not rospy.is_shutdown():
            scene_time = step * CLOCK_STEP
            if scene_time > self.scene.duration:
                break
            self._sim_time = self._scene_start + scene_time
            self._publish_clock()
            while requests and requests[0][0] <= scene_time:
                self._target_pub.publish(Int32(data=requests.pop(0)[1]))
            if step % tracks_every == 0:
                self._publish_tracks(scene_time)
            step += 1
            # Pace the simulated clock against the wall clock.
            delay = wall_start + step * CLOCK_STEP / self.speed - time.monotonic()
            if delay > 0:
                time.sleep(delay)
        if self.output:
            with open(self.output, "w") as f:
                json.dump({"scene": self.scene_name, "target_id": self.scene.target_id,
                           "target_leaves": self.scene.target_leaves, "samples": self.samples,
                           "people_paths": {str(p.track_id): [p.position(s["time"]) for s in self.samples
                                                              if p.present(s["time"])]
                                            for p in self.scene.people}}, f)
        rospy.loginfo("%s: scene '%s' done, %d samples", rospy.get_name(), self.scene_name, len(self.samples))


def load_recording(path):
    """(samples as FollowSample list, recording dict) from a file written by this node."""
    from .follow_metrics import FollowSample
    with open(path) as f:
        recording = json.load(f)
    samples = [FollowSample(s["time"], Pose2D(s["x"], s["y"], s["yaw"]),
                            tuple(s["target_xy"]) if s["target_xy"] is not None else None,
                            s["linear"], s["angular"], s["followed_id"], s["reason"])
               for s in recording["samples"]]
    return samples, recording


def main(argv=None):
    rospy.init_node("scripted_scene", argv=argv)
    try:
        ScriptedSceneNode().run()
    except ImportError as error:
        rospy.logfatal("%s: %s: build the catkin workspace and source devel/setup.bash", rospy.get_name(), error)
        raise SystemExit(1)
    except (ValueError, RuntimeError) as error:
        rospy.logfatal("%s: %s", rospy.get_name(), error)
        raise SystemExit(1)


if __name__ == "__main__":
    main()
