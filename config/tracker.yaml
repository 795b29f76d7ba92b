# tracker nodelet (rgbd_people_tracking/tracker): ~parameters with their defaults.
# Marked (live) ones are also in dynamic_reconfigure. The table in src/ros/parameters.cpp
# (docs/parameters.md) is the reference: test/python/test_stage_params.py checks this file against it.
fixed_frame: odom                # detections must come in this frame
# image_topic: image  # deprecated: remap `image` (launch/tracker.launch's image_topic) to the image
#                      /tracker/image draws on
max_image_pixels: 10000000   # larger images on `image` are refused
trail_length: 60                 # positions kept per trail in /tracker/markers
# Motion (UKF, constant velocity on the floor)
process_noise_acceleration: 1.0  # m/s^2
measurement_noise: 0.1           # m
initial_velocity_sigma: 1.0      # m/s
# Association: joint log-likelihood of motion, appearance and detector confidence
gate_distance: 9.21              # (live) squared Mahalanobis gate (chi-square, 2 dof, 99 %)
max_association_distance: 3.0    # (live) m: a track never takes a detection farther than this
motion_weight: 1.0               # (live)
appearance_weight: 1.0           # (live)
detector_weight: 1.0             # (live)
# Track management (seconds)
# Evidence of a detection: its classifier score rescaled (people_detector.h) to 0 at the
# classifier's reference threshold and 1 at a typical person; see tracker.h for the rules.
min_evidence_new_track: 0.0      # (live) an unassociated detection needs this to start a New track
min_mean_evidence_to_confirm: 0.25 # (live) mean evidence over evidence_window to confirm a New track
min_evidence_update: 0.1         # (live) weaker detections neither move nor keep alive a confirmed track
evidence_window: 1.0             # s: a track's mean evidence is taken over its detections this recent
min_distance_new_track: 0.2      # (live) m: no new track this close to an existing one
reidentify_probability: 0.9      # (live) a lost track takes back a look-alike detection outside its gate (1: never)
detections_to_confirm: 3
min_detection_rate_to_confirm: 0.5  # ... in at least this share of its sensor's frames since it started
detections_to_confirm_seen_whole: 2   # or this many, each showing the whole person ...
min_evidence_to_confirm_seen_whole: 0.5  # ... with at least this evidence
new_track_timeout: 0.5
occluded_after: 0.2
delete_after: 4.0                # (live) a person hidden this long (behind a cabinet) keeps the id
max_detection_delay: 0.5         # older frames than the newest minus this are dropped
max_time_jump: 0.5               # s: a frame stamped this far ahead of the clock (or behind its sensor's last) may be an outlier
time_jump_frames: 3              # consecutive frames of a sensor on a new timeline before it is followed (back: reset)
# Online AdaBoost appearance classifier per track
adaboost_weak_classifiers: 50    # pool size per track
adaboost_selectors: 10           # weak classifiers in each track's strong classifier
adaboost_feature_bank_size: 200  # colour-histogram features computed once per detection
adaboost_max_negatives: 10       # other detections of a frame a track learns from
random_seed: 1                   # features and pools are random but repeatable
# Input checks: detections failing them are skipped with a warning
duplicate_distance: 0.1          # m: two detections of one frame closer than this are one person
max_abs_coordinate: 1000.0       # m
max_person_height: 3.0           # m
max_detections_per_frame: 50     # more are refused: each track's nearest kept, then the most confident
max_tracks: 100                  # no new track while this many are alive
sensor_timeout: 1.0                # wall-clock s without detections before /diagnostics calls a sensor stale
predicted_box_timeout: 0.6       # s: a confirmed track unseen this long still gets a (thin) box where it is predicted (longer while a person seen in front hides it)
