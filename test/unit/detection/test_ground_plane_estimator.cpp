// The floor from a cloud alone (RANSAC with up/height priors), from three points, and the
// ground-plane yaml files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <sys/stat.h>
#include <unistd.h>

#include "rgbd_people_tracking/detection/cloud_io.h"
#include "rgbd_people_tracking/detection/ground_plane_estimator.h"

using namespace rgbd_people_tracking;

namespace
{
const std::string kCloudFile = std::string(SHARED_DATA_DIR) + "/five_people.pcd";

float angleDeg(const GroundPlane& a, const GroundPlane& b)
{
  return std::acos(std::min(1.0f, a.upNormal().dot(b.upNormal()))) * 180.0f / float(M_PI);
}

float sensorHeight(const GroundPlane& p)
{
  return p.heightAbove(Eigen::Vector3f::Zero());
}

void addPoint(Cloud& cloud, float x, float y, float z)
{
  PointT p;
  p.x = x;
  p.y = y;
  p.z = z;
  p.r = p.g = p.b = 100;
  cloud.push_back(p);
}

// Points on the floor y = 1.2 (tilted by `tilt_deg` about x), a wall, and optionally a table
// top 0.75 m above the floor that holds more points than the floor.
Cloud makeRoom(float tilt_deg, bool with_table, unsigned seed = 1)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::normal_distribution<float> noise(0.0f, 0.005f);
  const float t = tilt_deg * float(M_PI) / 180.0f;
  Cloud cloud;
  for (int i = 0; i < 4000; ++i)  // floor, x in [-2, 2], z in [1, 6]
  {
    const float x = -2 + 4 * u(rng), z = 1 + 5 * u(rng), y = 1.2f + noise(rng);
    addPoint(cloud, x, std::cos(t) * y - std::sin(t) * z, std::sin(t) * y + std::cos(t) * z);
  }
  for (int i = 0; i < 3000; ++i)  // a wall at x = 2
    addPoint(cloud, 2.0f + noise(rng), -1.0f + 2.2f * u(rng), 1 + 5 * u(rng));
  if (with_table)
    for (int i = 0; i < 6000; ++i)  // table top at 0.45 m below the sensor
      addPoint(cloud, -0.5f + u(rng), 0.45f + noise(rng), 2 + u(rng));
  cloud.width = std::uint32_t(cloud.size());
  cloud.height = 1;
  return cloud;
}

TEST(GroundPlaneEstimator, RecoversFivePeoplePlaneFromTheCloudAlone)
{
  if (!std::ifstream(kCloudFile).good())
    GTEST_SKIP() << "missing test data file " << kCloudFile;
  const Cloud::Ptr cloud = loadPcdFile(kCloudFile);
  const GroundPlane reference(Eigen::Vector4f(-0.0103586f, 0.997011f, 0.0765573f, -1.26614f));  // README
  GroundPlane plane;
  int inliers = 0;
  ASSERT_TRUE(GroundPlaneEstimator().estimate(*cloud, plane, &inliers));
  EXPECT_GT(inliers, 500);
  EXPECT_LT(angleDeg(plane, reference), 2.0f);
  EXPECT_NEAR(sensorHeight(plane), sensorHeight(reference), 0.03f);
  EXPECT_GT(plane.coefficients[3], 0.0f);  // oriented up
}

TEST(GroundPlaneEstimator, FindsTheFloorNotTheWallNorTheTableAbove)
{
  for (float tilt : {0.0f, 15.0f})
  {
    GroundPlane plane;
    ASSERT_TRUE(GroundPlaneEstimator().estimate(makeRoom(tilt, true), plane)) << tilt;
    const GroundPlane truth(
        Eigen::Vector4f(0.0f, -std::cos(tilt * float(M_PI) / 180), -std::sin(tilt * float(M_PI) / 180), 1.2f));
    EXPECT_LT(angleDeg(plane, truth), 1.0f) << tilt;
    EXPECT_NEAR(sensorHeight(plane), 1.2f, 0.02f) << tilt;
  }
}

TEST(GroundPlaneEstimator, HeightPriorRejectsFloorsAtTheWrongHeight)
{
  GroundPlaneEstimatorParams params;
  params.height_prior = 0.45f;  // only the table top fits
  params.max_height_error = 0.1f;
  GroundPlane plane;
  ASSERT_TRUE(GroundPlaneEstimator(params).estimate(makeRoom(0, true), plane));
  EXPECT_NEAR(sensorHeight(plane), 0.45f, 0.02f);
  params.height_prior = 3.0f;  // nothing there
  EXPECT_FALSE(GroundPlaneEstimator(params).estimate(makeRoom(0, true), plane));
}

