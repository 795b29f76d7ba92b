#include "rgbd_people_tracking/detection/flat_yaml.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace rgbd_people_tracking
{
namespace
{
std::string trim(const std::string& s)
{
  const std::size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return std::string();
  const std::size_t e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

// The line without its comment: `#` at the start or after a blank, outside quotes.
std::string stripComment(const std::string& line)
{
  char quote = 0;
  for (std::size_t i = 0; i < line.size(); ++i)
  {
    const char c = line[i];
    if (quote)
    {
      if (c == quote) quote = 0;
    }
    else if (c == '"' || c == '\'')
    {
      quote = c;
    }
    else if (c == '#' && (i == 0 || line[i - 1] == ' ' || line[i - 1] == '\t'))
    {
      return line.substr(0, i);
    }
  }
  return line;
}

std::string unquote(const std::string& s)
{
  if (s.size() >= 2 && (s.front() == '"' || s.front() == '\'') && s.back() == s.front())
    return s.substr(1, s.size() - 2);
  return s;
}
}  // namespace

bool parseNumber(const std::string& text, double& value)
{
  const std::string t = trim(text);
  if (t.empty()) return false;
  const char* begin = t.data();
  if (*begin == '+') ++begin;
  const char* end = t.data() + t.size();
  const auto result = std::from_chars(begin, end, value);
  return result.ec == std::errc() && result.ptr == end && std::isfinite(value);
}

FlatYaml FlatYaml::read(const std::string& path)
{
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path + ": " + std::strerror(errno));
  FlatYaml yaml;
  yaml.path_ = path;
  std::string line;
  int line_number = 0;
  std::string open_key;  // a [list that has not been closed yet
  while (std::getline(in, line))
  {
    ++line_number;
    const std::string content = trim(stripComment(line));
    if (!open_key.empty())
    {
      FlatYamlValue& v = yaml.values_[open_key];
      v.text += " " + content;
      if (content.find(']') != std::string::npos) open_key.clear();
      continue;
    }
    if (content.empty() || content == "---" || content[0] == '%') continue;
    const std::size_t colon = content.find(':');
    if (colon == std::string::npos || colon == 0)
      throw std::runtime_error(path + " line " + std::to_string(line_number) + ": expected `key: value`, got `" +
                               content + "`");
    const std::string key = trim(content.substr(0, colon));
    if (yaml.values_.count(key))
      throw std::runtime_error(path + " line " + std::to_string(line_number) + ": `" + key +
                               "` appears twice (first on line " + std::to_string(yaml.values_[key].line) + ")");
    FlatYamlValue v;
    v.text = unquote(trim(content.substr(colon + 1)));
    v.line = line_number;
    if (!v.text.empty() && v.text[0] == '[' && v.text.find(']') == std::string::npos) open_key = key;
    yaml.values_[key] = v;
  }
  if (!open_key.empty())
    throw std::runtime_error(path + " line " + std::to_string(yaml.values_[open_key].line) + ": the list of `" +
                             open_key + "` is never closed with ]");
  return yaml;
}

const FlatYamlValue& FlatYaml::value(const std::string& key) const
{
  const auto it = values_.find(key);
  if (it == values_.end()) throw std::runtime_error(path_ + ": no `" + key + "` field");
  return it->second;
}

double FlatYaml::number(const std::string& key) const
{
  const FlatYamlValue& v = value(key);
  double d = 0.0;
  if (!parseNumber(v.text, d))
    throw std::runtime_error(path_ + " line " + std::to_string(v.line) + ": `" + key + "` must be a number, got `" +
                             v.text + "`");
  return d;
}

int FlatYaml::integer(const std::string& key) const
{
  const FlatYamlValue& v = value(key);
  const double d = number(key);
  if (d != std::floor(d) || std::fabs(d) > 1e9)
    throw std::runtime_error(path_ + " line " + std::to_string(v.line) + ": `" + key +
                             "` must be an integer, got `" + v.text + "`");
  return static_cast<int>(d);
}

std::string FlatYaml::text(const std::string& key) const
{
  return value(key).text;
}

std::vector<double> FlatYaml::numbers(const std::string& key) const
{
  const FlatYamlValue& v = value(key);
  const std::string where = path_ + " line " + std::to_string(v.line) + ": `" + key + "`";
  const std::size_t open = v.text.find('['), close = v.text.rfind(']');
  if (open != 0 || close == std::string::npos || close != v.text.size() - 1)
    throw std::runtime_error(where + " must be a list like [1, 2, 3]");
  std::vector<double> out;
  const std::string inner = v.text.substr(1, close - 1);
  if (trim(inner).empty()) return out;
  std::size_t start = 0;
  while (true)
  {
    const std::size_t comma = inner.find(',', start);
    const std::string item = inner.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    double d = 0.0;
    if (!parseNumber(item, d))
      throw std::runtime_error(where + ": item " + std::to_string(out.size() + 1) + " is not a number (`" + trim(item) +
                               "`)");
    out.push_back(d);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}
}  // namespace rgbd_people_tracking
