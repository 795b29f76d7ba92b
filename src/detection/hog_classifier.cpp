#include "rgbd_people_tracking/detection/hog_classifier.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <functional>
#include <limits>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <pcl/people/hog.h>
#include <stdexcept>

#include "rgbd_people_tracking/detection/yaml_file.h"

namespace rgbd_people_tracking
{
namespace
{
constexpr int kPclHogCell = 8;
constexpr int kPclHogOrientations = 9;

// Which column of the source image shows each column of a window in its pixels: the column itself
// inside the image; beyond its left or right border -1 (padding), except for a person cut by that
// border whose centre line is still in view: there the visible side mirrored about that line (a
// standing person is close to left-right symmetric), so HOG sees a whole person rather than a
// padded edge. Furniture cut by the border stays furniture when mirrored. Read in place: the
// mirrored window is never copied.
class SourceColumns
{
public:
  SourceColumns(int source_cols, const cv::Rect& window) : cols_(source_cols)
  {
    const int axis = window.x + window.width / 2;
    const bool cut = window.x < 0 || window.x + window.width > source_cols;
    mirrored_ = cut && axis >= 0 && axis < source_cols;
    mirror_ = 2 * axis - 1;
  }
  int operator()(int x) const
  {
    if (x >= 0 && x < cols_)
      return x;
    return mirrored_ ? std::clamp(mirror_ - x, 0, cols_ - 1) : -1;
  }

private:
  int cols_;
  bool mirrored_ = false;
  int mirror_ = 0;  // column x mirrors to mirror_ - x: the window's first column to its last
};

// One output row of PCL's resize, for each of its n values (a column's channel): PCL's expression
// on the neighbours g1 (row c1, floor column), g3 (row f1, floor column) and g4 (row f1, ceil
// column), in its order. Branch-free, so the compiler vectorizes it; also compiled for AVX2, picked
// when the library loads, without FMA either way, so both give PCL's floats.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
void pclBlendRow(const unsigned char* g1, const unsigned char* g3, const unsigned char* g4, const float* w2,
                 const float* one_minus_w2, float w1, int n, unsigned char* out)
{
  const float one_minus_w1 = 1 - w1;
  for (int k = 0; k < n; ++k)
    out[k] = static_cast<unsigned char>(int(one_minus_w1 * (one_minus_w2[k] * float(g1[k]) + w2[k] * float(g4[k])) +
                                            w1 * (one_minus_w2[k] * float(g3[k]) + w2[k] * float(g4[k]))));
}

// PCL's PersonClassifier::copyMakeBorder + resize, kept as PCL wrote them (its choice of
// neighbours and weights, and the last rows/columns it cannot interpolate left black): the SVM
// was trained on windows made this way, and its scores move with any change. `box` is the
// window in `source`'s pixels, `columns_of` its source columns; outside `source` the window is black.
// Reads `source` in place instead of copying the padded box first: per output row the three
// neighbours of every column are gathered (black outside `source`), then blended in one pass.
cv::Mat pclResize(const cv::Mat& source, const cv::Rect& box, const SourceColumns& columns_of, int width, int height)
{
  cv::Mat output(height, width, CV_8UC3);
  const float scale1 = float(height) / float(box.height);
  const float scale2 = float(width) / float(box.width);
  const float inv1 = 1 / scale1, inv2 = 1 / scale2;
  const int n = 3 * width;
  // Per output column, where PCL's two neighbours (floor, ceil) are in a source row: read as four
  // bytes from `at`, shifted right by `shift` bits, masked by `mask` (0: black, outside `source` or
  // a column PCL cannot interpolate). Four bytes from the byte before the pixel (from the pixel in
  // column 0) stay inside the row when it has two pixels or more; a one-pixel row is read bytewise.
  struct Neighbour
  {
    int at = 0;
    int shift = 0;
    std::uint32_t mask = 0;
  };
  const auto neighbour = [&](int col)
  {
    Neighbour b;
    if (col >= 0)
    {
      b.at = col > 0 ? 3 * col - 1 : 0;
      b.shift = col > 0 ? 8 : 0;
      b.mask = 0xffffff;
    }
    return b;
  };
  std::vector<Neighbour> floor_of(width), ceil_of(width);
  std::vector<float> w2(n), one_minus_w2(n);
  for (int j = 0; j < width; j++)
  {
    const float a1 = inv2 * float(j);
    const int c2 = int(std::ceil(a1)), f2 = int(std::floor(a1));
    const bool valid = !(f2 < 0 || c2 < 0 || f2 >= box.width || c2 >= box.width);
    floor_of[j] = neighbour(valid ? columns_of(f2 + box.x) : -1);
    ceil_of[j] = neighbour(valid ? columns_of(c2 + box.x) : -1);
    const float w = a1 - float(f2);
    for (int ch = 0; ch < 3; ++ch)
    {
      w2[3 * j + ch] = w;
      one_minus_w2[3 * j + ch] = 1 - w;
    }
  }
  // The neighbours of each output value in row `row_ptr` (nullptr: outside `source`, black), three
  // bytes a column; `to` has one byte more for the fourth byte of the last column's write.
  const auto gather = [&](const unsigned char* row_ptr, const std::vector<Neighbour>& neighbours, unsigned char* to)
  {
    if (!row_ptr)
      std::fill(to, to + n, 0);
    else if (source.cols < 2)
      for (int j = 0; j < width; j++)
        for (int ch = 0; ch < 3; ++ch)
          to[3 * j + ch] = neighbours[j].mask ? row_ptr[ch] : 0;
    else
      for (int j = 0; j < width; j++)
      {
        const Neighbour& b = neighbours[j];
        std::uint32_t bytes;
        std::memcpy(&bytes, row_ptr + b.at, 4);
        bytes = (bytes >> b.shift) & b.mask;
        std::memcpy(to + 3 * j, &bytes, 4);
      }
  };
  auto row = [&](int r) { return r >= 0 && r < source.rows ? source.ptr<unsigned char>(r) : nullptr; };
  std::vector<unsigned char> g1(n + 1), g3(n + 1), g4(n + 1);
  for (int i = 0; i < height; i++)
  {
    unsigned char* out = output.ptr<unsigned char>(i);
    const float a0 = inv1 * float(i);
    const int c1 = int(std::ceil(a0)), f1 = int(std::floor(a0));
    if (f1 < 0 || c1 < 0 || f1 >= box.height || c1 >= box.height)
    {
      std::fill(out, out + n, 0);
      continue;
    }
    gather(row(c1 + box.y), floor_of, g1.data());
    gather(row(f1 + box.y), floor_of, g3.data());
    gather(row(f1 + box.y), ceil_of, g4.data());
    pclBlendRow(g1.data(), g3.data(), g4.data(), w2.data(), one_minus_w2.data(), a0 - float(f1), n, out);
  }
  return output;
}

struct AreaTap
{
  int out;
  int src;
  float weight;
};

// Which source pixels each output pixel averages, with their covered fractions: a window of
// `length` source pixels from `offset` onto `out_length`. `source_of` gives a pixel's source
// pixel, -1 outside the source's `limit` pixels: then the nearest one (edge replication).
template <class SourceOf>
std::vector<AreaTap> areaTaps(int offset, int length, int out_length, int limit, const SourceOf& source_of)
{
  std::vector<AreaTap> taps;
  const double scale = double(length) / out_length;
  for (int o = 0; o < out_length; ++o)
  {
    const double a = o * scale, b = (o + 1) * scale;
    for (int j = int(std::floor(a)); j < int(std::ceil(b)); ++j)
    {
      const double w = (std::min(b, j + 1.0) - std::max(a, double(j))) / scale;
      const int source = source_of(offset + j);
      if (w > 1e-7)
        taps.push_back({o, source >= 0 ? source : std::clamp(offset + j, 0, limit - 1), float(w)});
    }
  }
  return taps;
}

// acc[k] += weight * src[k] for k < n: most of areaResize's time. Also compiled for AVX2 (eight
// floats an instruction instead of four), picked when the library loads; without FMA either way,
// so both give the same floats.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
void addWeighted(const unsigned char* src, float weight, int n, float* acc)
{
  for (int k = 0; k < n; ++k)
    acc[k] += weight * float(src[k]);
}

// out[k] += weight[k] * acc[from[k]] for k < n: one round of areaResize's column taps, across an
// output row. AVX2 gathers eight values an instruction; without FMA either way, as addWeighted.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
void addGathered(const float* __restrict acc, const int* __restrict from, const float* __restrict weight, int n,
                 float* __restrict out)
{
  for (int k = 0; k < n; ++k)
    out[k] += weight[k] * acc[from[k]];
}

// to[k] = cv::saturate_cast<unsigned char>(from[k]) for k < n (rounded to nearest, ties to even,
// then clamped to 0-255), sixteen at a time where SSE2 is there: the same conversion and saturation.
void saturateToBytes(const float* from, int n, unsigned char* to)
{
  int k = 0;
#if defined(__SSE2__)
  for (; k + 16 <= n; k += 16)
  {
    const __m128i a = _mm_cvtps_epi32(_mm_loadu_ps(from + k)), b = _mm_cvtps_epi32(_mm_loadu_ps(from + k + 4));
    const __m128i c = _mm_cvtps_epi32(_mm_loadu_ps(from + k + 8)), d = _mm_cvtps_epi32(_mm_loadu_ps(from + k + 12));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(to + k),
                     _mm_packus_epi16(_mm_packs_epi32(a, b), _mm_packs_epi32(c, d)));
  }
#endif
  for (; k < n; ++k)
    to[k] = cv::saturate_cast<unsigned char>(from[k]);
}

// The window `box` of `source` (its columns `columns_of`, edge-replicated outside it) averaged down
// (or spread up) to width x height: what cv::resize's INTER_AREA computes, without copying the
// padded crop and several times faster on these non-integer ratios. Rows first, over contiguous memory.
cv::Mat areaResize(const cv::Mat& source, const cv::Rect& box, const SourceColumns& columns_of, int width, int height)
{
  const auto row_of = [&](int y) { return y >= 0 && y < source.rows ? y : -1; };
  const std::vector<AreaTap> rows = areaTaps(box.y, box.height, height, source.rows, row_of);
  const std::vector<AreaTap> cols = areaTaps(box.x, box.width, width, source.cols, columns_of);
  int first_col = source.cols, last_col = 0;
  for (const AreaTap& t : cols)
  {
    first_col = std::min(first_col, t.src);
    last_col = std::max(last_col, t.src);
  }
  const int span = (last_col - first_col + 1) * 3;
  // The column taps in rounds: round m adds each output value's m-th tap (a zero weight where it
  // has fewer, and x + 0 * a is x), so every value sums its taps in order, as tap by tap would, and
  // a round runs across the whole row.
  const int n = width * 3;
  std::vector<int> taps_of(std::size_t(width), 0);
  for (const AreaTap& t : cols)
    ++taps_of[std::size_t(t.out)];
  const int rounds = *std::max_element(taps_of.begin(), taps_of.end());
  std::vector<int> from(std::size_t(rounds) * n, 0);
  std::vector<float> weight(std::size_t(rounds) * n, 0.0f);
  std::fill(taps_of.begin(), taps_of.end(), 0);
  for (const AreaTap& t : cols)
  {
    const std::size_t at = std::size_t(taps_of[std::size_t(t.out)]++) * n + std::size_t(t.out) * 3;
    for (int ch = 0; ch < 3; ++ch)
    {
      from[at + ch] = (t.src - first_col) * 3 + ch;
      weight[at + ch] = t.weight;
    }
  }
  std::vector<float> acc(span), out_row(static_cast<std::size_t>(n));
  cv::Mat output(height, width, CV_8UC3);
  std::size_t r = 0;
  for (int y = 0; y < height; ++y)
  {
    std::fill(acc.begin(), acc.end(), 0.0f);
    for (; r < rows.size() && rows[r].out == y; ++r)
    {
      const unsigned char* src = source.ptr<unsigned char>(rows[r].src) + first_col * 3;
      addWeighted(src, rows[r].weight, span, acc.data());
    }
    std::fill(out_row.begin(), out_row.end(), 0.0f);
    for (int m = 0; m < rounds; ++m)
      addGathered(acc.data(), &from[std::size_t(m) * n], &weight[std::size_t(m) * n], n, out_row.data());
    saturateToBytes(out_row.data(), n, output.ptr<unsigned char>(y));
  }
  return output;
}

// A box of a width x height image, in the pixels of that image turned by `rotation`.
cv::Rect rotateRect(const cv::Rect& r, ImageRotation rotation, int width, int height)
{
  switch (rotation)
  {
    case ImageRotation::kCounterClockwise90:  // (u, v) -> (v, width - 1 - u)
      return cv::Rect(r.y, width - r.x - r.width, r.height, r.width);
    case ImageRotation::kClockwise90:  // (u, v) -> (height - 1 - v, u)
      return cv::Rect(height - r.y - r.height, r.x, r.height, r.width);
    case ImageRotation::kNone:
      break;
  }
  return r;
}
}  // namespace

