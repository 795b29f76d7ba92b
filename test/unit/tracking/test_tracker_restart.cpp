// A restarted tracker (its process died and was respawned) must not hand out ids that consumers
// may still follow: the ROS wrapper keeps the next id outside the process and sets it back here.
#include <gtest/gtest.h>

#include <vector>

#include "rgbd_people_tracking/tracking/tracker.h"

using namespace rgbd_people_tracking;

namespace
{
// One person standing at x, seen `frames` times at 30 Hz from t0.
void seeStandingPerson(Tracker& tracker, double x, double t0, int frames)
{
  for (int k = 0; k < frames; ++k)
  {
    TrackerDetection detection;
    detection.stamp = t0 + k / 30.0;
    detection.sensor_frame = "cam";
    detection.position = Eigen::Vector2d(x, 0.0);
    detection.height = 1.7;
    detection.distance = x;
    detection.confidence = 1.5;
    tracker.processFrame(detection.stamp, "cam", {detection});
  }
}

TEST(TrackerRestart, NextIdContinuesFromTheValueSet)
{
  Tracker before;
  EXPECT_EQ(before.nextTrackId(), 1);
  seeStandingPerson(before, 2.0, 0.0, 5);
  ASSERT_EQ(before.tracks().size(), 1u);
  EXPECT_EQ(before.tracks()[0].id, 1);
  EXPECT_EQ(before.nextTrackId(), 2);

  Tracker restarted;
  restarted.setNextTrackId(before.nextTrackId());
  seeStandingPerson(restarted, 2.0, 0.0, 5);
  ASSERT_EQ(restarted.tracks().size(), 1u);
  EXPECT_EQ(restarted.tracks()[0].id, 2);
  EXPECT_EQ(restarted.nextTrackId(), 3);
}

TEST(TrackerRestart, IdsNeverGoBack)
{
  Tracker tracker;
  tracker.setNextTrackId(40);
  tracker.setNextTrackId(7);  // an older saved value: ignored
  EXPECT_EQ(tracker.nextTrackId(), 40);
  seeStandingPerson(tracker, 3.0, 0.0, 5);
  tracker.reset();
  EXPECT_EQ(tracker.nextTrackId(), 41);
}
}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
