// Rendered scenes for the detection gtests: a Kinect-like camera 1.3 m above a floor, people as
// a body cylinder, a narrower neck-and-shoulders cylinder and a head sphere. No data files needed.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "rgbd_people_tracking/detection/types.h"

namespace rgbd_people_tracking
{
namespace test
{
struct RenderedPerson
{
  float x, z;  // floor position in the camera frame
  float height = 1.75f;
  float radius = 0.2f;  // body
  float bottom = 0.0f;  // lowest point of the body over the floor: above 0, it has no legs
};

// A vertical panel facing the camera (a low wall, a box's front), standing on the floor.
struct RenderedPanel
{
  float left, right, z, height;
};

// An organized cloud of the camera's size, each point set by `cast(ray, point)` from the ray through
// its pixel (scaled to z = 1).
template <class Cast>
Cloud castRays(const CameraIntrinsics& k, Cast cast)
{
  Cloud cloud;
  cloud.width = k.width;
  cloud.height = k.height;
  cloud.points.resize(std::size_t(k.width) * k.height);
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u)
      cast(Eigen::Vector3f(float((u - k.cx) / k.fx), float((v - k.cy) / k.fy), 1.0f),
           cloud.points[std::size_t(v) * k.width + u]);
  return cloud;
}

inline Cloud renderScene(const std::vector<RenderedPerson>& people, float camera_height = 1.3f,
                         const std::vector<RenderedPanel>& panels = {}, const CameraIntrinsics& k = CameraIntrinsics())
{
  struct Cylinder
  {
    float x, z, radius, bottom, top;  // heights over the floor
    std::uint8_t r, g, b;
  };
  struct Sphere
  {
    Eigen::Vector3f centre;
    float radius;
  };
  const float head_radius = 0.12f;
  std::vector<Cylinder> cylinders;
  std::vector<Sphere> heads;
  for (std::size_t i = 0; i < people.size(); ++i)
  {
    const RenderedPerson& p = people[i];
    const std::uint8_t shade = std::uint8_t(40 + 60 * i);
    cylinders.push_back({p.x, p.z, p.radius, p.bottom, p.height - 0.22f, shade, 30, 200});
    cylinders.push_back({p.x, p.z, head_radius, p.height - 0.3f, p.height - head_radius, 200, 30, shade});
    heads.push_back({Eigen::Vector3f(p.x, camera_height - (p.height - head_radius), p.z), head_radius});
  }
  return castRays(k,
                  [&](const Eigen::Vector3f& d, PointT& pt)
                  {
                    float best = std::numeric_limits<float>::infinity();
                    std::uint8_t r = 60, g = 60, b = 60;  // background: colour, no depth
                    if (d.y() > 0)
                    {
                      best = camera_height / d.y();  // the floor, y = camera_height
                      r = g = b = 120;
                    }
                    for (const Cylinder& c : cylinders)
                    {
                      const float a = d.x() * d.x() + d.z() * d.z();
                      const float bq = -2 * (d.x() * c.x + d.z() * c.z);
                      const float cq = c.x * c.x + c.z * c.z - c.radius * c.radius;
                      const float disc = bq * bq - 4 * a * cq;
                      if (disc < 0)
                        continue;
                      const float t = (-bq - std::sqrt(disc)) / (2 * a);
                      const float height = camera_height - t * d.y();
                      if (t > 0 && t < best && height >= c.bottom && height <= c.top)
                      {
                        best = t;
                        r = c.r;
                        g = c.g;
                        b = c.b;
                      }
                    }
                    for (const RenderedPanel& panel : panels)
                    {
                      const float t = panel.z / d.z();
                      const float x = t * d.x(), height = camera_height - t * d.y();
                      if (t < best && x >= panel.left && x <= panel.right && height >= 0.0f && height <= panel.height)
                      {
                        best = t;
                        r = 150;
                        g = 120;
                        b = 90;
                      }
                    }
                    for (const Sphere& s : heads)
                    {
                      const float bd = d.dot(s.centre), cd = s.centre.squaredNorm() - s.radius * s.radius;
                      const float disc = bd * bd - d.squaredNorm() * cd;
                      if (disc < 0)
                        continue;
                      const float t = (bd - std::sqrt(disc)) / d.squaredNorm();
                      if (t > 0 && t < best)
                      {
                        best = t;
                        r = 220;
                        g = 180;
                        b = 150;
                      }
                    }
                    pt.r = r;
                    pt.g = g;
                    pt.b = b;
                    if (std::isfinite(best) && best * d.z() <= 9.0f)
                      pt.getVector3fMap() = d * best;
                    else
                      pt.x = pt.y = pt.z = std::numeric_limits<float>::quiet_NaN();
                  });
}

}  // namespace test
}  // namespace rgbd_people_tracking
