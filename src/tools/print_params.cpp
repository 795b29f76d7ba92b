// print_params: every stage's parameters from their tables (parameters.h), as JSON (for the
// consistency test of cfg/*.cfg and config/*.yaml) or as the markdown of docs/parameters.md.
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "rgbd_people_tracking/common/command_line.h"
#include "rgbd_people_tracking/ros/parameters.h"

using namespace rgbd_people_tracking;

namespace
{
const char* const kUsage = "usage: rosrun rgbd_people_tracking print_params [--json | --markdown]\n";
const char* const kAbout =
    "Prints every stage's parameters (name, default, range, live or not, description) from the tables\n"
    "the nodelets load them with.\n";

struct Stage
{
  const char* name;
  const char* title;
  std::vector<ParamDescription> params;
};

std::vector<Stage> stages()
{
  return {
      {"voxel_filter",
       "Voxel filter (`rgbd_people_tracking/voxel_filter`, `depth_image_voxel_filter`; config/voxel_filter.yaml)",
       describeParams(voxelFilterParamTable())},
      {"people_detector", "People detector (`rgbd_people_tracking/people_detector`; config/people_detector.yaml)",
       describeParams(peopleDetectorParamTable())},
      {"tracker", "Tracker (`rgbd_people_tracking/tracker`; config/tracker.yaml)", describeParams(trackerParamTable())},
      {"input_limits", "Input checks of every stage (listed in the yaml of each stage that reads that input)",
       describeParams(inputLimitParamTable())},
  };
}

std::string quoted(const std::string& text)
{
  std::string out = "\"";
  for (char c : text)
  {
    if (c == '"' || c == '\\')
      out += '\\';
    out += c;
  }
  return out + "\"";
}

const char* typeName(const ParamValue& value)
{
  switch (value.index())
  {
    case 0:
      return "double";
    case 1:
      return "int";
    case 2:
      return "bool";
    case 3:
      return "string";
    default:
      return "list";
  }
}

bool isNumber(const ParamValue& value)
{
  return value.index() <= 1 || value.index() == 4;
}

void printJson(const std::vector<Stage>& all)
{
  std::cout << std::setprecision(10) << "{";
  for (size_t s = 0; s < all.size(); ++s)
  {
    std::cout << (s ? ",\n" : "\n") << " " << quoted(all[s].name) << ": [";
    for (size_t k = 0; k < all[s].params.size(); ++k)
    {
      const ParamDescription& p = all[s].params[k];
      std::cout << (k ? ",\n" : "\n") << "  {\"name\": " << quoted(p.spec.name) << ", \"type\": \""
                << typeName(p.default_value) << "\", \"default\": " << formatParamValue(p.default_value);
      if (isNumber(p.default_value))
        std::cout << ", \"min\": " << p.spec.min_value << ", \"max\": " << p.spec.max_value;
      std::cout << ", \"live\": " << (p.spec.tuning == Tuning::kLive ? "true" : "false")
                << ", \"optional\": " << (p.spec.optional ? "true" : "false") << ", \"doc\": " << quoted(p.spec.doc)
                << "}";
    }
    std::cout << "]";
  }
  std::cout << "\n}\n";
}

std::string cell(const std::string& text)
{
  std::string out;
  for (char c : text)
    out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

void printMarkdown(const std::vector<Stage>& all)
{
  std::cout << "# Parameters\n\n"
               "Printed by `rosrun rgbd_people_tracking print_params --markdown` from the parameter tables of\n"
               "`src/ros/parameters.cpp` (test/python/test_stage_params.py fails when this file, cfg/*.cfg or\n"
               "config/*.yaml disagree with them). *Live* parameters can also be changed while the stage runs\n"
               "(`rosrun rqt_reconfigure rqt_reconfigure`, `rosrun dynamic_reconfigure dynparam set`); the\n"
               "server starts from the loaded values. A value outside its range, or of another type, is\n"
               "reported and replaced by the default.\n\n"
               "The detection module has one voxel size, the voxel filter's `voxel_size`: the people detector\n"
               "follows it (its `voxel_filter` parameter names the filter), also when it is reconfigured, and\n"
               "shows the size in use in its `~voxel_size_in_use` parameter. `track_bag` gives the detector the\n"
               "voxel size of voxel_filter.yaml.\n";
  for (const Stage& stage : all)
  {
    std::cout << "\n## " << stage.title
              << "\n\n| name | default | range | live | description |\n|---|---|---|---|---|\n";
    for (const ParamDescription& p : stage.params)
    {
      std::string range;
      if (isNumber(p.default_value))
      {
        std::ostringstream text;
        text << std::setprecision(10) << "[" << p.spec.min_value << ", " << p.spec.max_value << "]";
        range = text.str();
      }
      const std::string shown =
          p.spec.optional && p.default_value.index() == 4 ? "unset" : formatParamValue(p.default_value);
      std::cout << "| `" << p.spec.name << "` | " << cell(shown) << " | " << range << " | "
                << (p.spec.tuning == Tuning::kLive ? "live" : "") << " | " << cell(p.spec.doc) << " |\n";
    }
  }
}
}  // namespace

int main(int argc, char** argv)
{
  bool markdown = false, json = false;  // --json is the default; --markdown wins when both are given
  CommandLine command_line("print_params", kUsage, kAbout);
  command_line.options.add_options()(
      "json", po::bool_switch(&json),
      "(default) a list per stage: voxel_filter, people_detector, tracker, input_limits")(
      "markdown", po::bool_switch(&markdown), "the tables of docs/parameters.md");
  command_line.parse(argc, argv);
  if (markdown)
    printMarkdown(stages());
  else
    printJson(stages());
  return 0;
}