int pclHogDescriptorSize(int window_width, int window_height)
{
  const int cells_x = window_width / kPclHogCell - 2, cells_y = window_height / kPclHogCell - 2;
  if (cells_x <= 0 || cells_y <= 0)
    return 0;
  return cells_x * cells_y * kPclHogOrientations * 4;
}

PclSvmModel loadPclSvmYaml(const std::string& path)
{
  try
  {
    const YamlFile yaml = YamlFile::read(path);
    PclSvmModel model;
    model.window_height = yaml.integer("window_height");
    model.window_width = yaml.integer("window_width");
    model.bias = static_cast<float>(yaml.number("b"));
    const std::vector<double> weights = yaml.numbers("weights");
    const int line = yaml.line("window_width");
    if (model.window_width < 3 * kPclHogCell || model.window_height < 3 * kPclHogCell ||
        model.window_width % kPclHogCell || model.window_height % kPclHogCell)
      throw std::runtime_error(path + " line " + std::to_string(line) + ": the window must be a multiple of " +
                               std::to_string(kPclHogCell) + " pixels and at least " + std::to_string(3 * kPclHogCell) +
                               " each way, got " + std::to_string(model.window_width) + "x" +
                               std::to_string(model.window_height));
    const int expected = pclHogDescriptorSize(model.window_width, model.window_height);
    if (int(weights.size()) != expected)
      throw std::runtime_error(path + " line " + std::to_string(yaml.line("weights")) + ": `weights` has " +
                               std::to_string(weights.size()) + " values, PCL's HOG of a " +
                               std::to_string(model.window_width) + "x" + std::to_string(model.window_height) +
                               " window has " + std::to_string(expected));
    model.weights.assign(weights.begin(), weights.end());
    return model;
  }
  catch (const std::runtime_error& e)
  {
    throw std::runtime_error(std::string("PCL SVM file: ") + e.what());
  }
}

