// The layout checks every stage runs before a library reads a message: each malformation of issue
// 10 is refused with its kind, and the well-formed messages of a Kinect-class sensor pass.
#include <gtest/gtest.h>

#include "rgbd_people_tracking/detection/input_validation.h"

using namespace rgbd_people_tracking;

namespace
{
// A 640x480 organized XYZRGB cloud as a driver publishes it (PCL's PointXYZRGB: 32-byte points).
CloudLayout kinectCloud()
{
  CloudLayout c;
  c.width = 640;
  c.height = 480;
  c.point_step = 32;
  c.row_step = 32 * 640;
  c.is_bigendian = hostIsBigEndian();
  c.data_size = uint64_t(c.row_step) * c.height;
  c.fields = {{"x", 0, 7, 1}, {"y", 4, 7, 1}, {"z", 8, 7, 1}, {"rgb", 16, 7, 1}};
  return c;
}

std::string kindOf(const InputCheck& check)
{
  return check ? check->kind : "accepted";
}

ImageLayout vgaImage()
{
  return ImageLayout{640, 480, 640 * 3, "bgr8", 3, 640 * 480 * 3};
}

CameraInfoLayout vgaInfo()
{
  return CameraInfoLayout{640, 480, {525, 0, 319.5, 0, 525, 239.5, 0, 0, 1}};
}
}  // namespace

TEST(CheckCloudLayout, AcceptsDriverCloudsAndEmptyOnes)
{
  EXPECT_EQ(kindOf(checkCloudLayout(kinectCloud(), kDefaultMaxCloudPoints)), "accepted");
  CloudLayout empty = kinectCloud();
  empty.width = 0;
  empty.height = 1;
  empty.row_step = 0;
  empty.data_size = 0;
  EXPECT_EQ(kindOf(checkCloudLayout(empty, kDefaultMaxCloudPoints)), "accepted");
  CloudLayout padded_rows = kinectCloud();  // rows longer than width * point_step are allowed
  padded_rows.row_step += 64;
  padded_rows.data_size = uint64_t(padded_rows.row_step) * padded_rows.height;
  EXPECT_EQ(kindOf(checkCloudLayout(padded_rows, kDefaultMaxCloudPoints)), "accepted");
  CloudLayout sxga = kinectCloud();
  sxga.width = 1280;
  sxga.height = 1024;
  sxga.row_step = 32 * 1280;
  sxga.data_size = uint64_t(sxga.row_step) * sxga.height;
  EXPECT_EQ(kindOf(checkCloudLayout(sxga, kDefaultMaxCloudPoints)), "accepted");
}

TEST(CheckCloudLayout, RefusesDataShorterOrLongerThanRowStepTimesHeight)
{
  CloudLayout one_byte = kinectCloud();
  one_byte.data_size = 1;
  const InputCheck check = checkCloudLayout(one_byte, kDefaultMaxCloudPoints);
  EXPECT_EQ(kindOf(check), "cloud data size");
  EXPECT_NE(check->detail.find("9830400"), std::string::npos) << check->detail;
  CloudLayout long_rows = kinectCloud();  // row_step larger than the data holds
  long_rows.row_step *= 2;
  EXPECT_EQ(kindOf(checkCloudLayout(long_rows, kDefaultMaxCloudPoints)), "cloud data size");
  CloudLayout extra = kinectCloud();
  extra.data_size += 1;
  EXPECT_EQ(kindOf(checkCloudLayout(extra, kDefaultMaxCloudPoints)), "cloud data size");
}

TEST(CheckCloudLayout, RefusesRowStepBelowWidthTimesPointStepAndZeroSteps)
{
  CloudLayout short_rows = kinectCloud();
  short_rows.row_step = 16 * 640;
  short_rows.data_size = uint64_t(short_rows.row_step) * short_rows.height;
  EXPECT_EQ(kindOf(checkCloudLayout(short_rows, kDefaultMaxCloudPoints)), "cloud row_step too small");
  CloudLayout zero_row_step = kinectCloud();
  zero_row_step.row_step = 0;
  zero_row_step.data_size = 0;
  EXPECT_EQ(kindOf(checkCloudLayout(zero_row_step, kDefaultMaxCloudPoints)), "cloud row_step too small");
  CloudLayout zero_point_step = kinectCloud();
  zero_point_step.point_step = 0;
  EXPECT_EQ(kindOf(checkCloudLayout(zero_point_step, kDefaultMaxCloudPoints)), "cloud point_step 0");
}

