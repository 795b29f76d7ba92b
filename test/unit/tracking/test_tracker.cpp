// The tracker on synthetic detection streams generated here: people walking on the floor, seen at
// 30 Hz with position noise, each with a colour histogram made from their clothes.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <random>
#include <set>
#include <string>

#include "rgbd_people_tracking/tracking/linear_assignment.h"
#include "rgbd_people_tracking/tracking/tracker.h"
#include "synthetic_histograms.h"

using namespace rgbd_people_tracking;

namespace
{
constexpr double kRate = 30.0;

using rgbd_people_tracking::test::kBins;
using rgbd_people_tracking::test::kBlue;
using rgbd_people_tracking::test::kDark;
using rgbd_people_tracking::test::kGreen;
using rgbd_people_tracking::test::kRed;
using rgbd_people_tracking::test::personHistogram;
const Eigen::Vector3d kYellow(0.85, 0.8, 0.2), kGrey(0.5, 0.5, 0.5);

struct SimPerson
{
  std::function<Eigen::Vector2d(double)> path;
  Eigen::Vector3d shirt = kRed, trousers = kBlue;
  std::function<bool(double)> visible = [](double) { return true; };
  std::function<double(double)> confidence = [](double) { return 1.5; };
  std::function<double(double)> evidence = [](double) { return 1.0; };  // a typical person
  // Seen truncated (close to the sensor, head out of view): only the shirt and up to 1.3 m in view.
  std::function<bool(double)> truncated = [](double) { return false; };
  // Seen whole (box inside the image, feet in view) when neither truncated nor this says otherwise.
  std::function<bool(double)> seen_whole = [](double) { return true; };
};

SimPerson walker(Eigen::Vector2d start, Eigen::Vector2d velocity, Eigen::Vector3d shirt = kRed,
                 Eigen::Vector3d trousers = kBlue)
{
  SimPerson p;
  p.path = [start, velocity](double t) -> Eigen::Vector2d { return start + t * velocity; };
  p.shirt = shirt;
  p.trousers = trousers;
  return p;
}

struct Frame
{
  double stamp = 0.0;
  std::string sensor = "cam";
  std::vector<TrackerDetection> detections;
};

// Frames of one sensor from t0 for `duration` s (empty frames when nobody is visible).
std::vector<Frame> makeFrames(const std::vector<SimPerson>& people, double duration, unsigned seed,
                              double noise_sigma = 0.03, const std::string& sensor = "cam", double t0 = 0.0,
                              double rate = kRate)
{
  std::mt19937 random(seed);
  std::normal_distribution<double> noise(0.0, noise_sigma);
  std::vector<Frame> frames;
  const int count = static_cast<int>(std::lround(duration * rate));
  for (int k = 0; k < count; ++k)
  {
    Frame frame;
    frame.stamp = t0 + k / rate;
    frame.sensor = sensor;
    for (const SimPerson& person : people)
    {
      if (!person.visible(frame.stamp))
        continue;
      TrackerDetection d;
      d.stamp = frame.stamp;
      d.sensor_frame = sensor;
      d.position = person.path(frame.stamp) + Eigen::Vector2d(noise(random), noise(random));
      d.truncated = person.truncated(frame.stamp);
      d.fully_visible = !d.truncated && person.seen_whole(frame.stamp);
      d.height = d.truncated ? 1.3 : 1.75;
      d.distance = 3.0;
      d.confidence = person.confidence(frame.stamp);
      d.evidence = person.evidence(frame.stamp);
      d.color_histogram = personHistogram(random, person.shirt, d.truncated ? person.shirt : person.trousers);
      d.box.width = 50;
      d.box.height = 120;
      frame.detections.push_back(d);
    }
    frames.push_back(frame);
  }
  return frames;
}

// Which track id each visible person had in each frame (-1: hidden, or no track within 0.5 m),
// matched as CLEAR MOT does: a person keeps last frame's track while it is still within 0.5 m, the
// others are matched optimally. Hidden people are not matched, as in the evaluator, so a track
// coasting through an occlusion is not blamed for passing near the hidden person's true position.
struct TrackedRun
{
  std::vector<std::vector<int>> ids;  // [person][frame]
  std::vector<std::vector<TrackOutput>> outputs;

  int previousId(size_t person) const
  {
    for (auto id = ids[person].rbegin(); id != ids[person].rend(); ++id)
      if (*id >= 0)
        return *id;
    return -1;
  }
  int switches(size_t person) const
  {
    int count = 0, last = -1;
    for (int id : ids[person])
    {
      if (id < 0)
        continue;
      count += (last >= 0 && id != last);
      last = id;
    }
    return count;
  }
  int totalSwitches() const
  {
    int total = 0;
    for (size_t p = 0; p < ids.size(); ++p)
      total += switches(p);
    return total;
  }
  double trackedFraction(size_t person, size_t from_frame = 0) const
  {
    int tracked = 0, total = 0;
    for (size_t k = from_frame; k < ids[person].size(); ++k, ++total)
      tracked += ids[person][k] >= 0;
    return total ? double(tracked) / total : 0.0;
  }
};

TrackedRun runFrames(Tracker& tracker, const std::vector<Frame>& frames, const std::vector<SimPerson>& people)
{
  TrackedRun run;
  run.ids.assign(people.size(), {});
  for (const Frame& frame : frames)
  {
    tracker.processFrame(frame.stamp, frame.sensor, frame.detections);
    const std::vector<TrackOutput> tracks = tracker.tracks(frame.stamp);
    Eigen::MatrixXd distance = Eigen::MatrixXd::Constant(people.size(), tracks.size(), INFINITY);
    for (size_t p = 0; p < people.size(); ++p)
      for (size_t t = 0; t < tracks.size() && people[p].visible(frame.stamp); ++t)
      {
        const double d = (tracks[t].position - people[p].path(frame.stamp)).norm();
        if (d < 0.5)
          distance(p, t) = d;
      }
    std::vector<int> match(people.size(), -1);
    for (size_t p = 0; p < people.size(); ++p)
    {
      const int previous = run.previousId(p);
      for (size_t t = 0; t < tracks.size() && previous >= 0; ++t)
        if (tracks[t].id == previous && std::isfinite(distance(p, t)))
        {
          match[p] = static_cast<int>(t);
          distance.row(p).setConstant(INFINITY);
          distance.col(t).setConstant(INFINITY);
        }
    }
    const std::vector<int> optimal = solveLinearAssignment(distance);
    for (size_t p = 0; p < people.size(); ++p)
    {
      if (match[p] < 0)
        match[p] = optimal[p];
      run.ids[p].push_back(match[p] >= 0 ? tracks[match[p]].id : -1);
    }
    run.outputs.push_back(tracks);
  }
  return run;
}

struct WarningLog
{
  std::vector<std::string> messages;
  std::vector<TrackerWarning> kinds;
  Tracker::WarningHandler handler()
  {
    return [this](TrackerWarning kind, const std::string& m)
    {
      kinds.push_back(kind);
      messages.push_back(m);
    };
  }
  int containing(const std::string& text) const
  {
    return static_cast<int>(std::count_if(messages.begin(), messages.end(),
                                          [&](const std::string& m) { return m.find(text) != std::string::npos; }));
  }
  int count(TrackerWarning kind) const { return static_cast<int>(std::count(kinds.begin(), kinds.end(), kind)); }
};

std::set<int> trackIds(const std::vector<TrackOutput>& tracks)
{
  std::set<int> ids;
  for (const TrackOutput& t : tracks)
    ids.insert(t.id);
  return ids;
}

const TrackOutput* findTrack(const std::vector<TrackOutput>& tracks, int id)
{
  for (const TrackOutput& t : tracks)
    if (t.id == id)
      return &t;
  return nullptr;
}
}  // namespace

