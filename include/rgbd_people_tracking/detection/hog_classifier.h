// HOG people classifier scoring one person window (paper 3.1, after the depth clustering).
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/objdetect.hpp>
#include <string>
#include <vector>

#include "rgbd_people_tracking/common/image_box.h"

namespace rgbd_people_tracking
{
// How an image is turned so that a person in it stands upright (portrait-mounted sensors).
enum class ImageRotation
{
  kNone,
  kCounterClockwise90,  // the head points to the image's right (+u)
  kClockwise90,         // the head points to the image's left (-u)
};

// A linear SVM in PCL's people format (trainedLinearSVMForPeopleDetectionWithHOG.yaml):
// score = weights . HOG(window) - bias.
struct PclSvmModel
{
  int window_height = 0;
  int window_width = 0;
  float bias = 0.0f;  // the file's `b`
  std::vector<float> weights;
};

// Reads a PCL-format SVM yaml. Throws std::runtime_error naming the file and what is wrong
// (missing file, missing or malformed field, weight count not matching the window).
PclSvmModel loadPclSvmYaml(const std::string& path);

// Length of pcl::people::HOG's descriptor of a window: 8-pixel cells, 9 orientations,
// 4 block normalizations per cell, the border cells left out (3024 for 64x128).
int pclHogDescriptorSize(int window_width, int window_height);

// The crop of PCL's PersonClassifier::evaluate, in the pixels of the upright image: the person
// (`person_pixel_height` tall, centred on `centre_u`, `centre_v`) fills 0.75 of the window height,
// and the window has the classifier's aspect ratio. Same integer rounding as PCL.
ImageBox personWindow(float person_pixel_height, float centre_u, float centre_v, int window_width, int window_height);

class HogClassifier
{
public:
  // Empty `svm_file`: OpenCV's HOGDescriptor::getDefaultPeopleDetector() (64x128 Dalal-Triggs),
  // score = descriptor . weights + bias, on PCL's window padded by replicating its edge and
  // area-averaged to 64x128.
  // Otherwise a PCL-format SVM scored on pcl::people::HOG exactly as PCL's PersonClassifier does
  // (black padding, PCL's own resize), so the confidences are PCL's for the same window.
  // Both are safe to use from several threads at once.
  // Throws std::runtime_error naming the file when it cannot be used.
  explicit HogClassifier(const std::string& svm_file = std::string());

  bool usesPclSvm() const { return !pcl_svm_.weights.empty(); }
  std::string name() const;
  int windowWidth() const { return window_width_; }
  int windowHeight() const { return window_height_; }

  // Score of the person whose head top, floor point and centre project to these pixels of `bgr`
  // (CV_8UC3). `rotation` turns the image so the person is upright before the window is cut.
  // `window` (optional) gets the crop in `bgr`'s own pixels. NaN when the person has no height.
  double score(const cv::Mat& bgr, const Eigen::Vector2f& top_px, const Eigen::Vector2f& bottom_px,
               const Eigen::Vector2f& centre_px, ImageRotation rotation, ImageBox* window = nullptr) const;

  // The window score() cuts for that person, in the pixels of the upright image (rotated by
  // `rotation`; unrotateBox gives it in the image's own pixels); empty when the person has no height.
  ImageBox uprightWindow(const cv::Size& image, const Eigen::Vector2f& top_px, const Eigen::Vector2f& bottom_px,
                         const Eigen::Vector2f& centre_px, ImageRotation rotation) const;
  // The window as the classifier sees it: windowWidth() x windowHeight(), BGR, upright.
  cv::Mat prepareWindow(const cv::Mat& bgr, const ImageBox& window_in_image, ImageRotation rotation) const;
  double scoreWindow(const cv::Mat& prepared) const;

  // The score of a window whose image is partly hidden by something nearer than the person:
  // `hidden` (CV_8U, windowHeight() x windowWidth(), non-zero where it is hidden) marks those pixels.
  // A linear score is the bias plus one term per HOG block (OpenCV) or cell (PCL); a hidden one (a
  // quarter of its pixels or more) shows the obstacle, or its edge, rather than the person, so its
  // term is replaced by its share of `hidden_score` ((hidden_score - bias) / number of blocks), the
  // score given to a window with every block hidden. The visible blocks then decide how far the
  // score moves from there. Nothing hidden: scoreWindow(prepared). `whole` (optional) gets the
  // score with nothing hidden, from the same descriptor (scoreWindow's within rounding);
  // `visible_share` (optional) the share of the blocks that are not hidden.
  double scoreVisibleBlocks(const cv::Mat& prepared, const cv::Mat& hidden, double hidden_score,
                            double* whole = nullptr, double* visible_share = nullptr) const;

private:
  double scorePclWindow(const cv::Mat& prepared) const;
  std::vector<float> pclDescriptor(const cv::Mat& prepared) const;

  int window_width_ = 64;
  int window_height_ = 128;
  PclSvmModel pcl_svm_;
  cv::HOGDescriptor opencv_hog_;
  std::vector<float> opencv_weights_;  // descriptor weights, then the bias
};

// Rotated image coordinates (the person upright) of a pixel of a width x height image, and back.
Eigen::Vector2f rotatePixel(const Eigen::Vector2f& px, ImageRotation rotation, int width, int height);
ImageBox unrotateBox(const ImageBox& box, ImageRotation rotation, int width, int height);
}  // namespace rgbd_people_tracking