ImageBox personWindow(float person_pixel_height, float centre_u, float centre_v, int window_width, int window_height)
{
  // PersonClassifier::evaluate: std::floor(x + 0.5) rounding, and width / 2 in integers.
  ImageBox box;
  box.height = int(std::floor((person_pixel_height * window_height) / (0.75 * window_height) + 0.5));
  box.width = int(std::floor((person_pixel_height * window_width) / (0.75 * window_height) + 0.5));
  box.x = int(std::floor(centre_u - box.width / 2 + 0.5));
  box.y = int(std::floor(centre_v - box.height / 2 + 0.5));
  return box;
}

Eigen::Vector2f rotatePixel(const Eigen::Vector2f& px, ImageRotation rotation, int width, int height)
{
  switch (rotation)
  {
    case ImageRotation::kCounterClockwise90:  // the right column becomes the top row
      return Eigen::Vector2f(px.y(), float(width - 1) - px.x());
    case ImageRotation::kClockwise90:  // the left column becomes the top row
      return Eigen::Vector2f(float(height - 1) - px.y(), px.x());
    case ImageRotation::kNone:
      break;
  }
  return px;
}

ImageBox unrotateBox(const ImageBox& box, ImageRotation rotation, int width, int height)
{
  ImageBox out = box;
  switch (rotation)
  {
    case ImageRotation::kCounterClockwise90:
      out.x = width - box.y - box.height;
      out.y = box.x;
      out.width = box.height;
      out.height = box.width;
      break;
    case ImageRotation::kClockwise90:
      out.x = box.y;
      out.y = height - box.x - box.width;
      out.width = box.height;
      out.height = box.width;
      break;
    case ImageRotation::kNone:
      break;
  }
  return out;
}