TEST(Tracker, SingleWalkerHasOneStableIdAndItsVelocity)
{
  const std::vector<SimPerson> people = {walker({-2.0, 1.0}, {1.0, 0.5})};
  Tracker tracker;
  WarningLog warnings;
  tracker.setWarningHandler(warnings.handler());
  const TrackedRun run = runFrames(tracker, makeFrames(people, 5.0, 1), people);

  EXPECT_TRUE(warnings.messages.empty());
  EXPECT_EQ(tracker.statistics().tracks_created, 1);
  EXPECT_EQ(run.switches(0), 0);
  EXPECT_EQ(run.trackedFraction(0), 1.0);
  // Seen whole and scoring like a typical person: New for the first
  // detections_to_confirm_seen_whole - 1 frames, then Visible.
  EXPECT_EQ(run.outputs[0].at(0).state, TrackState::New);
  EXPECT_EQ(run.outputs[1].at(0).state, TrackState::Visible);

  const std::vector<TrackOutput> tracks = tracker.tracks();
  ASSERT_EQ(tracks.size(), 1u);
  const double end = 149.0 / kRate;
  EXPECT_EQ(tracks[0].state, TrackState::Visible);
  EXPECT_LT((tracks[0].position - people[0].path(end)).norm(), 0.06);
  EXPECT_LT((tracks[0].velocity - Eigen::Vector2d(1.0, 0.5)).norm(), 0.15);
  EXPECT_NEAR(tracks[0].age, end, 1e-9);
  EXPECT_NEAR(tracks[0].time_since_detection, 0.0, 1e-9);
  EXPECT_TRUE(tracks[0].has_box);
  EXPECT_EQ(tracks[0].sensor_frame, "cam");
  EXPECT_NEAR(tracks[0].height, 1.75, 1e-6);

  // Predicted ahead: moves with the velocity, grows its covariance, reports the time unseen.
  const std::vector<TrackOutput> ahead = tracker.tracks(end + 0.1);
  ASSERT_EQ(ahead.size(), 1u);
  EXPECT_LT((ahead[0].position - people[0].path(end + 0.1)).norm(), 0.08);
  EXPECT_GT(ahead[0].covariance(0, 0), tracks[0].covariance(0, 0));
  EXPECT_NEAR(ahead[0].time_since_detection, 0.1, 1e-9);
}

TEST(Tracker, APersonComingCloseStandingAndWalkingAwayKeepsOneIdThroughTruncatedDetections)
{
  // From 4 m to 0.8 m in front of the sensor at (0, 0), 3 s there, back to 4 m; closer than 1.9 m
  // the detector sees it truncated (trunk only, its own evidence scale).
  SimPerson person;
  person.path = [](double t) -> Eigen::Vector2d
  {
    const double x = t < 3.2 ? 4.0 - t : (t < 6.2 ? 0.8 : 0.8 + (t - 6.2));
    return {x, 0.2};
  };
  person.truncated = [&person](double t) { return person.path(t).x() < 1.9; };
  person.evidence = [&person](double t) { return person.truncated(t) ? 0.6 : 1.0; };
  const std::vector<SimPerson> people = {person};
  Tracker tracker;
  const TrackedRun run = runFrames(tracker, makeFrames(people, 9.4, 3), people);

  EXPECT_EQ(tracker.statistics().tracks_created, 1);
  EXPECT_EQ(run.switches(0), 0);
  EXPECT_GE(run.trackedFraction(0), 0.97);
  const int standing = static_cast<int>(4.5 * kRate), leaving = static_cast<int>(9.3 * kRate);
  ASSERT_EQ(run.outputs[standing].size(), 1u);
  EXPECT_TRUE(run.outputs[standing][0].truncated);
  EXPECT_NEAR(run.outputs[standing][0].height, 1.75, 1e-6);  // a truncated view does not shrink it
  ASSERT_EQ(run.outputs[leaving].size(), 1u);
  EXPECT_FALSE(run.outputs[leaving][0].truncated);
}

TEST(Tracker, APersonFirstSeenTruncatedStartsAndConfirmsATrack)
{
  SimPerson person;
  person.path = [](double) -> Eigen::Vector2d { return {0.8, 0.0}; };
  person.truncated = [](double) { return true; };
  person.evidence = [](double) { return 0.6; };
  const std::vector<SimPerson> people = {person};
  Tracker tracker;
  const TrackedRun run = runFrames(tracker, makeFrames(people, 2.0, 4), people);
  EXPECT_EQ(tracker.statistics().tracks_created, 1);
  const std::vector<TrackOutput> tracks = tracker.tracks();
  ASSERT_EQ(tracks.size(), 1u);
  EXPECT_EQ(tracks[0].state, TrackState::Visible);
  EXPECT_TRUE(tracks[0].truncated);
  EXPECT_EQ(run.switches(0), 0);
}

TEST(Tracker, CrossingPeopleKeepTheirIds)
{
  // Perpendicular paths through the same point, the second person 0.3 s behind the first: they
  // pass 0.21 m from each other.
  const std::vector<SimPerson> people = {walker({-3.0, 0.0}, {1.0, 0.0}, kRed, kBlue),
                                         walker({0.0, -3.3}, {0.0, 1.0}, kGreen, kDark)};
  Tracker tracker;
  const TrackedRun run = runFrames(tracker, makeFrames(people, 6.0, 2), people);
  EXPECT_EQ(run.totalSwitches(), 0);
  EXPECT_EQ(tracker.statistics().tracks_created, 2);
  EXPECT_GE(run.trackedFraction(0), 0.99);
  EXPECT_GE(run.trackedFraction(1), 0.99);
}

// Two people walk towards each other at 1.4 m/s, 0.2 m apart (the paper's closest case), meet and
// both turn back; around the meeting the nearer one hides the other from the sensor for 0.6 s. The
// motion model expects them to walk on, so without appearance the hidden person's track, coasting
// on, takes over the visible person who turned back.
std::vector<SimPerson> meetAndTurnBack()
{
  const double speed = 1.4, t_meet = 2.0;
  auto bounce = [=](double y, double velocity)
  {
    return [=](double t) -> Eigen::Vector2d
    {
      const double x = velocity * (t < t_meet ? t - t_meet : t_meet - t);
      return Eigen::Vector2d(x, y);
    };
  };
  SimPerson a, b;
  a.path = bounce(0.1, speed);
  a.shirt = kRed;
  a.trousers = kBlue;
  b.path = bounce(-0.1, -speed);
  b.shirt = kYellow;
  b.trousers = kGrey;
  b.visible = [=](double t) { return t < t_meet - 0.2 || t >= t_meet + 0.4; };
  return {a, b};
}

int switchesMeetingAndTurningBack(const TrackerParams& params, int trials)
{
  const std::vector<SimPerson> people = meetAndTurnBack();
  int switches = 0;
  for (int trial = 0; trial < trials; ++trial)
  {
    Tracker tracker(params);
    switches += runFrames(tracker, makeFrames(people, 4.0, 100 + trial), people).totalSwitches();
  }
  return switches;
}

