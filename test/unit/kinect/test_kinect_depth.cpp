// The Kinect's 11-bit disparity <-> depth: the known points of the model, round trips within one
// disparity step, no-reading values, and the frame conversion the driver applies (in mm).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "rgbd_people_tracking/kinect/kinect_depth.h"

using namespace rgbd_people_tracking;

TEST(KinectDepth, ModelPointsAndNoReadings)
{
  const DisparityModel model;                              // 0.075 m, 580 px, offset 1090
  EXPECT_NEAR(model.depthMetres(1090 - 348), 1.0, 1e-12);  // 8 * 0.075 * 580 = 348
  EXPECT_NEAR(model.depthMetres(1090 - 87), 4.0, 1e-12);
  EXPECT_EQ(model.depthMetres(DisparityModel::kNoReading), 0.0);
  EXPECT_EQ(model.depthMetres(1090), 0.0);  // at infinity
  EXPECT_EQ(model.depthMetres(1500), 0.0);  // beyond it
  EXPECT_EQ(model.rawDisparity(std::nan("")), DisparityModel::kNoReading);
  EXPECT_EQ(model.rawDisparity(0.0), DisparityModel::kNoReading);
  EXPECT_EQ(model.rawDisparity(0.1), DisparityModel::kNoReading);  // nearer than raw 0 can say
}

TEST(KinectDepth, RoundTripWithinOneDisparityStep)
{
  const DisparityModel model;
  for (double z = 0.5; z <= 9.0; z += 0.01)
  {
    const std::uint16_t raw = model.rawDisparity(z);
    ASSERT_LT(raw, DisparityModel::kNoReading) << z;
    // One raw step is dz = z^2 / (8 b f): 2.9 mm at 1 m, 23 cm at 9 m; rounding costs half of it.
    const double half_step = 0.5 * z * z / (8.0 * model.baseline * model.focal) * 1.05;
    EXPECT_NEAR(model.depthMetres(raw), z, half_step) << z;
    EXPECT_EQ(model.rawDisparity(model.depthMetres(raw)), raw);  // exact for depths on the lattice
  }
}

TEST(KinectDepth, FrameToMillimetres)
{
  DisparityModel model;
  model.focal = 525.0;
  const std::vector<std::uint16_t> raw = {1090 - 315, DisparityModel::kNoReading, 1090, 0, 4095};
  std::vector<std::uint16_t> mm(raw.size(), 12345);
  disparityToMillimetres(raw.data(), raw.size(), model, mm.data());
  EXPECT_EQ(mm[0], 1000);  // 8 * 0.075 * 525 = 315 -> 1 m
  EXPECT_EQ(mm[1], 0);
  EXPECT_EQ(mm[2], 0);
  EXPECT_EQ(mm[3], static_cast<std::uint16_t>(std::round(315.0 / 1090.0 * 1000.0)));
  EXPECT_EQ(mm[4], 0);  // not an 11-bit value
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
