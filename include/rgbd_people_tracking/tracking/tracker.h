// Multi-person tracker (paper 3.2): a UKF and an online AdaBoost colour classifier per track, and
// global detection-to-track association maximising a joint likelihood of motion, appearance and
// detector confidence.
//
// Per frame (one sensor, one time stamp), for track t and detection d with floor position z:
//   motion(t, d)     = -1/2 Mahalanobis^2(z; z_t, S_t) - 1/2 ln(det S_t / det R)
//                      the detection under the track's predicted measurement distribution N(z_t, S_t)
//                      (UKF, predicted to the frame's stamp), relative to a perfectly known track
//                      (S = R, the measurement noise); <= 0.
//   appearance(t, d) = ln(2 sigmoid(2 F_t(d))), F_t the track's boosted margin on the detection's
//                      colour-histogram features: 0 when the classifier has no opinion, up to ln 2
//                      when sure it is the track's person, strongly negative when sure it is not.
//   detector(d)      = ln(2 sigmoid(confidence)): 0 at the HOG decision boundary.
//   score(t, d)      = motion_weight * motion + appearance_weight * appearance + detector_weight * detector
// Pairs with Mahalanobis^2 > gate_distance or farther than max_association_distance (m) are
// forbidden. The assignment maximising the number of allowed pairs and then the sum of their scores
// is solved exactly (Hungarian method, linear_assignment.h). The detector term is the same for every
// track, so it only decides which of several detections competing for tracks win them.
//
// Appearance learning: each associated (or newly created) track's classifier takes its detection as
// a positive and up to adaboost_max_negatives other detections of the same frame (nearest first) as
// negatives. With appearance_weight = 0 the classifiers are neither trained nor evaluated.
//
// Track states (times are seconds since the last associated detection from any sensor, "unseen"):
//   (new)   an unassociated detection with confidence >= min_confidence_new_track, at least
//           min_distance_new_track from every track, starts a New track.
//   New -> Visible   after detections_to_confirm associated detections (the first included).
//   New -> deleted   when unseen > new_track_timeout.
//   Visible -> Occluded   when unseen >= occluded_after (predicted only, probably behind someone).
//   Occluded -> Visible   on the next associated detection.
//   Visible/Occluded -> deleted   when unseen > delete_after.
//
// Time: frames are processed as they arrive. A frame older than a track's filter (another sensor
// was processed first) is used as a lagged measurement: the UKF predicts where the person was at
// that stamp (motion model run backwards, plus the process noise over the lag) and corrects the
// current state, so no filter ever runs backwards. Frames older than the newest stamp by more than
// max_detection_delay are dropped with a warning. A sensor whose own stamps go back by more than
// max_detection_delay (a bag looping, a clock reset) resets the tracker with a warning; the other
// sensors' frames that still continue the old timeline are then dropped until their stamps jump
// back too, so a looping multi-sensor bag causes one reset. Track ids keep increasing across
// resets so that a consumer following an id never jumps to another person.
//
// Bad input (non-finite or absurd values, histograms of the wrong size, duplicates closer than
// duplicate_distance, frames without or with an unknown sensor frame) is skipped with one warning
// per frame; the other detections and the tracks are unaffected.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "rgbd_people_tracking/tracking/types.h"

namespace rgbd_people_tracking
{
struct TrackerParams
{
  // Motion model (constant velocity on the floor)
  double process_noise_acceleration = 1.0;  // m/s^2, white acceleration noise
  double measurement_noise = 0.1;           // m, detection position sigma
  double initial_velocity_sigma = 1.0;      // m/s
  // Association
  double gate_distance = 9.21;              // squared Mahalanobis gate (chi-square 2 dof, 99 %)
  double max_association_distance = 3.0;    // m: hard cap, so a long-predicted track cannot take a far detection;
                                            // a person hidden 2 s who turned back comes out 2 to 3 m from the prediction
  double motion_weight = 1.0;
  double appearance_weight = 1.0;
  double detector_weight = 1.0;
  // Track management
  double min_confidence_new_track = 0.5;    // detector score an unassociated detection needs to start a track
  double min_distance_new_track = 0.2;      // m: no new track this close to an existing one
  int detections_to_confirm = 3;            // consistent detections before a track leaves New
  double new_track_timeout = 0.5;           // s: a New track unseen this long is dropped
  double occluded_after = 0.2;              // s unseen before a Visible track is called Occluded
  double delete_after = 4.0;                // s unseen before a track is deleted (people stay 2.5 s behind a pillar)
  double max_detection_delay = 0.5;         // s: older detections (relative to the newest) are dropped
  // Input checks
  double duplicate_distance = 0.1;          // m: two detections of one frame closer than this are one person
  double max_abs_coordinate = 1000.0;       // m: detections farther from the origin are absurd
  double max_person_height = 3.0;           // m: taller (or negative) heights are absurd
  std::vector<std::string> sensor_frames;   // accepted sensor frames; empty: any non-empty name
  // Appearance
  int adaboost_weak_classifiers = 50;       // pool size per track
  int adaboost_selectors = 10;              // weak classifiers in each track's strong classifier
  int adaboost_feature_bank_size = 200;     // histogram features computed once per detection
  int adaboost_max_negatives = 10;          // other detections of a frame a track learns from
  unsigned int random_seed = 1;             // features and pools are random but repeatable
};

class Tracker
{
public:
  explicit Tracker(const TrackerParams& params = TrackerParams());
  ~Tracker();
  // Takes effect from the next frame; changing the AdaBoost sizes restarts every track's classifier.
  void setParams(const TrackerParams& params);
  const TrackerParams& params() const;

  // Warnings (dropped late detections, time going backwards, absurd values) go here, unthrottled;
  // the ROS wrapper throttles them. By default they are printed on stderr; an empty handler
  // silences them.
  void setWarningHandler(std::function<void(const std::string&)> handler);

  // One frame of one sensor (possibly no detections). Frames may arrive out of order across
  // sensors; time going backwards by more than max_detection_delay resets the tracker.
  void processFrame(double stamp, const std::string& sensor_frame, const std::vector<TrackerDetection>& detections);

  // Current tracks, predicted to `stamp` (>= the last processed stamp), deleted ones excluded,
  // sorted by id. State and times are evaluated at `stamp`.
  std::vector<TrackOutput> tracks(double stamp) const;
  std::vector<TrackOutput> tracks() const;  // at the newest processed stamp

  // Forgets every track and all time history (ids keep increasing).
  void reset();

  // The id the next new track gets. setNextTrackId continues a numbering from before (a restarted
  // tracker whose consumers may still follow the old ids); ids never decrease, so a smaller value
  // is ignored.
  int nextTrackId() const;
  void setNextTrackId(int id);

  // Counters for tests and diagnostics.
  struct Statistics
  {
    long frames_processed = 0;
    long frames_dropped = 0;        // older than max_detection_delay
    long resets = 0;                // time went backwards
    long detections_rejected = 0;   // invalid or duplicate
    long tracks_created = 0;
  };
  const Statistics& statistics() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};
}  // namespace rgbd_people_tracking
