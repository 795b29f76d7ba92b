#include "rgbd_people_tracking/tracking/tracker.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>

#include "rgbd_people_tracking/tracking/linear_assignment.h"
#include "rgbd_people_tracking/tracking/online_adaboost.h"
#include "rgbd_people_tracking/tracking/unscented_kalman_filter.h"

namespace rgbd_people_tracking
{
namespace
{
// A track's height follows its detections with this rate (heights are noisy, people do not shrink).
constexpr double kHeightRate = 0.2;
// Detections a track's classifier must have learnt from before it may re-identify its person.
constexpr int kMinReidentifySamples = 10;
// m: a standing person's measured height varies by about a voxel (0.06 m) from frame to frame.
constexpr double kSameHeight = 0.1;
constexpr double kLog2 = 0.6931471805599453;
// A track unseen is output where it was last seen, not carried on by its velocity, when its
// positions at its detections over the last kStillWindow s (at least kMinStillSpan of them) moved
// slower than kStillSpeed: a person standing. Slower than anyone walks (0.5-1.5 m/s), and above
// how far a standing person's filtered position wanders in that time (on the tuning seeds 0.2, 0.3
// and 0.4 m/s did the same). The filter's velocity is not used for this: its steady-state sigma is
// 0.4 m/s at the default noises, and that noise carried hidden standing people's boxes off them
// within a second or two (tuning seeds 1072, 1088).
constexpr double kStillWindow = 0.5;   // s
constexpr double kMinStillSpan = 0.3;  // s
constexpr double kStillSpeed = 0.3;    // m/s

// A track's window of (stamp, value) at its detections: drops those older than `oldest_kept`,
// keeping at least the newest.
template <typename Value>
void dropOlderThan(std::deque<std::pair<double, Value>>& window, double oldest_kept)
{
  while (window.size() > 1 && window.front().first < oldest_kept)
    window.pop_front();
}

// ln(2 sigmoid(x)): 0 at x = 0, -> ln 2 for large x, ~ x for very negative x.
double logTwiceSigmoid(double x)
{
  const double log_sigmoid = x > 0.0 ? -std::log1p(std::exp(-x)) : x - std::log1p(std::exp(x));
  return kLog2 + log_sigmoid;
}

OnlineAdaBoostParams boostParams(const TrackerParams& p)
{
  OnlineAdaBoostParams b;
  b.weak_classifiers = p.adaboost_weak_classifiers;
  b.selectors = p.adaboost_selectors;
  return b;
}

std::string formatFixed(double value)
{
  std::ostringstream s;
  s << std::fixed << std::setprecision(3) << value;
  return s.str();
}
}  // namespace

const char* trackerWarningName(TrackerWarning kind)
{
  switch (kind)
  {
    case TrackerWarning::InvalidFrame:
      return "invalid_frame";
    case TrackerWarning::LateFrame:
      return "late_frame";
    case TrackerWarning::FutureFrame:
      return "future_frame";
    case TrackerWarning::StaleTimeline:
      return "stale_timeline";
    case TrackerWarning::TimeJump:
      return "time_jump";
    case TrackerWarning::Reset:
      return "reset";
    case TrackerWarning::InvalidDetections:
      return "invalid_detections";
    case TrackerWarning::TooManyDetections:
      return "too_many_detections";
    case TrackerWarning::TooManyTracks:
      return "too_many_tracks";
  }
  return "unknown";
}

struct Tracker::Impl
{
  struct Track
  {
    int id = 0;
    TrackState state = TrackState::New;
    UnscentedKalmanFilter filter;
    double filter_time = 0.0;
    double created = 0.0;
    double last_detection_time = 0.0;
    int detections = 0;
    int frames_while_new = 0;  // frames of its sensor since it started, while New (for the detection rate)
    // The lowest evidence of its detections while New, -infinity once one did not show the whole person.
    double weakest_whole_while_new = std::numeric_limits<double>::infinity();
    // (stamp, evidence) of the detections associated within the last evidence_window seconds.
    std::deque<std::pair<double, double>> recent_evidence;
    double height = 0.0;
    bool truncated = false;  // the last associated detection was
    double confidence = 0.0;
    std::unique_ptr<OnlineAdaBoost> classifier;
    bool associated_in_last_frame = false;
    std::string sensor_frame;
    ImageBox box;
    // (stamp, filtered position) at the detections of the last kStillWindow s.
    std::deque<std::pair<double, Eigen::Vector2d>> recent_positions;
    // Per frame: the predicted measurement at the frame's stamp.
    UnscentedKalmanFilter::MeasurementPrediction prediction;
  };

  // A detection that passed the checks, with its appearance features (empty without a histogram).
  struct ValidDetection
  {
    const TrackerDetection* detection;
    std::vector<float> features;
  };

  // A frame off the timeline, held until its sensor confirms the jump or returns to the timeline.
  struct HeldFrame
  {
    double stamp;
    std::vector<TrackerDetection> detections;
    TrackerWarning kind;  // LateFrame (behind) or FutureFrame (ahead), if it turns out an outlier
    std::string offset;   // "1.000 s before this sensor's previous frame", for that warning
  };
  enum class Jump
  {
    None,
    Back,
    Ahead
  };

