// The people detector on the real five_people.pcd frame (both classifiers, landscape and
// portrait), on rendered scenes (ground removal, clustering, head-based sub-clustering), and
// on bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <numeric>

#include "rgbd_people_tracking/detection/cloud_io.h"
#include "rgbd_people_tracking/detection/hog_classifier.h"
#include "rgbd_people_tracking/detection/people_detector.h"
#include "rendered_scene.h"

using namespace rgbd_people_tracking;

namespace
{
const std::string kDataDir = SHARED_DATA_DIR;
const std::string kCloudFile = kDataDir + "/five_people.pcd";
const std::string kSvmFile = kDataDir + "/trainedLinearSVMForPeopleDetectionWithHOG.yaml";

// shared/data/README.md: the plane and the five people PCL's reference run accepts (> -1.5).
const GroundPlane kFivePeopleGround(Eigen::Vector4f(-0.0103586f, 0.997011f, 0.0765573f, -1.26614f));
const std::vector<Eigen::Vector3f> kFivePeople = {{-0.924f, 0.202f, 2.166f},
                                                  {-0.597f, 0.225f, 2.416f},
                                                  {0.470f, 0.201f, 2.644f},
                                                  {0.123f, 0.157f, 2.883f},
                                                  {0.758f, 0.231f, 1.928f}};

bool fileExists(const std::string& path)
{
  return std::ifstream(path).good();
}

#define REQUIRE_FILE(path) \
  if (!fileExists(path))   \
  GTEST_SKIP() << "missing test data file " << (path)

// The people matched one to one with the expected centres, each within `tolerance`.
::testing::AssertionResult sameCentres(const std::vector<PersonDetection>& people,
                                       const std::vector<Eigen::Vector3f>& expected, float tolerance)
{
  if (people.size() != expected.size())
    return ::testing::AssertionFailure() << people.size() << " people, expected " << expected.size();
  std::vector<bool> used(people.size(), false);
  for (const Eigen::Vector3f& e : expected)
  {
    int best = -1;
    for (std::size_t i = 0; i < people.size(); ++i)
      if (!used[i] && (people[i].centroid - e).norm() < tolerance &&
          (best < 0 || (people[i].centroid - e).norm() < (people[best].centroid - e).norm()))
        best = int(i);
    if (best < 0)
      return ::testing::AssertionFailure() << "nobody within " << tolerance << " m of " << e.transpose();
    used[best] = true;
  }
  return ::testing::AssertionSuccess();
}

class FivePeople : public ::testing::Test
{
protected:
  void SetUp() override
  {
    REQUIRE_FILE(kCloudFile);
    cloud_ = loadPcdFile(kCloudFile);
  }
  Cloud::Ptr cloud_;
  const CameraIntrinsics intrinsics_;  // Kinect VGA, as in the README
};

TEST_F(FivePeople, PclSvmFindsExactlyTheFivePeople)
{
  REQUIRE_FILE(kSvmFile);
  PeopleDetectorParams params;
  params.svm_file = kSvmFile;
  params.confidence_threshold = kDefaultPclSvmThreshold;  // -1.5, as the reference run
  const PeopleDetector detector(params);
  DetectionReport report;
  const auto people =
      detector.detectOrganized(*cloud_, intrinsics_, kFivePeopleGround, VoxelFilterParams(), nullptr, &report);
  EXPECT_EQ(report.status, DetectionStatus::kOk) << report.reason;
  EXPECT_TRUE(sameCentres(people, kFivePeople, 0.15f));
  for (const auto& p : people)
    EXPECT_GT(p.confidence, -1.5f);
}

TEST_F(FivePeople, OpenCvDefaultClassifierFindsExactlyTheFivePeople)
{
  const PeopleDetector detector;  // OpenCV's people detector at its default threshold
  ASSERT_FALSE(detector.classifier().usesPclSvm());
  const auto people = detector.detectOrganized(*cloud_, intrinsics_, kFivePeopleGround, VoxelFilterParams());
  EXPECT_TRUE(sameCentres(people, kFivePeople, 0.15f));
}

// Two of the five stand where the HOG window crosses the image's border (the left one, and the
// right one at 1.9 m): scored on the blocks in view as well, they score higher with both
// classifiers; the other candidates, whose windows lie inside the image (among them the two that
// are no people), score as before.
TEST_F(FivePeople, PeopleTheImageBorderCutsAreAlsoScoredOnTheBlocksInView)
{
  for (const bool svm : {false, true})
  {
    if (svm)
      REQUIRE_FILE(kSvmFile);
    PeopleDetectorParams params;
    params.keep_rejected = true;
    if (svm)
    {
      params.svm_file = kSvmFile;
      params.confidence_threshold = kDefaultPclSvmThreshold;
    }
    PeopleDetectorParams padded = params;
    padded.border_aware_hog = false;
    const auto ours =
        PeopleDetector(params).detectOrganized(*cloud_, intrinsics_, kFivePeopleGround, VoxelFilterParams());
    const auto before =
        PeopleDetector(padded).detectOrganized(*cloud_, intrinsics_, kFivePeopleGround, VoxelFilterParams());
    ASSERT_EQ(ours.size(), before.size());
    int raised = 0, same = 0;
    for (const auto& d : ours)
      for (const auto& b : before)
      {
        if ((d.centroid - b.centroid).norm() > 1e-4f)
          continue;
        const bool at_border =
            (d.centroid - kFivePeople[0]).norm() < 0.15f || (d.centroid - kFivePeople[4]).norm() < 0.15f;
        if (at_border)
        {
          EXPECT_GT(d.confidence, b.confidence + 0.3f) << (svm ? "svm" : "opencv") << " at " << d.centroid.transpose();
          ++raised;
        }
        else
        {
          EXPECT_FLOAT_EQ(d.confidence, b.confidence) << (svm ? "svm" : "opencv") << " at " << d.centroid.transpose();
          ++same;
        }
      }
    EXPECT_EQ(raised, 2) << (svm ? "svm" : "opencv");
    EXPECT_EQ(same, 5) << (svm ? "svm" : "opencv");  // three people and the two other candidates
  }
}

TEST_F(FivePeople, DefaultThresholdSeparatesPeopleFromTheOtherCandidatesWithMargin)
{
  PeopleDetectorParams params;
  params.keep_rejected = true;
  params.reject_floating = false;  // PCL has no such check
  const PeopleDetector detector(params);
  const auto candidates = detector.detectOrganized(*cloud_, intrinsics_, kFivePeopleGround, VoxelFilterParams());
  ASSERT_EQ(candidates.size(), 7u);  // the reference run's 7 clusters
  // Best first: five people, then the two far half-seen clusters.
  for (int i = 0; i < 5; ++i)
    EXPECT_GT(candidates[i].confidence, kDefaultOpenCvHogThreshold + 0.5f);
  for (int i = 5; i < 7; ++i)
    EXPECT_LT(candidates[i].confidence, kDefaultOpenCvHogThreshold - 0.5f);
  for (std::size_t i = 1; i < candidates.size(); ++i)
    EXPECT_GE(candidates[i - 1].confidence, candidates[i].confidence);
  // One of the two far clusters shows no legs, but something nearer hides where they would be: it
  // does not float, so the floating check keeps it for HOG, which rejects it (above). The people
  // all stay candidates.
  params.reject_floating = true;
  DetectionReport report;
  const auto kept = PeopleDetector(params).detectOrganized(*cloud_, intrinsics_, kFivePeopleGround, VoxelFilterParams(),
                                                           nullptr, &report);
  ASSERT_EQ(kept.size(), 7u);
  EXPECT_EQ(report.floating, 0);
  for (int i = 0; i < 5; ++i)
    EXPECT_FLOAT_EQ(kept[i].confidence, candidates[i].confidence);
}

TEST_F(FivePeople, DetectionsCarryGeometryBoxAndColourHistogram)
{
  PeopleDetectorParams params;
  params.histogram_bins_per_channel = 4;
  const PeopleDetector detector(params);
  DetectionTimings timings;
  const auto people = detector.detectOrganized(*cloud_, intrinsics_, kFivePeopleGround, VoxelFilterParams(), &timings);
  ASSERT_EQ(people.size(), 5u);
  for (const auto& p : people)
  {
    EXPECT_GT(p.height, 1.6f);
    EXPECT_LT(p.height, 1.9f);
    EXPECT_NEAR((p.top - p.bottom).norm(), p.height, 1e-3);
    EXPECT_NEAR(p.distance, p.centroid.norm(), 1e-4);
    EXPECT_NEAR(kFivePeopleGround.heightAbove(p.bottom), 0.0f, 0.05f);  // on the (refitted) floor
    EXPECT_GT(p.num_points, 30);
    EXPECT_FALSE(p.box.empty());
    EXPECT_GE(p.box.x, 0);
    EXPECT_GE(p.box.y, 0);
    EXPECT_LE(p.box.x + p.box.width, 640);
    EXPECT_LE(p.box.y + p.box.height, 480);
    ASSERT_EQ(p.color_histogram.size(), 64u);
    EXPECT_NEAR(std::accumulate(p.color_histogram.begin(), p.color_histogram.end(), 0.0f), 1.0f, 1e-4);
  }
  // The leftmost person is cut by the image border, the three in the middle are whole.
  int fully_visible = 0;
  for (const auto& p : people)
    fully_visible += p.fully_visible;
  EXPECT_EQ(fully_visible, 3);
  EXPECT_GT(timings.voxel_ms, 0.0);
  EXPECT_GT(timings.clustering_ms, 0.0);
  EXPECT_GT(timings.hog_ms, 0.0);
  EXPECT_GE(timings.total_ms, timings.voxel_ms + timings.ground_ms + timings.clustering_ms + timings.subclustering_ms +
                                  timings.hog_ms - 1e-6);
}

// The box a track predicts for a person the detector did not give (kSeenWholeWidthToHeight) is as
// wide as the boxes of the real people seen whole (0.30 to 0.35 of their height); the narrower
// width for partly hidden clusters (kPersonWidthToHeight) is not.
TEST_F(FivePeople, SeenWholeWidthIsThatOfTheRealPeopleSeenWhole)
{
  const PeopleDetector detector;
  const auto people = detector.detectOrganized(*cloud_, intrinsics_, kFivePeopleGround, VoxelFilterParams());
  std::vector<float> ratios;
  for (const auto& p : people)
    if (p.fully_visible)
      ratios.push_back(float(p.box.width) / float(p.box.height));
  ASSERT_EQ(ratios.size(), 3u);
  std::sort(ratios.begin(), ratios.end());
  EXPECT_NEAR(kSeenWholeWidthToHeight, ratios[1], 0.03f);
  EXPECT_LT(kPersonWidthToHeight, ratios.front());
}

TEST_F(FivePeople, ReportsTheRefittedFloor)
{
  const PeopleDetector detector;
  DetectionReport report;
  detector.detectOrganized(*cloud_, intrinsics_, kFivePeopleGround, VoxelFilterParams(), nullptr, &report);
  ASSERT_TRUE(report.ground.valid());
  const float angle = std::acos(std::min(1.0f, report.ground.upNormal().dot(kFivePeopleGround.upNormal())));
  EXPECT_LT(angle * 180.0f / float(M_PI), 3.0f);
  EXPECT_NEAR(report.ground.heightAbove(Eigen::Vector3f::Zero()), 1.266f, 0.03f);
  EXPECT_GT(report.no_ground_points, 5000);
}

TEST_F(FivePeople, InfAndNanPointsDoNotChangeTheResult)
{
  Cloud noisy = *cloud_;
  const float inf = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < noisy.size(); i += 97)
  {
    PointT& p = noisy.points[i];
    if (i % 3 == 0)
      p.x = inf;
    else if (i % 3 == 1)
      p.z = -inf;
    else
      p.y = std::numeric_limits<float>::quiet_NaN();
  }
  const PeopleDetector detector;
  DetectionReport report;
  const auto people =
      detector.detectOrganized(noisy, intrinsics_, kFivePeopleGround, VoxelFilterParams(), nullptr, &report);
  EXPECT_EQ(report.status, DetectionStatus::kOk);
  EXPECT_TRUE(sameCentres(people, kFivePeople, 0.15f));
}

