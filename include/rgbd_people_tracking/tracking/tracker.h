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
// Appearance learning: each track updated by (or created from) a detection takes it as
// a positive and up to adaboost_max_negatives other detections of the same frame (nearest first) as
// negatives. With appearance_weight = 0 the classifiers are neither trained nor evaluated.
//
// Evidence: each detection carries `evidence`, its classifier score on one scale for every
// classifier (people_detector.h: 0 at the classifier's reference threshold, about 1 at a typical
// person; measured: the weakest real person of five_people.pcd 0.47 with either classifier, rendered
// people median 0.6 to 1.0, rendered furniture that reaches the classifier below 0). A track keeps
// the evidence of the detections that updated it over the last evidence_window seconds. Rules, and
// why:
//   start    any unassociated detection with evidence >= min_evidence_new_track (0: what the
//            detector publishes at its reference threshold) starts a New track. One frame's score
//            cannot tell a weak person from furniture (real people score lower than rendered ones:
//            the old rule, score >= 0.5 in one frame, never started 2 of the 5 real people), so
//            the decision is left to the confirmation.
//   confirm  New -> Visible once the track has detections_to_confirm detections and their MEAN
//            evidence over the window is >= min_mean_evidence_to_confirm (0.25, half way between
//            furniture, below 0, and the weakest real person, 0.47). A mean, not a sum of log-odds:
//            a static object seen in 300 identical frames would pile up evidence without bound,
//            while the mean of identical frames is that of one frame, so 300 frames of a cabinet
//            stay below the bound and 30 frames of a weakly scored standing person stay above it.
//            The detection count still asks for several consistent detections, and they must come
//            in at least min_detection_rate_to_confirm (0.5) of the frames of the track's sensor
//            since it started: a person in view is detected in most frames, while a static object
//            that HOG passes now and then (a cabinet's edge at 9 m: 3 detections in 30 frames, each
//            within new_track_timeout of the last) would otherwise confirm on a lucky mean.
//            Sooner: after detections_to_confirm_seen_whole (2) detections, at that rate, when each
//            showed the whole person (fully_visible: its box inside the image, its feet on the floor
//            in view) with evidence >= min_evidence_to_confirm_seen_whole (0.5, about the weakest
//            real person), so a person walking into plain view is output a frame sooner. Furniture
//            a passer-by makes person-like for a frame or two is not seen whole then (a coat rack in
//            `obstacles`: 0.31 and 0.83 with a person in front of its base) or scores lower, and
//            still needs the three detections and their mean.
//   update   a New track takes every associated detection (that is how it gathers evidence). A
//            confirmed track is moved and kept alive only by a detection with evidence >=
//            min_evidence_update (0.1) that keeps its window mean >= min_mean_evidence_to_confirm;
//            weaker ones are still assigned to it (so they start no duplicate), but it coasts. So
//            static furniture scoring just above the threshold cannot keep a track alive or pull
//            it off a person who went behind it (the track coasts, goes Occluded and is deleted
//            after delete_after), while a person who stands still keeps the track for as long as
//            they look like a person on average, however long that is. A weaker detection (evidence
//            above 0) still supports a track when it is the track's person by height (within
//            0.1 m, full-body detections) and by appearance (the track's classifier as sure as
//            re-identification needs, below): people standing side-on close to the camera score
//            just above the threshold for seconds; furniture does not look like the person it hid.
// The detector term of the association (above) still uses the raw confidence.
//
// Re-identification: a detection no track took (outside every gate) that lies within
// max_association_distance of a confirmed track missing its person in this frame, and that this
// track's classifier (trained on at least 10 detections) says is its person with
// probability sigmoid(2 F) >= reidentify_probability, is that person: the track jumps to it (its
// filter restarts there) instead of a new id starting. It recovers the people a motion gate loses:
// someone coming out from behind a person who passed close to the sensor, whose track that person's
// detections had pulled away (one cluster of two people touching in depth), or who turned back
// while hidden. Several candidates: the most probable.
//
// Track states (times are seconds since the last associated detection from any sensor, "unseen"):
//   (new)   an unassociated detection with evidence >= min_evidence_new_track, at least
//           min_distance_new_track from every track, starts a New track.
//   New -> Visible   when the confirmation rule above holds.
//   New -> deleted   when unseen > new_track_timeout.
//   Visible -> Occluded   when unseen >= occluded_after (predicted only, probably behind someone,
//                         or coasting past furniture whose detections it ignores).
//   Occluded -> Visible   on the next detection that updates it.
//   Visible/Occluded -> deleted   when unseen > delete_after.
//
// Time: frames are processed as they arrive. A frame older than a track's filter (another sensor
// was processed first) is used as a lagged measurement: the UKF predicts where the person was at
// that stamp (motion model run backwards, plus the process noise over the lag) and corrects the
// current state, so no filter ever runs backwards. Frames older than the newest stamp by more than
// max_detection_delay are dropped with a warning.
// A frame off the timeline - stamped more than max_time_jump ahead of the clock it was received by
// (offline, without a receive time: ahead of the newest frame), or more than max_time_jump before
// its own sensor's previous frame - is held, not processed. One such stamp (a frame 1 s late, a
// frame stamped days ahead) is an outlier: it is dropped with a warning when the sensor's next
// frame is back on the timeline, so it neither resets the tracker nor moves the newest stamp
// (which would make every later good frame look late). Only time_jump_frames consecutive frames
// of one sensor that continue each other on the new timeline confirm a jump: back (a bag looping,
// a clock reset) resets the tracker with a warning; ahead (a sensor clock running ahead of the
// receiver's, or offline a gap in the stream) is followed with a warning, the sensor's offset to
// the clock being kept. The held frames are then processed, so a confirmed jump loses no frame.
// After a reset the other sensors' frames that still continue the old timeline are dropped until
// their stamps jump back too, so a looping multi-sensor bag causes one reset. Track ids keep
// increasing across resets so that a consumer following an id never jumps to another person.
//
// Caps: at most max_detections_per_frame detections of a frame are used (for each track its
// nearest detection first, so that a flood cannot take people's identities away, then the most
// confident), and no track is started while max_tracks are alive; both are reported.
//
// Bad input (non-finite or absurd values, histograms of the wrong size, duplicates closer than
// duplicate_distance, frames without or with an unknown sensor frame) is skipped with one warning
// per frame; the other detections and the tracks are unaffected.
#pragma once