HogClassifier::HogClassifier(const std::string& svm_file)
{
  if (svm_file.empty())
  {
    opencv_hog_ = cv::HOGDescriptor();  // 64x128, 16-pixel blocks, 8-pixel cells, 9 bins (Dalal-Triggs)
    opencv_weights_ = cv::HOGDescriptor::getDefaultPeopleDetector();
    window_width_ = opencv_hog_.winSize.width;
    window_height_ = opencv_hog_.winSize.height;
    if (opencv_weights_.size() != opencv_hog_.getDescriptorSize() + 1)
      throw std::runtime_error("OpenCV's default people detector has an unexpected size");
  }
  else
  {
    pcl_svm_ = loadPclSvmYaml(svm_file);
    window_width_ = pcl_svm_.window_width;
    window_height_ = pcl_svm_.window_height;
    // pcl::people::HOG fills a static lookup table on first use, unguarded: do it here, before
    // detectors on several threads (one per sensor) can race for it.
    scorePclWindow(cv::Mat(window_height_, window_width_, CV_8UC3, cv::Scalar::all(0)));
  }
}

std::string HogClassifier::name() const
{
  return usesPclSvm() ? "PCL linear SVM on PCL's HOG" : "OpenCV default people detector (HOG 64x128)";
}

double HogClassifier::score(const cv::Mat& bgr, const Eigen::Vector2f& top_px, const Eigen::Vector2f& bottom_px,
                            const Eigen::Vector2f& centre_px, ImageRotation rotation, ImageBox* window) const
{
  const ImageBox upright = uprightWindow(bgr.size(), top_px, bottom_px, centre_px, rotation);
  const ImageBox in_image = unrotateBox(upright, rotation, bgr.cols, bgr.rows);
  if (window)
    *window = in_image;
  if (upright.empty())
    return std::numeric_limits<double>::quiet_NaN();
  return scoreWindow(prepareWindow(bgr, in_image, rotation));
}

