// Loading .pcd files (clear errors, never a crash on a broken file), subsampling, intrinsics.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <pcl/io/pcd_io.h>
#include <sstream>

#include "rgbd_people_tracking/detection/cloud_io.h"

using namespace rgbd_people_tracking;

namespace
{
const std::string kCloudFile = std::string(SHARED_DATA_DIR) + "/five_people.pcd";

class CloudFiles : public ::testing::Test
{
protected:
  void SetUp() override
  {
    char pattern[] = "/tmp/cloud_io_XXXXXX";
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
  std::string write(const std::string& name, const std::string& bytes)
  {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }
  std::string loadError(const std::string& path)
  {
    try
    {
      loadPcdFile(path);
    }
    catch (const std::runtime_error& e)
    {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      return e.what();
    }
    ADD_FAILURE() << "no error loading " << path;
    return "";
  }
  std::string dir_;
};

TEST_F(CloudFiles, BrokenFilesGiveErrorsNotCrashes)
{
  EXPECT_NE(loadError(dir_ + "/missing.pcd").find("cannot open"), std::string::npos);
  EXPECT_NE(loadError(write("text.pcd", "Tests read them from ../shared/data\nand skip\n")).find("unexpected header"),
            std::string::npos);
  EXPECT_NE(loadError(write("empty.pcd", "")).find("no FIELDS"), std::string::npos);
  const std::string header =
      "VERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 1\n"
      "WIDTH 4\nHEIGHT 2\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 8\n";
  EXPECT_NE(loadError(write("short.pcd", header + "DATA binary\n" + std::string(20, '\0'))).find("cut short"),
            std::string::npos);
  EXPECT_NE(loadError(write("lz.pcd", header + "DATA binary_compressed\n" + std::string(6, '\1'))).find("compressed"),
            std::string::npos);
  EXPECT_NE(
      loadError(write("mismatch.pcd", "FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n"))
          .find("different numbers"),
      std::string::npos);
  EXPECT_NE(
      loadError(write("points.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 2\nPOINTS 3\nDATA ascii\n"))
          .find("WIDTH x HEIGHT"),
      std::string::npos);
  EXPECT_NE(
      loadError(write("noxyz.pcd", "FIELDS a b\nSIZE 4 4\nTYPE F F\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2\n"))
          .find("no x y z"),
      std::string::npos);
}

TEST_F(CloudFiles, CloudWithoutColourLoadsBlack)
{
  const std::string path = write("xyz.pcd",
                                 "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 1\nPOINTS 2\n"
                                 "DATA ascii\n1 2 3\n4 5 nan\n");
  const Cloud::Ptr cloud = loadPcdFile(path);
  ASSERT_EQ(cloud->size(), 2u);
  EXPECT_FLOAT_EQ(cloud->points[0].z, 3.0f);
  const CloudSummary summary = summarize(*cloud);
  EXPECT_EQ(summary.finite, 1u);
  EXPECT_FALSE(summary.has_colour);
}

TEST_F(CloudFiles, FivePeopleLoadsOrganizedAndSubsamples)
{
  if (!std::ifstream(kCloudFile).good())
    GTEST_SKIP() << "missing test data file " << kCloudFile;
  const Cloud::Ptr cloud = loadPcdFile(kCloudFile);
  EXPECT_EQ(cloud->width, 640u);
  EXPECT_EQ(cloud->height, 480u);
  EXPECT_EQ(summarize(*cloud).finite, 239075u);  // shared/data/README.md
  EXPECT_TRUE(summarize(*cloud).has_colour);
  const Cloud qvga = subsampleOrganized(*cloud, 2);
  EXPECT_EQ(qvga.width, 320u);
  EXPECT_EQ(qvga.height, 240u);
  const PointT& a = qvga.points[10 * 320 + 7];
  const PointT& b = cloud->points[20 * 640 + 14];
  EXPECT_EQ(a.rgba, b.rgba);
  // Pixel (u, v) of the subsampled cloud is (2u, 2v) of the original: the intrinsics agree.
  const CameraIntrinsics k = subsampledIntrinsics(CameraIntrinsics(), 2);
  for (std::size_t i = 0; i < qvga.size(); i += 997)
  {
    const PointT& p = qvga.points[i];
    if (!std::isfinite(p.z))
      continue;
    EXPECT_NEAR(k.fx * p.x / p.z + k.cx, double(i % 320), 0.6);
    EXPECT_NEAR(k.fy * p.y / p.z + k.cy, double(i / 320), 0.6);
  }
}

TEST(Intrinsics, KinectForLandscapePortraitAndOtherSizes)
{
  const CameraIntrinsics vga = kinectIntrinsics(640, 480);
  EXPECT_DOUBLE_EQ(vga.fx, 525.0);
  EXPECT_DOUBLE_EQ(vga.cx, 319.5);
  const CameraIntrinsics portrait = kinectIntrinsics(480, 640);
  EXPECT_DOUBLE_EQ(portrait.fx, 525.0);
  EXPECT_DOUBLE_EQ(portrait.fy, 525.0);
  EXPECT_DOUBLE_EQ(portrait.cx, 239.5);
  EXPECT_DOUBLE_EQ(portrait.cy, 319.5);
  const CameraIntrinsics qvga = kinectIntrinsics(320, 240);
  EXPECT_DOUBLE_EQ(qvga.fx, 262.5);
  EXPECT_EQ(qvga.width, 320);
}
}  // namespace

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