  TrackerParams params;
  WarningHandler warn = [](TrackerWarning kind, const std::string& message)
  { std::cerr << "[tracker] " << trackerWarningName(kind) << ": " << message << std::endl; };
  std::vector<Track> tracks;
  int next_id = 1;
  bool has_time = false;
  double newest_stamp = 0.0;
  std::map<std::string, double> sensor_last_stamp;
  // After a reset caused by one sensor's clock going back, the other sensors' newest stamps from
  // before it: their frames that still continue the old timeline are dropped until they jump back
  // too, so that several sensors of a looping bag cause one reset, not one each.
  std::map<std::string, double> stale_sensor_stamp;
  std::map<std::string, std::vector<HeldFrame>> held_frames;       // per sensor, in arrival order
  double receive_time = std::numeric_limits<double>::quiet_NaN();  // of the frame being admitted
  std::map<std::string, double> sensor_clock_offset;               // confirmed jumps ahead of the receiving clock
  HistogramFeatureBank feature_bank;                               // built from the first histogram seen
  Statistics statistics;
  // Scratch of learnAppearance, kept so that learning allocates nothing per track and frame:
  // (squared distance to the positive, index in the frame) of the candidate negatives.
  std::vector<std::pair<double, size_t>> negative_candidates;

  explicit Impl(const TrackerParams& p) : params(p) {}

  void resetState()
  {
    tracks.clear();
    has_time = false;
    newest_stamp = 0.0;
    sensor_last_stamp.clear();
    stale_sensor_stamp.clear();
    held_frames.clear();
    sensor_clock_offset.clear();
  }

  std::unique_ptr<OnlineAdaBoost> makeClassifier(int id) const
  {
    return std::make_unique<OnlineAdaBoost>(params.adaboost_feature_bank_size, boostParams(params),
                                            params.random_seed * 2654435761u + static_cast<unsigned>(id));
  }

  // Position the track had at `stamp` (its filter may be ahead of it).
  Eigen::Vector2d positionAt(const Track& track, double stamp) const
  {
    const double lag = std::max(track.filter_time - stamp, 0.0);
    return track.filter.position() - lag * track.filter.velocity();
  }

  // After a reset: false (and a warning) for a frame of a sensor still on the old timeline.
  bool leftOldTimeline(double stamp, const std::string& sensor_frame)
  {
    auto stale = stale_sensor_stamp.find(sensor_frame);
    if (stale == stale_sensor_stamp.end())
      return true;
    if (stamp >= stale->second - params.max_detection_delay)
    {
      warn(TrackerWarning::StaleTimeline, "dropping a frame of '" + sensor_frame + "' at " + formatFixed(stamp) +
                                              " s: it continues the timeline from before the tracker was reset");
      stale->second = std::max(stale->second, stamp);
      ++statistics.frames_dropped;
      return false;
    }
    stale_sensor_stamp.erase(stale);  // this sensor has jumped back as well
    return true;
  }

  // How far ahead of the receiving clock a sensor's stamps were confirmed to run (a skewed clock).
  double clockOffset(const std::string& sensor_frame) const
  {
    auto offset = sensor_clock_offset.find(sensor_frame);
    return offset == sensor_clock_offset.end() ? 0.0 : offset->second;
  }

  // Ahead of the receiving clock (a slow or paused stream is not), or of the newest frame offline.
  Jump jumpOf(double stamp, const std::string& sensor_frame) const
  {
    if (std::isfinite(receive_time) ? stamp > receive_time + clockOffset(sensor_frame) + params.max_time_jump
                                    : has_time && stamp > newest_stamp + params.max_time_jump)
      return Jump::Ahead;
    auto last = sensor_last_stamp.find(sensor_frame);
    if (last != sensor_last_stamp.end() && stamp < last->second - params.max_time_jump)
      return Jump::Back;
    return Jump::None;
  }

  // Older than the newest frame by more than max_detection_delay: dropped with a warning.
  bool late(double stamp, const std::string& sensor_frame)
  {
    if (!has_time || stamp >= newest_stamp - params.max_detection_delay)
      return false;
    warn(TrackerWarning::LateFrame, "dropping a frame of '" + sensor_frame + "' at " + formatFixed(stamp) +
                                        " s: " + formatFixed(newest_stamp - stamp) +
                                        " s older than the newest frame (max_detection_delay " +
                                        formatFixed(params.max_detection_delay) + " s)");
    auto last = sensor_last_stamp.find(sensor_frame);
    if (last == sensor_last_stamp.end())
      sensor_last_stamp.emplace(sensor_frame, stamp);
    else
      last->second = std::max(last->second, stamp);
    ++statistics.frames_dropped;
    return true;
  }

  void dropOutlier(const HeldFrame& frame, const std::string& sensor_frame)
  {
    warn(frame.kind, "dropping a frame of '" + sensor_frame + "' at " + formatFixed(frame.stamp) +
                         " s: " + frame.offset + " (max_time_jump " + formatFixed(params.max_time_jump) +
                         " s), a single outlier stamp; " + std::to_string(params.time_jump_frames) +
                         " consecutive frames on a new timeline would be followed");
    ++statistics.frames_dropped;
  }

  // The sensor's next frame is on the timeline: its held frames were outliers, unless the timeline
  // has come to them meanwhile (another sensor confirmed the same jump ahead).
  std::vector<HeldFrame> settleHeldFrames(const std::string& sensor_frame)
  {
    std::vector<HeldFrame> usable;
    auto held = held_frames.find(sensor_frame);
    if (held == held_frames.end())
      return usable;
    for (HeldFrame& frame : held->second)
    {
      if (jumpOf(frame.stamp, sensor_frame) != Jump::None)
        dropOutlier(frame, sensor_frame);
      else if (!late(frame.stamp, sensor_frame))
        usable.push_back(std::move(frame));
    }
    held_frames.erase(held);
    return usable;
  }