ImageBox HogClassifier::uprightWindow(const cv::Size& image, const Eigen::Vector2f& top_px,
                                      const Eigen::Vector2f& bottom_px, const Eigen::Vector2f& centre_px,
                                      ImageRotation rotation) const
{
  const Eigen::Vector2f top = rotatePixel(top_px, rotation, image.width, image.height);
  const Eigen::Vector2f bottom = rotatePixel(bottom_px, rotation, image.width, image.height);
  const Eigen::Vector2f centre = rotatePixel(centre_px, rotation, image.width, image.height);
  const float pixel_height = bottom.y() - top.y();
  if (!(pixel_height > 0.0f))
    return ImageBox();
  return personWindow(pixel_height, centre.x(), centre.y(), window_width_, window_height_);
}

cv::Mat HogClassifier::prepareWindow(const cv::Mat& bgr, const ImageBox& box, ImageRotation rotation) const
{
  // Padded where it leaves the image: black for PCL (as its copyMakeBorder does), edge-replicated
  // for OpenCV's detector (a black border reads as a strong edge to it).
  const cv::Rect wanted(box.x, box.y, box.width, box.height);
  const cv::Rect inside = wanted & cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (inside.area() == 0)
    return cv::Mat(window_height_, window_width_, CV_8UC3, cv::Scalar::all(0));
  cv::Mat source = bgr(inside);
  cv::Rect window(wanted.x - inside.x, wanted.y - inside.y, wanted.width, wanted.height);
  if (rotation != ImageRotation::kNone)
  {
    cv::Mat turned;
    cv::rotate(
        source, turned,
        rotation == ImageRotation::kCounterClockwise90 ? cv::ROTATE_90_COUNTERCLOCKWISE : cv::ROTATE_90_CLOCKWISE);
    window = rotateRect(window, rotation, source.cols, source.rows);
    source = turned;
  }
  const SourceColumns columns(source.cols, window);
  // Area averaging for OpenCV's detector: the crops are mostly 2-5 times the window, and
  // bilinear sampling at that ratio aliases the gradients HOG measures.
  return usesPclSvm() ? pclResize(source, window, columns, window_width_, window_height_)
                      : areaResize(source, window, columns, window_width_, window_height_);
}

double HogClassifier::scoreWindow(const cv::Mat& prepared) const
{
  if (usesPclSvm())
    return scorePclWindow(prepared);
  std::vector<float> descriptor;
  opencv_hog_.compute(prepared, descriptor);
  double s = opencv_weights_.back();
  for (std::size_t i = 0; i < descriptor.size(); ++i)
    s += double(descriptor[i]) * opencv_weights_[i];
  return s;
}

