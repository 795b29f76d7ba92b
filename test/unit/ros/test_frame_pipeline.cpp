// The frame pipeline's rules shared by the nodelets and track_bag: the cloud/image pairing, the
// tracks-file rows (the same bytes as harness/mot_files.write_mot_file), the predicted boxes of
// people hidden behind others, and the per-instance log throttle.
#include <gtest/gtest.h>

#include <pcl_conversions/pcl_conversions.h>

#include "rgbd_people_tracking/ros/frame_pipeline.h"
#include "rgbd_people_tracking/ros/log_throttle.h"
#include "rgbd_people_tracking/ros/message_conversions.h"

using namespace rgbd_people_tracking;

namespace
{
RosCloudConstPtr cloudAt(double stamp)
{
  RosCloudPtr cloud(new Cloud);
  std_msgs::Header header;
  header.stamp = ros::Time(stamp);
  header.frame_id = "camera_rgb_optical_frame";
  cloud->header = pcl_conversions::toPCL(header);
  return cloud;
}

sensor_msgs::ImageConstPtr imageAt(double stamp)
{
  sensor_msgs::ImagePtr image(new sensor_msgs::Image);
  image->header.stamp = ros::Time(stamp);
  return image;
}

sensor_msgs::CameraInfoConstPtr info()
{
  return sensor_msgs::CameraInfoConstPtr(new sensor_msgs::CameraInfo);
}
}  // namespace

TEST(PythonFloatRepr, WritesWhatPythonReprWrites)
{
  // Each expected text is repr(float(value)) in Python 3.
  EXPECT_EQ(pythonFloatRepr(0.0), "0.0");
  EXPECT_EQ(pythonFloatRepr(-0.0), "-0.0");
  EXPECT_EQ(pythonFloatRepr(12.0), "12.0");
  EXPECT_EQ(pythonFloatRepr(640.0), "640.0");
  EXPECT_EQ(pythonFloatRepr(0.1), "0.1");
  EXPECT_EQ(pythonFloatRepr(-1.2345678901234567), "-1.2345678901234567");
  EXPECT_EQ(pythonFloatRepr(0.0001), "0.0001");
  EXPECT_EQ(pythonFloatRepr(0.00001), "1e-05");
  EXPECT_EQ(pythonFloatRepr(1.5e-7), "1.5e-07");
  EXPECT_EQ(pythonFloatRepr(1e15), "1000000000000000.0");
  EXPECT_EQ(pythonFloatRepr(1e16), "1e+16");
  EXPECT_EQ(pythonFloatRepr(1.25e22), "1.25e+22");
  EXPECT_EQ(pythonFloatRepr(123456.789), "123456.789");
  EXPECT_EQ(pythonFloatRepr(1.0 / 3.0), "0.3333333333333333");
}

TEST(TracksFileRows, ConfirmedTracksWithABoxOnlyInTheEvaluatorsFormat)
{
  TrackArray tracks;
  Track seen;
  seen.id = 7;
  seen.state = Track::VISIBLE;
  seen.has_box = true;
  seen.box.x_offset = 12;
  seen.box.y_offset = 30;
  seen.box.width = 40;
  seen.box.height = 100;
  seen.confidence = 0.1f;  // float32: written as 0.1, as harness/evaluate.py reads it
  seen.position.x = 1.5;
  seen.position.y = -0.25;
  Track unconfirmed = seen, without_box = seen, empty_box = seen;
  unconfirmed.id = 8;
  unconfirmed.state = Track::NEW;
  without_box.id = 9;
  without_box.has_box = false;
  empty_box.id = 10;
  empty_box.box.width = 0;
  tracks.tracks = {seen, unconfirmed, without_box, empty_box};
  const std::vector<TracksFileRow> rows = tracksFileRows(tracks, 3);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].frame, 3u);
  EXPECT_EQ(rows[0].id, 7u);
  EXPECT_EQ(rows[0].line, "3,7,12.0,30.0,40.0,100.0,0.1,1.5,-0.25,0.0\n");
}