  // Holds a frame off the timeline; returns the held frames once time_jump_frames consecutive ones
  // continue each other (after resetting the tracker for a jump back), else nothing.
  std::vector<HeldFrame> holdFrame(double stamp, const std::string& sensor_frame,
                                   const std::vector<TrackerDetection>& detections, Jump jump)
  {
    std::vector<HeldFrame>& held = held_frames[sensor_frame];
    const bool continues = !held.empty() && stamp >= held.back().stamp - params.max_detection_delay &&
                           stamp <= held.back().stamp + params.max_time_jump;
    if (!held.empty() && !continues)
    {
      for (const HeldFrame& frame : held)
        dropOutlier(frame, sensor_frame);
      held.clear();
    }
    const bool clock = std::isfinite(receive_time);
    const double last = jump == Jump::Back ? sensor_last_stamp.at(sensor_frame)
                        : clock            ? receive_time + clockOffset(sensor_frame)
                                           : newest_stamp;
    held.push_back({stamp, detections, jump == Jump::Back ? TrackerWarning::LateFrame : TrackerWarning::FutureFrame,
                    jump == Jump::Back ? formatFixed(last - stamp) + " s before this sensor's previous frame"
                                       : formatFixed(stamp - last) + (clock ? " s ahead of the clock it was received by"
                                                                            : " s after the newest frame")});
    if (static_cast<int>(held.size()) < std::max(params.time_jump_frames, 1))
      return {};
    std::vector<HeldFrame> confirmed = std::move(held);
    held_frames.erase(sensor_frame);
    const std::string frames = std::to_string(confirmed.size()) + " consecutive frames";
    if (jump == Jump::Back)
    {
      warn(TrackerWarning::Reset, "time went backwards by " + formatFixed(last - confirmed.front().stamp) +
                                      " s on sensor '" + sensor_frame + "' (bag looping or clock reset; " + frames +
                                      "): resetting the tracker (" + std::to_string(tracks.size()) +
                                      " tracks dropped)");
      std::map<std::string, double> others = sensor_last_stamp;
      others.erase(sensor_frame);
      resetState();
      stale_sensor_stamp = std::move(others);
      ++statistics.resets;
    }
    else
    {
      // The clock is the confirming (last) frame's receive time; offline, the newest before the first.
      const double ahead = (clock ? confirmed.back().stamp : confirmed.front().stamp) - last;
      warn(TrackerWarning::TimeJump, "the stamps of sensor '" + sensor_frame + "' jumped " + formatFixed(ahead) +
                                         (clock ? " s ahead of the clock they are received by (" : " s ahead (") +
                                         frames +
                                         "): following them; tracks unseen longer than delete_after are "
                                         "deleted");
      if (clock)
        sensor_clock_offset[sensor_frame] = ahead + clockOffset(sensor_frame);
      ++statistics.time_jumps_ahead;
    }
    return confirmed;
  }

  // Admits a frame on the timeline: returns the frames to process now, in order (held frames of
  // its sensor that turned out good, then it), or none when it is dropped or held.
  std::vector<HeldFrame> admitFrame(double stamp, const std::string& sensor_frame,
                                    const std::vector<TrackerDetection>& detections)
  {
    if (!leftOldTimeline(stamp, sensor_frame))
      return {};
    const Jump jump = jumpOf(stamp, sensor_frame);
    if (jump != Jump::None)
      return holdFrame(stamp, sensor_frame, detections, jump);
    std::vector<HeldFrame> admitted = settleHeldFrames(sensor_frame);
    if (!late(stamp, sensor_frame))
      admitted.push_back({stamp, detections, TrackerWarning::LateFrame, {}});
    return admitted;
  }

  // Why a detection cannot be used ("" when it can), apart from its colour histogram.
  std::string detectionProblem(const TrackerDetection& d, double stamp, const std::string& sensor_frame) const
  {
    if (!d.position.allFinite())
      return "non-finite position";
    if (d.position.cwiseAbs().maxCoeff() > params.max_abs_coordinate)
      return "position (" + formatFixed(d.position.x()) + ", " + formatFixed(d.position.y()) +
             ") farther than max_abs_coordinate";
    if (!std::isfinite(d.height) || d.height < 0.0 || d.height > params.max_person_height)
      return "height " + std::to_string(d.height) + " m outside [0, max_person_height]";
    if (!std::isfinite(d.confidence))
      return "non-finite confidence";
    if (!std::isfinite(d.evidence))
      return "non-finite evidence";
    if (!d.sensor_frame.empty() && d.sensor_frame != sensor_frame)
      return "sensor_frame '" + d.sensor_frame + "' differs from the frame's '" + sensor_frame + "'";
    if (d.stamp != 0.0 && !(std::abs(d.stamp - stamp) <= 1e-3))
      return "stamp " + formatFixed(d.stamp) + " differs from the frame's " + formatFixed(stamp);
    return "";
  }

