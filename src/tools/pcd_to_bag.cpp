// pcd_to_bag: turns one organized XYZRGB .pcd into a short bag the live graph can play, with the
// topics of architecture.md (cloud, RGB image, camera_info) and tf placing the camera over the
// floor given by the ground plane, so `tracking.launch bag:=...` runs on a single captured frame.
//
//   pcd_to_bag CLOUD.pcd OUT.bag --ground a,b,c,d [--frames N] [--rate HZ] [--camera NS]
//              [--fx F --fy F --cx C --cy C] [--depth-images [--depth-encoding 16UC1|32FC1]]
#include <cv_bridge/cv_bridge.h>
#include <pcl/io/pcd_io.h>
#include <pcl_conversions/pcl_conversions.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/image_encodings.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_msgs/TFMessage.h>

#include <iostream>
#include <sstream>

#include "rgbd_people_tracking/common/command_line.h"
#include "rgbd_people_tracking/detection/people_detector.h"

using namespace rgbd_people_tracking;

namespace
{
const char* kUsage =
    "usage: pcd_to_bag CLOUD.pcd OUT.bag --ground a,b,c,d [--frames N] [--rate HZ] [--camera NS]\n"
    "                  [--fx F] [--fy F] [--cx C] [--cy C] [--depth-images [--depth-encoding 16UC1|32FC1]]\n";
const char* kAbout =
    "\nWrites one organized XYZRGB .pcd as a bag the live graph can play: the same frame N times, with\n"
    "<ns>/depth_registered/points, <ns>/rgb/image_color, <ns>/rgb/camera_info, /tf (odom -> base_link)\n"
    "and /tf_static (base_link -> the camera, placed over the floor the ground plane gives).\n";

// base_link: on the floor below the camera, z up, x along the camera's view projected on the floor.
Eigen::Isometry3d baseFromCamera(const GroundPlane& ground)
{
  const Eigen::Vector3d up = ground.upNormal().cast<double>();
  const double height = ground.heightAbove(Eigen::Vector3f::Zero());
  Eigen::Vector3d x = Eigen::Vector3d::UnitZ() - up * up.z();
  x.normalize();
  const Eigen::Vector3d y = up.cross(x);
  Eigen::Isometry3d camera_from_base = Eigen::Isometry3d::Identity();
  camera_from_base.linear() << x, y, up;
  camera_from_base.translation() = -height * up;
  return camera_from_base.inverse();
}

geometry_msgs::TransformStamped transform(const Eigen::Isometry3d& t, const std::string& parent,
                                          const std::string& child, const ros::Time& stamp)
{
  geometry_msgs::TransformStamped msg = tf2::eigenToTransform(t);
  msg.header.frame_id = parent;
  msg.header.stamp = stamp;
  msg.child_frame_id = child;
  return msg;
}
}  // namespace