// A person hidden behind a nearer one keeps a predicted box for as long as they stay hidden, from
// before predicted_box_timeout ran out; one with nobody in front loses it after the timeout, and so
// does one "behind" a person at the same depth (side by side: that one hides nothing). A person who
// lost the box does not get it back when someone later passes in front of where they are predicted
// (they may have walked out of range long ago). Nor does a track seen for less than the timeout
// before it went unseen (a duplicate in a crowd, confirmed and then lost: not a person behind).
TEST(TracksAfterFrame, APersonHiddenBehindASeenOneKeepsThePredictedBoxWhileHidden)
{
  // Camera 1 m over the fixed frame's origin, looking along +x (optical: x right, y down, z forward).
  Eigen::Isometry3d sensor_from_fixed = Eigen::Isometry3d::Identity();
  sensor_from_fixed.linear() << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  sensor_from_fixed.translation() = Eigen::Vector3d(0.0, 1.0, 0.0);
  DetectionArray frame;
  frame.sensor_frame = "camera_rgb_optical_frame";
  frame.intrinsics = {525.0, 0.0, 319.5, 0.0, 525.0, 239.5, 0.0, 0.0, 1.0};
  frame.image_width = 640;
  frame.image_height = 480;
  CameraIntrinsics k;

  TrackOutput front;
  front.id = 1;
  front.state = TrackState::Visible;
  front.position = Eigen::Vector2d(3.0, 0.0);
  front.height = 1.7;
  front.has_box = true;
  front.sensor_frame = frame.sensor_frame;
  front.box = projectPersonBox(front.position, front.height, sensor_from_fixed, k);
  TrackOutput behind = front;
  behind.id = 2;
  behind.state = TrackState::Occluded;
  behind.position = Eigen::Vector2d(5.0, 0.05);
  behind.has_box = false;
  behind.age = 10.0;  // seen for seconds before it went behind `front`
  TrackOutput alone = behind, beside = behind, returning = behind, far = behind, brief = behind;
  alone.id = 3;
  alone.position = Eigen::Vector2d(5.0, 2.0);
  beside.id = 4;
  beside.position = Eigen::Vector2d(3.1, 0.05);
  returning.id = 5;
  returning.position = Eigen::Vector2d(5.0, 2.0);  // unseen and alone: it loses its box
  far.id = 7;
  far.position = Eigen::Vector2d(kHiddenMaxDepth + 1.0, 0.1);  // hidden, but beyond a trustworthy prediction
  brief.id = 8;
  brief.position = Eigen::Vector2d(5.0, -0.05);  // hidden like `behind`, but seen for 0.2 s only

  const double timeout = 0.6;
  BoxesShown shown;
  // Within the timeout every confirmed unseen track keeps its predicted box, hidden or not.
  for (TrackOutput* t : {&behind, &alone, &beside, &returning, &far, &brief})
    t->time_since_detection = 0.3;
  brief.age = 0.5;
  TrackArray out = tracksAfterFrame({front, behind, alone, beside, returning, far, brief}, frame, &sensor_from_fixed,
                                    timeout, &shown);
  for (const Track& t : out.tracks)
    EXPECT_TRUE(t.has_box) << "track " << t.id;
  EXPECT_EQ(shown[frame.sensor_frame], (std::set<uint32_t>{1, 2, 3, 4, 5, 7, 8}));

  for (TrackOutput* t : {&behind, &alone, &beside, &returning, &far, &brief})
    t->time_since_detection = 1.0;
  brief.age = 1.2;
  out = tracksAfterFrame({front, behind, alone, beside, returning, far, brief}, frame, &sensor_from_fixed, timeout,
                         &shown);
  EXPECT_TRUE(out.tracks[0].has_box);
  EXPECT_FALSE(out.tracks[0].box_predicted);
  EXPECT_TRUE(out.tracks[1].has_box);
  EXPECT_TRUE(out.tracks[1].box_predicted);
  EXPECT_FALSE(out.tracks[2].has_box);
  EXPECT_FALSE(out.tracks[3].has_box);
  EXPECT_FALSE(out.tracks[4].has_box);
  EXPECT_FALSE(out.tracks[5].has_box);
  EXPECT_FALSE(out.tracks[6].has_box);  // as hidden as `behind`, but seen for 0.2 s

  // Later someone stands in front of where `returning` is predicted: it stays without a box,
  // while `behind`, hidden all along, keeps its own.
  TrackOutput front2 = front;
  front2.id = 6;
  front2.position = Eigen::Vector2d(3.0, 1.2);
  front2.box = projectPersonBox(front2.position, front2.height, sensor_from_fixed, k);
  behind.time_since_detection = returning.time_since_detection = 1.5;
  out = tracksAfterFrame({front, behind, returning, front2}, frame, &sensor_from_fixed, timeout, &shown);
  EXPECT_TRUE(out.tracks[1].has_box);
  EXPECT_FALSE(out.tracks[2].has_box);

  // Without the state (nobody carries the chain) or without the camera pose, no hidden box.
  EXPECT_FALSE(tracksAfterFrame({front, behind}, frame, &sensor_from_fixed, timeout).tracks[1].has_box);
  EXPECT_FALSE(tracksAfterFrame({front, behind}, frame, nullptr, timeout, &shown).tracks[1].has_box);
  EXPECT_EQ(shown[frame.sensor_frame], (std::set<uint32_t>{1}));
}

