// Rendered close-range scenes for the truncated-person gtests: a Kinect v1 (VGA, fx = fy = 525)
// `camera_height` above the floor, pitched down by `pitch_deg`, ray-cast against people made of a
// trunk, arms, legs, neck and head (elliptic cylinders and a sphere) and against boxes (walls, door
// frames, cabinets, chairs). Depth gets Kinect-like noise (sigma 1.425e-3 z^2) from a fixed seed.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "rendered_scene.h"
#include "rgbd_people_tracking/detection/types.h"

namespace rgbd_people_tracking
{
namespace test
{
// World frame of the scene: X right, Y down (the floor at Y = camera height), Z forward, level.
struct ClosePrimitive
{
  enum Kind
  {
    kEllipticCylinder,
    kBox,
    kSphere
  } kind;
  float x, z;         // centre on the floor
  float sx, sz;       // semi-axes (cylinder) or half sizes (box) along its own axes
  float yaw;          // radians, its own x axis from the world's X towards Z
  float bottom, top;  // heights over the floor (sphere: centre height in `bottom`, radius in `sx`)
  std::uint8_t r, g, b;
};

struct CloseScene
{
  std::vector<ClosePrimitive> primitives;

  // A person standing at (x, z), facing `yaw` (0: towards the camera).
  void addPerson(float x, float z, float height = 1.75f, float yaw = 0.0f, float build = 1.0f)
  {
    const float H = height, b = build;
    auto at = [&](float lateral, float forward, ClosePrimitive p)
    {
      p.x = x + lateral * std::cos(yaw) - forward * std::sin(yaw);
      p.z = z + lateral * std::sin(yaw) + forward * std::cos(yaw);
      p.yaw = yaw;
      primitives.push_back(p);
    };
    for (float side : {-1.0f, 1.0f})
    {
      at(side * 0.1f * b, 0,
         {ClosePrimitive::kEllipticCylinder, 0, 0, 0.075f * b, 0.075f * b, 0, 0.0f, 0.53f * H, 40, 50, 90});
      at(side * (0.19f * b + 0.05f), 0,
         {ClosePrimitive::kEllipticCylinder, 0, 0, 0.045f, 0.045f, 0, 0.45f * H, 0.81f * H, 160, 40, 40});
    }
    at(0, 0, {ClosePrimitive::kEllipticCylinder, 0, 0, 0.17f * b, 0.11f * b, 0, 0.50f * H, 0.72f * H, 160, 40, 40});
    at(0, 0, {ClosePrimitive::kEllipticCylinder, 0, 0, 0.19f * b, 0.12f * b, 0, 0.72f * H, 0.82f * H, 160, 40, 40});
    at(0, 0, {ClosePrimitive::kEllipticCylinder, 0, 0, 0.06f, 0.06f, 0, 0.82f * H, 0.88f * H, 200, 160, 130});
    at(0, 0, {ClosePrimitive::kSphere, 0, 0, 0.11f, 0.11f, 0, H - 0.11f, 0, 200, 160, 130});
  }

  // A round pole from the floor to `height`, centred at (x, z).
  void addPole(float x, float z, float radius, float height)
  {
    ClosePrimitive p{ClosePrimitive::kEllipticCylinder, 0, 0, radius, radius, 0, 0.0f, height, 190, 185, 175};
    p.x = x;
    p.z = z;
    primitives.push_back(p);
  }

  // A coat rack as the scenario renderer builds one (harness/scene.py): a pole of radius 0.022 m
  // to 1.78 m, a coat 0.42 m wide and 0.16 m thick hanging 0.17 m from it at `angle` (0: in
  // front of it, facing the camera; pi / 2: beside it, side-on) from 1.68 m down to `coat_bottom`.
  void addCoatRack(float x, float z, float angle = 0.0f, float coat_bottom = 0.7f)
  {
    addPole(x, z, 0.022f, 1.78f);
    primitives.push_back({ClosePrimitive::kEllipticCylinder, x + 0.17f * std::sin(angle), z - 0.17f * std::cos(angle),
                          0.21f, 0.08f, angle, coat_bottom, 1.68f, 90, 40, 35});
  }

  // An upright box standing on the floor (or from `bottom` up), centred at (x, z).
  void addBox(float x, float z, float width, float depth, float height, float yaw = 0.0f, float bottom = 0.0f)
  {
    primitives.push_back(
        {ClosePrimitive::kBox, x, z, 0.5f * width, 0.5f * depth, yaw, bottom, bottom + height, 150, 120, 90});
  }

  // A wall at distance z across the whole view, with a door opening [door_left, door_right] (none
  // when equal) 2.05 m high, framed by casings 0.08 m wide standing 0.03 m out of the wall.
  void addWallWithDoor(float z, float door_left, float door_right)
  {
    const float thickness = 0.12f;
    if (door_right <= door_left)
    {
      addBox(0.0f, z, 8.0f, thickness, 2.8f);
      return;
    }
    addBox(0.5f * (door_left - 4.0f), z, door_left + 4.0f, thickness, 2.8f);
    addBox(0.5f * (door_right + 4.0f), z, 4.0f - door_right, thickness, 2.8f);
    addBox(0.5f * (door_left + door_right), z, door_right - door_left, thickness, 0.75f, 0.0f, 2.05f);
    for (float post : {door_left - 0.04f, door_right + 0.04f})
      addBox(post, z - 0.5f * thickness - 0.015f, 0.08f, 0.03f, 2.1f);
  }