TEST(CheckCloudLayout, RefusesSizesThatOverflowOrExceedMaxPoints)
{
  CloudLayout overflow = kinectCloud();
  overflow.width = 65536;
  overflow.height = 65537;  // 2^32 + 65536 points: wraps to 65536 in 32 bits
  overflow.row_step = 0;    // row_step * height would also wrap
  overflow.data_size = 0;
  EXPECT_EQ(kindOf(checkCloudLayout(overflow, kDefaultMaxCloudPoints)), "cloud size overflow");
  CloudLayout huge = kinectCloud();
  huge.width = 4000;
  huge.height = 3000;
  huge.row_step = 32 * 4000;
  huge.data_size = uint64_t(huge.row_step) * huge.height;
  const InputCheck check = checkCloudLayout(huge, kDefaultMaxCloudPoints);
  EXPECT_EQ(kindOf(check), "cloud too large");
  EXPECT_NE(check->detail.find("max_points"), std::string::npos) << check->detail;
  EXPECT_EQ(kindOf(checkCloudLayout(huge, 20000000)), "accepted");  // configurable
  CloudLayout wrapping_row = kinectCloud();  // width * point_step wraps in 32 bits to a small number
  wrapping_row.width = 1u << 27;
  wrapping_row.height = 1;
  wrapping_row.row_step = 0;
  wrapping_row.data_size = 0;
  EXPECT_EQ(kindOf(checkCloudLayout(wrapping_row, 1ull << 30)), "cloud row_step too small");
}

TEST(CheckCloudLayout, RefusesFieldsOutsideThePointAndWrongDatatypes)
{
  CloudLayout past = kinectCloud();
  past.fields[1].offset = 40;
  const InputCheck check = checkCloudLayout(past, kDefaultMaxCloudPoints);
  EXPECT_EQ(kindOf(check), "cloud field outside point");
  EXPECT_NE(check->detail.find("'y'"), std::string::npos) << check->detail;
  CloudLayout wide = kinectCloud();
  wide.fields[3].offset = 30;  // 4 bytes from 30 end at 34 > 32
  EXPECT_EQ(kindOf(checkCloudLayout(wide, kDefaultMaxCloudPoints)), "cloud field outside point");
  CloudLayout huge_count = kinectCloud();
  huge_count.fields.push_back({"normal", 12, 7, 0xFFFFFFFFu});  // offset + size * count overflows 32 bits
  EXPECT_EQ(kindOf(checkCloudLayout(huge_count, kDefaultMaxCloudPoints)), "cloud field outside point");
  CloudLayout doubles = kinectCloud();
  doubles.fields[2].datatype = 8;
  const InputCheck z_check = checkCloudLayout(doubles, kDefaultMaxCloudPoints);
  EXPECT_EQ(kindOf(z_check), "cloud xyz datatype");
  EXPECT_NE(z_check->detail.find("'z' is 1 x FLOAT64"), std::string::npos) << z_check->detail;
  CloudLayout bytes = kinectCloud();
  bytes.fields[0].datatype = 2;
  EXPECT_EQ(kindOf(checkCloudLayout(bytes, kDefaultMaxCloudPoints)), "cloud xyz datatype");
  CloudLayout unknown = kinectCloud();
  unknown.fields[0].datatype = 42;
  EXPECT_EQ(kindOf(checkCloudLayout(unknown, kDefaultMaxCloudPoints)), "cloud field datatype");
  CloudLayout short_rgb = kinectCloud();
  short_rgb.fields[3].datatype = 2;
  EXPECT_EQ(kindOf(checkCloudLayout(short_rgb, kDefaultMaxCloudPoints)), "cloud rgb datatype");
  CloudLayout no_z = kinectCloud();
  no_z.fields.erase(no_z.fields.begin() + 2);
  EXPECT_EQ(kindOf(checkCloudLayout(no_z, kDefaultMaxCloudPoints)), "cloud without xyz");
}