TEST(GroundPlaneEstimator, FailsWithoutAFloor)
{
  GroundPlane plane;
  const GroundPlaneEstimator estimator;
  EXPECT_FALSE(estimator.estimate(Cloud(), plane));
  Cloud wall;
  for (int i = 0; i < 500; ++i)
    addPoint(wall, 1.0f, -1.0f + 0.004f * i, 1.0f + 0.01f * (i % 37));
  EXPECT_FALSE(estimator.estimate(wall, plane));
  Cloud nan_cloud = makeRoom(0, false);
  for (auto& p : nan_cloud.points)
    p.z = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(estimator.estimate(nan_cloud, plane));
  // A ceiling (above the sensor) is not a floor.
  Cloud ceiling;
  for (int i = 0; i < 1000; ++i)
    addPoint(ceiling, -1.0f + 0.002f * i, -1.5f, 1.0f + 0.003f * (i % 997));
  EXPECT_FALSE(estimator.estimate(ceiling, plane));
}

TEST(GroundPlaneEstimator, PlaneFromThreePoints)
{
  GroundPlane plane;
  ASSERT_TRUE(GroundPlaneEstimator::fromThreePoints({0, 1.3f, 2}, {1, 1.3f, 3}, {-1, 1.3f, 4}, plane));
  EXPECT_NEAR(sensorHeight(plane), 1.3f, 1e-5);
  EXPECT_GT(plane.coefficients[3], 0.0f);
  EXPECT_LT((plane.upNormal() - Eigen::Vector3f(0, -1, 0)).norm(), 1e-5f);
  // Any order of the points gives the same oriented plane.
  GroundPlane swapped;
  ASSERT_TRUE(GroundPlaneEstimator::fromThreePoints({1, 1.3f, 3}, {0, 1.3f, 2}, {-1, 1.3f, 4}, swapped));
  EXPECT_LT((swapped.coefficients - plane.coefficients).norm(), 1e-5f);

  EXPECT_FALSE(GroundPlaneEstimator::fromThreePoints({0, 1, 1}, {1, 1, 2}, {2, 1, 3}, plane));    // collinear
  EXPECT_FALSE(GroundPlaneEstimator::fromThreePoints({0, 1, 1}, {0, 1, 1}, {2, 1, 3}, plane));    // repeated
  EXPECT_FALSE(GroundPlaneEstimator::fromThreePoints({1, 0, 0}, {0, 1, 0}, {-1, -1, 0}, plane));  // through sensor
  EXPECT_FALSE(GroundPlaneEstimator::fromThreePoints({0, std::nanf(""), 1}, {1, 1, 2}, {2, 1, 4}, plane));
}

// A scratch directory removed at the end.
class GroundPlaneYaml : public ::testing::Test
{
protected:
  void SetUp() override
  {
    char pattern[] = "/tmp/ground_plane_yaml_XXXXXX";
    ASSERT_NE(mkdtemp(pattern), nullptr);
    dir_ = pattern;
  }
  void TearDown() override
  {
    if (!dir_.empty())
    {
      EXPECT_EQ(std::system(("rm -rf '" + dir_ + "'").c_str()), 0);
    }
  }
  std::string write(const std::string& name, const std::string& text)
  {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path) << text;
    return path;
  }
  static std::string read(const std::string& path)
  {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  std::string dir_;
};

TEST_F(GroundPlaneYaml, SaveThenLoadGivesThePlaneAndFrameBack)
{
  const GroundPlane plane(Eigen::Vector4f(-0.0103586f, 0.997011f, 0.0765573f, -1.26614f));
  const std::string path = dir_ + "/ground.yaml";
  std::string error;
  ASSERT_TRUE(saveGroundPlaneYaml(path, plane, "camera_rgb_optical_frame", &error)) << error;
  GroundPlane loaded;
  std::string frame;
  ASSERT_TRUE(loadGroundPlaneYaml(path, loaded, &frame, &error)) << error;
  EXPECT_LT((loaded.coefficients - plane.coefficients).norm(), 1e-6f);
  EXPECT_EQ(frame, "camera_rgb_optical_frame");
}

TEST_F(GroundPlaneYaml, AcceptsCommentsAndAListOverSeveralLines)
{
  const std::string path = write("ground.yaml",
                                 "# floor of the lab\nframe_id: cam_rgb_optical_frame  # optical\n"
                                 "ground_plane: [0.0, -1.0,\n   0.0, 1.25]\n");
  GroundPlane plane;
  std::string frame, error;
  ASSERT_TRUE(loadGroundPlaneYaml(path, plane, &frame, &error)) << error;
  EXPECT_FLOAT_EQ(plane.coefficients[3], 1.25f);
  EXPECT_EQ(frame, "cam_rgb_optical_frame");
}