  // The appearance features of a detection's colour histogram (none without one), or why the
  // histogram cannot be used. The first histogram seen sizes the feature bank.
  std::string appearanceFeatures(const TrackerDetection& d, std::vector<float>& features)
  {
    if (d.color_histogram.empty())
      return "";
    bool finite_non_negative = true;
    double mass = 0.0;
    for (float bin : d.color_histogram)
    {
      finite_non_negative = finite_non_negative && std::isfinite(bin) && bin >= 0.0f;
      mass += bin;
    }
    if (!finite_non_negative)
      return "colour histogram has negative or non-finite bins";
    if (!(mass > 0.0))
      return "colour histogram is all zero";
    if (feature_bank.empty())
      feature_bank = HistogramFeatureBank(static_cast<int>(d.color_histogram.size()), params.adaboost_feature_bank_size,
                                          params.random_seed);
    if (static_cast<int>(d.color_histogram.size()) != feature_bank.histogramSize())
      return "colour histogram has " + std::to_string(d.color_histogram.size()) + " bins, expected " +
             std::to_string(feature_bank.histogramSize());
    if (params.appearance_weight > 0.0)
      feature_bank.compute(d.color_histogram, features);
    return "";
  }

  // Duplicate merging: of two detections closer than duplicate_distance the more confident stays.
  // Returns how many were merged away.
  int mergeDuplicates(std::vector<ValidDetection>& valid) const
  {
    std::vector<char> keep(valid.size(), 1);
    int duplicates = 0;
    for (size_t i = 0; i < valid.size(); ++i)
      for (size_t j = i + 1; j < valid.size() && keep[i]; ++j)
      {
        if (!keep[j])
          continue;
        if ((valid[i].detection->position - valid[j].detection->position).norm() < params.duplicate_distance)
        {
          const bool drop_i = valid[j].detection->confidence > valid[i].detection->confidence;
          keep[drop_i ? i : j] = 0;
          ++duplicates;
        }
      }
    if (duplicates > 0)
    {
      std::vector<ValidDetection> unique;
      for (size_t i = 0; i < valid.size(); ++i)
        if (keep[i])
          unique.push_back(std::move(valid[i]));
      valid.swap(unique);
    }
    return duplicates;
  }

  // Checks every detection, caps their number and merges duplicates; returns the usable ones and
  // reports the rest in one warning.
  std::vector<ValidDetection> validate(double stamp, const std::string& sensor_frame,
                                       const std::vector<TrackerDetection>& detections)
  {
    std::vector<ValidDetection> valid;
    valid.reserve(detections.size());
    std::ostringstream problems;
    int rejected = 0;
    for (size_t i = 0; i < detections.size(); ++i)
    {
      ValidDetection v{&detections[i], {}};
      std::string problem = detectionProblem(detections[i], stamp, sensor_frame);
      if (problem.empty())
        problem = appearanceFeatures(detections[i], v.features);
      if (problem.empty())
        valid.push_back(std::move(v));
      else
        problems << (rejected++ ? "; " : "") << "detection " << i << ": " << problem;
    }

    capDetections(valid, stamp, sensor_frame);

    const int duplicates = mergeDuplicates(valid);
    if (duplicates > 0)
      problems << (rejected ? "; " : "") << duplicates << " duplicate detection(s) closer than "
               << params.duplicate_distance << " m merged";
    if (rejected + duplicates > 0)
    {
      statistics.detections_rejected += rejected + duplicates;
      warn(TrackerWarning::InvalidDetections, "frame of '" + sensor_frame + "' at " + formatFixed(stamp) +
                                                  " s: skipped " + std::to_string(rejected + duplicates) + " of " +
                                                  std::to_string(detections.size()) + " detections (" + problems.str() +
                                                  ")");
    }
    return valid;
  }

  // Over max_detections_per_frame: keeps for each track its nearest detection within
  // max_association_distance, so that a flood cannot take the people being tracked away from their
  // tracks, then the most confident ones (what the detector believes most); the order is kept.
  void capDetections(std::vector<ValidDetection>& valid, double stamp, const std::string& sensor_frame)
  {
    const size_t cap = static_cast<size_t>(std::max(params.max_detections_per_frame, 0));
    if (valid.size() <= cap)
      return;
    std::vector<char> keep(valid.size(), 0);
    size_t kept = 0;
    for (size_t t = 0; t < tracks.size() && kept < cap; ++t)
    {
      const Eigen::Vector2d position = positionAt(tracks[t], stamp);
      double nearest_distance = params.max_association_distance;
      size_t nearest = valid.size();
      for (size_t j = 0; j < valid.size(); ++j)
      {
        const double distance = (valid[j].detection->position - position).norm();
        if (!keep[j] && distance < nearest_distance)
        {
          nearest_distance = distance;
          nearest = j;
        }
      }
      if (nearest < valid.size())
      {
        keep[nearest] = 1;
        ++kept;
      }
    }
    std::vector<size_t> by_confidence;
    for (size_t j = 0; j < valid.size(); ++j)
      if (!keep[j])
        by_confidence.push_back(j);
    std::stable_sort(by_confidence.begin(), by_confidence.end(),
                     [&](size_t a, size_t b)
                     { return valid[a].detection->confidence > valid[b].detection->confidence; });
    for (size_t k = 0; k < by_confidence.size() && kept < cap; ++k, ++kept)
      keep[by_confidence[k]] = 1;
    std::vector<ValidDetection> capped;
    capped.reserve(cap);
    for (size_t j = 0; j < valid.size(); ++j)
      if (keep[j])
        capped.push_back(std::move(valid[j]));
    const size_t refused = valid.size() - capped.size();
    statistics.detections_capped += static_cast<long>(refused);
    warn(TrackerWarning::TooManyDetections,
         "frame of '" + sensor_frame + "' at " + formatFixed(stamp) + " s: " + std::to_string(valid.size()) +
             " valid detections, more than max_detections_per_frame (" + std::to_string(cap) + "); refused " +
             std::to_string(refused) + " (kept each track's nearest, then the most confident)");
    valid.swap(capped);
  }