TEST(Tracker, AppearanceKeepsIdsWhenPeopleMeetAndTurnBack)
{
  const int trials = 10;
  TrackerParams all_terms;
  TrackerParams motion_only;
  motion_only.appearance_weight = 0.0;
  const int with_appearance = switchesMeetingAndTurningBack(all_terms, trials);
  const int without_appearance = switchesMeetingAndTurningBack(motion_only, trials);
  RecordProperty("switches_all_terms", with_appearance);
  RecordProperty("switches_motion_only", without_appearance);
  std::cout << "meet and turn back, " << trials << " trials: " << with_appearance << " id switches with all terms, "
            << without_appearance << " with motion only" << std::endl;
  EXPECT_EQ(with_appearance, 0);
  EXPECT_GE(without_appearance, trials / 2) << "the ablation case is no longer hard for the motion model";
}

TEST(Tracker, SideBySideWalkersThirtyCentimetresApart)
{
  const std::vector<SimPerson> people = {walker({-3.0, 0.15}, {1.0, 0.0}, kRed, kBlue),
                                         walker({-3.0, -0.15}, {1.0, 0.0}, kGreen, kDark)};
  Tracker tracker;
  const TrackedRun run = runFrames(tracker, makeFrames(people, 6.0, 3), people);
  EXPECT_EQ(tracker.statistics().tracks_created, 2);
  EXPECT_EQ(run.totalSwitches(), 0);
  EXPECT_GE(run.trackedFraction(0), 0.99);
  EXPECT_GE(run.trackedFraction(1), 0.99);
  EXPECT_EQ(tracker.tracks().size(), 2u);
}

TEST(Tracker, OccludedForOneSecondKeepsItsIdAndIsOccludedMeanwhile)
{
  SimPerson person = walker({-2.0, 0.0}, {1.0, 0.0});
  person.visible = [](double t) { return t < 2.0 || t >= 3.0; };
  const std::vector<SimPerson> people = {person};
  Tracker tracker;
  const std::vector<Frame> frames = makeFrames(people, 5.0, 4);
  const TrackedRun run = runFrames(tracker, frames, people);

  EXPECT_EQ(tracker.statistics().tracks_created, 1);
  EXPECT_EQ(run.switches(0), 0);
  const int id = run.ids[0][0];
  for (size_t k = 0; k < frames.size(); ++k)
  {
    const double t = frames[k].stamp;
    ASSERT_EQ(run.outputs[k].size(), 1u) << "at " << t << " s";
    const TrackOutput& track = run.outputs[k][0];
    EXPECT_EQ(track.id, id);
    if (t > 2.0 + 0.2 + 1e-6 && t < 3.0 - 1e-6)
    {
      EXPECT_EQ(track.state, TrackState::Occluded) << "at " << t << " s";
      EXPECT_FALSE(track.has_box);
    }
    else if (t > 0.1 && (t < 2.0 || t >= 3.0))
    {
      EXPECT_EQ(track.state, TrackState::Visible) << "at " << t << " s";
    }
  }
}

// Unseen, a standing person is output where they stood: with a far person's depth noise the
// filter's velocity of someone standing is noise (here 0.11 m/s, which carried the track 0.18 m off
// in 1.5 s before the rule). A walker unseen is still carried on at their velocity.
TEST(Tracker, AHiddenStandingPersonStaysWhereTheyStoodAHiddenWalkerWalksOn)
{
  SimPerson standing;
  standing.path = [](double) -> Eigen::Vector2d { return {7.0, 1.0}; };
  standing.visible = [](double t) { return t < 3.0; };
  SimPerson walking = walker({2.0, -2.0}, {0.0, 0.8});
  walking.visible = standing.visible;
  const std::vector<SimPerson> people = {standing, walking};
  Tracker tracker;
  runFrames(tracker, makeFrames(people, 3.0, 11, 0.06), people);
  const double hidden_for = 1.5;
  const std::vector<TrackOutput> tracks = tracker.tracks(3.0 + hidden_for);
  ASSERT_EQ(tracks.size(), 2u);
  const bool first_standing = (tracks[0].position - standing.path(0)).norm() < 1.0;
  const TrackOutput& still = tracks[first_standing ? 0 : 1];
  const TrackOutput& moving = tracks[first_standing ? 1 : 0];
  EXPECT_LT((still.position - standing.path(0)).norm(), 0.1);
  EXPECT_EQ(still.velocity, Eigen::Vector2d::Zero());
  EXPECT_LT((moving.position - walking.path(3.0 + hidden_for)).norm(), 0.3);
  EXPECT_GT(moving.velocity.norm(), 0.5);
}

TEST(Tracker, UnseenTracksAreDeletedAfterDeleteAfter)
{
  SimPerson person = walker({0.0, 0.0}, {0.5, 0.0});
  person.visible = [](double t) { return t < 1.0; };
  const std::vector<SimPerson> people = {person};
  Tracker tracker;
  const std::vector<Frame> frames = makeFrames(people, 3.5, 5);
  for (const Frame& frame : frames)
  {
    tracker.processFrame(frame.stamp, frame.sensor, frame.detections);
    const double deletion = 1.0 - 1.0 / kRate + tracker.params().delete_after;  // last detection + delete_after
    if (std::abs(frame.stamp - deletion) < 0.5 / kRate)
      continue;
    const size_t expected = frame.stamp < deletion ? 1u : 0u;
    EXPECT_EQ(tracker.tracks(frame.stamp).size(), expected) << "at " << frame.stamp << " s";
  }
}

// Gives `person` the evidence `evidence(t)` and the OpenCV HOG score that goes with it.
void setEvidence(SimPerson& person, std::function<double(double)> evidence)
{
  person.evidence = evidence;
  person.confidence = [evidence](double t) { return -1.0 + 2.0 * evidence(t); };
}

// Something static that the detector publishes every frame with evidence just above its threshold
// (the side of a cabinet, coats on a rack).
SimPerson furniture(Eigen::Vector2d at, double evidence = 0.05)
{
  SimPerson f;
  f.path = [at](double) -> Eigen::Vector2d { return at; };
  f.shirt = kGrey;
  f.trousers = kGrey;
  setEvidence(f, [evidence](double) { return evidence; });
  return f;
}

int confirmedTracks(const std::vector<TrackOutput>& tracks)
{
  return static_cast<int>(
      std::count_if(tracks.begin(), tracks.end(), [](const TrackOutput& t) { return t.state != TrackState::New; }));
}

TEST(Tracker, WeaklyScoredPeopleAreConfirmedFromTheirMeanEvidence)
{
  // The weakest real person of five_people.pcd (evidence 0.47), standing, 30 frames; and a person
  // whose score alternates between the threshold and a clear person (mean 0.45): neither is ever
  // above the old one-frame start rule, both are people on average.
  SimPerson steady = walker({2.0, -0.8}, {0.0, 0.0});
  setEvidence(steady, [](double) { return 0.47; });
  SimPerson flickering = walker({3.0, 1.0}, {0.0, 0.0}, kGreen, kDark);
  setEvidence(flickering, [](double t) { return std::lround(t * kRate) % 2 ? 0.9 : 0.0; });
  const std::vector<SimPerson> people = {steady, flickering};
  Tracker tracker;
  const TrackedRun run = runFrames(tracker, makeFrames(people, 1.0, 12), people);
  EXPECT_EQ(confirmedTracks(tracker.tracks()), 2);
  EXPECT_EQ(run.totalSwitches(), 0);
  EXPECT_EQ(tracker.statistics().tracks_created, 2);
}