TEST_F(GroundPlaneYaml, ErrorsNameTheFileAndWhatIsWrong)
{
  GroundPlane plane;
  std::string error;
  auto fails = [&](const std::string& path, const std::string& expected)
  {
    error.clear();
    EXPECT_FALSE(loadGroundPlaneYaml(path, plane, nullptr, &error)) << path;
    EXPECT_NE(error.find(path), std::string::npos) << error;
    EXPECT_NE(error.find(expected), std::string::npos) << error;
  };
  fails(dir_ + "/missing.yaml", "cannot open");
  fails(write("three.yaml", "ground_plane: [0, -1, 1.2]\n"), "line 1: ground_plane needs 4 numbers");
  fails(write("word.yaml", "frame_id: x\nground_plane: [0, -1, zero, 1.2]\n"), "line 2");
  fails(write("nokey.yaml", "plane: [0, -1, 0, 1.2]\n"), "no `ground_plane` field");
  fails(write("zero.yaml", "ground_plane: [0, 0, 0, 1.2]\n"), "zero or non-finite normal");
  fails(write("open.yaml", "ground_plane: [0, -1, 0, 1.2\n"), "never closed");
  fails(write("garbage.yaml", "this is not yaml\n"), "expected `key: value`");
}

TEST_F(GroundPlaneYaml, FailedSaveLeavesTheExistingFileAlone)
{
  const std::string path = write("ground.yaml", "ground_plane: [0, -1, 0, 1.2]\nframe_id: cam\n");
  const std::string before = read(path);
  std::string error;
  EXPECT_FALSE(saveGroundPlaneYaml(path, GroundPlane(), "cam", &error));
  EXPECT_NE(error.find(path), std::string::npos) << error;
  EXPECT_EQ(read(path), before);

  const std::string unwritable = dir_ + "/no/such/dir/ground.yaml";
  EXPECT_FALSE(saveGroundPlaneYaml(unwritable, GroundPlane(Eigen::Vector4f(0, -1, 0, 1)), "cam", &error));
  EXPECT_NE(error.find(unwritable), std::string::npos) << error;
  // No temporary file left behind.
  EXPECT_EQ(std::system(("test $(ls '" + dir_ + "' | wc -l) -eq 1").c_str()), 0);
}

// ground_initialization (often root) saves with this function: a link planted at the temporary's
// name (path.tmp.<pid>) must not make it overwrite the link's target.
TEST_F(GroundPlaneYaml, SymlinkAtTheTemporaryNameIsNotFollowed)
{
  const std::string victim = write("victim.conf", "precious\n");
  const std::string path = dir_ + "/ground.yaml";
  const std::string planted = path + ".tmp." + std::to_string(::getpid());
  ASSERT_EQ(::symlink(victim.c_str(), planted.c_str()), 0);
  std::string error;
  ASSERT_TRUE(saveGroundPlaneYaml(path, GroundPlane(Eigen::Vector4f(0, -1, 0, 1.2f)), "cam", &error)) << error;
  EXPECT_EQ(read(victim), "precious\n");
  struct stat link_stat;
  ASSERT_EQ(::lstat(planted.c_str(), &link_stat), 0);
  EXPECT_TRUE(S_ISLNK(link_stat.st_mode)) << "the planted link is someone else's: left alone";
  GroundPlane loaded;
  ASSERT_TRUE(loadGroundPlaneYaml(path, loaded, nullptr, &error)) << error;
  EXPECT_FLOAT_EQ(loaded.coefficients[3], 1.2f);
}

TEST_F(GroundPlaneYaml, SymlinkAtTheFinalNameIsRefusedNamingThePath)
{
  const std::string victim = write("victim.conf", "precious\n");
  const std::string path = dir_ + "/ground.yaml";
  ASSERT_EQ(::symlink(victim.c_str(), path.c_str()), 0);
  std::string error;
  EXPECT_FALSE(saveGroundPlaneYaml(path, GroundPlane(Eigen::Vector4f(0, -1, 0, 1.2f)), "cam", &error));
  EXPECT_NE(error.find(path + ": it is a symbolic link"), std::string::npos) << error;
  EXPECT_EQ(read(victim), "precious\n");
  struct stat link_stat;
  ASSERT_EQ(::lstat(path.c_str(), &link_stat), 0);
  EXPECT_TRUE(S_ISLNK(link_stat.st_mode));
}
}  // namespace

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