  // A chair at (x, z): seat 0.45 m high, back to 0.95 m on the far side, four legs.
  void addChair(float x, float z, float yaw = 0.0f)
  {
    auto at = [&](float lateral, float forward, float w, float d, float h, float bottom)
    {
      addBox(x + lateral * std::cos(yaw) - forward * std::sin(yaw),
             z + lateral * std::sin(yaw) + forward * std::cos(yaw), w, d, h, yaw, bottom);
    };
    at(0.0f, 0.0f, 0.45f, 0.45f, 0.05f, 0.43f);
    at(0.0f, 0.2f, 0.45f, 0.04f, 0.47f, 0.48f);
    for (float lx : {-0.2f, 0.2f})
      for (float lz : {-0.2f, 0.2f})
        at(lx, lz, 0.03f, 0.03f, 0.43f, 0.0f);
  }
};

// The camera-frame coefficients of the floor for a camera `camera_height` up, pitched down.
inline GroundPlane closeRangeFloor(float camera_height, float pitch_deg)
{
  const float p = pitch_deg * float(M_PI) / 180.0f;
  return GroundPlane(Eigen::Vector4f(0.0f, -std::cos(p), -std::sin(p), camera_height));
}

// A world floor point (x, z) in the camera frame.
inline Eigen::Vector3f closeRangeFloorPoint(float x, float z, float camera_height, float pitch_deg)
{
  const float p = pitch_deg * float(M_PI) / 180.0f;
  const Eigen::Vector3f world(x, camera_height, z);
  return Eigen::AngleAxisf(-p, Eigen::Vector3f::UnitX()).toRotationMatrix().transpose() * world;
}

// Highest point over the floor the camera sees at horizontal distance z.
inline float visibleTop(float z, float camera_height, float pitch_deg, const CameraIntrinsics& k = CameraIntrinsics())
{
  const float up = std::atan(float(k.cy / k.fy)) - pitch_deg * float(M_PI) / 180.0f;
  return camera_height + z * std::tan(up);
}

inline Cloud renderCloseScene(const CloseScene& scene, float camera_height, float pitch_deg, unsigned seed = 1,
                              const CameraIntrinsics& k = CameraIntrinsics())
{
  const Eigen::Matrix3f to_world =
      Eigen::AngleAxisf(-pitch_deg * float(M_PI) / 180.0f, Eigen::Vector3f::UnitX()).toRotationMatrix();
  std::mt19937 rng(seed);
  std::normal_distribution<float> unit_noise(0.0f, 1.0f);
  const float inf = std::numeric_limits<float>::infinity();
  return castRays(k,
                  [&](const Eigen::Vector3f& d, PointT& pt)
                  {
                    const Eigen::Vector3f w = to_world * d;  // the ray in the world, same parameter t
                    float best = inf;
                    std::uint8_t r = 60, g = 60, b = 60;
                    if (w.y() > 0)
                    {
                      best = camera_height / w.y();
                      r = g = b = 120;
                    }
                    for (const ClosePrimitive& p : scene.primitives)
                    {
                      float t = inf;
                      if (p.kind == ClosePrimitive::kSphere)
                      {
                        const Eigen::Vector3f c(p.x, camera_height - p.bottom, p.z);
                        const float bd = w.dot(c), cd = c.squaredNorm() - p.sx * p.sx, a = w.squaredNorm();
                        const float disc = bd * bd - a * cd;
                        if (disc >= 0)
                          t = (bd - std::sqrt(disc)) / a;
                      }
                      else
                      {
                        // The ray in the primitive's own horizontal axes.
                        const float c = std::cos(p.yaw), s = std::sin(p.yaw);
                        const float ox = -(p.x * c + p.z * s), oz = -(-p.x * s + p.z * c);
                        const float dx = w.x() * c + w.z() * s, dz = -w.x() * s + w.z() * c;
                        if (p.kind == ClosePrimitive::kEllipticCylinder)
                        {
                          const float ex = ox / p.sx, ez = oz / p.sz, fx = dx / p.sx, fz = dz / p.sz;
                          const float a = fx * fx + fz * fz, bq = 2 * (ex * fx + ez * fz), cq = ex * ex + ez * ez - 1;
                          const float disc = bq * bq - 4 * a * cq;
                          if (disc >= 0)
                            t = (-bq - std::sqrt(disc)) / (2 * a);
                        }
                        else
                        {
                          float t0 = 0.0f, t1 = inf;
                          auto slab = [&](float o, float dir, float lo, float hi)
                          {
                            if (std::fabs(dir) < 1e-9f)
                            {
                              if (o < lo || o > hi)
                                t1 = -1.0f;
                              return;
                            }
                            float a = (lo - o) / dir, bb = (hi - o) / dir;
                            if (a > bb)
                              std::swap(a, bb);
                            t0 = std::max(t0, a);
                            t1 = std::min(t1, bb);
                          };
                          slab(ox, dx, -p.sx, p.sx);
                          slab(oz, dz, -p.sz, p.sz);
                          slab(0.0f, -w.y(), p.bottom - camera_height, p.top - camera_height);  // heights along -Y
                          if (t1 >= t0 && t0 > 0)
                            t = t0;
                        }
                        if (p.kind == ClosePrimitive::kEllipticCylinder && std::isfinite(t))
                        {
                          const float h = camera_height - t * w.y();
                          if (h < p.bottom || h > p.top)
                            t = inf;
                        }
                      }
                      if (t > 0 && t < best)
                      {
                        best = t;
                        r = p.r;
                        g = p.g;
                        b = p.b;
                      }
                    }
                    pt.r = r;
                    pt.g = g;
                    pt.b = b;
                    const float z = best;  // d.z() == 1
                    if (std::isfinite(best) && z >= 0.5f && z <= 9.0f)
                      pt.getVector3fMap() = d * (z + 1.425e-3f * z * z * unit_noise(rng));
                    else
                      pt.x = pt.y = pt.z = std::numeric_limits<float>::quiet_NaN();
                  });
}
}  // namespace test
}  // namespace rgbd_people_tracking
