// One table per stage lists its parameters: name, the member it sets (whose initializer is the
// default), range, whether dynamic_reconfigure serves it (live) and a one-line description. The
// table drives the loading (range checks, messages), the dynamic_reconfigure forwarding both ways
// (ReconfigureForwarder) and the documentation (`rosrun rgbd_people_tracking print_params`, which
// writes docs/parameters.md); test/python/test_stage_params.py checks cfg/*.cfg and config/*.yaml
// against it.
#pragma once

#include <dynamic_reconfigure/Config.h>
#include <functional>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "rgbd_people_tracking/ros/param_reader.h"

namespace rgbd_people_tracking
{
using ParamValue = std::variant<double, int, bool, std::string, std::vector<double>>;

enum class Tuning
{
  kStartup,  // read once, when the stage starts
  kLive,     // also changed at run time through the stage's dynamic_reconfigure server (cfg/*.cfg)
};

// What the documentation and the consistency checks need to know of a parameter.
struct ParamSpec
{
  std::string name;
  double min_value = 0.0, max_value = 0.0;  // numbers; for a list, each item
  Tuning tuning = Tuning::kStartup;
  std::string doc;
  size_t list_size = 0;  // lists: how many numbers
  // Not written with its value in config/*.yaml (only as a comment): no default (an empty list), or a
  // default that follows other parameters (default_from).
  bool optional = false;
};

template <typename P>
struct ParamEntry : ParamSpec
{
  std::function<ParamValue(const P&)> get;
  std::function<void(P&, const ParamValue&)> set;
  // A default computed from the parameters loaded before this one (table order); else get(P{}).
  std::function<ParamValue(const P&)> default_from;
};

template <typename P>
using ParamTable = std::vector<ParamEntry<P>>;

namespace detail
{
template <typename T>
ParamValue toParamValue(const T& value)
{
  if constexpr (std::is_same_v<T, bool>)
    return value;
  else if constexpr (std::is_floating_point_v<T>)
    return static_cast<double>(value);
  else if constexpr (std::is_integral_v<T>)
    return static_cast<int>(value);
  else
    return value;  // std::string, std::vector<double>
}

template <typename T>
void fromParamValue(const ParamValue& value, T& out)
{
  if constexpr (std::is_same_v<T, bool>)
    out = std::get<bool>(value);
  else if constexpr (std::is_floating_point_v<T>)
    out = static_cast<T>(std::get<double>(value));
  else if constexpr (std::is_integral_v<T>)
    out = static_cast<T>(std::get<int>(value));
  else
    out = std::get<T>(value);
}
}  // namespace detail

// An entry for a data member of P (or of one of its bases): the member's initializer is the default.
template <typename P, typename T, typename Owner>
ParamEntry<P> param(std::string name, T Owner::*member, double min_value, double max_value, Tuning tuning,
                    std::string doc)
{
  static_assert(std::is_base_of_v<Owner, P>, "the member must belong to the stage's parameters");
  ParamEntry<P> entry;
  entry.name = std::move(name);
  entry.min_value = min_value;
  entry.max_value = max_value;
  entry.tuning = tuning;
  entry.doc = std::move(doc);
  entry.get = [member](const P& p) { return detail::toParamValue(p.*member); };
  entry.set = [member](P& p, const ParamValue& v) { detail::fromParamValue(v, p.*member); };
  return entry;
}

// The value of `entry` from `reader` (its default when unset; the default, with a message, when the
// value is of another type or out of range). The type is the default's.
ParamValue readParam(const ParamReader& reader, const ParamSpec& entry, const ParamValue& default_value);

template <typename P>
P loadParams(const ParamTable<P>& table, const ParamReader& reader)
{
  P p;
  for (const ParamEntry<P>& entry : table)
    entry.set(p, readParam(reader, entry, entry.default_from ? entry.default_from(p) : entry.get(P{})));
  return p;
}

// dynamic_reconfigure messages <-> parameters, by name, for the live entries.
void setConfigValue(dynamic_reconfigure::Config& msg, const std::string& name, const ParamValue& value);
// False when `msg` has no `name` of the type of `value` (which is left alone).
bool getConfigValue(const dynamic_reconfigure::Config& msg, const std::string& name, ParamValue& value);

template <typename P>
void liveParamsToMessage(const ParamTable<P>& table, const P& p, dynamic_reconfigure::Config& msg)
{
  for (const ParamEntry<P>& entry : table)
    if (entry.tuning == Tuning::kLive)
      setConfigValue(msg, entry.name, entry.get(p));
}

template <typename P>
void liveParamsFromMessage(const ParamTable<P>& table, const dynamic_reconfigure::Config& msg, P& p)
{
  for (const ParamEntry<P>& entry : table)
  {
    ParamValue value = entry.get(p);
    if (entry.tuning == Tuning::kLive && getConfigValue(msg, entry.name, value))
      entry.set(p, value);
  }
}

// For the documentation: each entry with its default (as loaded from an empty parameter source).
struct ParamDescription
{
  ParamSpec spec;
  ParamValue default_value;
};

template <typename P>
std::vector<ParamDescription> describeParams(const ParamTable<P>& table)
{
  std::vector<ParamDescription> out;
  P p;
  for (const ParamEntry<P>& entry : table)
  {
    const ParamValue value = entry.default_from ? entry.default_from(p) : entry.get(P{});
    out.push_back({entry, value});
    entry.set(p, value);
  }
  return out;
}

std::string formatParamValue(const ParamValue& value);
}  // namespace rgbd_people_tracking