  void reportRefusedTracks(int refused, double stamp, const std::string& sensor_frame)
  {
    if (refused == 0)
      return;
    statistics.tracks_refused += refused;
    warn(TrackerWarning::TooManyTracks,
         "frame of '" + sensor_frame + "' at " + formatFixed(stamp) + " s: " + std::to_string(refused) +
             " new track(s) not started, max_tracks (" + std::to_string(params.max_tracks) + ") are alive");
  }

  // Track expiry: a track unseen for longer than delete_after (a New one: new_track_timeout) at
  // `now` is gone; a Visible one unseen for occluded_after is Occluded.
  bool expired(const Track& t, double now) const
  {
    const double unseen = now - t.last_detection_time;
    return unseen > params.delete_after || (t.state == TrackState::New && unseen > params.new_track_timeout);
  }
  bool occluded(const Track& t, double now) const
  {
    return t.state == TrackState::Visible && now - t.last_detection_time >= params.occluded_after;
  }

  // Deletes the expired tracks and marks the occluded ones, as of `now`.
  void expireTracks(double now)
  {
    tracks.erase(std::remove_if(tracks.begin(), tracks.end(), [&](const Track& t) { return expired(t, now); }),
                 tracks.end());
    for (Track& t : tracks)
      if (occluded(t, now))
        t.state = TrackState::Occluded;
  }

  double logDetMeasurementNoise() const
  {
    const double variance = std::max(params.measurement_noise * params.measurement_noise, 1e-10);
    return 2.0 * std::log(variance);
  }

  // Trains `track`'s classifier: detection `positive` of `valid`, and the nearest others as negatives.
  void learnAppearance(Track& track, size_t positive, const std::vector<ValidDetection>& valid)
  {
    if (params.appearance_weight <= 0.0 || valid[positive].features.empty() || !track.classifier)
      return;
    std::vector<std::pair<double, size_t>>& others = negative_candidates;
    others.clear();
    for (size_t j = 0; j < valid.size(); ++j)
      if (j != positive && !valid[j].features.empty())
        others.emplace_back((valid[j].detection->position - valid[positive].detection->position).squaredNorm(), j);
    const size_t negatives = std::min(others.size(), static_cast<size_t>(std::max(params.adaboost_max_negatives, 0)));
    std::partial_sort(others.begin(), others.begin() + negatives, others.end());
    // The positive weighs as much as all negatives together, so the boosting errors stay balanced.
    track.classifier->update(valid[positive].features.data(), true, std::max<double>(1.0, negatives));
    for (size_t k = 0; k < negatives; ++k)
      track.classifier->update(valid[others[k].second].features.data(), false);
  }

  // Evidence bookkeeping (tracker.h, "Evidence"): the window of a track's recent detections, up to
  // its newest detection (call after last_detection_time is updated).
  void recordEvidence(Track& track, double stamp, double evidence) const
  {
    track.recent_evidence.emplace_back(stamp, evidence);
    dropOlderThan(track.recent_evidence, track.last_detection_time - params.evidence_window);
  }

  // Mean evidence of the track's window, with `extra` more detections of evidence `extra_evidence`.
  static double meanEvidence(const Track& track, int extra = 0, double extra_evidence = 0.0)
  {
    const size_t count = track.recent_evidence.size() + static_cast<size_t>(extra);
    if (count == 0)
      return 0.0;
    double sum = extra * extra_evidence;
    for (const auto& e : track.recent_evidence)
      sum += e.second;
    return sum / static_cast<double>(count);
  }

  static void recordWholeEvidence(Track& track, const TrackerDetection& d)
  {
    track.weakest_whole_while_new = std::min(track.weakest_whole_while_new,
                                             d.fully_visible ? d.evidence : -std::numeric_limits<double>::infinity());
  }

  // A New track becomes a person once it has been seen in most of its sensor's frames, and either
  // often enough with detections that on average over the window look like one, or, sooner, when
  // each detection showed the whole person scoring like one (tracker.h, "confirm").
  bool confirmable(const Track& track) const
  {
    if (!(track.detections >= params.min_detection_rate_to_confirm * track.frames_while_new))
      return false;
    if (track.detections >= params.detections_to_confirm_seen_whole &&
        track.weakest_whole_while_new >= params.min_evidence_to_confirm_seen_whole)
      return true;
    return track.detections >= params.detections_to_confirm &&
           meanEvidence(track) >= params.min_mean_evidence_to_confirm;
  }

  // Whether an associated detection may move a track and keep it alive. New tracks take every
  // detection (that is how they gather evidence). A confirmed track takes a detection only if it is
  // not weak itself and keeps the track's mean evidence at the confirmation bound: detections of
  // static furniture (just above the classifier's threshold) then cannot keep a track alive or pull
  // it away from a person who went behind the furniture; the track coasts and is deleted unseen.
  //
  // A weak detection that is the track's person by height and by appearance (the model as sure as
  // re-identification needs) still supports it: a person standing still, side-on or with the head at
  // the image's top, scores low with HOG for seconds. Furniture where a person went out of sight is
  // seldom as tall as them and does not look like them (its candidates were the model's negatives).
  bool supportsTrack(const Track& track, const ValidDetection& v) const
  {
    if (track.state == TrackState::New)
      return true;
    const double evidence = v.detection->evidence;
    if (evidence >= params.min_evidence_update &&
        meanEvidence(track, 1, evidence) >= params.min_mean_evidence_to_confirm)
      return true;
    return evidence > 0.0 && !v.detection->truncated && !track.truncated &&
           std::abs(v.detection->height - track.height) <= kSameHeight && isTracksPersonByAppearance(track, v);
  }