TEST(Tracker, APersonSeenWholeScoringLikeOneIsConfirmedAfterTwoDetectionsOthersAfterThree)
{
  // The frame of each person's first Visible output, one tracker per person.
  auto confirmedAtFrame = [](SimPerson person)
  {
    Tracker tracker;
    const TrackedRun run = runFrames(tracker, makeFrames({person}, 0.5, 21), {person});
    for (size_t k = 0; k < run.outputs.size(); ++k)
      if (!run.outputs[k].empty() && run.outputs[k][0].state == TrackState::Visible)
        return int(k);
    return -1;
  };
  const SimPerson whole = walker({3.0, 0.0}, {0.0, 1.0});
  EXPECT_EQ(confirmedAtFrame(whole), 1);
  SimPerson weak = whole;  // a clear person by the mean (0.4 >= 0.25), not by each detection
  setEvidence(weak, [](double) { return 0.4; });
  EXPECT_EQ(confirmedAtFrame(weak), 2);
  SimPerson partly_hidden = whole;  // feet hidden, or cut by the image border
  partly_hidden.seen_whole = [](double) { return false; };
  EXPECT_EQ(confirmedAtFrame(partly_hidden), 2);
  SimPerson whole_after_one_partial = whole;
  whole_after_one_partial.seen_whole = [](double t) { return t > 0.0; };
  EXPECT_EQ(confirmedAtFrame(whole_after_one_partial), 2);

  // A coat rack that a passer-by makes person-like for two frames (obstacles: evidence 0.31 and
  // 0.83, its base hidden by the person), then back to clutter the detector drops: never a track,
  // nor with a first score as high as a person's. Seen whole with such scores, it would be one.
  auto rackConfirmed = [](double first_evidence, bool seen_whole)
  {
    Tracker tracker;
    for (int k = 0; k < 30; ++k)
    {
      std::vector<TrackerDetection> seen;
      if (k < 2)
      {
        TrackerDetection d;
        d.position = Eigen::Vector2d(6.4, 1.9);
        d.height = 1.67;
        d.evidence = k == 0 ? first_evidence : 0.83;
        d.fully_visible = seen_whole;
        seen.push_back(d);
      }
      tracker.processFrame(k / kRate, "cam", seen);
      if (confirmedTracks(tracker.tracks()) > 0)
        return true;
    }
    return false;
  };
  EXPECT_FALSE(rackConfirmed(0.31, false));
  EXPECT_FALSE(rackConfirmed(0.6, false));
  EXPECT_FALSE(rackConfirmed(0.31, true));  // each detection must score like a person
  EXPECT_TRUE(rackConfirmed(0.6, true));
}

TEST(Tracker, StaticFurnitureNeverBecomesATrackHoweverLongItIsSeen)
{
  // 300 identical frames: a sum of per-frame evidence would grow without bound, the mean does not.
  const std::vector<SimPerson> room = {furniture({3.0, 0.5}), furniture({4.0, -1.0}, 0.2)};
  Tracker tracker;
  for (const Frame& frame : makeFrames(room, 10.0, 13))
  {
    tracker.processFrame(frame.stamp, frame.sensor, frame.detections);
    ASSERT_EQ(confirmedTracks(tracker.tracks()), 0) << "at " << frame.stamp << " s";
  }
}

TEST(Tracker, FurnitureDoesNotCaptureATrackWhosePersonWentBehindIt)
{
  // A person walks past a cabinet and disappears behind it at t = 3 s. The cabinet's detections
  // are in the track's gate, but they must neither keep the track alive nor pull it onto the
  // cabinet: the track coasts on, unseen, and is deleted after delete_after.
  SimPerson person = walker({0.0, 0.0}, {1.0, 0.0});
  person.visible = [](double t) { return t < 3.0; };
  const Eigen::Vector2d cabinet(3.2, 0.45);
  const std::vector<SimPerson> scene = {person, furniture(cabinet)};
  Tracker tracker;
  tracker.setWarningHandler(nullptr);
  int person_id = -1;
  for (const Frame& frame : makeFrames(scene, 8.0, 14))
  {
    tracker.processFrame(frame.stamp, frame.sensor, frame.detections);
    for (const TrackOutput& t : tracker.tracks(frame.stamp))
    {
      if (t.state == TrackState::New)
        continue;
      if (frame.stamp < 3.0)
      {
        EXPECT_TRUE(person_id < 0 || person_id == t.id) << "at " << frame.stamp << " s";
        person_id = t.id;
        continue;
      }
      EXPECT_GT(t.time_since_detection, 0.0)
          << "track " << t.id << " updated by the cabinet at " << frame.stamp << " s";
      EXPECT_LT(std::abs(t.position.y()), 0.25)
          << "track " << t.id << " pulled towards the cabinet at " << frame.stamp << " s";
    }
  }
  EXPECT_GT(person_id, 0);
  EXPECT_EQ(confirmedTracks(tracker.tracks()), 0);
}

// The follower's crossing (issue 13): someone passes between the sensor and the person being
// followed, close to both; while the followed person is hidden, only the passer-by is detected, and
// its detections pull the followed person's track sideways. When the person comes out, outside the
// pulled track's gate, their track takes them back by appearance instead of a new id starting.
SimPerson passerBy()
{
  SimPerson b = walker({3.1, 0.1 - 1.5 * 3.0}, {0.0, 1.5}, kGreen, kDark);
  b.visible = [](double t) { return t >= 3.0 && t < 3.5; };
  return b;
}

TEST(Tracker, ATrackPulledAwayByAPasserByTakesItsPersonBackByAppearance)
{
  SimPerson person = walker({0.0, 0.0}, {1.0, 0.0});
  person.visible = [](double t) { return t < 3.0 || t >= 3.6; };
  const std::vector<SimPerson> scene = {person, passerBy()};
  for (unsigned seed : {3u, 4u, 5u})
  {
    Tracker tracker;
    tracker.setWarningHandler(nullptr);
    const TrackedRun run = runFrames(tracker, makeFrames(scene, 6.0, seed), scene);
    EXPECT_EQ(run.switches(0), 0) << "seed " << seed;
    EXPECT_GT(run.trackedFraction(0, 120), 0.95) << "seed " << seed;
    EXPECT_GE(tracker.statistics().tracks_reidentified, 1) << "seed " << seed;

    // The rule is what keeps the id: without it the person comes back as someone new.
    TrackerParams no_reid;
    no_reid.reidentify_probability = 1.0;
    Tracker without(no_reid);
    without.setWarningHandler(nullptr);
    EXPECT_GE(runFrames(without, makeFrames(scene, 6.0, seed), scene).switches(0), 1) << "seed " << seed;
  }
}

TEST(Tracker, ALostTrackDoesNotTakeSomeoneWhoLooksDifferent)
{
  // The person leaves the view at 3 s; 0.3 s later someone else, dressed differently, appears 1 m
  // from where the track predicts them: a new id, the lost track coasts on.
  SimPerson person = walker({0.0, 0.0}, {1.0, 0.0});
  person.visible = [](double t) { return t < 3.0; };
  SimPerson other = walker({3.3, 1.0 - 3.3 * 0.5}, {0.0, 0.5}, kGreen, kDark);
  other.visible = [](double t) { return t >= 3.3; };
  const std::vector<SimPerson> scene = {person, other};
  for (unsigned seed : {6u, 7u, 8u})
  {
    Tracker tracker;
    tracker.setWarningHandler(nullptr);
    const TrackedRun run = runFrames(tracker, makeFrames(scene, 5.0, seed), scene);
    const int person_id = run.ids[0][60];
    ASSERT_GT(person_id, 0) << "seed " << seed;
    for (size_t k = 0; k < run.ids[1].size(); ++k)
      EXPECT_NE(run.ids[1][k], person_id) << "frame " << k << ", seed " << seed;
    EXPECT_EQ(tracker.statistics().tracks_reidentified, 0) << "seed " << seed;
  }
}