// The frame as a sensor turned by 90 degrees records it (seen from behind). Clockwise: pixel
// (u, v) moves to (H-1-v, u), points (x, y, z) become (-y, x, z); counter-clockwise: pixel (u, v)
// moves to (v, W-1-u), points become (y, -x, z).
Cloud rotateQuarterTurn(const Cloud& in, bool clockwise)
{
  Cloud out;
  out.width = in.height;
  out.height = in.width;
  out.points.resize(in.size());
  for (std::uint32_t v2 = 0; v2 < out.height; ++v2)
    for (std::uint32_t u2 = 0; u2 < out.width; ++u2)
    {
      PointT p = clockwise ? in.points[std::size_t(in.height - 1 - u2) * in.width + v2]
                           : in.points[std::size_t(u2) * in.width + (in.width - 1 - v2)];
      const float x = p.x;
      p.x = clockwise ? -p.y : p.y;
      p.y = clockwise ? x : -x;
      out.points[std::size_t(v2) * out.width + u2] = p;
    }
  out.is_dense = in.is_dense;
  return out;
}

TEST_F(FivePeople, PortraitSensorFindsTheSamePeopleWithTheSameScores)
{
  PeopleDetectorParams params;
  params.keep_rejected = true;  // every candidate: the masks of nearer points decide some of them
  const auto landscape =
      PeopleDetector(params).detectOrganized(*cloud_, intrinsics_, kFivePeopleGround, VoxelFilterParams());
  params.portrait = true;
  for (const bool clockwise : {true, false})
  {
    SCOPED_TRACE(clockwise ? "turned clockwise" : "turned counter-clockwise");
    const Cloud portrait = rotateQuarterTurn(*cloud_, clockwise);
    CameraIntrinsics k;
    k.width = 480;
    k.height = 640;
    k.cx = clockwise ? 479 - 239.5 : 239.5;
    k.cy = clockwise ? 319.5 : 639 - 319.5;
    const Eigen::Vector4f& g = kFivePeopleGround.coefficients;
    const GroundPlane ground(clockwise ? Eigen::Vector4f(-g.y(), g.x(), g.z(), g.w())
                                       : Eigen::Vector4f(g.y(), -g.x(), g.z(), g.w()));
    const auto people = PeopleDetector(params).detectOrganized(portrait, k, ground, VoxelFilterParams());
    std::vector<PersonDetection> back = people;
    for (auto& p : back)
      p.centroid = clockwise ? Eigen::Vector3f(p.centroid.y(), -p.centroid.x(), p.centroid.z())
                             : Eigen::Vector3f(-p.centroid.y(), p.centroid.x(), p.centroid.z());
    std::vector<PersonDetection> accepted;
    std::copy_if(back.begin(), back.end(), std::back_inserter(accepted),
                 [&](const PersonDetection& p) { return p.confidence > params.confidence_threshold; });
    EXPECT_TRUE(sameCentres(accepted, kFivePeople, 0.15f));
    ASSERT_EQ(back.size(), landscape.size());
    // The upright patch is the landscape one, and so are the masks of what is nearer, so the
    // scores agree.
    for (const auto& p : back)
    {
      float closest = std::numeric_limits<float>::max(), confidence = 0;
      for (const auto& q : landscape)
        if ((q.centroid - p.centroid).norm() < closest)
        {
          closest = (q.centroid - p.centroid).norm();
          confidence = q.confidence;
        }
      EXPECT_LT(closest, 0.01f);
      EXPECT_NEAR(p.confidence, confidence, 1e-4f);
      EXPECT_GT(p.box.width, p.box.height);  // people lie on their side in the portrait image
    }
  }
}