#include <cstddef>
#include <functional>
#include <limits>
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
  double gate_distance = 9.21;            // squared Mahalanobis gate (chi-square 2 dof, 99 %)
  double max_association_distance = 3.0;  // m: hard cap, so a long-predicted track cannot take a far detection;
                                          // a person hidden 2 s who turned back comes out 2 to 3 m from the prediction
  double motion_weight = 1.0;
  double appearance_weight = 1.0;
  double detector_weight = 1.0;
  // Track management
  // Evidence (detection evidence: 0 at the classifier's reference threshold, 1 at a typical person)
  double min_evidence_new_track = 0.0;         // an unassociated detection needs this to start a New track
  double min_mean_evidence_to_confirm = 0.25;  // mean over the window a New track needs to be confirmed
  double min_evidence_update = 0.1;            // a confirmed track ignores (coasts through) weaker detections
  double evidence_window = 1.0;                // s: the detections a track's mean evidence is taken over
  double min_distance_new_track = 0.2;         // m: no new track this close to an existing one
  double reidentify_probability = 0.9;         // a lost track takes back a look-alike detection (1: never)
  int detections_to_confirm = 3;               // associated detections before a track leaves New
  double min_detection_rate_to_confirm = 0.5;  // ... in at least this share of its sensor's frames since it started
  int detections_to_confirm_seen_whole = 2;    // or this many, when each showed the whole person ...
  double min_evidence_to_confirm_seen_whole = 0.5;  // ... scoring at least this
  double new_track_timeout = 0.5;                   // s: a New track unseen this long is dropped
  double occluded_after = 0.2;                      // s unseen before a Visible track is called Occluded
  double delete_after = 4.0;         // s unseen before a track is deleted (people stay 2.5 s behind a pillar)
  double max_detection_delay = 0.5;  // s: older detections (relative to the newest) are dropped
  // Time jumps (see above). Keep max_time_jump <= max_detection_delay: a frame ahead by less is
  // followed, and would make the next frames of the other sensors later than max_detection_delay.
  // Offline (no receive time), a stream slower than 1 / max_time_jump Hz needs a larger one.
  double max_time_jump = 0.5;  // s: a frame farther off the timeline is held as a possible outlier
  int time_jump_frames = 3;    // consecutive frames of one sensor on a new timeline that confirm a jump
  // Input checks
  double duplicate_distance = 0.1;         // m: two detections of one frame closer than this are one person
  double max_abs_coordinate = 1000.0;      // m: detections farther from the origin are absurd
  double max_person_height = 3.0;          // m: taller (or negative) heights are absurd
  std::vector<std::string> sensor_frames;  // accepted sensor frames; empty: any non-empty name
  // Caps against floods (a broken or hostile publisher): cost grows with detections x tracks, and
  // 500 detections a frame made 500 tracks and cut the output to 19 Hz. A camera sees only people
  // not hidden behind others: its 58 degree view is 8 m wide at 8 m, 16 people shoulder to shoulder
  // per row, so 50 leaves room for three loose rows; 100 tracks covers two such views.
  int max_detections_per_frame = 50;  // more are refused (see "Caps" above)
  int max_tracks = 100;               // no new track while this many are alive
  // Appearance
  int adaboost_weak_classifiers = 50;    // pool size per track
  int adaboost_selectors = 10;           // weak classifiers in each track's strong classifier
  int adaboost_feature_bank_size = 200;  // histogram features computed once per detection
  int adaboost_max_negatives = 10;       // other detections of a frame a track learns from
  unsigned int random_seed = 1;          // features and pools are random but repeatable
};