TEST(FrameAssembler, PairsTheNearestImageWithinTheBoundInEitherOrder)
{
  FrameAssembler assembler(0.02);
  EXPECT_TRUE(assembler.setCameraInfo(info()).empty());
  // Image first.
  EXPECT_TRUE(assembler.addImage(imageAt(10.0)).empty());
  EXPECT_TRUE(assembler.addImage(imageAt(10.015)).empty());
  std::vector<AssembledFrame> ready = assembler.addCloud(cloudAt(10.01));
  ASSERT_EQ(ready.size(), 1u);
  EXPECT_EQ(ready[0].image->header.stamp, ros::Time(10.015));  // 5 ms away, not 10 ms
  // Cloud first: it waits for its image.
  EXPECT_TRUE(assembler.addCloud(cloudAt(10.1)).empty());
  ready = assembler.addImage(imageAt(10.1));
  ASSERT_EQ(ready.size(), 1u);
  EXPECT_EQ(pcl_conversions::fromPCL(ready[0].cloud->header.stamp), ros::Time(10.1));
  EXPECT_EQ(assembler.takeDroppedClouds(), 0u);
}

TEST(FrameAssembler, DropsACloudOnceNoImageCanPairAndWaitsForCameraInfo)
{
  FrameAssembler assembler(0.02);
  EXPECT_TRUE(assembler.addImage(imageAt(5.0)).empty());
  EXPECT_TRUE(assembler.addCloud(cloudAt(5.0)).empty());  // no camera_info yet
  EXPECT_EQ(assembler.setCameraInfo(info()).size(), 1u);
  EXPECT_TRUE(assembler.addCloud(cloudAt(5.1)).empty());
  EXPECT_TRUE(assembler.addImage(imageAt(5.2)).empty());  // 0.1 s later than the cloud: hopeless
  EXPECT_EQ(assembler.takeDroppedClouds(), 1u);
  EXPECT_TRUE(assembler.addImage(imageAt(5.1)).empty());  // the cloud is gone
}

TEST(LogThrottle, EachInstanceAndKindHasItsOwnPeriod)
{
  LogThrottle first_detector, second_detector;
  EXPECT_TRUE(first_detector.allow("no_image", 5.0, 100.0));
  // Another instance (another nodelet in the same manager) still gets its first warning out.
  EXPECT_TRUE(second_detector.allow("no_image", 5.0, 100.5));
  // Another kind of the same instance too.
  EXPECT_TRUE(first_detector.allow("no_camera_info", 5.0, 101.0));
  EXPECT_FALSE(first_detector.allow("no_image", 5.0, 102.0));
  EXPECT_FALSE(first_detector.allow("no_image", 5.0, 103.0));
  long suppressed = -1;
  EXPECT_TRUE(first_detector.allow("no_image", 5.0, 105.0, &suppressed));
  EXPECT_EQ(suppressed, 2);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