TEST_F(FivePeople, LowerResolutionsStillFindThePeople)
{
  const PeopleDetector detector;
  for (int factor : {2, 4})
  {
    const Cloud small = subsampleOrganized(*cloud_, factor);
    const auto people = detector.detectOrganized(small, subsampledIntrinsics(intrinsics_, factor), kFivePeopleGround,
                                                 VoxelFilterParams());
    EXPECT_TRUE(sameCentres(people, kFivePeople, 0.15f)) << "subsampled by " << factor;
  }
}

// --- Rendered scenes (rendered_scene.h). No data files needed.
using test::RenderedPanel;
using test::RenderedPerson;
using test::renderScene;

const GroundPlane kRenderedFloor(Eigen::Vector4f(0.0f, -1.0f, 0.0f, 1.3f));

std::vector<PersonDetection> candidatesIn(const Cloud& cloud, DetectionReport* report = nullptr)
{
  PeopleDetectorParams params;
  params.keep_rejected = true;  // rendered cylinders are not for HOG to judge
  return PeopleDetector(params).detectOrganized(cloud, CameraIntrinsics(), kRenderedFloor, VoxelFilterParams(), nullptr,
                                                report);
}

bool hasCandidateNear(const std::vector<PersonDetection>& people, float x, float z, float tolerance)
{
  for (const auto& p : people)
    if (std::hypot(p.bottom.x() - x, p.bottom.z() - z) < tolerance)
      return true;
  return false;
}

