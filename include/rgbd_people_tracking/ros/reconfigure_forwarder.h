// A stage's dynamic_reconfigure server driven by its parameter table: the server starts from the
// values the stage loaded (so a value set at start-up survives a reconfigure of another field), and
// every reconfigure writes the table's live entries through to the stage.
#pragma once

#include <boost/bind/bind.hpp>
#include <boost/thread/recursive_mutex.hpp>
#include <dynamic_reconfigure/server.h>
#include <functional>
#include <memory>
#include <ros/ros.h>
#include <set>
#include <string>

#include "rgbd_people_tracking/ros/parameter_table.h"

namespace rgbd_people_tracking
{
template <typename Config, typename P>
class ReconfigureForwarder
{
public:
  // Gets the requested parameters (the loaded ones with the live fields changed) and returns those
  // the stage uses from now on (e.g. the previous ones when the request is inconsistent).
  using Apply = std::function<P(const P& requested, const P& previous)>;

  // `table` must outlive this; `stage` prefixes the messages.
  ReconfigureForwarder(ros::NodeHandle private_nh, const ParamTable<P>& table, const P& loaded, Apply apply,
                       const std::string& stage)
      : table_(table), current_(loaded), apply_(std::move(apply))
  {
    std::set<std::string> served, live;
    for (const auto& description : Config::__getParamDescriptions__())
      served.insert(description->name);
    for (const ParamEntry<P>& entry : table_)
      if (entry.tuning == Tuning::kLive)
        live.insert(entry.name);
    if (served != live)
      ROS_ERROR(
          "%s: cfg/*.cfg and the parameter table disagree on the live parameters; rebuild after editing "
          "either (test_stage_params.py checks them)",
          stage.c_str());
    server_ = std::make_unique<dynamic_reconfigure::Server<Config>>(mutex_, private_nh);
    server_->updateConfig(toConfig(current_));
    server_->setCallback(
        boost::bind(&ReconfigureForwarder::reconfigure, this, boost::placeholders::_1, boost::placeholders::_2));
  }

private:
  Config toConfig(const P& p) const
  {
    Config config = Config::__getDefault__();
    dynamic_reconfigure::Config msg;
    config.__toMessage__(msg);
    liveParamsToMessage(table_, p, msg);
    config.__fromMessage__(msg);
    return config;
  }

  void reconfigure(Config& config, uint32_t)
  {
    dynamic_reconfigure::Config msg;
    config.__toMessage__(msg);
    P requested = current_;
    liveParamsFromMessage(table_, msg, requested);
    current_ = apply_(requested, current_);
    config = toConfig(current_);  // shows what is in use
  }

  const ParamTable<P>& table_;
  P current_;  // under the server's mutex
  Apply apply_;
  boost::recursive_mutex mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<Config>> server_;
};
}  // namespace rgbd_people_tracking