TEST(CheckCloudLayout, RefusesTheOtherByteOrder)
{
  CloudLayout swapped = kinectCloud();
  swapped.is_bigendian = !hostIsBigEndian();
  EXPECT_EQ(kindOf(checkCloudLayout(swapped, kDefaultMaxCloudPoints)), "cloud byte order");
}

TEST(CheckImageLayout, AcceptsDriverImagesAndRefusesEachMalformation)
{
  EXPECT_EQ(kindOf(checkImageLayout(vgaImage(), kDefaultMaxImagePixels)), "accepted");
  const ImageLayout full_hd{1920, 1080, 1920 * 3, "rgb8", 3, 1920 * 1080 * 3};
  EXPECT_EQ(kindOf(checkImageLayout(full_hd, kDefaultMaxImagePixels)), "accepted");
  ImageLayout unknown = vgaImage();
  unknown.encoding = "yuv9000";
  unknown.bytes_per_pixel = 0;
  EXPECT_EQ(kindOf(checkImageLayout(unknown, kDefaultMaxImagePixels)), "image encoding");
  ImageLayout empty = vgaImage();
  empty.width = 0;
  EXPECT_EQ(kindOf(checkImageLayout(empty, kDefaultMaxImagePixels)), "image empty");
  ImageLayout short_data = vgaImage();
  short_data.data_size = 100;
  EXPECT_EQ(kindOf(checkImageLayout(short_data, kDefaultMaxImagePixels)), "image data size");
  ImageLayout narrow_step = vgaImage();
  narrow_step.step = 640;  // a mono8 step for a bgr8 image
  narrow_step.data_size = 640 * 480;
  EXPECT_EQ(kindOf(checkImageLayout(narrow_step, kDefaultMaxImagePixels)), "image step too small");
  ImageLayout overflow = vgaImage();  // step * height and width * height overflow 32 bits
  overflow.width = 1u << 31;
  overflow.height = 1u << 31;
  overflow.step = 0;
  overflow.data_size = 0;
  EXPECT_EQ(kindOf(checkImageLayout(overflow, kDefaultMaxImagePixels)), "image too large");
}

TEST(CheckCameraInfo, AcceptsACalibrationAndRefusesAbsurdOnes)
{
  EXPECT_EQ(kindOf(checkCameraInfo(vgaInfo(), kDefaultMaxImagePixels)), "accepted");
  CameraInfoLayout zero_f = vgaInfo();
  zero_f.K[0] = 0;
  EXPECT_EQ(kindOf(checkCameraInfo(zero_f, kDefaultMaxImagePixels)), "camera_info focal length");
  CameraInfoLayout negative_f = vgaInfo();
  negative_f.K[4] = -525;
  EXPECT_EQ(kindOf(checkCameraInfo(negative_f, kDefaultMaxImagePixels)), "camera_info focal length");
  CameraInfoLayout nan_k = vgaInfo();
  nan_k.K[2] = std::nan("");
  EXPECT_EQ(kindOf(checkCameraInfo(nan_k, kDefaultMaxImagePixels)), "camera_info K");
  CameraInfoLayout inf_f = vgaInfo();
  inf_f.K[0] = INFINITY;
  EXPECT_EQ(kindOf(checkCameraInfo(inf_f, kDefaultMaxImagePixels)), "camera_info K");
  CameraInfoLayout not_projective = vgaInfo();
  not_projective.K[8] = 0;
  EXPECT_EQ(kindOf(checkCameraInfo(not_projective, kDefaultMaxImagePixels)), "camera_info K");
  CameraInfoLayout off_image = vgaInfo();
  off_image.K[2] = 5000;
  EXPECT_EQ(kindOf(checkCameraInfo(off_image, kDefaultMaxImagePixels)), "camera_info principal point");
  CameraInfoLayout no_size = vgaInfo();
  no_size.width = 0;
  EXPECT_EQ(kindOf(checkCameraInfo(no_size, kDefaultMaxImagePixels)), "camera_info size");
  CameraInfoLayout huge = vgaInfo();
  huge.width = huge.height = 100000;
  EXPECT_EQ(kindOf(checkCameraInfo(huge, kDefaultMaxImagePixels)), "camera_info size");
}