TEST(RenderedScene, SeparatePeopleBecomeCandidatesWithTheirHeights)
{
  const Cloud cloud = renderScene({{-1.0f, 3.0f, 1.80f}, {0.8f, 4.0f, 1.65f}});
  DetectionReport report;
  const auto people = candidatesIn(cloud, &report);
  ASSERT_EQ(report.status, DetectionStatus::kOk) << report.reason;
  ASSERT_EQ(people.size(), 2u);
  EXPECT_TRUE(hasCandidateNear(people, -1.0f, 3.0f, 0.15f));
  EXPECT_TRUE(hasCandidateNear(people, 0.8f, 4.0f, 0.15f));
  for (const auto& p : people)
  {
    const float expected = p.bottom.z() < 3.5f ? 1.80f : 1.65f;
    EXPECT_NEAR(p.height, expected, 0.05f);
    EXPECT_TRUE(p.fully_visible);
  }
  // The floor is removed: what is left is the two people.
  EXPECT_LT(report.no_ground_points, 1000);
}

TEST(RenderedScene, HeadBasedSubclusteringSplitsTwoTouchingPeople)
{
  // Bodies touch (0.4 m apart, radius 0.2 m): one Euclidean cluster with two heads.
  const Cloud cloud = renderScene({{-0.2f, 3.0f, 1.75f}, {0.2f, 3.0f, 1.70f}});
  DetectionReport report;
  const auto people = candidatesIn(cloud, &report);
  EXPECT_EQ(report.clusters, 1);
  ASSERT_EQ(people.size(), 2u);
  EXPECT_TRUE(hasCandidateNear(people, -0.2f, 3.0f, 0.12f));
  EXPECT_TRUE(hasCandidateNear(people, 0.2f, 3.0f, 0.12f));
}