double HogClassifier::scoreVisibleBlocks(const cv::Mat& prepared, const cv::Mat& hidden, double hidden_score,
                                         double* whole, double* visible_share) const
{
  if (hidden.empty() || cv::countNonZero(hidden) == 0)
  {
    const double s = scoreWindow(prepared);
    if (whole)
      *whole = s;
    if (visible_share)
      *visible_share = 1.0;
    return s;
  }
  // Each descriptor value's block (its term of the linear score) and the window pixels that block
  // describes. OpenCV: 16x16 blocks at an 8-pixel stride, column by column (index = row + rows *
  // column), 36 values each. PCL: 8x8 cells without the border ring, each of the 36 channels a
  // column-major plane of cells (index = row + rows * column + rows * columns * channel).
  std::vector<float> descriptor;
  std::vector<float> weights;
  double bias = 0.0;
  int block_rows = 0, block_cols = 0;
  std::function<int(std::size_t)> block_of;
  std::function<cv::Rect(int)> pixels_of;
  if (usesPclSvm())
  {
    descriptor = pclDescriptor(prepared);
    weights = pcl_svm_.weights;
    bias = -double(pcl_svm_.bias);
    block_rows = window_height_ / kPclHogCell - 2;
    block_cols = window_width_ / kPclHogCell - 2;
    const int plane = block_rows * block_cols;
    block_of = [plane](std::size_t i) { return int(i % std::size_t(plane)); };
    pixels_of = [block_rows](int b) {
      return cv::Rect(kPclHogCell * (b / block_rows + 1), kPclHogCell * (b % block_rows + 1), kPclHogCell, kPclHogCell);
    };
  }
  else
  {
    opencv_hog_.compute(prepared, descriptor);
    weights.assign(opencv_weights_.begin(), opencv_weights_.end() - 1);
    bias = opencv_weights_.back();
    const cv::Size stride = opencv_hog_.blockStride, size = opencv_hog_.blockSize;
    block_rows = (window_height_ - size.height) / stride.height + 1;
    block_cols = (window_width_ - size.width) / stride.width + 1;
    const std::size_t per_block = std::size_t(opencv_hog_.nbins) * (size.width / opencv_hog_.cellSize.width) *
                                  (size.height / opencv_hog_.cellSize.height);
    block_of = [per_block](std::size_t i) { return int(i / per_block); };
    pixels_of = [block_rows, stride, size](int b)
    { return cv::Rect(stride.width * (b / block_rows), stride.height * (b % block_rows), size.width, size.height); };
  }
  const int blocks = block_rows * block_cols;
  std::vector<double> terms(std::size_t(blocks), 0.0);
  for (std::size_t i = 0; i < descriptor.size() && i < weights.size(); ++i)
    terms[std::size_t(block_of(i))] += double(descriptor[i]) * weights[i];
  const double hidden_term = (hidden_score - bias) / blocks;
  double score = bias, all = bias;
  int visible = 0;
  for (int b = 0; b < blocks; ++b)
  {
    const cv::Rect pixels = pixels_of(b) & cv::Rect(0, 0, hidden.cols, hidden.rows);
    const bool is_hidden = 4 * cv::countNonZero(hidden(pixels)) >= pixels.area();
    score += is_hidden ? hidden_term : terms[std::size_t(b)];
    all += terms[std::size_t(b)];
    visible += is_hidden ? 0 : 1;
  }
  if (whole)
    *whole = all;
  if (visible_share)
    *visible_share = double(visible) / double(blocks);
  return score;
}

std::vector<float> HogClassifier::pclDescriptor(const cv::Mat& prepared) const
{
  // PersonClassifier::evaluate: channels r, g, b as column-major float planes in [0, 1]. Filled
  // column by column: the small window is read across its rows, the large planes written in order.
  const int h = prepared.rows, w = prepared.cols, delta = h * w;
  // Every value is written below: not zeroed first (96 KB a window).
  const std::unique_ptr<float[]> image(new float[std::size_t(delta) * 3]);
  for (int col = 0; col < w; ++col)
  {
    float* red = &image[std::size_t(h) * col];
    float* green = red + delta;
    float* blue = green + delta;
    for (int row = 0; row < h; ++row)
    {
      const cv::Vec3b& px = prepared.ptr<cv::Vec3b>(row)[col];
      red[row] = float(px[2]) / 255;
      green[row] = float(px[1]) / 255;
      blue[row] = float(px[0]) / 255;
    }
  }
  std::vector<float> descriptor(pcl_svm_.weights.size(), 0.0f);
  pcl::people::HOG hog;
  hog.compute(image.get(), h, w, 3, kPclHogCell, kPclHogOrientations, true, descriptor.data());
  return descriptor;
}

double HogClassifier::scorePclWindow(const cv::Mat& prepared) const
{
  const std::vector<float> descriptor = pclDescriptor(prepared);
  double confidence = 0.0;
  for (std::size_t i = 0; i < descriptor.size(); ++i)
    confidence += pcl_svm_.weights[i] * descriptor[i];
  return confidence - pcl_svm_.bias;
}
}  // namespace rgbd_people_tracking
