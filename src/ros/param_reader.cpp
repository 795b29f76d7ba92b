#include "rgbd_people_tracking/ros/param_reader.h"

#include <cmath>
#include <ros/console.h>
#include <sstream>
#include <stdexcept>
#include <yaml-cpp/yaml.h>

namespace rgbd_people_tracking
{
bool RosParamSource::has(const std::string& name) const
{
  return nh_.hasParam(name);
}

bool RosParamSource::getDouble(const std::string& name, double& value) const
{
  if (nh_.getParam(name, value))
    return true;
  int as_int;  // yaml `1` is an int, not a double
  if (!nh_.getParam(name, as_int))
    return false;
  value = as_int;
  return true;
}

bool RosParamSource::getInt(const std::string& name, int& value) const
{
  return nh_.getParam(name, value);
}
bool RosParamSource::getBool(const std::string& name, bool& value) const
{
  return nh_.getParam(name, value);
}
bool RosParamSource::getString(const std::string& name, std::string& value) const
{
  return nh_.getParam(name, value);
}

bool RosParamSource::getDoubleList(const std::string& name, std::vector<double>& value) const
{
  XmlRpc::XmlRpcValue raw;
  if (!nh_.getParam(name, raw) || raw.getType() != XmlRpc::XmlRpcValue::TypeArray)
    return false;
  value.clear();
  for (int i = 0; i < raw.size(); ++i)
  {
    if (raw[i].getType() == XmlRpc::XmlRpcValue::TypeDouble)
      value.push_back(static_cast<double>(raw[i]));
    else if (raw[i].getType() == XmlRpc::XmlRpcValue::TypeInt)
      value.push_back(static_cast<int>(raw[i]));
    else
      return false;
  }
  return true;
}

YamlParamSource::YamlParamSource(const std::string& path) : path_(path)
{
  try
  {
    root_ = std::make_unique<YAML::Node>(YAML::LoadFile(path));
  }
  catch (const std::exception& e)
  {
    throw std::runtime_error("cannot read parameter file " + path + ": " + e.what());
  }
  if (!root_->IsMap() && !root_->IsNull())
    throw std::runtime_error("parameter file " + path + " is not a mapping of name: value");
}

YamlParamSource::~YamlParamSource() = default;

bool YamlParamSource::has(const std::string& name) const
{
  return root_->IsMap() && (*root_)[name];
}

template <typename T>
static bool yamlScalar(const YAML::Node& root, const std::string& name, T& value)
{
  if (!root.IsMap() || !root[name] || !root[name].IsScalar())
    return false;
  try
  {
    value = root[name].as<T>();
    return true;
  }
  catch (const YAML::Exception&)
  {
    return false;
  }
}

bool YamlParamSource::getDouble(const std::string& name, double& value) const
{
  return yamlScalar(*root_, name, value);
}
bool YamlParamSource::getInt(const std::string& name, int& value) const
{
  return yamlScalar(*root_, name, value);
}
bool YamlParamSource::getBool(const std::string& name, bool& value) const
{
  return yamlScalar(*root_, name, value);
}
bool YamlParamSource::getString(const std::string& name, std::string& value) const
{
  return yamlScalar(*root_, name, value);
}

bool YamlParamSource::getDoubleList(const std::string& name, std::vector<double>& value) const
{
  if (!root_->IsMap() || !(*root_)[name] || !(*root_)[name].IsSequence())
    return false;
  try
  {
    value = (*root_)[name].as<std::vector<double>>();
    return true;
  }
  catch (const YAML::Exception&)
  {
    return false;
  }
}

ParamReader::ParamReader(const ParamSource& source, Reporter report)
    : source_(source), report_(report ? report : [](const std::string& m) { ROS_ERROR("%s", m.c_str()); })
{
}

ParamReader::ParamReader(const ros::NodeHandle& private_nh)
    : owned_(std::make_shared<RosParamSource>(private_nh)),
      source_(*owned_),
      report_([](const std::string& m) { ROS_ERROR("%s", m.c_str()); })
{
}

namespace
{
std::string describe(const ParamSource& source, const std::string& name)
{
  return "Parameter " + name + " (" + source.where() + ")";
}
}  // namespace

double ParamReader::getDouble(const std::string& name, double default_value, double min_value, double max_value) const
{
  double value = default_value;
  if (!source_.getDouble(name, value) && source_.has(name))
    complain(describe(source_, name) + " is not a number; using the default " + std::to_string(default_value));
  if (!std::isfinite(value) || value < min_value || value > max_value)
  {
    std::ostringstream m;
    m << describe(source_, name) << " = " << value << " is outside [" << min_value << ", " << max_value
      << "]; using the default " << default_value;
    complain(m.str());
    value = default_value;
  }
  return value;
}

int ParamReader::getInt(const std::string& name, int default_value, int min_value, int max_value) const
{
  int value = default_value;
  if (!source_.getInt(name, value) && source_.has(name))
    complain(describe(source_, name) + " is not an integer; using the default " + std::to_string(default_value));
  if (value < min_value || value > max_value)
  {
    std::ostringstream m;
    m << describe(source_, name) << " = " << value << " is outside [" << min_value << ", " << max_value
      << "]; using the default " << default_value;
    complain(m.str());
    value = default_value;
  }
  return value;
}

bool ParamReader::getBool(const std::string& name, bool default_value) const
{
  bool value = default_value;
  if (!source_.getBool(name, value) && source_.has(name))
    complain(describe(source_, name) + " is not true/false; using the default " + (default_value ? "true" : "false"));
  return value;
}

std::string ParamReader::getString(const std::string& name, const std::string& default_value) const
{
  std::string value = default_value;
  if (!source_.getString(name, value) && source_.has(name))
    complain(describe(source_, name) + " is not a string; using the default '" + default_value + "'");
  return value;
}

std::vector<double> ParamReader::getDoubleList(const std::string& name, size_t size,
                                               const std::vector<double>& default_value, double min_item,
                                               double max_item) const
{
  std::vector<double> values;
  if (!source_.has(name))
    return default_value;
  bool ok = source_.getDoubleList(name, values) && values.size() == size;
  for (double v : values)
    ok = ok && std::isfinite(v) && v >= min_item && v <= max_item;
  if (!ok)
  {
    std::ostringstream m;
    m << describe(source_, name) << " must be a list of " << size << " numbers";
    if (std::isfinite(min_item) || std::isfinite(max_item))
      m << " in [" << min_item << ", " << max_item << "]";
    complain(m.str() + "; ignoring it");
    return default_value;
  }
  return values;
}
}  // namespace rgbd_people_tracking