TEST(Tracker, APersonStandingStillForAMinuteKeepsTheTrack)
{
  // Real standing people score anywhere between the threshold and a clear person from frame to
  // frame; a coat rack stands next to them.
  SimPerson standing = walker({2.5, 0.0}, {0.0, 0.0});
  setEvidence(standing, [](double t) {  // scattered over [0.05, 1), a function of the time
    const double hash = std::sin(t * 12.9898) * 43758.5453;
    return 0.05 + 0.95 * (hash - std::floor(hash));
  });
  const std::vector<SimPerson> scene = {standing, furniture({2.5, 1.0})};
  Tracker tracker;
  const TrackedRun run = runFrames(tracker, makeFrames(scene, 60.0, 16), scene);
  EXPECT_EQ(run.switches(0), 0);
  EXPECT_GT(run.trackedFraction(0, 10), 0.99);
  EXPECT_EQ(confirmedTracks(tracker.tracks()), 1);
  EXPECT_EQ(tracker.statistics().tracks_created, 2);  // the person, and a New track on the rack
}

// Share of the frames from `from_stamp` on in which the track `id` was updated by a detection.
double updatedFraction(const TrackedRun& run, const std::vector<Frame>& frames, int id, double from_stamp)
{
  int updated = 0, total = 0;
  for (size_t k = 0; k < frames.size(); ++k)
  {
    if (frames[k].stamp < from_stamp)
      continue;
    ++total;
    const TrackOutput* t = findTrack(run.outputs[k], id);
    updated += t && t->time_since_detection == 0.0;
  }
  return total ? double(updated) / total : 0.0;
}

TEST(Tracker, APersonWhoStopsAndScoresWeaklyWhileStandingKeepsTheTrack)
{
  // Walks up and stands side-on 1.3 m from the camera for 6 s: HOG scores such a person just above
  // its threshold (evidence 0.1-0.2) the whole time. The track keeps taking the person's detections:
  // same height, same appearance. Without the appearance model they cannot hold it; it coasts.
  SimPerson person;
  person.path = [](double t) -> Eigen::Vector2d { return {1.0 + 0.5 * std::min(t, 3.0), 0.0}; };
  setEvidence(person, [](double t) { return t < 3.0 ? 1.0 : 0.1 + 0.1 * std::fmod(t, 1.0); });
  const std::vector<SimPerson> scene = {person};
  for (unsigned seed : {21u, 22u})
  {
    const std::vector<Frame> frames = makeFrames(scene, 9.0, seed);
    Tracker tracker;
    const TrackedRun run = runFrames(tracker, frames, scene);
    EXPECT_EQ(run.switches(0), 0) << "seed " << seed;
    const int id = run.ids[0][60];
    ASSERT_GT(id, 0) << "seed " << seed;
    EXPECT_GT(updatedFraction(run, frames, id, 3.0), 0.99) << "seed " << seed;

    TrackerParams no_appearance;
    no_appearance.appearance_weight = 0.0;
    Tracker without(no_appearance);
    const TrackedRun run_without = runFrames(without, frames, scene);
    EXPECT_LT(updatedFraction(run_without, frames, run_without.ids[0][60], 3.0), 0.5) << "seed " << seed;
  }
}

TEST(Tracker, SomethingDetectedInFewOfItsFramesIsNotConfirmed)
{
  // A static object HOG passes now and then (the edge of a cabinet at 9 m): clearly person-like
  // evidence, but in one frame of eight, each detection within new_track_timeout of the last. The
  // same object detected in every other frame, and a second sensor's frames that never see it, are
  // a person's rate: confirmed.
  auto detections = [](int every, double at_x)
  {
    std::vector<std::pair<double, std::vector<TrackerDetection>>> frames;
    for (int k = 0; k < 90; ++k)
    {
      std::vector<TrackerDetection> seen;
      if (k % every == 0)
      {
        TrackerDetection d;
        d.position = Eigen::Vector2d(at_x, 0.5);
        d.height = 1.7;
        d.evidence = 0.8;
        d.confidence = 0.6;
        seen.push_back(d);
      }
      frames.emplace_back(k / kRate, seen);
    }
    return frames;
  };
  Tracker sparse;
  for (const auto& [stamp, seen] : detections(8, 9.0))
  {
    sparse.processFrame(stamp, "cam", seen);
    ASSERT_EQ(confirmedTracks(sparse.tracks()), 0) << "at " << stamp << " s";
  }
  TrackerParams without_rate;
  without_rate.min_detection_rate_to_confirm = 0.0;  // what rejected it: the rate, not the evidence
  Tracker sparse_without_rate(without_rate);
  for (const auto& [stamp, seen] : detections(8, 9.0))
    sparse_without_rate.processFrame(stamp, "cam", seen);
  EXPECT_EQ(confirmedTracks(sparse_without_rate.tracks()), 1);
  Tracker every_other;
  for (const auto& [stamp, seen] : detections(2, 9.0))
  {
    every_other.processFrame(stamp, "cam", seen);
    every_other.processFrame(stamp + 0.5 / kRate, "other_cam", {});
  }
  EXPECT_EQ(confirmedTracks(every_other.tracks()), 1);
}

TEST(Tracker, SingleFalsePositiveNeverBecomesVisible)
{
  Tracker tracker;
  TrackerDetection ghost;
  ghost.position = Eigen::Vector2d(1.0, 1.0);
  ghost.height = 1.7;
  ghost.confidence = 2.0;
  tracker.processFrame(0.0, "cam", {ghost});
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_EQ(tracker.tracks()[0].state, TrackState::New);
  for (int k = 1; k < 30; ++k)
    tracker.processFrame(k / kRate, "cam", {});
  EXPECT_TRUE(tracker.tracks().empty());
}

