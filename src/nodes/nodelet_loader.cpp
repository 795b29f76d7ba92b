// nodelet_loader: `nodelet load TYPE MANAGER` that outlives its manager. It loads the nodelet (named
// after this node, with this node's remappings and parameters), holds a bond with the manager, and
// when the bond breaks (the manager died) waits for the manager's load service to come back - a
// respawned manager - and loads the nodelet into it again.
//
//   rosrun rgbd_people_tracking nodelet_loader TYPE MANAGER [--heartbeat-timeout S] [ARGS...]
//
// Why not `nodelet load` with respawn: it notices a dead manager only through the bond's default
// 4 s heartbeat timeout, exits, and a new process must start and register before it loads again;
// here the timeout is --heartbeat-timeout (default 2 s; the manager beats once a second) and the
// re-load needs no new process. SIGINT / SIGTERM break the bond, so the manager unloads the nodelet.
#include <bondcpp/bond.h>
#include <nodelet/NodeletLoad.h>
#include <ros/ros.h>

#include <csignal>
#include <random>
#include <string>
#include <vector>

namespace
{
volatile std::sig_atomic_t stop_requested = 0;

void requestStop(int)
{
  stop_requested = 1;
}

bool running()
{
  return !stop_requested && ros::ok();
}

// The loader keeps wall time even when the graph runs on sim time: its bond runs on steady timers
// and it reads no stamps, while a subscription to /clock would wake it at the clock's rate (a bag's
// 100-1000 Hz) for nothing, in every loader process. It reads /use_sim_time through a remapping
// to a parameter nobody sets.
const std::string kUseSimTime = "/use_sim_time";
const std::string kWallTime = "/nodelet_loader_keeps_wall_time";

std::string randomSuffix()
{
  std::random_device device;
  return std::to_string(device()) + std::to_string(device());
}

// One load into the manager; false when the manager refused it or went away meanwhile.
bool loadOnce(ros::NodeHandle& nh, const std::string& name, const std::string& type, const std::string& manager,
              const std::vector<std::string>& my_argv, const std::string& bond_id)
{
  ros::ServiceClient client = nh.serviceClient<nodelet::NodeletLoad>(manager + "/load_nodelet");
  while (running() && !client.waitForExistence(ros::Duration(0.2)))
    ROS_INFO_THROTTLE(10.0, "nodelet_loader: waiting for the manager %s to load %s", manager.c_str(), name.c_str());
  if (!running())
    return false;
  nodelet::NodeletLoad load;
  load.request.name = name;
  load.request.type = type;
  for (const auto& [source, target] : ros::names::getRemappings())
  {
    if (source == kUseSimTime)
      continue;  // the loader's own (see main), not the nodelet's
    load.request.remap_source_args.push_back(source);
    load.request.remap_target_args.push_back(target);
  }
  load.request.my_argv = my_argv;
  load.request.bond_id = bond_id;
  return client.call(load) && load.response.success;
}
}  // namespace

int main(int argc, char** argv)
{
  std::vector<char*> init_argv(argv, argv + argc);
  std::string wall_time_remap = kUseSimTime + ":=" + kWallTime;
  init_argv.push_back(wall_time_remap.data());
  int init_argc = int(init_argv.size());
  ros::init(init_argc, init_argv.data(), "nodelet_loader", ros::init_options::NoSigintHandler);
  std::vector<std::string> args;
  ros::removeROSArgs(argc, argv, args);
  double heartbeat_timeout = 2.0;
  std::vector<std::string> positional, my_argv;
  for (size_t i = 1; i < args.size(); ++i)
  {
    if (args[i] == "--heartbeat-timeout" && i + 1 < args.size())
      heartbeat_timeout = std::stod(args[++i]);
    else if (positional.size() < 2)
      positional.push_back(args[i]);
    else
      my_argv.push_back(args[i]);
  }
  if (positional.size() < 2 || !(heartbeat_timeout > 1.0))
  {
    ROS_FATAL(
        "usage: nodelet_loader TYPE MANAGER [--heartbeat-timeout S (> 1: the manager beats every second)] "
        "[ARGS...]");
    return 2;
  }
  const std::string type = positional[0], manager = positional[1];
  std::signal(SIGINT, requestStop);
  std::signal(SIGTERM, requestStop);

  ros::NodeHandle nh;
  const std::string name = ros::this_node::getName();
  ros::AsyncSpinner spinner(1);  // the bond's messages and timers
  spinner.start();
  int loads = 0;
  while (running())
  {
    const std::string bond_id = name + "_" + randomSuffix();
    bond::Bond bond(manager + "/bond", bond_id);
    bond.setHeartbeatTimeout(heartbeat_timeout);
    if (!loadOnce(nh, name, type, manager, my_argv, bond_id))
    {
      if (running())
      {
        ROS_ERROR_THROTTLE(10.0,
                           "nodelet_loader: %s could not load %s (%s); trying again every second (see the "
                           "manager's log)",
                           manager.c_str(), name.c_str(), type.c_str());
        ros::WallDuration(1.0).sleep();
      }
      continue;
    }
    if (loads++ == 0)
      ROS_INFO("nodelet_loader: loaded %s (%s) into %s", name.c_str(), type.c_str(), manager.c_str());
    else
      ROS_WARN("nodelet_loader: loaded %s into %s again (%d times since this loader started)", name.c_str(),
               manager.c_str(), loads - 1);
    bond.start();
    while (running() && !bond.isBroken())
      ros::WallDuration(0.05).sleep();
    if (!running())
    {
      bond.breakBond();  // the manager unloads the nodelet
      bond.waitUntilBroken(ros::WallDuration(1.0));
      break;
    }
    ROS_WARN(
        "nodelet_loader: lost the bond with %s (the manager died or hung); loading %s again as soon as the "
        "manager is back",
        manager.c_str(), name.c_str());
  }
  spinner.stop();
  ros::shutdown();
  return 0;
}
