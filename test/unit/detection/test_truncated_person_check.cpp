// Close range (issue 13): people whose head is above the view become truncated detections on
// their floor position; walls, door frames, cabinets, a chair and an arm seen from the same
// distances give nothing. Rendered frames (close_range_scene.h), no data files.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "close_range_scene.h"
#include "rgbd_people_tracking/detection/people_detector.h"
#include "rgbd_people_tracking/detection/truncated_person_check.h"

namespace rgbd_people_tracking
{
namespace
{
using test::CloseScene;

constexpr float kCameraHeight = 1.1f;  // a Kinect on the front of a base
const float kDistances[] = {0.7f, 1.0f, 1.4f, 1.8f};
// A level camera sees the head of a 1.75 m person from about 1.4 m; pitched down 12 degrees
// (a camera looking at the floor ahead) the head stays out of view to beyond 1.8 m.
const float kPitches[] = {0.0f, 12.0f};

std::vector<PersonDetection> detectIn(const CloseScene& scene, float pitch, DetectionReport* report = nullptr)
{
  static const PeopleDetector detector;  // OpenCV's HOG, default parameters
  return detector.detectOrganized(test::renderCloseScene(scene, kCameraHeight, pitch), CameraIntrinsics(),
                                  test::closeRangeFloor(kCameraHeight, pitch), VoxelFilterParams(), nullptr, report);
}

std::string describe(const std::vector<PersonDetection>& people)
{
  std::string text;
  for (const PersonDetection& d : people)
  {
    char line[200];
    std::snprintf(line, sizeof(line), "[%s at (%.2f %.2f %.2f) evidence %.2f box %d,%d %dx%d] ",
                  d.truncated ? "truncated" : "full", d.bottom.x(), d.bottom.y(), d.bottom.z(), d.evidence, d.box.x,
                  d.box.y, d.box.width, d.box.height);
    text += line;
  }
  return text;
}

struct PersonCase
{
  float x, z, height, yaw;
};

TEST(TruncatedPerson, PeopleWithTheHeadOutOfViewAreFoundOnTheirFloorPosition)
{
  int checked = 0;
  for (float pitch : kPitches)
    for (float z : kDistances)
      for (const PersonCase& c : {PersonCase{0.0f, z, 1.75f, 0.0f}, PersonCase{0.12f * z, z, 1.65f, 1.5708f},
                                  PersonCase{-0.15f * z, z, 1.85f, 0.6f}})
      {
        // Side-on at 0.7 m the near arm is closer than the Kinect's 0.5 m: no depth there.
        if (c.yaw > 1.0f && c.z < 1.0f)
          continue;
        if (test::visibleTop(c.z, kCameraHeight, pitch) > c.height - 0.22f)
          continue;  // head in view
        ++checked;
        CloseScene scene;
        scene.addPerson(c.x, c.z, c.height, c.yaw);
        const std::vector<PersonDetection> people = detectIn(scene, pitch);
        const std::string where = "person at x " + std::to_string(c.x) + " z " + std::to_string(c.z) + " yaw " +
                                  std::to_string(c.yaw) + ", pitch " + std::to_string(pitch) + ": " + describe(people);
        ASSERT_EQ(people.size(), 1u) << where;
        const PersonDetection& d = people[0];
        EXPECT_TRUE(d.truncated) << where;
        EXPECT_FALSE(d.fully_visible) << where;
        const Eigen::Vector3f truth = test::closeRangeFloorPoint(c.x, c.z, kCameraHeight, pitch);
        EXPECT_LT((d.bottom - truth).norm(), 0.15f) << where;
        EXPECT_GT(d.evidence, 0.0f) << where;
        // The box is clipped to the image and starts at its top row.
        EXPECT_EQ(d.box.y, 0) << where;
        EXPECT_GE(d.box.x, 0) << where;
        EXPECT_LE(d.box.x + d.box.width, 640) << where;
        EXPECT_LE(d.box.y + d.box.height, 480) << where;
        EXPECT_GT(d.box.width, 0) << where;
        EXPECT_EQ(d.color_histogram.size(), 64u) << where;
      }
  EXPECT_GE(checked, 10);  // every distance is checked with the head out of view
}

// Seen side-on, a slim person's trunk is about 0.2 m across the view: three 6 cm voxel columns.
TEST(TruncatedPerson, ASlimPersonSeenSideOnIsFound)
{
  for (float pitch : kPitches)
    for (float z : {1.0f, 1.4f})
    {
      if (test::visibleTop(z, kCameraHeight, pitch) > 1.6f - 0.22f)
        continue;  // head in view
      CloseScene scene;
      scene.addPerson(0.05f, z, 1.6f, 1.5708f, 0.85f);
      const std::vector<PersonDetection> people = detectIn(scene, pitch);
      const std::string where =
          "at " + std::to_string(z) + " m, pitch " + std::to_string(pitch) + ": " + describe(people);
      ASSERT_EQ(people.size(), 1u) << where;
      EXPECT_TRUE(people[0].truncated) << where;
      EXPECT_LT((people[0].bottom - test::closeRangeFloorPoint(0.05f, z, kCameraHeight, pitch)).norm(), 0.15f) << where;
    }
}

// Thinner than any trunk: a lamp post or a coat stand's pole that ends below the view's top.
TEST(TruncatedPerson, AThinPoleIsNotAPerson)
{
  for (float pitch : kPitches)
    for (float z : kDistances)
      for (float radius : {0.04f, 0.06f, 0.08f})
      {
        CloseScene scene;
        scene.addPole(0.05f, z, radius, 2.0f);
        const std::vector<PersonDetection> people = detectIn(scene, pitch);
        EXPECT_TRUE(people.empty()) << "pole of radius " << radius << " at " << z << " m, pitch " << pitch << ": "
                                    << describe(people);
      }
}

// A coat on a rack cut by the top border is as wide and as round as a trunk, and the rack's pole
// reaches the floor: only the legs tell them apart. Generated tuning scene 1034: a robot driving
// towards a coat rack 4 m ahead, its top above the view, kept a confirmed track on it for 4 s.
TEST(TruncatedPerson, ACoatOnARackIsNotAPerson)
{
  int cut = 0;
  for (float pitch : kPitches)
    for (float z : {1.4f, 1.8f, 2.4f, 3.0f, 3.6f})
      for (float angle : {0.0f, 0.8f, 1.5708f, 2.4f})
        for (float coat_bottom : {0.65f, 0.8f})
        {
          if (test::visibleTop(z, kCameraHeight, pitch) > 1.7f)
            continue;  // the rack is seen whole
          ++cut;
          CloseScene scene;
          scene.addCoatRack(0.1f, z, angle, coat_bottom);
          const std::vector<PersonDetection> people = detectIn(scene, pitch);
          EXPECT_TRUE(people.empty()) << "coat rack at " << z << " m, coat at " << angle << " rad down to "
                                      << coat_bottom << " m, pitch " << pitch << ": " << describe(people);
        }
  EXPECT_GE(cut, 6);
}

TEST(TruncatedPerson, TwoPeopleSideBySideAreTwoDetections)
{
  for (float z : {1.0f, 1.5f})
  {
    CloseScene scene;
    scene.addPerson(-0.3f, z, 1.75f);
    scene.addPerson(0.32f, z, 1.70f);
    const std::vector<PersonDetection> people = detectIn(scene, 12.0f);
    ASSERT_EQ(people.size(), 2u) << "at " << z << ": " << describe(people);
    EXPECT_TRUE(people[0].truncated && people[1].truncated) << describe(people);
  }
}

TEST(TruncatedPerson, WallsDoorFramesCabinetsChairsAndArmsGiveNothing)
{
  struct Case
  {
    std::string name;
    void (*build)(CloseScene&, float z);
  };
  const Case cases[] = {
      {"wall", [](CloseScene& s, float z) { s.addWallWithDoor(z, 0, 0); }},
      {"oblique wall", [](CloseScene& s, float z) { s.addBox(0.0f, z + 0.5f, 6.0f, 0.12f, 2.8f, 0.5f); }},
      {"wall edge", [](CloseScene& s, float z) { s.addBox(-1.6f + 0.2f * z, z, 3.0f, 0.12f, 2.8f); }},
      {"door frame", [](CloseScene& s, float z) { s.addWallWithDoor(z, -0.45f, 0.45f); }},
      {"door frame to the side", [](CloseScene& s, float z) { s.addWallWithDoor(z, 0.1f, 1.0f); }},
      {"free-standing door frame",
       [](CloseScene& s, float z)
       {
         s.addBox(-0.49f, z, 0.08f, 0.12f, 2.1f);
         s.addBox(0.49f, z, 0.08f, 0.12f, 2.1f);
         s.addBox(0.0f, z, 1.06f, 0.12f, 0.1f, 0.0f, 2.0f);
       }},
      {"cabinet", [](CloseScene& s, float z) { s.addBox(0.0f, z + 0.22f, 0.6f, 0.45f, 1.95f); }},
      {"narrow cabinet", [](CloseScene& s, float z) { s.addBox(0.1f, z + 0.2f, 0.4f, 0.4f, 2.0f); }},
      {"cabinet corner", [](CloseScene& s, float z) { s.addBox(0.0f, z + 0.3f, 0.5f, 0.45f, 1.95f, 0.785f); }},
      {"cabinet at 30 degrees", [](CloseScene& s, float z) { s.addBox(-0.1f, z + 0.3f, 0.6f, 0.45f, 1.95f, 0.52f); }},
      {"chair", [](CloseScene& s, float z) { s.addChair(0.0f, z + 0.2f); }},
      {"chair sideways", [](CloseScene& s, float z) { s.addChair(0.1f, z + 0.2f, 1.5708f); }},
      {"raised arm", [](CloseScene& s, float z) { s.addBox(0.1f, z, 0.09f, 0.09f, 2.2f, 0.0f, 0.9f); }},
      {"arm of a person beside the view",
       [](CloseScene& s, float z) { s.addPerson(0.62f * z + 0.24f, z, 1.75f, 0.0f); }},
  };
  for (float pitch : kPitches)
    for (float z : kDistances)
      for (const Case& c : cases)
      {
        CloseScene scene;
        c.build(scene, z);
        const std::vector<PersonDetection> people = detectIn(scene, pitch);
        EXPECT_TRUE(people.empty()) << c.name << " at " << z << " m, pitch " << pitch << ": " << describe(people);
      }
}

// A pole cut by the top border where the view reaches higher than the head of the tallest person
// (max_height less a head) is taller than a person: the obstacles scene's pole, 2.5 to 3.5 m ahead
// of its robot, was a confirmed track for 2.5 s.
TEST(TruncatedPerson, APoleWhereTheViewReachesOverAnyHeadIsNotAPerson)
{
  for (float z : {2.6f, 3.2f, 4.0f})
  {
    ASSERT_GT(test::visibleTop(z, kCameraHeight, 0.0f), 2.3f - kHeadHeight);
    CloseScene scene;
    scene.addPole(0.1f, z, 0.1f, 3.0f);
    const std::vector<PersonDetection> people = detectIn(scene, 0.0f);
    EXPECT_TRUE(people.empty()) << "pole at " << z << " m: " << describe(people);
  }
  // A person there has the head in view: a full detection, not a truncated one.
  CloseScene scene;
  scene.addPerson(0.1f, 2.6f, 1.8f);
  for (const PersonDetection& d : detectIn(scene, 0.0f))
    EXPECT_FALSE(d.truncated) << describe({d});
}

TEST(TruncatedPerson, CanBeSwitchedOff)
{
  CloseScene scene;
  scene.addPerson(0.0f, 1.0f);
  PeopleDetectorParams params;
  params.detect_truncated = false;
  const std::vector<PersonDetection> people =
      PeopleDetector(params).detectOrganized(test::renderCloseScene(scene, kCameraHeight, 0.0f), CameraIntrinsics(),
                                             test::closeRangeFloor(kCameraHeight, 0.0f), VoxelFilterParams());
  for (const PersonDetection& d : people)
    EXPECT_FALSE(d.truncated);
}
}  // namespace
}  // namespace rgbd_people_tracking

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