TEST(RenderedScene, HeadsCloserThanTheMinimumDistanceStayOnePerson)
{
  PeopleDetectorParams params;
  params.keep_rejected = true;
  params.heads_minimum_distance = 0.5f;  // the two heads above are 0.4 m apart
  const Cloud cloud = renderScene({{-0.2f, 3.0f, 1.75f}, {0.2f, 3.0f, 1.70f}});
  const auto people =
      PeopleDetector(params).detectOrganized(cloud, CameraIntrinsics(), kRenderedFloor, VoxelFilterParams());
  EXPECT_EQ(people.size(), 1u);
}

TEST(RenderedScene, TooShortOrTooTallClustersAreNotPeople)
{
  const Cloud cloud = renderScene({{-1.0f, 3.0f, 1.0f}, {0.0f, 3.0f, 1.75f}, {1.0f, 3.0f, 2.6f}});
  const auto people = candidatesIn(cloud);
  ASSERT_EQ(people.size(), 1u);
  EXPECT_TRUE(hasCandidateNear(people, 0.0f, 3.0f, 0.15f));
}

TEST(RenderedScene, ClustersWithoutLegsInPlainViewAreNotPeople)
{
  // Coats on a rack: a person-sized shape from 0.7 m up, the floor in front of it in view.
  RenderedPerson coats{0.0f, 4.0f, 1.8f};
  coats.bottom = 0.7f;
  DetectionReport report;
  EXPECT_TRUE(candidatesIn(renderScene({coats}), &report).empty());
  EXPECT_EQ(report.floating, 1);
  // The same shape is kept when the check is off...
  PeopleDetectorParams params;
  params.keep_rejected = true;
  params.reject_floating = false;
  EXPECT_EQ(PeopleDetector(params)
                .detectOrganized(renderScene({coats}), CameraIntrinsics(), kRenderedFloor, VoxelFilterParams())
                .size(),
            1u);
  // ... and a person whose legs a low wall hides is a person: the wall hides the floor too.
  const Cloud behind_wall = renderScene({{0.0f, 4.0f, 1.8f}}, 1.3f, {{-0.8f, 0.8f, 3.2f, 0.8f}});
  const auto people = candidatesIn(behind_wall, &report);
  ASSERT_EQ(people.size(), 1u);
  EXPECT_EQ(report.floating, 0);
  EXPECT_FALSE(people[0].fully_visible);
  EXPECT_TRUE(hasCandidateNear(people, 0.0f, 4.0f, 0.15f));
}

