#include "rgbd_people_tracking/detection/yaml_file.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>
#include <stdexcept>

namespace rgbd_people_tracking
{
namespace
{
bool finiteNumber(const YAML::Node& node, double& value)
{
  if (!node.IsScalar())
    return false;
  try
  {
    value = node.as<double>();
  }
  catch (const YAML::Exception&)
  {
    return false;
  }
  return std::isfinite(value);
}
}  // namespace

YamlFile YamlFile::read(const std::string& path)
{
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error("cannot open " + path + ": " + std::strerror(errno));
  YamlFile file;
  file.path_ = path;
  try
  {
    file.root_ = YAML::Load(in);
  }
  catch (const YAML::ParserException& e)
  {
    const std::string what =
        e.msg.find("end of sequence flow") != std::string::npos ? "a [list is never closed with ]" : e.msg;
    throw std::runtime_error(path + " line " + std::to_string(e.mark.line + 1) + ": " + what);
  }
  if (file.root_.IsNull())
    file.root_ = YAML::Node(YAML::NodeType::Map);  // an empty file: every key is missing
  if (!file.root_.IsMap())
    throw std::runtime_error(path + " line " + std::to_string(file.root_.Mark().line + 1) +
                             ": expected `key: value`, got `" +
                             (file.root_.IsScalar() ? file.root_.Scalar() : std::string("a list")) + "`");
  std::set<std::string> keys;
  for (const auto& entry : file.root_)
  {
    const std::string key = entry.first.Scalar();
    if (!keys.insert(key).second)
      throw std::runtime_error(path + " line " + std::to_string(entry.first.Mark().line + 1) + ": `" + key +
                               "` appears twice (first on line " + std::to_string(file.line(key)) + ")");
  }
  return file;
}

int YamlFile::line(const std::string& key) const
{
  for (const auto& entry : root_)
    if (entry.first.Scalar() == key)
      return entry.first.Mark().line + 1;
  return 0;
}

YAML::Node YamlFile::value(const std::string& key) const
{
  const YAML::Node node = root_[key];
  if (!node)
    throw std::runtime_error(path_ + ": no `" + key + "` field");
  return node;
}

std::string YamlFile::where(const std::string& key) const
{
  return path_ + " line " + std::to_string(line(key)) + ": `" + key + "`";
}

double YamlFile::number(const std::string& key) const
{
  const YAML::Node node = value(key);
  double d = 0.0;
  if (!finiteNumber(node, d))
    throw std::runtime_error(where(key) + " must be a number, got `" + (node.IsScalar() ? node.Scalar() : "a list") +
                             "`");
  return d;
}

int YamlFile::integer(const std::string& key) const
{
  const double d = number(key);
  if (d != std::floor(d) || std::fabs(d) > 1e9)
    throw std::runtime_error(where(key) + " must be an integer, got `" + value(key).Scalar() + "`");
  return static_cast<int>(d);
}

std::string YamlFile::text(const std::string& key) const
{
  const YAML::Node node = value(key);
  if (!node.IsScalar() && !node.IsNull())
    throw std::runtime_error(where(key) + " must be a single value");
  return node.IsNull() ? std::string() : node.Scalar();
}

std::vector<double> YamlFile::numbers(const std::string& key) const
{
  const YAML::Node node = value(key);
  if (!node.IsSequence())
    throw std::runtime_error(where(key) + " must be a list like [1, 2, 3]");
  std::vector<double> out;
  out.reserve(node.size());
  for (const YAML::Node& item : node)
  {
    double d = 0.0;
    if (!finiteNumber(item, d))
      throw std::runtime_error(where(key) + ": item " + std::to_string(out.size() + 1) + " is not a number (`" +
                               (item.IsScalar() ? item.Scalar() : std::string("a list")) + "`)");
    out.push_back(d);
  }
  return out;
}
}  // namespace rgbd_people_tracking