// What a warning is about, so that a consumer can throttle each kind on its own (a reset must not
// be hidden by a late frame logged just before it).
enum class TrackerWarning
{
  InvalidFrame,       // non-finite stamp, no or an unknown sensor frame
  LateFrame,          // older than max_detection_delay, or a single outlier stamp behind
  FutureFrame,        // a single outlier stamp ahead of the timeline
  StaleTimeline,      // after a reset, a frame still on the old timeline
  TimeJump,           // a confirmed jump ahead, followed
  Reset,              // a confirmed jump back: the tracker was reset
  InvalidDetections,  // detections skipped (absurd values, duplicates, bad histograms)
  TooManyDetections,  // more than max_detections_per_frame
  TooManyTracks,      // tracks not started because max_tracks are alive
};
constexpr int kTrackerWarningKinds = static_cast<int>(TrackerWarning::TooManyTracks) + 1;
const char* trackerWarningName(TrackerWarning kind);  // "late_frame", ...

class Tracker
{
public:
  explicit Tracker(const TrackerParams& params = TrackerParams());
  ~Tracker();
  // Takes effect from the next frame; changing the AdaBoost sizes restarts every track's classifier.
  void setParams(const TrackerParams& params);
  const TrackerParams& params() const;

  // Warnings (dropped late detections, time going backwards, absurd values) go here, unthrottled,
  // with their kind; the ROS wrapper throttles each kind. By default they are printed on stderr;
  // an empty handler (or nullptr) silences them.
  using WarningHandler = std::function<void(TrackerWarning kind, const std::string& message)>;
  void setWarningHandler(WarningHandler handler);

  // One frame of one sensor (possibly no detections). Frames may arrive out of order across
  // sensors; a frame off the timeline is held until confirmed or refused (see "Time" above).
  // receive_time: when it arrived, on the stamps' clock (ROS time); NaN when unknown (offline).
  void processFrame(double stamp, const std::string& sensor_frame, const std::vector<TrackerDetection>& detections,
                    double receive_time = std::numeric_limits<double>::quiet_NaN());

  // Current tracks, predicted to `stamp` (>= the last processed stamp), deleted ones excluded,
  // sorted by id. State and times are evaluated at `stamp`. An unseen track whose recent
  // detections stood still (under 0.3 m/s over their last 0.5 s) is output where it was last
  // seen, at zero velocity: a standing person hidden does not drift with the filter's velocity
  // noise (tracker.cpp, kStillSpeed).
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
    long frames_dropped = 0;       // older than max_detection_delay, outlier stamps, stale timeline
    long resets = 0;               // time went backwards (confirmed)
    long time_jumps_ahead = 0;     // confirmed jumps ahead, followed
    long detections_rejected = 0;  // invalid or duplicate
    long tracks_created = 0;
    long tracks_reidentified = 0;  // lost tracks that took back their person (re-identification)
    long detections_capped = 0;    // beyond max_detections_per_frame
    long tracks_refused = 0;       // not started because of max_tracks
  };
  const Statistics& statistics() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};
}  // namespace rgbd_people_tracking
