#include "rgbd_people_tracking/kinect/kinect_device.h"

#include <libfreenect.h>
#include <sys/time.h>

#include <utility>

namespace rgbd_people_tracking
{
namespace
{
// The depth mode to ask for: registered millimetres if the library has it, else 11-bit disparity.
// Found by listing the modes rather than freenect_find_depth_mode(), which asserts in fakenect 0.5.3
// for any format but 11-bit.
freenect_frame_mode chooseDepthMode(bool* registered)
{
  freenect_frame_mode eleven_bit{};
  for (int i = 0; i < freenect_get_depth_mode_count(); ++i)
  {
    const freenect_frame_mode mode = freenect_get_depth_mode(i);
    if (!mode.is_valid || mode.resolution != FREENECT_RESOLUTION_MEDIUM)
      continue;
    if (mode.depth_format == FREENECT_DEPTH_REGISTERED)
    {
      *registered = true;
      return mode;
    }
    if (mode.depth_format == FREENECT_DEPTH_11BIT)
      eleven_bit = mode;
  }
  *registered = false;
  return eleven_bit;
}
}  // namespace

KinectDevice::KinectDevice(KinectDeviceOptions options, DepthHandler depth_handler, VideoHandler video_handler)
    : options_(std::move(options)),
      depth_handler_(std::move(depth_handler)),
      video_handler_(std::move(video_handler)),
      millimetres_(static_cast<std::size_t>(kWidth) * kHeight)
{
}

KinectDevice::~KinectDevice()
{
  close();
}

std::string KinectDevice::open()
{
  close();
  if (freenect_init(&context_, nullptr) < 0)
  {
    context_ = nullptr;
    return "libfreenect could not be initialised (libusb)";
  }
  freenect_set_log_level(context_, FREENECT_LOG_ERROR);
  freenect_select_subdevices(context_, FREENECT_DEVICE_CAMERA);
  const int count = freenect_num_devices(context_);
  if (count <= options_.index)
  {
    close();
    return "no Kinect #" + std::to_string(options_.index) + " found (" + std::to_string(count < 0 ? 0 : count) +
           " Kinect v1 on USB): is it plugged in and powered (its own adapter)?";
  }
  if (freenect_open_device(context_, &device_, options_.index) < 0)
  {
    device_ = nullptr;
    close();
    return "Kinect #" + std::to_string(options_.index) +
           " found but cannot be opened: in use by another program, or no permission on its USB device (udev rule)";
  }
  const freenect_frame_mode video = freenect_find_video_mode(FREENECT_RESOLUTION_MEDIUM, FREENECT_VIDEO_RGB);
  const freenect_frame_mode depth = chooseDepthMode(&registered_);
  if (!video.is_valid || !depth.is_valid || freenect_set_video_mode(device_, video) < 0 ||
      freenect_set_depth_mode(device_, depth) < 0)
  {
    close();
    return "the Kinect refused the 640x480 RGB / depth modes";
  }
  // Frames land in a buffer of ours: aligned for uint16_t (fakenect's own would sit after a file header).
  depth_buffer_.assign(static_cast<std::size_t>(depth.bytes + 1) / 2, 0);
  freenect_set_depth_buffer(device_, depth_buffer_.data());
  freenect_set_user(device_, this);
  freenect_set_depth_callback(device_, &KinectDevice::depthCallback);
  freenect_set_video_callback(device_, &KinectDevice::videoCallback);
  if (freenect_start_depth(device_) < 0 || freenect_start_video(device_) < 0)
  {
    close();
    return "the Kinect's depth or RGB stream did not start";
  }
  return "";
}

std::string KinectDevice::processEvents(int timeout_ms)
{
  if (!context_)
    return "the Kinect is not open";
  timeval timeout{timeout_ms / 1000, (timeout_ms % 1000) * 1000};
  if (freenect_process_events_timeout(context_, &timeout) < 0)
    return "libfreenect lost the Kinect (unplugged, a USB error, or the end of a fakenect recording)";
  return "";
}

void KinectDevice::close()
{
  if (device_)
  {
    freenect_stop_depth(device_);
    freenect_stop_video(device_);
    freenect_close_device(device_);
    device_ = nullptr;
  }
  if (context_)
  {
    freenect_shutdown(context_);
    context_ = nullptr;
  }
}

void KinectDevice::depthCallback(freenect_device* device, void* depth, std::uint32_t timestamp)
{
  auto* self = static_cast<KinectDevice*>(freenect_get_user(device));
  const auto* values = static_cast<const std::uint16_t*>(depth);
  if (self->registered_)
  {
    self->depth_handler_(values, timestamp);
    return;
  }
  disparityToMillimetres(values, self->millimetres_.size(), self->options_.disparity, self->millimetres_.data());
  self->depth_handler_(self->millimetres_.data(), timestamp);
}

void KinectDevice::videoCallback(freenect_device* device, void* video, std::uint32_t timestamp)
{
  auto* self = static_cast<KinectDevice*>(freenect_get_user(device));
  self->video_handler_(static_cast<const std::uint8_t*>(video), timestamp);
}
}  // namespace rgbd_people_tracking