  // sigmoid(2 F) >= reidentify_probability  <=>  F >= logit(p) / 2, for the track's classifier F.
  double reidentifyMargin() const
  {
    const double p = std::max(params.reidentify_probability, 0.5);
    return 0.5 * std::log(p / (1.0 - p));
  }

  bool isTracksPersonByAppearance(const Track& track, const ValidDetection& v) const
  {
    return params.appearance_weight > 0.0 && params.reidentify_probability < 1.0 && !v.features.empty() &&
           track.classifier && track.classifier->samples() >= kMinReidentifySamples &&
           track.classifier->margin(v.features.data()) >= reidentifyMargin();
  }

  // Returns whether the detection updated the track (see supportsTrack).
  bool associate(Track& track, const ValidDetection& v, double stamp, const std::string& sensor_frame)
  {
    if (!supportsTrack(track, v))
      return false;
    track.filter.update(v.detection->position, track.prediction);
    recordDetection(track, *v.detection, stamp, sensor_frame);
    return true;
  }

  // A re-identified track (tracker.h): its filter restarts at the detection, as a new track's does.
  void relocate(Track& track, const ValidDetection& v, double stamp, const std::string& sensor_frame)
  {
    startFilterAt(track, v.detection->position, stamp);
    track.recent_positions.clear();  // where it was before is another place
    recordDetection(track, *v.detection, stamp, sensor_frame);
    ++statistics.tracks_reidentified;
  }

  // The filter at `position`, still, with the initial uncertainty (a new or re-identified track).
  void startFilterAt(Track& track, const Eigen::Vector2d& position, double stamp) const
  {
    track.filter.initialize(position, params.measurement_noise, params.initial_velocity_sigma);
    track.filter_time = stamp;
  }

  static void recordPosition(Track& track, double stamp)
  {
    track.recent_positions.emplace_back(stamp, track.filter.position());
    dropOlderThan(track.recent_positions, stamp - kStillWindow);
  }

  // Standing, by its positions at its recent detections (kStillSpeed above).
  static bool standing(const Track& track)
  {
    if (track.recent_positions.size() < 2)
      return false;
    const auto& [first_stamp, first] = track.recent_positions.front();
    const auto& [last_stamp, last] = track.recent_positions.back();
    const double span = last_stamp - first_stamp;
    return span >= kMinStillSpan && (last - first).norm() < kStillSpeed * span;
  }

  void recordDetection(Track& track, const TrackerDetection& d, double stamp, const std::string& sensor_frame)
  {
    track.last_detection_time = std::max(track.last_detection_time, stamp);
    recordPosition(track, stamp);
    ++track.detections;
    recordEvidence(track, stamp, d.evidence);
    if (track.state == TrackState::New)
      recordWholeEvidence(track, d);
    // A truncated detection's height is only what is in view: the person is at least that tall.
    track.height =
        d.truncated ? std::max(track.height, d.height) : track.height + kHeightRate * (d.height - track.height);
    track.truncated = d.truncated;
    track.confidence = d.confidence;
    track.associated_in_last_frame = true;
    track.sensor_frame = sensor_frame;
    track.box = d.box;
    if (track.state == TrackState::Occluded || (track.state == TrackState::New && confirmable(track)))
      track.state = TrackState::Visible;
  }

  void startTrack(const ValidDetection& v, double stamp, const std::string& sensor_frame)
  {
    const TrackerDetection& d = *v.detection;
    Track track;
    track.id = next_id++;
    track.filter = UnscentedKalmanFilter(params.process_noise_acceleration, params.measurement_noise);
    startFilterAt(track, d.position, stamp);
    track.created = stamp;
    track.last_detection_time = stamp;
    track.detections = 1;
    track.frames_while_new = 1;
    recordPosition(track, stamp);
    recordEvidence(track, stamp, d.evidence);
    recordWholeEvidence(track, d);
    track.height = d.height;
    track.truncated = d.truncated;
    track.confidence = d.confidence;
    track.classifier = makeClassifier(track.id);
    track.associated_in_last_frame = true;
    track.sensor_frame = sensor_frame;
    track.box = d.box;
    track.state = TrackState::New;
    if (confirmable(track))
      track.state = TrackState::Visible;
    tracks.push_back(std::move(track));
    ++statistics.tracks_created;
  }

  void processFrame(double stamp, const std::string& sensor_frame, const std::vector<TrackerDetection>& detections,
                    double frame_receive_time)
  {
    receive_time = frame_receive_time;
    if (!std::isfinite(stamp))
    {
      warn(TrackerWarning::InvalidFrame, "ignoring a frame of '" + sensor_frame + "' with a non-finite stamp");
      return;
    }
    if (sensor_frame.empty())
    {
      warn(TrackerWarning::InvalidFrame, "ignoring a frame at " + formatFixed(stamp) + " s with no sensor frame");
      return;
    }
    if (!params.sensor_frames.empty() &&
        std::find(params.sensor_frames.begin(), params.sensor_frames.end(), sensor_frame) == params.sensor_frames.end())
    {
      warn(TrackerWarning::InvalidFrame,
           "ignoring a frame of unknown sensor '" + sensor_frame + "' (not in sensor_frames)");
      return;
    }
    for (const HeldFrame& frame : admitFrame(stamp, sensor_frame, detections))
      processAdmittedFrame(frame.stamp, sensor_frame, frame.detections);
  }