TEST(CheckGroundPlane, AcceptsAFloorBelowTheSensorAndRefusesTheRest)
{
  const Eigen::Vector4f five_people(-0.0103586f, 0.997011f, 0.0765573f, -1.26614f);
  EXPECT_EQ(kindOf(checkGroundPlane(five_people, 0.2f, 3.0f)), "accepted");
  EXPECT_EQ(kindOf(checkGroundPlane(-2.0f * five_people, 0.2f, 3.0f)), "accepted");  // any scale and sign
  EXPECT_EQ(kindOf(checkGroundPlane(Eigen::Vector4f(0, 1, 0, -5), 0.2f, 3.0f)), "ground plane too far");
  EXPECT_EQ(kindOf(checkGroundPlane(Eigen::Vector4f(0, 1, 0, 0), 0.2f, 3.0f)), "ground plane through sensor");
  EXPECT_EQ(kindOf(checkGroundPlane(Eigen::Vector4f(0, 1, 0, 0.05f), 0.2f, 3.0f)), "ground plane through sensor");
  EXPECT_EQ(kindOf(checkGroundPlane(Eigen::Vector4f(0, 0, 0, 1), 0.2f, 3.0f)), "ground plane normal");
  EXPECT_EQ(kindOf(checkGroundPlane(Eigen::Vector4f(0, NAN, 0, 1), 0.2f, 3.0f)), "ground plane not finite");
  EXPECT_EQ(kindOf(checkGroundPlane(Eigen::Vector4f(0, 1e30f, 1e30f, 1), 0.2f, 3.0f)), "ground plane normal");
}

TEST(CheckGroundPlane, ComparesWithTheFloorFromTf)
{
  const GroundPlane tf_floor(Eigen::Vector4f(0, -1, 0, 1.2f));
  EXPECT_EQ(kindOf(checkGroundPlaneAgainst(GroundPlane(Eigen::Vector4f(0.02f, -1, 0, 1.25f)), tf_floor, 20, 0.5f)),
            "accepted");
  EXPECT_EQ(kindOf(checkGroundPlaneAgainst(GroundPlane(Eigen::Vector4f(0, -1, 0, 2.5f)), tf_floor, 20, 0.5f)),
            "ground plane disagrees with tf");
  EXPECT_EQ(kindOf(checkGroundPlaneAgainst(GroundPlane(Eigen::Vector4f(1, -1, 0, 1.2f)), tf_floor, 20, 0.5f)),
            "ground plane disagrees with tf");
}

TEST(RefusalLog, ReportsTheFirstOfEachKindThenThrottlesPerKind)
{
  RefusalLog log(5.0);
  long suppressed = -1;
  EXPECT_TRUE(log.refuse("/camera/points", "cloud data size", 100.0, &suppressed));
  EXPECT_EQ(suppressed, 0);
  EXPECT_FALSE(log.refuse("/camera/points", "cloud data size", 101.0));
  EXPECT_FALSE(log.refuse("/camera/points", "cloud data size", 102.0));
  // Another kind on the same input, and the same kind on another input, are not silenced.
  EXPECT_TRUE(log.refuse("/camera/points", "cloud byte order", 102.0));
  EXPECT_TRUE(log.refuse("/camera/image", "cloud data size", 102.0));
  EXPECT_TRUE(log.refuse("/camera/points", "cloud data size", 105.5, &suppressed));
  EXPECT_EQ(suppressed, 2);
  EXPECT_EQ(log.total(), 6);
  EXPECT_EQ(log.refusalsByInput().at("/camera/points"), 5);
  EXPECT_EQ(log.refusalsByInput().at("/camera/image"), 1);
}

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