TEST(Tracker, OutOfOrderFramesFromTwoSensors)
{
  // Sensor A sees both people, sensor B only the first; B's frames arrive 120 ms late, so they are
  // processed after A frames that are newer.
  SimPerson only_a = walker({0.0, 2.0}, {-0.8, 0.0}, kGreen, kDark);
  const std::vector<SimPerson> people = {walker({-2.0, 0.0}, {1.0, 0.3}), only_a};
  std::vector<Frame> a = makeFrames(people, 4.0, 7, 0.03, "cam_a");
  std::vector<Frame> b = makeFrames({people[0]}, 4.0, 8, 0.03, "cam_b", 0.5 / kRate);
  struct Arrival
  {
    double time;
    Frame frame;
  };
  std::vector<Arrival> arrivals;
  for (const Frame& f : a)
    arrivals.push_back({f.stamp + 0.01, f});
  for (const Frame& f : b)
    arrivals.push_back({f.stamp + 0.12, f});
  std::stable_sort(arrivals.begin(), arrivals.end(),
                   [](const Arrival& x, const Arrival& y) { return x.time < y.time; });
  std::vector<Frame> ordered;
  for (const Arrival& arrival : arrivals)
    ordered.push_back(arrival.frame);

  Tracker tracker;
  WarningLog warnings;
  tracker.setWarningHandler(warnings.handler());
  const TrackedRun run = runFrames(tracker, ordered, people);
  EXPECT_TRUE(warnings.messages.empty()) << warnings.messages.front();
  EXPECT_EQ(tracker.statistics().frames_dropped, 0);
  EXPECT_EQ(tracker.statistics().tracks_created, 2);
  EXPECT_EQ(run.totalSwitches(), 0);
  EXPECT_GE(run.trackedFraction(0), 0.99);
  EXPECT_GE(run.trackedFraction(1), 0.99);
  const double end = a.back().stamp;
  const std::vector<TrackOutput> tracks = tracker.tracks(end);
  ASSERT_EQ(tracks.size(), 2u);
  const TrackOutput* first = findTrack(tracks, run.ids[0].back());
  ASSERT_NE(first, nullptr);
  EXPECT_LT((first->position - people[0].path(end)).norm(), 0.06);
  EXPECT_LT((first->velocity - Eigen::Vector2d(1.0, 0.3)).norm(), 0.15);

  // A frame delayed beyond max_detection_delay is dropped with a warning, and changes nothing.
  // (A third sensor whose link lags by a second; its own stamps still increase, so no reset.)
  for (const Frame& late : makeFrames({walker({5.0, 5.0}, {0.0, 0.0})}, 2.0 / kRate, 9, 0.0, "cam_c", end - 1.0))
    tracker.processFrame(late.stamp, late.sensor, late.detections);
  EXPECT_EQ(warnings.containing("dropping a frame of 'cam_c'"), 2);
  EXPECT_EQ(tracker.statistics().frames_dropped, 2);
  EXPECT_EQ(tracker.statistics().resets, 0);
  const std::vector<TrackOutput> after = tracker.tracks(end);
  ASSERT_EQ(after.size(), 2u);
  EXPECT_EQ(after[0].id, tracks[0].id);
  EXPECT_EQ(after[0].position, tracks[0].position);
}

TEST(Tracker, TimeGoingBackwardsResetsTheTracker)
{
  const std::vector<SimPerson> people = {walker({-2.0, 0.0}, {1.0, 0.0})};
  const std::vector<Frame> frames = makeFrames(people, 3.0, 10);
  Tracker tracker;
  WarningLog warnings;
  tracker.setWarningHandler(warnings.handler());
  for (const Frame& f : frames)
    tracker.processFrame(f.stamp, f.sensor, f.detections);
  ASSERT_EQ(tracker.tracks().size(), 1u);
  const int first_id = tracker.tracks()[0].id;

  // The bag loops: the same frames again from t = 0.
  for (size_t k = 0; k < 30; ++k)
    tracker.processFrame(frames[k].stamp, frames[k].sensor, frames[k].detections);
  EXPECT_EQ(warnings.containing("time went backwards"), 1);
  EXPECT_EQ(warnings.containing("resetting the tracker"), 1);
  EXPECT_EQ(warnings.count(TrackerWarning::Reset), 1);
  EXPECT_EQ(warnings.messages.size(), 1u);
  EXPECT_EQ(tracker.statistics().resets, 1);
  EXPECT_EQ(tracker.statistics().frames_dropped, 0);
  const std::vector<TrackOutput> tracks = tracker.tracks();
  ASSERT_EQ(tracks.size(), 1u);
  EXPECT_GT(tracks[0].id, first_id);
  EXPECT_EQ(tracks[0].state, TrackState::Visible);
  EXPECT_LT((tracks[0].position - people[0].path(frames[29].stamp)).norm(), 0.1);
  EXPECT_NEAR(tracks[0].age, frames[29].stamp, 1e-9);
}

TEST(Tracker, TwoSensorsOfALoopingBagCauseOneReset)
{
  // Sensor B's frames arrive 0.1 s after sensor A's, so when the bag loops A jumps back first and
  // B's last frames of the first pass still arrive afterwards.
  const std::vector<SimPerson> people = {walker({-2.0, 0.0}, {1.0, 0.0})};
  const std::vector<Frame> a = makeFrames(people, 3.0, 13, 0.03, "cam_a");
  const std::vector<Frame> b = makeFrames(people, 3.0, 14, 0.03, "cam_b", 0.5 / kRate);
  std::vector<std::pair<double, Frame>> arrivals;
  for (int pass = 0; pass < 2; ++pass)
  {
    for (const Frame& f : a)
      arrivals.emplace_back(pass * 3.0 + f.stamp, f);
    for (const Frame& f : b)
      arrivals.emplace_back(pass * 3.0 + f.stamp + 0.1, f);
  }
  std::stable_sort(arrivals.begin(), arrivals.end(),
                   [](const std::pair<double, Frame>& x, const std::pair<double, Frame>& y)
                   { return x.first < y.first; });
  Tracker tracker;
  WarningLog warnings;
  tracker.setWarningHandler(warnings.handler());
  int first_pass_id = -1;
  for (const auto& arrival : arrivals)
  {
    if (arrival.first >= 3.0 && first_pass_id < 0)
      first_pass_id = tracker.tracks().at(0).id;
    tracker.processFrame(arrival.second.stamp, arrival.second.sensor, arrival.second.detections);
  }
  EXPECT_EQ(tracker.statistics().resets, 1);
  EXPECT_EQ(warnings.containing("resetting the tracker"), 1);
  // B's first-pass frames that arrived after A's jump back was confirmed (0.1 s after A looped,
  // less the time_jump_frames - 1 frames A took to confirm it: one or two frames) were dropped.
  EXPECT_GE(tracker.statistics().frames_dropped, 1);
  EXPECT_LE(tracker.statistics().frames_dropped, 3);
  EXPECT_EQ(warnings.containing("continues the timeline from before the tracker was reset"),
            tracker.statistics().frames_dropped);
  const std::vector<TrackOutput> tracks = tracker.tracks();
  ASSERT_EQ(tracks.size(), 1u);
  EXPECT_GT(tracks[0].id, first_pass_id);
  EXPECT_EQ(tracks[0].state, TrackState::Visible);
  EXPECT_LT((tracks[0].position - people[0].path(b.back().stamp)).norm(), 0.1);
  EXPECT_EQ(tracker.statistics().tracks_created, 2);
}

TEST(Tracker, OneLateAndOneFarFutureStampAreDroppedAndKeepTheIds)
{
  constexpr double kElevenDays = 11 * 86400.0;
  const std::vector<SimPerson> people = {walker({-2.0, 0.0}, {1.0, 0.0}), walker({2.0, 1.0}, {-0.5, 0.2}, kGreen)};
  const std::vector<Frame> frames = makeFrames(people, 4.0, 15);
  // Each outlier is a copy of the frame before it with only the stamp wrong, as a driver with a bad
  // clock would send it: alone (1 s late, then 11 days ahead), then both back to back.
  auto outlier = [](Frame frame, double offset)
  {
    frame.stamp += offset;
    for (TrackerDetection& d : frame.detections)
      d.stamp = frame.stamp;
    return frame;
  };
  Tracker tracker;
  WarningLog warnings;
  tracker.setWarningHandler(warnings.handler());
  std::set<int> ids_before;
  for (size_t k = 0; k < frames.size(); ++k)
  {
    tracker.processFrame(frames[k].stamp, frames[k].sensor, frames[k].detections);
    if (k == 45)
      ids_before = trackIds(tracker.tracks());
    std::vector<Frame> outliers;
    if (k == 50)
      outliers = {outlier(frames[k], -1.0)};
    else if (k == 60)
      outliers = {outlier(frames[k], kElevenDays)};
    else if (k == 70)
      outliers = {outlier(frames[k], -1.0), outlier(frames[k], kElevenDays)};
    for (const Frame& bad : outliers)
      tracker.processFrame(bad.stamp, bad.sensor, bad.detections);
  }
  ASSERT_EQ(ids_before.size(), 2u);
  EXPECT_EQ(trackIds(tracker.tracks()), ids_before);
  EXPECT_EQ(tracker.statistics().resets, 0);
  EXPECT_EQ(tracker.statistics().tracks_created, 2);
  EXPECT_EQ(tracker.statistics().frames_dropped, 4);
  EXPECT_EQ(warnings.messages.size(), 4u);
  EXPECT_EQ(warnings.count(TrackerWarning::LateFrame), 2);
  EXPECT_EQ(warnings.count(TrackerWarning::FutureFrame), 2);
  EXPECT_EQ(warnings.containing("a single outlier stamp"), 4);
  // The future stamp did not become the newest: every good frame after it was used.
  EXPECT_EQ(tracker.statistics().frames_processed, static_cast<long>(frames.size()));
  for (const TrackOutput& t : tracker.tracks(frames.back().stamp))
  {
    EXPECT_EQ(t.state, TrackState::Visible);
    EXPECT_LT(std::min((t.position - people[0].path(frames.back().stamp)).norm(),
                       (t.position - people[1].path(frames.back().stamp)).norm()),
              0.1);
  }
}