  // A frame on the timeline, in named steps.
  void processAdmittedFrame(double stamp, const std::string& sensor_frame,
                            const std::vector<TrackerDetection>& detections)
  {
    advanceClock(stamp, sensor_frame);
    const std::vector<ValidDetection> valid = validate(stamp, sensor_frame, detections);
    expireTracks(newest_stamp);
    predictTracks(stamp);
    for (Track& t : tracks)
      if (t.state == TrackState::New && t.sensor_frame == sensor_frame)
        ++t.frames_while_new;
    std::vector<int> track_of_detection = assign(associationCosts(valid), valid.size());
    updateAssociatedTracks(track_of_detection, valid, stamp, sensor_frame);
    reidentifyLostTracks(track_of_detection, valid, stamp, sensor_frame);
    startNewTracks(track_of_detection, valid, stamp, sensor_frame);
  }

  void advanceClock(double stamp, const std::string& sensor_frame)
  {
    has_time = true;
    newest_stamp = std::max(newest_stamp, stamp);
    double& last_stamp = sensor_last_stamp.emplace(sensor_frame, stamp).first->second;
    last_stamp = std::max(last_stamp, stamp);
    ++statistics.frames_processed;
  }

  // Prediction: every track to the frame's stamp, or a lagged measurement when the track is ahead.
  void predictTracks(double stamp)
  {
    for (Track& t : tracks)
    {
      t.associated_in_last_frame = false;
      if (stamp > t.filter_time)
      {
        t.filter.predict(stamp - t.filter_time);
        t.filter_time = stamp;
      }
      t.prediction = t.filter.predictMeasurement(t.filter_time - stamp);
    }
  }

  // Association costs: the negative joint log-likelihood (motion, appearance, detector confidence)
  // of every track (row) and detection (column); infinite outside the gate.
  Eigen::MatrixXd associationCosts(const std::vector<ValidDetection>& valid) const
  {
    const int rows = static_cast<int>(tracks.size()), cols = static_cast<int>(valid.size());
    Eigen::MatrixXd cost(rows, cols);
    if (rows == 0 || cols == 0)
      return cost;
    const double inf = std::numeric_limits<double>::infinity();
    const double log_det_r = logDetMeasurementNoise();
    const double max_distance_squared = params.max_association_distance * params.max_association_distance;
    std::vector<double> detector_term(cols);
    for (int j = 0; j < cols; ++j)
      detector_term[j] = logTwiceSigmoid(valid[j].detection->confidence);
    for (int i = 0; i < rows; ++i)
    {
      const Track& t = tracks[i];
      for (int j = 0; j < cols; ++j)
      {
        const Eigen::Vector2d& z = valid[j].detection->position;
        const double d2 = t.prediction.mahalanobisSquared(z);
        if (!(d2 <= params.gate_distance) || (z - t.prediction.mean).squaredNorm() > max_distance_squared)
        {
          cost(i, j) = inf;
          continue;
        }
        const double motion = -0.5 * d2 - 0.5 * (t.prediction.log_det_covariance - log_det_r);
        double appearance = 0.0;
        if (params.appearance_weight > 0.0 && !valid[j].features.empty() && t.classifier && t.classifier->samples() > 0)
          appearance = logTwiceSigmoid(2.0 * t.classifier->margin(valid[j].features.data()));
        cost(i, j) = -(params.motion_weight * motion + params.appearance_weight * appearance +
                       params.detector_weight * detector_term[j]);
      }
    }
    return cost;
  }

  // Assignment: the track of each detection (-1: none) minimising the total cost.
  static std::vector<int> assign(const Eigen::MatrixXd& cost, size_t detections)
  {
    std::vector<int> track_of_detection(detections, -1);
    if (cost.rows() == 0 || cost.cols() == 0)
      return track_of_detection;
    const std::vector<int> assignment = solveLinearAssignment(cost);
    for (int i = 0; i < static_cast<int>(cost.rows()); ++i)
      if (assignment[i] >= 0)
        track_of_detection[assignment[i]] = i;
    return track_of_detection;
  }

  void updateAssociatedTracks(const std::vector<int>& track_of_detection, const std::vector<ValidDetection>& valid,
                              double stamp, const std::string& sensor_frame)
  {
    for (size_t j = 0; j < valid.size(); ++j)
    {
      if (track_of_detection[j] < 0)
        continue;
      Track& track = tracks[track_of_detection[j]];
      if (associate(track, valid[j], stamp, sensor_frame))
        learnAppearance(track, j, valid);
    }
  }