TEST(RenderedScene, ClustersWhoseLegsANearerPersonHidesAreCandidates)
{
  // A tall person 0.45 m behind a shorter, slim one, in line with the camera: the legs are hidden,
  // but the floor just in front of the rear person's foot point shows beside and in front of the
  // front person. What hides the legs makes it a candidate for HOG to judge, not a floating shape.
  RenderedPerson rear{0.0f, 4.0f, 1.9f};
  rear.bottom = 0.7f;  // what the camera sees of it: nothing below the front person's hips
  RenderedPerson front{0.0f, 3.55f, 1.55f};
  front.radius = 0.12f;
  DetectionReport report;
  const auto people = candidatesIn(renderScene({front, rear}), &report);
  EXPECT_EQ(report.floating, 0);
  EXPECT_TRUE(hasCandidateNear(people, 0.0f, 4.0f, 0.15f));
  EXPECT_TRUE(hasCandidateNear(people, 0.0f, 3.55f, 0.15f));
}

TEST(RenderedScene, AFarPersonInPiecesADepthStepApartIsOneCandidate)
{
  // At 6.5 m the Kinect's depth comes in steps of about 0.13 m: the legs can land a step or two
  // behind the body, too far to join its cluster and too few points to be one. The body alone
  // floats (no legs, the floor in front in view); with its legs merged on the floor it stands.
  RenderedPerson body{0.0f, 6.5f, 1.75f};
  body.bottom = 0.65f;
  const RenderedPanel legs{-0.08f, 0.08f, 6.5f + 0.1f, 0.45f};  // the lower legs
  const Cloud cloud = renderScene({body}, 1.3f, {legs});
  DetectionReport report;
  const auto people = candidatesIn(cloud, &report);
  EXPECT_EQ(report.clusters, 1);  // the legs are a piece, not a cluster
  EXPECT_EQ(report.floating, 0);
  ASSERT_EQ(people.size(), 1u);
  EXPECT_TRUE(hasCandidateNear(people, 0.0f, 6.5f, 0.15f));
  EXPECT_TRUE(people[0].fully_visible);  // feet on the floor
  // Without the pieces (PCL's rule: clusters under min_cluster_points dropped first) it floats.
  PeopleDetectorParams pcl_rule;
  pcl_rule.keep_rejected = true;
  pcl_rule.min_fragment_points = pcl_rule.min_cluster_points;
  DetectionReport pcl_report;
  EXPECT_TRUE(PeopleDetector(pcl_rule)
                  .detectOrganized(cloud, CameraIntrinsics(), kRenderedFloor, VoxelFilterParams(), nullptr, &pcl_report)
                  .empty());
  EXPECT_EQ(pcl_report.floating, 1);
}

// The occlusion-aware score (occlusion_aware_hog) changes only candidates whose lower part is
// hidden by something nearer: a person behind a low wall is rescored, a panel standing alone (a
// cabinet) and a person in plain view keep their plain score.
TEST(RenderedScene, OnlyCandidatesHiddenBelowByANearerObstacleAreRescored)
{
  auto confidences = [](const Cloud& cloud, bool occlusion_aware)
  {
    PeopleDetectorParams params;
    params.keep_rejected = true;
    params.occlusion_aware_hog = occlusion_aware;
    std::vector<float> out;
    for (const PersonDetection& d :
         PeopleDetector(params).detectOrganized(cloud, CameraIntrinsics(), kRenderedFloor, VoxelFilterParams()))
      out.push_back(d.confidence);
    return out;
  };
  const Cloud behind_wall = renderScene({{0.0f, 4.0f, 1.8f}}, 1.3f, {{-0.8f, 0.8f, 3.2f, 0.8f}});
  const std::vector<float> plain = confidences(behind_wall, false), aware = confidences(behind_wall, true);
  ASSERT_EQ(plain.size(), 1u);
  ASSERT_EQ(aware.size(), 1u);
  EXPECT_NE(plain[0], aware[0]);
  const Cloud cabinet_and_person = renderScene({{0.8f, 3.5f, 1.75f}}, 1.3f, {{-0.9f, -0.3f, 4.0f, 1.6f}});
  EXPECT_EQ(confidences(cabinet_and_person, false), confidences(cabinet_and_person, true));
  EXPECT_FALSE(confidences(cabinet_and_person, true).empty());
}