TEST(Tracker, AStalledPipelineIsFollowedWithoutLosingFramesOrIds)
{
  // No frame for 1.5 s (the detector stalled), then the sensor goes on: a jump ahead, confirmed by
  // the following frames, held meanwhile and then used; the person keeps the id.
  const std::vector<SimPerson> people = {walker({-2.0, 0.0}, {1.0, 0.0})};
  std::vector<Frame> frames = makeFrames(people, 4.0, 16);
  frames.erase(frames.begin() + 30, frames.begin() + 75);
  Tracker tracker;
  WarningLog warnings;
  tracker.setWarningHandler(warnings.handler());
  const TrackedRun run = runFrames(tracker, frames, people);
  EXPECT_EQ(run.totalSwitches(), 0);
  EXPECT_EQ(tracker.statistics().tracks_created, 1);
  EXPECT_EQ(tracker.statistics().frames_processed, static_cast<long>(frames.size()));
  EXPECT_EQ(tracker.statistics().frames_dropped, 0);
  EXPECT_EQ(tracker.statistics().resets, 0);
  EXPECT_EQ(tracker.statistics().time_jumps_ahead, 1);
  EXPECT_EQ(warnings.count(TrackerWarning::TimeJump), 1);
  EXPECT_EQ(warnings.messages.size(), 1u);
}

TEST(Tracker, WithAReceiveClockASlowStreamIsUsedAndAFutureStampDropped)
{
  // A detector managing 1.5 Hz: every frame is 0.67 s after the previous (more than max_time_jump)
  // but on time by the clock it is received by (50 ms later), so none is held. One frame stamped
  // 11 days ahead is dropped; the person keeps the id.
  const std::vector<SimPerson> people = {walker({-2.0, 0.0}, {0.5, 0.0})};
  TrackerParams params;
  params.new_track_timeout = 2.0;
  Tracker tracker(params);
  WarningLog warnings;
  tracker.setWarningHandler(warnings.handler());
  const std::vector<Frame> frames = makeFrames(people, 8.0, 19, 0.03, "cam", 0.0, 1.5);
  for (size_t k = 0; k < frames.size(); ++k)
  {
    tracker.processFrame(frames[k].stamp, frames[k].sensor, frames[k].detections, frames[k].stamp + 0.05);
    if (k == 6)
      tracker.processFrame(frames[k].stamp + 11 * 86400.0, frames[k].sensor, {}, frames[k].stamp + 0.1);
  }
  EXPECT_EQ(tracker.statistics().frames_processed, static_cast<long>(frames.size()));
  EXPECT_EQ(tracker.statistics().frames_dropped, 1);
  EXPECT_EQ(tracker.statistics().tracks_created, 1);
  EXPECT_EQ(tracker.statistics().resets, 0);
  ASSERT_EQ(warnings.messages.size(), 1u);
  EXPECT_EQ(warnings.count(TrackerWarning::FutureFrame), 1);
  EXPECT_EQ(warnings.containing("950399.900 s ahead of the clock it was received by"), 1) << warnings.messages[0];
}

TEST(Tracker, ASensorClockAheadOfTheReceiverIsFollowedAfterOneWarning)
{
  // The sensor's computer runs 2 s ahead: confirmed once, then its frames are used as they come.
  const std::vector<SimPerson> people = {walker({-2.0, 0.0}, {1.0, 0.0})};
  const std::vector<Frame> frames = makeFrames(people, 3.0, 20);
  Tracker tracker;
  WarningLog warnings;
  tracker.setWarningHandler(warnings.handler());
  for (const Frame& f : frames)
    tracker.processFrame(f.stamp, f.sensor, f.detections, f.stamp - 2.0);
  EXPECT_EQ(tracker.statistics().frames_processed, static_cast<long>(frames.size()));
  EXPECT_EQ(tracker.statistics().frames_dropped, 0);
  EXPECT_EQ(tracker.statistics().time_jumps_ahead, 1);
  ASSERT_EQ(warnings.messages.size(), 1u);
  EXPECT_EQ(warnings.count(TrackerWarning::TimeJump), 1);
  EXPECT_EQ(warnings.containing("2.000 s ahead of the clock they are received by"), 1) << warnings.messages[0];
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_EQ(tracker.tracks()[0].state, TrackState::Visible);
}

TEST(Tracker, FiveHundredDetectionsAFrameAreCappedAndPeopleKeepTheirIds)
{
  // Two people tracked for a second, then a flood: 500 detections a frame, 498 of them clutter
  // more confident than the people, anywhere but within 0.5 m of them.
  const std::vector<SimPerson> people = {walker({-2.0, 0.0}, {1.0, 0.0}), walker({2.0, 1.0}, {-0.5, 0.2}, kGreen)};
  std::vector<Frame> frames = makeFrames(people, 3.0, 17);
  std::mt19937 random(18);
  std::uniform_real_distribution<double> anywhere(-20.0, 20.0);
  for (size_t k = 30; k < frames.size(); ++k)
    while (frames[k].detections.size() < 500)
    {
      TrackerDetection clutter = frames[k].detections.front();
      clutter.position = {anywhere(random), anywhere(random)};
      clutter.confidence = 3.0;
      clutter.color_histogram.clear();
      if ((clutter.position - people[0].path(frames[k].stamp)).norm() > 0.5 &&
          (clutter.position - people[1].path(frames[k].stamp)).norm() > 0.5)
        frames[k].detections.push_back(clutter);
    }
  Tracker tracker;
  WarningLog warnings;
  tracker.setWarningHandler(warnings.handler());
  const TrackerParams& params = tracker.params();
  const TrackedRun run = runFrames(tracker, frames, people);
  EXPECT_EQ(run.totalSwitches(), 0);
  EXPECT_GE(run.trackedFraction(0), 0.99);
  EXPECT_GE(run.trackedFraction(1), 0.99);
  size_t most_tracks = 0;
  for (const std::vector<TrackOutput>& tracks : run.outputs)
    most_tracks = std::max(most_tracks, tracks.size());
  EXPECT_EQ(most_tracks, static_cast<size_t>(params.max_tracks));
  const long flooded = static_cast<long>(frames.size()) - 30;
  EXPECT_EQ(tracker.statistics().detections_capped, flooded * (500 - params.max_detections_per_frame));
  EXPECT_EQ(warnings.count(TrackerWarning::TooManyDetections), flooded);
  EXPECT_GE(warnings.count(TrackerWarning::TooManyTracks), 1);
  EXPECT_GT(tracker.statistics().tracks_refused, 0);
  EXPECT_EQ(warnings.containing("more than max_detections_per_frame (50); refused 450"), flooded);
}

