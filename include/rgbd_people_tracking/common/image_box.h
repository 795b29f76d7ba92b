// A person's box in an image, in pixels. Shared by the detection and tracking cores.
#pragma once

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
}  // namespace rgbd_people_tracking
