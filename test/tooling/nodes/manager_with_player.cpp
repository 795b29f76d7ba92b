// manager_with_player: a nodelet manager that also plays a bag from inside its own process, the way
// a camera driver nodelet in the manager feeds the detection modules: the messages reach the
// nodelets as shared pointers, without the serialization, TCP and deserialization that `rosbag
// play` in another process costs (about 1.5 MB per VGA frame on each side). The architecture
// benchmark uses it for its "sensors in the manager" row; everything else plays bags with rosbag.
//
//   manager_with_player BAG --start-file F --done-file D [--topics T ...] [--rate R] [--clock-hz H]
//                       __name:=MANAGER
//
// Nodelets load into it as into `nodelet manager` (the same load/unload services, and
// ~num_worker_threads). Playing starts once F exists (the graph is up and recorded); the bag's
// times go out on /clock, as `rosbag play --clock` does (at H Hz between messages and at every
// message). When the bag is played D is written and the manager keeps running until SIGINT.
#include <nodelet/loader.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>

#include <boost/program_options.hpp>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <string>
#include <sys/stat.h>
#include <thread>
#include <vector>

namespace
{
namespace po = boost::program_options;

struct Options
{
  std::string bag, start_file, done_file;
  std::vector<std::string> topics;
  double rate = 1.0, clock_hz = 1000.0;
};

bool fileExists(const std::string& path)
{
  struct stat s;
  return stat(path.c_str(), &s) == 0;
}

// A publisher per played topic, typed so that the nodelets of this process get the very message.
class TypedPublishers
{
public:
  explicit TypedPublishers(ros::NodeHandle& nh) : nh_(nh) {}

  void publish(const rosbag::MessageInstance& m)
  {
    auto found = publishers_.find(m.getTopic());
    if (found == publishers_.end())
      found = publishers_.emplace(m.getTopic(), advertise(m)).first;
    found->second.publish(m);
  }

private:
  struct Publisher
  {
    ros::Publisher publisher;
    std::function<void(ros::Publisher&, const rosbag::MessageInstance&)> send;
    void publish(const rosbag::MessageInstance& m) { send(publisher, m); }
  };

  template <class M>
  Publisher typed(const rosbag::MessageInstance& m, bool latch)
  {
    return Publisher{nh_.advertise<M>(m.getTopic(), 10, latch),
                     [](ros::Publisher& p, const rosbag::MessageInstance& message)
                     { p.publish(message.instantiate<M>()); }};
  }

  Publisher advertise(const rosbag::MessageInstance& m)
  {
    const auto header = m.getConnectionHeader();
    const bool latch = header && header->count("latching") && header->at("latching") == "1";
    const std::string& type = m.getDataType();
    if (type == "sensor_msgs/Image")
      return typed<sensor_msgs::Image>(m, latch);
    if (type == "sensor_msgs/CameraInfo")
      return typed<sensor_msgs::CameraInfo>(m, latch);
    if (type == "sensor_msgs/PointCloud2")
      return typed<sensor_msgs::PointCloud2>(m, latch);
    if (type == "tf2_msgs/TFMessage")
      return typed<tf2_msgs::TFMessage>(m, latch);
    throw std::runtime_error(
        "manager_with_player plays sensor_msgs/Image, CameraInfo, PointCloud2 and "
        "tf2_msgs/TFMessage; " +
        m.getTopic() + " is " + type + " (choose the topics with --topics)");
  }

  ros::NodeHandle& nh_;
  std::map<std::string, Publisher> publishers_;
};

// Plays the bag on the wall clock scaled by `rate`, /clock following the bag's time.
void play(const Options& options)
{
  while (ros::ok() && !fileExists(options.start_file))
    ros::WallDuration(0.02).sleep();
  if (!ros::ok())
    return;
  ros::NodeHandle nh;
  ros::Publisher clock = nh.advertise<rosgraph_msgs::Clock>("/clock", 1);
  TypedPublishers publishers(nh);
  rosbag::Bag bag(options.bag, rosbag::bagmode::Read);
  rosbag::View view =
      options.topics.empty() ? rosbag::View(bag) : rosbag::View(bag, rosbag::TopicQuery(options.topics));
  const ros::Time bag_start = view.getBeginTime();
  const ros::WallTime wall_start = ros::WallTime::now();
  const ros::WallDuration clock_period(1.0 / options.clock_hz);
  rosgraph_msgs::Clock now;
  for (const rosbag::MessageInstance& m : view)
  {
    const ros::WallTime due = wall_start + ros::WallDuration((m.getTime() - bag_start).toSec() / options.rate);
    for (ros::WallTime wall = ros::WallTime::now(); wall < due && ros::ok(); wall = ros::WallTime::now())
    {
      now.clock = bag_start + ros::Duration((wall - wall_start).toSec() * options.rate);
      clock.publish(now);
      const ros::WallDuration left = due - wall;
      (left < clock_period ? left : clock_period).sleep();
    }
    if (!ros::ok())
      return;
    now.clock = m.getTime();
    clock.publish(now);
    publishers.publish(m);
  }
  std::ofstream(options.done_file) << "played " << options.bag << "\n";
}
}  // namespace

int main(int argc, char** argv)
{
  ros::init(argc, argv, "manager_with_player");
  std::vector<std::string> args;
  ros::removeROSArgs(argc, argv, args);
  Options options;
  po::options_description described("manager_with_player BAG --start-file F --done-file D [options]");
  described.add_options()("help,h", "this help")("start-file", po::value(&options.start_file)->required(),
                                                 "play once this file exists")(
      "done-file", po::value(&options.done_file)->required(), "written when the bag is played")(
      "topics", po::value(&options.topics)->multitoken(), "play only these topics")(
      "rate", po::value(&options.rate), "playing rate (1: real time)")("clock-hz", po::value(&options.clock_hz),
                                                                       "/clock rate between messages")(
      "bag", po::value(&options.bag)->required(), "the bag");
  po::positional_options_description positional;
  positional.add("bag", 1);
  po::variables_map values;
  try
  {
    std::vector<const char*> c_args;
    for (const auto& a : args)
      c_args.push_back(a.c_str());
    po::store(
        po::command_line_parser(int(c_args.size()), c_args.data()).options(described).positional(positional).run(),
        values);
    if (values.count("help"))
    {
      std::cout << described << "\n";
      return 0;
    }
    po::notify(values);
    if (!(options.rate > 0.0) || !(options.clock_hz > 0.0))
      throw std::invalid_argument("--rate and --clock-hz must be positive");
  }
  catch (const std::exception& e)
  {
    std::cerr << "manager_with_player: " << e.what() << "\n" << described << "\n";
    return 2;
  }

  nodelet::Loader manager;  // the load/unload services of `nodelet manager`, ~num_worker_threads
  int status = 0;
  std::thread player(
      [&]
      {
        try
        {
          play(options);
        }
        catch (const std::exception& e)
        {
          ROS_FATAL("manager_with_player: %s", e.what());
          status = 1;
          ros::shutdown();
        }
      });
  ros::spin();
  player.join();
  return status;
}