  // Re-identification (tracker.h): the detections no track took, given back to the confirmed track
  // missing its person in this frame that is surest they are its person.
  void reidentifyLostTracks(std::vector<int>& track_of_detection, const std::vector<ValidDetection>& valid,
                            double stamp, const std::string& sensor_frame)
  {
    if (params.appearance_weight <= 0.0 || params.reidentify_probability >= 1.0)
      return;
    const double min_margin = reidentifyMargin();
    const double max_distance_squared = params.max_association_distance * params.max_association_distance;
    std::vector<char> taken(tracks.size(), 0);
    for (int i : track_of_detection)
      if (i >= 0)
        taken[i] = 1;
    for (size_t j = 0; j < valid.size(); ++j)
    {
      const TrackerDetection& d = *valid[j].detection;
      if (track_of_detection[j] >= 0 || valid[j].features.empty() || d.evidence < params.min_evidence_update)
        continue;
      int best = -1;
      double best_margin = min_margin;
      for (size_t i = 0; i < tracks.size(); ++i)
      {
        const Track& t = tracks[i];
        if (taken[i] || t.state == TrackState::New || !t.classifier ||
            t.classifier->samples() < kMinReidentifySamples ||
            (d.position - t.prediction.mean).squaredNorm() > max_distance_squared)
          continue;
        const double margin = t.classifier->margin(valid[j].features.data());
        if (margin >= best_margin)
        {
          best_margin = margin;
          best = static_cast<int>(i);
        }
      }
      if (best < 0)
        continue;
      taken[best] = 1;
      track_of_detection[j] = best;
      relocate(tracks[best], valid[j], stamp, sensor_frame);
      learnAppearance(tracks[best], j, valid);
    }
  }

  // Track start: unassociated detections with some evidence, away from every track, up to max_tracks.
  void startNewTracks(const std::vector<int>& track_of_detection, const std::vector<ValidDetection>& valid,
                      double stamp, const std::string& sensor_frame)
  {
    int tracks_refused = 0;
    for (size_t j = 0; j < valid.size(); ++j)
    {
      if (track_of_detection[j] >= 0 || valid[j].detection->evidence < params.min_evidence_new_track)
        continue;
      const Eigen::Vector2d& z = valid[j].detection->position;
      bool near_track = false;
      for (const Track& t : tracks)
        near_track = near_track || (positionAt(t, stamp) - z).norm() < params.min_distance_new_track;
      if (near_track)
        continue;
      if (static_cast<int>(tracks.size()) >= params.max_tracks)
      {
        ++tracks_refused;
        continue;
      }
      startTrack(valid[j], stamp, sensor_frame);
      learnAppearance(tracks.back(), j, valid);
    }
    reportRefusedTracks(tracks_refused, stamp, sensor_frame);
  }

  TrackOutput output(const Track& t, double stamp) const
  {
    TrackOutput out;
    UnscentedKalmanFilter filter = t.filter;
    if (stamp > t.filter_time)
      filter.predict(stamp - t.filter_time);
    const double now = std::max(stamp, t.filter_time);
    out.id = t.id;
    out.state = t.state;
    const double unseen = std::max(now - t.last_detection_time, 0.0);
    if (occluded(t, now))
      out.state = TrackState::Occluded;
    out.position = filter.position();
    out.velocity = filter.velocity();
    if (unseen > 0.0 && standing(t))
    {
      out.position = t.recent_positions.back().second;
      out.velocity = Eigen::Vector2d::Zero();
    }
    out.covariance = filter.covariance();
    out.height = t.height;
    out.age = std::max(now - t.created, 0.0);
    out.time_since_detection = unseen;
    out.confidence = t.confidence;
    out.has_box = t.associated_in_last_frame;
    out.truncated = t.truncated;
    out.sensor_frame = t.sensor_frame;
    out.box = t.box;
    return out;
  }

  std::vector<TrackOutput> outputs(double stamp) const
  {
    std::vector<TrackOutput> result;
    for (const Track& t : tracks)
    {
      if (expired(t, std::max(stamp, t.filter_time)))
        continue;
      result.push_back(output(t, stamp));
    }
    std::sort(result.begin(), result.end(), [](const TrackOutput& a, const TrackOutput& b) { return a.id < b.id; });
    return result;
  }
};

Tracker::Tracker(const TrackerParams& params) : impl_(std::make_unique<Impl>(params)) {}

Tracker::~Tracker() = default;

void Tracker::setParams(const TrackerParams& params)
{
  const TrackerParams old = impl_->params;
  impl_->params = params;
  for (Impl::Track& t : impl_->tracks)
    t.filter.setNoise(params.process_noise_acceleration, params.measurement_noise);
  const bool appearance_changed = old.adaboost_weak_classifiers != params.adaboost_weak_classifiers ||
                                  old.adaboost_selectors != params.adaboost_selectors ||
                                  old.adaboost_feature_bank_size != params.adaboost_feature_bank_size ||
                                  old.random_seed != params.random_seed;
  if (appearance_changed)
  {
    impl_->feature_bank = HistogramFeatureBank();
    for (Impl::Track& t : impl_->tracks)
      t.classifier = impl_->makeClassifier(t.id);
  }
}

const TrackerParams& Tracker::params() const
{
  return impl_->params;
}

void Tracker::setWarningHandler(WarningHandler handler)
{
  if (handler)
    impl_->warn = std::move(handler);
  else
    impl_->warn = [](TrackerWarning, const std::string&) {};
}

void Tracker::processFrame(double stamp, const std::string& sensor_frame,
                           const std::vector<TrackerDetection>& detections, double receive_time)
{
  impl_->processFrame(stamp, sensor_frame, detections, receive_time);
}

std::vector<TrackOutput> Tracker::tracks(double stamp) const
{
  return impl_->outputs(stamp);
}

std::vector<TrackOutput> Tracker::tracks() const
{
  return impl_->outputs(impl_->newest_stamp);
}

void Tracker::reset()
{
  impl_->resetState();
}

int Tracker::nextTrackId() const
{
  return impl_->next_id;
}

void Tracker::setNextTrackId(int id)
{
  impl_->next_id = std::max(impl_->next_id, id);
}

const Tracker::Statistics& Tracker::statistics() const
{
  return impl_->statistics;
}
}  // namespace rgbd_people_tracking
