// The detection core's yaml files (ground plane, PCL's SVM), read with yaml-cpp: a mapping of
// `key: value`, values scalars or lists. Errors name the file, the line and the key.
#pragma once

#include <string>
#include <vector>
#include <yaml-cpp/yaml.h>

namespace rgbd_people_tracking
{
class YamlFile
{
public:
  // Throws std::runtime_error "cannot open FILE: reason" or "FILE line N: what is wrong" (not
  // yaml, not a mapping, a key twice).
  static YamlFile read(const std::string& path);

  const std::string& path() const { return path_; }
  bool has(const std::string& key) const { return bool(root_[key]); }
  int line(const std::string& key) const;  // 1-based, where the key is

  // Each throws std::runtime_error naming the file, line and key when the key is missing or its
  // value is not of the asked type.
  double number(const std::string& key) const;  // finite
  int integer(const std::string& key) const;
  std::string text(const std::string& key) const;
  std::vector<double> numbers(const std::string& key) const;  // a [a, b, ...] list of finite numbers

private:
  YAML::Node value(const std::string& key) const;
  std::string where(const std::string& key) const;  // "FILE line N: `key`"

  std::string path_;
  YAML::Node root_;
};
}  // namespace rgbd_people_tracking
