#include "rgbd_people_tracking/detection/cloud_io.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>
#include <stdexcept>

namespace rgbd_people_tracking
{
namespace
{
// PCL's reader crashes on some files that are not PCD at all or are cut short, so the header
// and the data size are checked here first.
void checkPcdHeader(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw std::runtime_error("cannot open " + path + ": " + std::strerror(errno));
  in.seekg(0, std::ios::end);
  const std::streamoff file_size = in.tellg();
  in.seekg(0);
  auto bad = [&](const std::string& why) { return std::runtime_error(path + " is not a readable .pcd file: " + why); };
  std::map<std::string, std::vector<std::string>> header;
  std::string line;
  int lines = 0;
  while (std::getline(in, line) && ++lines < 64)
  {
    if (!line.empty() && line.back() == '\r')
      line.pop_back();
    if (line.empty() || line[0] == '#')
      continue;
    std::istringstream words(line);
    std::string key, word;
    words >> key;
    static const std::set<std::string> keys{"VERSION", "FIELDS", "SIZE",      "TYPE",   "COUNT",
                                            "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
    if (!keys.count(key))
      throw bad("unexpected header line `" + line.substr(0, 60) + "`");
    while (words >> word)
      header[key].push_back(word);
    if (key == "DATA")
      break;
  }
  for (const char* key : {"FIELDS", "SIZE", "TYPE", "WIDTH", "HEIGHT", "POINTS", "DATA"})
    if (header[key].empty())
      throw bad(std::string("no ") + key + " line in the header");
  const std::size_t fields = header["FIELDS"].size();
  if (header["SIZE"].size() != fields || header["TYPE"].size() != fields ||
      (!header["COUNT"].empty() && header["COUNT"].size() != fields))
    throw bad("FIELDS, SIZE, TYPE and COUNT list different numbers of fields");
  std::size_t point_size = 0;
  try
  {
    for (std::size_t i = 0; i < fields; ++i)
      point_size += std::stoul(header["SIZE"][i]) * (header["COUNT"].empty() ? 1 : std::stoul(header["COUNT"][i]));
    const unsigned long width = std::stoul(header["WIDTH"][0]), height = std::stoul(header["HEIGHT"][0]);
    const unsigned long points = std::stoul(header["POINTS"][0]);
    if (width * height != points)
      throw bad("WIDTH x HEIGHT is not POINTS");
    const std::string data = header["DATA"][0];
    const std::streamoff remaining = file_size - std::streamoff(in.tellg());
    if (data == "binary" && remaining < std::streamoff(points * point_size))
      throw bad("the binary data is cut short (" + std::to_string(remaining) + " of " +
                std::to_string(points * point_size) + " bytes)");
    if (data == "binary_compressed")
    {
      std::uint32_t sizes[2] = {0, 0};
      in.read(reinterpret_cast<char*>(sizes), sizeof(sizes));
      if (!in || sizes[1] != points * point_size || std::streamoff(sizes[0]) + 8 > remaining)
        throw bad("the compressed data is cut short or does not match the header");
    }
    if (data != "ascii" && data != "binary" && data != "binary_compressed")
      throw bad("unknown DATA " + data);
  }
  catch (const std::logic_error&)
  {
    throw bad("a SIZE, COUNT, WIDTH, HEIGHT or POINTS value is not a number");
  }
}
}  // namespace

Cloud::Ptr loadPcdFile(const std::string& path)
{
  checkPcdHeader(path);
  Cloud::Ptr cloud(new Cloud);
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  const pcl::console::VERBOSITY_LEVEL verbosity = pcl::console::getVerbosityLevel();
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);  // our message replaces PCL's
  const int status = reader.read(path, blob);
  pcl::console::setVerbosityLevel(verbosity);
  if (status < 0)
    throw std::runtime_error(path + " is not a readable .pcd file (PCL's reader failed)");
  bool has_xyz = false, has_rgb = false;
  for (const auto& field : blob.fields)
  {
    has_xyz |= field.name == "z";
    has_rgb |= field.name == "rgb" || field.name == "rgba";
  }
  if (!has_xyz)
    throw std::runtime_error(path + " has no x y z fields");
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);  // a missing rgb field is reported by the detector
  pcl::fromPCLPointCloud2(blob, *cloud);
  pcl::console::setVerbosityLevel(verbosity);
  if (!has_rgb)
    for (auto& p : cloud->points)
      p.rgba = 0;
  return cloud;
}

Cloud subsampleOrganized(const Cloud& organized, int factor)
{
  Cloud out;
  if (factor < 1 || organized.height <= 1)
    return out;
  out.header = organized.header;
  out.width = organized.width / factor;
  out.height = organized.height / factor;
  out.points.resize(std::size_t(out.width) * out.height);
  for (std::uint32_t v = 0; v < out.height; ++v)
    for (std::uint32_t u = 0; u < out.width; ++u)
      out.points[std::size_t(v) * out.width + u] =
          organized.points[std::size_t(v) * factor * organized.width + u * factor];
  out.is_dense = organized.is_dense;
  return out;
}

CameraIntrinsics subsampledIntrinsics(const CameraIntrinsics& k, int factor)
{
  CameraIntrinsics s = k;
  s.fx /= factor;
  s.fy /= factor;
  s.cx /= factor;
  s.cy /= factor;
  s.width = k.width / factor;
  s.height = k.height / factor;
  return s;
}

CameraIntrinsics kinectIntrinsics(int width, int height)
{
  const CameraIntrinsics vga;  // 525, 525, 319.5, 239.5 at 640x480
  if (width == vga.width && height == vga.height)
    return vga;
  if (width * vga.width == height * vga.height)  // portrait: the sensor turned by 90 degrees
  {
    CameraIntrinsics portrait = vga;
    std::swap(portrait.cx, portrait.cy);
    std::swap(portrait.width, portrait.height);
    return portrait.scaledTo(width, height);
  }
  return vga.scaledTo(width, height);
}

CloudSummary summarize(const Cloud& cloud)
{
  CloudSummary s;
  for (const auto& p : cloud.points)
  {
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
      ++s.finite;
    if (p.r || p.g || p.b)
      s.has_colour = true;
  }
  return s;
}
}  // namespace rgbd_people_tracking
