// A person's box in an image, in pixels. Shared by the detection and tracking cores.
#pragma once

#include <algorithm>

namespace rgbd_people_tracking
{
struct ImageBox
{
  int x = 0;  // left column
  int y = 0;  // top row
  int width = 0;
  int height = 0;

  bool empty() const { return width <= 0 || height <= 0; }
};

// The share of `box`'s area that `cover` overlaps, in [0, 1] (0 for an empty box).
inline double coveredShare(const ImageBox& box, const ImageBox& cover)
{
  if (box.empty() || cover.empty())
    return 0.0;
  const int w = std::min(box.x + box.width, cover.x + cover.width) - std::max(box.x, cover.x);
  const int h = std::min(box.y + box.height, cover.y + cover.height) - std::max(box.y, cover.y);
  return w > 0 && h > 0 ? double(w) * h / (double(box.width) * box.height) : 0.0;
}
}  // namespace rgbd_people_tracking