TEST(Tracker, BadInputIsSkippedWithAWarningAndTracksAreUnaffected)
{
  const std::vector<SimPerson> people = {walker({-2.0, 0.0}, {1.0, 0.0})};
  std::vector<Frame> frames = makeFrames(people, 4.0, 11);
  TrackerParams params;
  params.sensor_frames = {"cam"};
  Tracker tracker(params);
  WarningLog warnings;
  tracker.setWarningHandler(warnings.handler());

  const double nan = std::nan(""), inf = INFINITY;
  int bad_frames = 0;
  auto corrupt = [&](Frame& frame, int kind)
  {
    TrackerDetection bad = frame.detections.at(0);
    bad.position += Eigen::Vector2d(2.0, 2.0);  // far from the walker: would start a track if accepted
    switch (kind)
    {
      case 0:
        bad.position.x() = nan;
        break;
      case 1:
        bad.position = Eigen::Vector2d(1e7, 0.0);
        break;
      case 2:
        bad.height = -1.0;
        break;
      case 3:
        bad.height = inf;
        break;
      case 4:
        bad.confidence = nan;
        break;
      case 5:
        bad.color_histogram.resize(27);
        break;
      case 6:
        bad.color_histogram[3] = nan;
        break;
      case 7:
        bad.color_histogram[3] = -0.5f;
        break;
      case 8:
        bad.sensor_frame = "another_cam";
        break;
      case 9:  // a twin of the walker's own detection
        bad.position = frame.detections[0].position + Eigen::Vector2d(0.03, -0.02);
        bad.confidence -= 0.1;
        break;
    }
    frame.detections.push_back(bad);
    ++bad_frames;
  };
  for (size_t k = 10, kind = 0; k < frames.size(); k += 9, kind = (kind + 1) % 10)
    corrupt(frames[k], static_cast<int>(kind));

  std::vector<Frame> stream;
  for (size_t k = 0; k < frames.size(); ++k)
  {
    stream.push_back(frames[k]);
    if (k == 40)
    {
      Frame nan_stamp = frames[k];
      nan_stamp.stamp = nan;
      stream.push_back(nan_stamp);
      Frame no_sensor = frames[k];
      no_sensor.sensor = "";
      stream.push_back(no_sensor);
      Frame unknown = frames[k];
      unknown.sensor = "ghost_cam";
      unknown.detections[0].sensor_frame = "ghost_cam";
      unknown.detections[0].position += Eigen::Vector2d(3.0, 0.0);
      stream.push_back(unknown);
      Frame empty = frames[k];
      empty.detections.clear();
      stream.push_back(empty);
    }
  }
  TrackedRun run;
  run.ids.assign(1, {});
  for (const Frame& frame : stream)
  {
    tracker.processFrame(frame.stamp, frame.sensor, frame.detections);
    const std::vector<TrackOutput> tracks = tracker.tracks();
    ASSERT_LE(tracks.size(), 1u) << "a bad detection started a track at " << frame.stamp;
    for (const TrackOutput& t : tracks)
      ASSERT_TRUE(t.position.allFinite() && t.covariance.allFinite() && t.velocity.allFinite());
  }
  EXPECT_EQ(tracker.statistics().tracks_created, 1);
  EXPECT_EQ(static_cast<int>(tracker.statistics().detections_rejected), bad_frames);
  EXPECT_EQ(warnings.containing("skipped 1 of 2 detections"), bad_frames);
  for (const char* reason : {"non-finite position", "farther than max_abs_coordinate", "outside [0, max_person_height]",
                             "non-finite confidence", "27 bins, expected 64", "negative or non-finite bins",
                             "differs from the frame's 'cam'", "duplicate detection", "non-finite stamp",
                             "no sensor frame", "unknown sensor 'ghost_cam'"})
    EXPECT_GE(warnings.containing(reason), 1) << reason;

  const std::vector<TrackOutput> tracks = tracker.tracks();
  ASSERT_EQ(tracks.size(), 1u);
  EXPECT_EQ(tracks[0].state, TrackState::Visible);
  EXPECT_LT((tracks[0].position - people[0].path(frames.back().stamp)).norm(), 0.06);
  EXPECT_LT((tracks[0].velocity - Eigen::Vector2d(1.0, 0.0)).norm(), 0.15);
}

TEST(Tracker, TwoDetectionsAtTheSamePlaceInTheFirstFrameMakeOneTrack)
{
  Tracker tracker;
  tracker.setWarningHandler(nullptr);
  TrackerDetection a;
  a.position = Eigen::Vector2d(1.0, 1.0);
  a.height = 1.7;
  a.confidence = 1.0;
  TrackerDetection b = a;
  b.position.x() += 0.05;
  b.confidence = 2.0;
  tracker.processFrame(10.0, "cam", {a, b});
  const std::vector<TrackOutput> tracks = tracker.tracks();
  ASSERT_EQ(tracks.size(), 1u);
  EXPECT_NEAR(tracks[0].confidence, 2.0, 1e-12);  // the more confident one is kept
  EXPECT_NEAR(tracks[0].position.x(), 1.05, 1e-9);
}

TEST(Tracker, ChangingParametersLiveKeepsTheTracks)
{
  const std::vector<SimPerson> people = {walker({0.0, 0.0}, {1.0, 0.0}, kRed, kBlue),
                                         walker({0.0, 2.0}, {1.0, 0.0}, kGreen, kDark)};
  const std::vector<Frame> frames = makeFrames(people, 3.0, 15);
  Tracker tracker;
  for (size_t k = 0; k < frames.size(); ++k)
  {
    if (k == 40)
    {
      TrackerParams params = tracker.params();
      params.adaboost_weak_classifiers = 20;  // restarts the classifiers
      params.adaboost_selectors = 5;
      params.gate_distance = 12.0;
      params.measurement_noise = 0.05;
      tracker.setParams(params);
    }
    if (k == 60)
    {
      TrackerParams params = tracker.params();
      params.appearance_weight = 0.0;
      tracker.setParams(params);
    }
    tracker.processFrame(frames[k].stamp, frames[k].sensor, frames[k].detections);
  }
  EXPECT_EQ(tracker.statistics().tracks_created, 2);
  EXPECT_EQ(tracker.tracks().size(), 2u);
  EXPECT_EQ(tracker.params().adaboost_selectors, 5);
}

TEST(Tracker, ResetForgetsTracksAndTime)
{
  const std::vector<SimPerson> people = {walker({0.0, 0.0}, {1.0, 0.0})};
  Tracker tracker;
  for (const Frame& f : makeFrames(people, 1.0, 12, 0.03, "cam", 100.0))
    tracker.processFrame(f.stamp, f.sensor, f.detections);
  ASSERT_EQ(tracker.tracks().size(), 1u);
  tracker.reset();
  EXPECT_TRUE(tracker.tracks().empty());
  WarningLog warnings;
  tracker.setWarningHandler(warnings.handler());
  tracker.processFrame(0.0, "cam", {});  // earlier than before the reset: no warning, no drop
  EXPECT_TRUE(warnings.messages.empty());
  EXPECT_EQ(tracker.statistics().frames_dropped, 0);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
