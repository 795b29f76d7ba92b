#include "rgbd_people_tracking/ros/parameter_table.h"

#include <sstream>

namespace rgbd_people_tracking
{
ParamValue readParam(const ParamReader& reader, const ParamSpec& entry, const ParamValue& default_value)
{
  if (const double* d = std::get_if<double>(&default_value))
    return reader.getDouble(entry.name, *d, entry.min_value, entry.max_value);
  if (const int* i = std::get_if<int>(&default_value))
    return reader.getInt(entry.name, *i, static_cast<int>(entry.min_value), static_cast<int>(entry.max_value));
  if (const bool* b = std::get_if<bool>(&default_value))
    return reader.getBool(entry.name, *b);
  if (const std::string* s = std::get_if<std::string>(&default_value))
    return reader.getString(entry.name, *s);
  return reader.getDoubleList(entry.name, entry.list_size, std::get<std::vector<double>>(default_value),
                              entry.min_value, entry.max_value);
}

namespace
{
template <typename Entry, typename T>
void setNamed(std::vector<Entry>& entries, const std::string& name, const T& value)
{
  for (Entry& entry : entries)
    if (entry.name == name)
    {
      entry.value = value;
      return;
    }
  Entry entry;
  entry.name = name;
  entry.value = value;
  entries.push_back(entry);
}

template <typename Entry, typename T>
bool getNamed(const std::vector<Entry>& entries, const std::string& name, T& value)
{
  for (const Entry& entry : entries)
    if (entry.name == name)
    {
      value = entry.value;
      return true;
    }
  return false;
}
}  // namespace

void setConfigValue(dynamic_reconfigure::Config& msg, const std::string& name, const ParamValue& value)
{
  if (const double* d = std::get_if<double>(&value))
    setNamed(msg.doubles, name, *d);
  else if (const int* i = std::get_if<int>(&value))
    setNamed(msg.ints, name, *i);
  else if (const bool* b = std::get_if<bool>(&value))
    setNamed(msg.bools, name, static_cast<uint8_t>(*b));
  else if (const std::string* s = std::get_if<std::string>(&value))
    setNamed(msg.strs, name, *s);
}

bool getConfigValue(const dynamic_reconfigure::Config& msg, const std::string& name, ParamValue& value)
{
  if (double* d = std::get_if<double>(&value))
    return getNamed(msg.doubles, name, *d);
  if (int* i = std::get_if<int>(&value))
    return getNamed(msg.ints, name, *i);
  if (bool* b = std::get_if<bool>(&value))
  {
    uint8_t raw = 0;
    if (!getNamed(msg.bools, name, raw))
      return false;
    *b = raw != 0;
    return true;
  }
  if (std::string* s = std::get_if<std::string>(&value))
    return getNamed(msg.strs, name, *s);
  return false;
}

std::string formatParamValue(const ParamValue& value)
{
  std::ostringstream text;
  if (const double* d = std::get_if<double>(&value))
    text << static_cast<float>(*d);  // the members are mostly floats: 0.06, not 0.0599999987
  else if (const int* i = std::get_if<int>(&value))
    text << *i;
  else if (const bool* b = std::get_if<bool>(&value))
    text << (*b ? "true" : "false");
  else if (const std::string* s = std::get_if<std::string>(&value))
    text << '"' << *s << '"';
  else
  {
    text << "[";
    const auto& list = std::get<std::vector<double>>(value);
    for (size_t k = 0; k < list.size(); ++k)
      text << (k ? ", " : "") << static_cast<float>(list[k]);
    text << "]";
  }
  return text.str();
}
}  // namespace rgbd_people_tracking