int main(int argc, char** argv)
{
  std::string pcd_path, bag_path, camera, ground_text, depth_encoding;
  int frames = 30;
  bool depth_images = false;
  double rate = 10.0, fx = 525.0, fy = 525.0, cx = 319.5, cy = 239.5;
  CommandLine command_line("pcd_to_bag", kUsage, kAbout);
  command_line.options.add_options()(
      "ground", po::value(&ground_text)->value_name("a,b,c,d")->required(),
      "the floor a*x + b*y + c*z + d = 0 in the camera frame (required; for five_people.pcd: "
      "-0.0103586,0.997011,0.0765573,-1.26614)")("frames", po::value(&frames)->value_name("N")->default_value(30),
                                                 "how many frames")(
      "rate", po::value(&rate)->value_name("HZ")->default_value(10.0), "frames per second of the stamps")(
      "camera", po::value(&camera)->value_name("NS")->default_value("camera"), "sensor namespace of the topics")(
      "fx", po::value(&fx)->value_name("F")->default_value(525.0), "focal length x of the RGB camera (Kinect v1 VGA)")(
      "fy", po::value(&fy)->value_name("F")->default_value(525.0), "focal length y of the RGB camera")(
      "cx", po::value(&cx)->value_name("C")->default_value(319.5), "principal point x of the RGB camera")(
      "cy", po::value(&cy)->value_name("C")->default_value(239.5), "principal point y of the RGB camera")(
      "depth-images", po::bool_switch(&depth_images),
      "write the registered depth image (each pixel's z) as <ns>/depth_registered/image_raw and "
      "<ns>/depth_registered/camera_info instead of the cloud (depth_images:=true)")(
      "depth-encoding",
      po::value(&depth_encoding)->value_name("E")->default_value(sensor_msgs::image_encodings::TYPE_16UC1),
      "16UC1 (millimetres, as Kinect drivers publish) or 32FC1 (metres)");
  command_line.positional("cloud", &pcd_path);
  command_line.positional("bag", &bag_path);
  command_line.parse(argc, argv);
  if (pcd_path.empty() || bag_path.empty())
    command_line.usageError("needs a cloud and a bag");
  const std::vector<double> g = command_line.numbers("--ground", ground_text, 4, "a,b,c,d");
  const Eigen::Vector4f ground_coefficients = Eigen::Vector4d(g[0], g[1], g[2], g[3]).cast<float>();
  if (depth_encoding != sensor_msgs::image_encodings::TYPE_16UC1 &&
      depth_encoding != sensor_msgs::image_encodings::TYPE_32FC1)
    command_line.usageError("--depth-encoding is 16UC1 or 32FC1; got '" + depth_encoding + "'");
  if (frames < 1 || !(rate > 0.0))
    command_line.usageError("--frames needs at least 1 and --rate a positive number");
  const GroundPlane ground(ground_coefficients);
  if (!ground.valid())
  {
    std::cerr << "pcd_to_bag: the ground plane has no normal\n";
    return 2;
  }
  Cloud cloud;
  if (pcl::io::loadPCDFile(pcd_path, cloud) != 0 || !cloud.isOrganized())
  {
    std::cerr << "pcd_to_bag: " << pcd_path << " is not a readable organized XYZRGB .pcd\n";
    return 1;
  }
  const std::string optical = camera + "_rgb_optical_frame";
  sensor_msgs::PointCloud2 points;
  pcl::toROSMsg(cloud, points);
  points.header.frame_id = optical;
  const cv::Mat bgr = imageFromOrganizedCloud(cloud);
  const cv::Mat depth =
      depth_images ? depthImageFromOrganizedCloud(
                         cloud, depth_encoding == sensor_msgs::image_encodings::TYPE_32FC1 ? CV_32FC1 : CV_16UC1)
                   : cv::Mat();
  sensor_msgs::CameraInfo info;
  info.header.frame_id = optical;
  info.width = cloud.width;
  info.height = cloud.height;
  info.distortion_model = "plumb_bob";
  info.D.assign(5, 0.0);
  info.K = {fx, 0, cx, 0, fy, cy, 0, 0, 1};
  info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info.P = {fx, 0, cx, 0, 0, fy, cy, 0, 0, 0, 1, 0};

  rosbag::Bag bag;
  try
  {
    bag.open(bag_path, rosbag::bagmode::Write);
  }
  catch (const rosbag::BagException& e)
  {
    std::cerr << "pcd_to_bag: cannot write " << bag_path << ": " << e.what() << "\n";
    return 1;
  }
  const ros::Time start(1600000000.0);
  tf2_msgs::TFMessage statics;
  statics.transforms.push_back(transform(baseFromCamera(ground), "base_link", optical, start));
  auto latched = boost::make_shared<ros::M_string>();
  (*latched)["latching"] = "1";  // so late subscribers still get the static transforms
  (*latched)["callerid"] = "/pcd_to_bag";
  (*latched)["type"] = ros::message_traits::datatype(statics);
  (*latched)["md5sum"] = ros::message_traits::md5sum(statics);
  (*latched)["message_definition"] = ros::message_traits::definition(statics);
  bag.write("/tf_static", start, statics, latched);
  for (int k = 0; k < frames; ++k)
  {
    const ros::Time stamp = start + ros::Duration(k / rate);
    tf2_msgs::TFMessage odom;
    odom.transforms.push_back(transform(Eigen::Isometry3d::Identity(), "odom", "base_link", stamp));
    bag.write("/tf", stamp, odom);
    info.header.stamp = stamp;
    info.header.seq = k + 1;
    bag.write("/" + camera + "/rgb/camera_info", stamp, info);
    cv_bridge::CvImage image(info.header, sensor_msgs::image_encodings::BGR8, bgr);
    bag.write("/" + camera + "/rgb/image_color", stamp, image.toImageMsg());
    if (depth_images)
    {
      // Registered: the depth image is in the RGB camera's frame, with its camera_info.
      bag.write("/" + camera + "/depth_registered/camera_info", stamp, info);
      cv_bridge::CvImage depth_image(info.header, depth_encoding, depth);
      bag.write("/" + camera + "/depth_registered/image_raw", stamp, depth_image.toImageMsg());
    }
    else
    {
      points.header.stamp = stamp;
      points.header.seq = k + 1;
      bag.write("/" + camera + "/depth_registered/points", stamp, points);
    }
  }
  bag.close();
  std::cout << "pcd_to_bag: " << frames << " frames of " << pcd_path << " at " << rate << " Hz in " << bag_path << "\n";
  return 0;
}
