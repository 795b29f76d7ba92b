// A reader for the flat yaml files of the detection core (ground plane, PCL's SVM): one
// `key: value` per line, values that are scalars or [flow, lists] (which may span lines),
// `#` comments. Errors name the file, the line and the key.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace rgbd_people_tracking
{
struct FlatYamlValue
{
  std::string text;  // without surrounding spaces and quotes; a list keeps its brackets
  int line = 0;      // 1-based, where the key is
};

class FlatYaml
{
public:
  // Throws std::runtime_error "cannot open FILE: reason" or "FILE line N: what is wrong".
  static FlatYaml read(const std::string& path);

  const std::string& path() const { return path_; }
  bool has(const std::string& key) const { return values_.count(key) > 0; }

  // Each throws std::runtime_error naming the file, line and key when the key is missing or
  // its value is not of the asked type.
  const FlatYamlValue& value(const std::string& key) const;
  double number(const std::string& key) const;
  int integer(const std::string& key) const;
  std::string text(const std::string& key) const;
  std::vector<double> numbers(const std::string& key) const;  // a [a, b, ...] list

private:
  std::string path_;
  std::map<std::string, FlatYamlValue> values_;
};

// A number in C locale (the whole text must be the number).
bool parseNumber(const std::string& text, double& value);
}  // namespace rgbd_people_tracking
