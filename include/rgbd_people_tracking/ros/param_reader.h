// Parameters are read in one place per stage (parameters.h), from either the ROS parameter server
// (the nodelets) or a yaml file of config/ (the offline `track_bag` tool), so both run with the
// same values. Range checks: an absurd value is reported (naming the parameter, the value and the
// range) and replaced by the default, so a typo in a yaml file never takes a node down.
#pragma once

#include <cmath>
#include <functional>
#include <memory>
#include <ros/node_handle.h>
#include <string>
#include <vector>

namespace YAML
{
class Node;
}

namespace rgbd_people_tracking
{
// Where values come from. Each getter returns false when the key is absent or of another type.
class ParamSource
{
public:
  virtual ~ParamSource() = default;
  virtual bool has(const std::string& name) const = 0;
  virtual bool getDouble(const std::string& name, double& value) const = 0;
  virtual bool getInt(const std::string& name, int& value) const = 0;
  virtual bool getBool(const std::string& name, bool& value) const = 0;
  virtual bool getString(const std::string& name, std::string& value) const = 0;
  virtual bool getDoubleList(const std::string& name, std::vector<double>& value) const = 0;
  virtual std::string where() const = 0;  // for messages: a namespace or a file name
};

class RosParamSource : public ParamSource
{
public:
  explicit RosParamSource(const ros::NodeHandle& private_nh) : nh_(private_nh) {}
  bool has(const std::string& name) const override;
  bool getDouble(const std::string& name, double& value) const override;
  bool getInt(const std::string& name, int& value) const override;
  bool getBool(const std::string& name, bool& value) const override;
  bool getString(const std::string& name, std::string& value) const override;
  bool getDoubleList(const std::string& name, std::vector<double>& value) const override;
  std::string where() const override { return nh_.getNamespace(); }

private:
  ros::NodeHandle nh_;
};

// A flat yaml mapping (as `rosparam load` takes it). Throws std::runtime_error naming the file
// when it cannot be read or is not a mapping.
class YamlParamSource : public ParamSource
{
public:
  explicit YamlParamSource(const std::string& path);
  ~YamlParamSource() override;
  bool has(const std::string& name) const override;
  bool getDouble(const std::string& name, double& value) const override;
  bool getInt(const std::string& name, int& value) const override;
  bool getBool(const std::string& name, bool& value) const override;
  bool getString(const std::string& name, std::string& value) const override;
  bool getDoubleList(const std::string& name, std::vector<double>& value) const override;
  std::string where() const override { return path_; }

private:
  std::string path_;
  std::unique_ptr<YAML::Node> root_;
};

class ParamReader
{
public:
  using Reporter = std::function<void(const std::string&)>;
  // `report` receives each complaint; by default ROS_ERROR.
  explicit ParamReader(const ParamSource& source, Reporter report = Reporter());
  explicit ParamReader(const ros::NodeHandle& private_nh);

  double getDouble(const std::string& name, double default_value, double min_value, double max_value) const;
  int getInt(const std::string& name, int default_value, int min_value, int max_value) const;
  bool getBool(const std::string& name, bool default_value) const;
  std::string getString(const std::string& name, const std::string& default_value) const;
  // Exactly `size` finite numbers in [min_item, max_item], else `default_value` (empty when unset).
  std::vector<double> getDoubleList(const std::string& name, size_t size, const std::vector<double>& default_value = {},
                                    double min_item = -HUGE_VAL, double max_item = HUGE_VAL) const;
  bool has(const std::string& name) const { return source_.has(name); }
  void complain(const std::string& message) const { report_(message); }

private:
  std::shared_ptr<const ParamSource> owned_;
  const ParamSource& source_;
  Reporter report_;
};
}  // namespace rgbd_people_tracking