// The side-occlusion-aware score (side_occlusion_aware_hog) changes only candidates that something
// nearer hides at one side: a person 45 % behind another is rescored (its blocks of the nearer
// person neutral) and passes the threshold; the nearer person and one in plain view keep their
// score.
TEST(RenderedScene, OnlyAPersonHalfHiddenBehindANearerOneIsRescoredAtTheSide)
{
  auto detections = [](const Cloud& cloud, bool side_aware)
  {
    PeopleDetectorParams params;
    params.keep_rejected = true;
    params.side_occlusion_aware_hog = side_aware;
    return PeopleDetector(params).detectOrganized(cloud, CameraIntrinsics(), kRenderedFloor, VoxelFilterParams());
  };
  const Eigen::Vector3f hidden_person(0.45f, 0.0f, 4.6f);
  const Cloud scene = renderScene({{0.1f, 3.2f, 1.75f}, {0.45f, 4.6f, 1.8f}, {-1.4f, 4.0f, 1.7f}});
  const auto plain = detections(scene, false), aware = detections(scene, true);
  ASSERT_EQ(plain.size(), 3u);
  ASSERT_EQ(aware.size(), 3u);
  int rescored = 0;
  for (const PersonDetection& a : aware)
    for (const PersonDetection& p : plain)
    {
      if ((a.centroid - p.centroid).norm() > 1e-4f)
        continue;
      const Eigen::Vector2f floor_offset(a.centroid.x() - hidden_person.x(), a.centroid.z() - hidden_person.z());
      if (floor_offset.norm() < 0.3f)
      {
        // Below the default threshold before, above it now (-2.4 -> -0.7 with OpenCV's classifier).
        EXPECT_LT(p.confidence, PeopleDetectorParams().confidence_threshold) << a.centroid.transpose();
        EXPECT_GT(a.confidence, PeopleDetectorParams().confidence_threshold + 0.2f) << a.centroid.transpose();
        ++rescored;
      }
      else
      {
        EXPECT_FLOAT_EQ(a.confidence, p.confidence) << a.centroid.transpose();
      }
    }
  EXPECT_EQ(rescored, 1);
}

// --- Bad input: no crash, no people, and a reason.
class BadInput : public ::testing::Test
{
protected:
  BadInput() : cloud_(renderScene({{0.0f, 3.0f, 1.75f}})) {}
  DetectionStatus statusOf(const Cloud& cloud, const CameraIntrinsics& k, const GroundPlane& ground)
  {
    DetectionReport report;
    const auto people = detector_.detectOrganized(cloud, k, ground, VoxelFilterParams(), nullptr, &report);
    EXPECT_TRUE(people.empty());
    if (report.status != DetectionStatus::kOk)
    {
      EXPECT_FALSE(report.reason.empty());
    }
    return report.status;
  }
  Cloud cloud_;
  PeopleDetector detector_;
  const CameraIntrinsics k_;
};

TEST_F(BadInput, EmptyCloud)
{
  EXPECT_EQ(statusOf(Cloud(), k_, kRenderedFloor), DetectionStatus::kEmptyCloud);
  DetectionReport report;
  EXPECT_TRUE(
      detector_.detect(Cloud(), cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(90)), k_, kRenderedFloor, nullptr, &report)
          .empty());
  EXPECT_EQ(report.status, DetectionStatus::kEmptyCloud);
}

TEST_F(BadInput, AllPointsNanOrInf)
{
  Cloud bad = cloud_;
  for (std::size_t i = 0; i < bad.size(); ++i)
    bad.points[i].z = i % 2 ? std::numeric_limits<float>::quiet_NaN() : std::numeric_limits<float>::infinity();
  EXPECT_EQ(statusOf(bad, k_, kRenderedFloor), DetectionStatus::kNoFinitePoints);

  Cloud voxels;
  voxels.points.resize(10);
  for (auto& p : voxels.points)
    p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
  voxels.width = 10;
  voxels.height = 1;
  DetectionReport report;
  detector_.detect(voxels, cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(90)), k_, kRenderedFloor, nullptr, &report);
  EXPECT_EQ(report.status, DetectionStatus::kNoFinitePoints);
}

TEST_F(BadInput, UnorganizedCloudForDetectOrganized)
{
  Cloud flat = cloud_;
  flat.width = std::uint32_t(flat.size());
  flat.height = 1;
  EXPECT_EQ(statusOf(flat, k_, kRenderedFloor), DetectionStatus::kNotOrganized);
}

