# person_follower: private parameters, each with its default (FollowerParams in
# src/rgbd_people_tracking/follower/params.py; a unit test keeps the two equal).
# Load into the node's namespace:  <node ...><rosparam command="load" file="$(find rgbd_people_tracking)/config/follower.yaml"/></node>
# Distances in metres, times in seconds, angles as named.

# --- Node -------------------------------------------------------------------------------------
rate: 20.0                  # Hz: cmd_vel and ~status are published at this rate, stopped or not
base_frame: base_link       # robot frame (x forward, y left, z up); tracks are looked up into it via tf2
initial_target_id: -1       # >= 0: follow that track id; -1: the nearest person in front, then lock on; < -1: nobody
                            # (change at run time: rostopic pub -1 /person_follower/target_id std_msgs/Int32 -- 3)
log_throttle_period: 2.0    # s between repeated log lines about the same stop reason (changes are logged at once)

# --- Control law: v = (f v_radial + distance_gain (d - follow_distance)) cos(bearing),
#                  w = bearing_gain bearing + (f v_tangential + v sin(bearing)) / d ----------------
follow_distance: 1.0        # distance kept to the target
min_distance: 0.5           # never drive forward when the target, or another person in the path, is closer
distance_gain: 1.0          # 1/s
bearing_gain: 2.0           # 1/s
velocity_feedforward: 1.0   # f in [0, 1]: share of the target's own velocity (from the tracker) fed forward
max_linear_speed: 1.5       # m/s
allow_reverse: false        # back away from a target closer than follow_distance
max_reverse_speed: 0.3      # m/s, only with allow_reverse
max_linear_accel: 1.5       # m/s^2 when speeding up
max_linear_decel: 4.0       # m/s^2 when slowing down or stopping (also sets the braking envelope before min_distance)
max_angular_speed: 1.5      # rad/s
max_angular_accel: 4.0      # rad/s^2
max_prediction_time: 0.5    # tracks are extrapolated with their velocity to the control time, at most this far

# --- Target selection for initial_target_id = -1 -----------------------------------------------
acquire_half_angle_deg: 30.0  # a person must be VISIBLE within this angle either side of the heading
acquire_max_distance: 3.5     # and at most this far

# --- Safety: the robot stops (status says why) when ... ----------------------------------------
stale_timeout: 0.5          # ... the newest TrackArray is older than this (by stamp or by arrival)
occlusion_timeout: 2.0      # ... the target has not been detected for this long
vanish_timeout: 0.25        # ... or for this long when nothing explains it (nobody between, inside the view)
occluder_clearance: 0.6     # a closer person within this of the line of sight explains missing detections
camera_half_fov_deg: 28.5   # a target predicted outside this half-angle explains missing detections (Kinect: 28.5)
path_half_width: 0.4        # ... another person closer than min_distance is within this of the robot's centre line
stop_for_people_in_path: true
clock_jump_threshold: 1.0   # ... the clock goes back, or forward by more than this between steps
robot_pose_timeout: 0.5     # ... the newest <tracks frame> -> base_frame transform is older than this