TEST_F(BadInput, UnorganizedVoxelCloudIsWhatDetectExpects)
{
  Cloud voxels;
  cv::Mat bgr;
  VoxelFilter().filter(cloud_, voxels, &bgr);
  ASSERT_EQ(voxels.height, 1u);
  PeopleDetectorParams params;
  params.keep_rejected = true;
  DetectionReport report;
  const auto people = PeopleDetector(params).detect(voxels, bgr, k_, kRenderedFloor, nullptr, &report);
  EXPECT_EQ(report.status, DetectionStatus::kOk);
  EXPECT_EQ(people.size(), 1u);
}

TEST_F(BadInput, CloudWithoutColour)
{
  Cloud grey = cloud_;
  for (auto& p : grey.points)
    p.rgba = 0;
  EXPECT_EQ(statusOf(grey, k_, kRenderedFloor), DetectionStatus::kNoColour);
}

TEST_F(BadInput, ImageSizeDisagreesWithIntrinsics)
{
  CameraIntrinsics qvga = k_.scaledTo(320, 240);
  EXPECT_EQ(statusOf(cloud_, qvga, kRenderedFloor), DetectionStatus::kImageMismatch);
  Cloud voxels;
  VoxelFilter().filter(cloud_, voxels);
  DetectionReport report;
  detector_.detect(voxels, cv::Mat(240, 320, CV_8UC3, cv::Scalar::all(90)), k_, kRenderedFloor, nullptr, &report);
  EXPECT_EQ(report.status, DetectionStatus::kImageMismatch);
  EXPECT_NE(report.reason.find("320x240"), std::string::npos) << report.reason;
  detector_.detect(voxels, cv::Mat(480, 640, CV_8UC1, cv::Scalar::all(90)), k_, kRenderedFloor, nullptr, &report);
  EXPECT_EQ(report.status, DetectionStatus::kImageMismatch);
  detector_.detect(voxels, cv::Mat(), k_, kRenderedFloor, nullptr, &report);
  EXPECT_EQ(report.status, DetectionStatus::kImageMismatch);
}

TEST_F(BadInput, InvalidGroundPlane)
{
  EXPECT_EQ(statusOf(cloud_, k_, GroundPlane()), DetectionStatus::kInvalidGround);
  EXPECT_EQ(statusOf(cloud_, k_, GroundPlane(Eigen::Vector4f(0, std::nanf(""), 0, 1))),
            DetectionStatus::kInvalidGround);
  EXPECT_EQ(statusOf(cloud_, k_, GroundPlane(Eigen::Vector4f(0, -1, 0, 0))), DetectionStatus::kInvalidGround);
}

TEST_F(BadInput, InvalidIntrinsics)
{
  CameraIntrinsics k = k_;
  k.fx = 0;
  Cloud voxels;
  cv::Mat bgr;
  VoxelFilter().filter(cloud_, voxels, &bgr);
  DetectionReport report;
  EXPECT_TRUE(detector_.detect(voxels, bgr, k, kRenderedFloor, nullptr, &report).empty());
  EXPECT_EQ(report.status, DetectionStatus::kInvalidIntrinsics);
}

TEST_F(BadInput, InvalidVoxelParameters)
{
  VoxelFilterParams voxel;
  voxel.voxel_size = 0;
  DetectionReport report;
  EXPECT_TRUE(detector_.detectOrganized(cloud_, k_, kRenderedFloor, voxel, nullptr, &report).empty());
  EXPECT_EQ(report.status, DetectionStatus::kInvalidParameters);
}

TEST(PeopleDetectorSvm, MissingOrMalformedSvmFileThrowsNamingTheFile)
{
  PeopleDetectorParams params;
  params.svm_file = "/nonexistent/svm.yaml";
  try
  {
    PeopleDetector detector(params);
    FAIL() << "no exception";
  }
  catch (const std::runtime_error& e)
  {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/svm.yaml"), std::string::npos) << e.what();
  }
  // setParams keeps the working classifier when the new file fails.
  PeopleDetector detector;
  EXPECT_THROW(detector.setParams(params), std::runtime_error);
  EXPECT_TRUE(detector.params().svm_file.empty());
  EXPECT_FALSE(detector.classifier().usesPclSvm());
}
}  // namespace

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
