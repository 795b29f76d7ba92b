// The HOG classifiers: PCL's SVM scored exactly as PCL's PersonClassifier, OpenCV's default
// detector, the window geometry, portrait rotation, and SVM file errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <pcl/people/person_classifier.h>
#include <sstream>

#include "rgbd_people_tracking/detection/cloud_io.h"
#include "rgbd_people_tracking/detection/hog_classifier.h"
#include "rgbd_people_tracking/detection/people_detector.h"

using namespace rgbd_people_tracking;

namespace
{
const std::string kDataDir = SHARED_DATA_DIR;
const std::string kCloudFile = kDataDir + "/five_people.pcd";
const std::string kSvmFile = kDataDir + "/trainedLinearSVMForPeopleDetectionWithHOG.yaml";

bool fileExists(const std::string& path)
{
  return std::ifstream(path).good();
}

#define REQUIRE_FILE(path) \
  if (!fileExists(path))   \
  GTEST_SKIP() << "missing test data file " << (path)

std::string writeTemp(const std::string& text)
{
  char name[] = "/tmp/svm_yaml_XXXXXX";
  const int fd = mkstemp(name);
  EXPECT_GE(fd, 0);
  close(fd);
  std::ofstream(name) << text;
  return name;
}

std::string weightsList(int n, const std::string& last = "0.01")
{
  std::ostringstream s;
  s << "[";
  for (int i = 0; i < n; ++i)
    s << (i ? ", " : "") << (i + 1 == n ? last : "0.01");
  s << "]";
  return s.str();
}

std::string svmErrorOf(const std::string& text)
{
  const std::string path = writeTemp(text);
  std::string message;
  try
  {
    loadPclSvmYaml(path);
  }
  catch (const std::runtime_error& e)
  {
    message = e.what();
  }
  EXPECT_NE(message.find(path), std::string::npos) << "the error names the file: " << message;
  std::remove(path.c_str());
  return message;
}

TEST(PclSvmFile, LoadsTheSharedModel)
{
  REQUIRE_FILE(kSvmFile);
  const PclSvmModel model = loadPclSvmYaml(kSvmFile);
  EXPECT_EQ(model.window_width, 64);
  EXPECT_EQ(model.window_height, 128);
  EXPECT_FLOAT_EQ(model.bias, 4.1021f);
  EXPECT_EQ(model.weights.size(), 3024u);
  EXPECT_EQ(pclHogDescriptorSize(64, 128), 3024);
  EXPECT_FLOAT_EQ(model.weights.front(), 0.14246f);
}

TEST(PclSvmFile, MalformedFilesGiveErrorsNamingFileAndProblem)
{
  const std::string header = "window_height: 128\nwindow_width: 64\nb: 4.1\n";
  EXPECT_NE(svmErrorOf(header + "weights: " + weightsList(3000) + "\n").find("has 3000 values"), std::string::npos);
  EXPECT_NE(svmErrorOf(header + "weights: " + weightsList(3024, "abc") + "\n").find("item 3024 is not a number"),
            std::string::npos);
  EXPECT_NE(
      svmErrorOf("window_height: 128\nwindow_width: 64\nweights: " + weightsList(3024) + "\n").find("no `b` field"),
      std::string::npos);
  EXPECT_NE(svmErrorOf("window_height: 128\nwindow_width: 60\nb: 1\nweights: [1]\n").find("multiple of 8"),
            std::string::npos);
  EXPECT_NE(svmErrorOf("window_height: tall\nwindow_width: 64\nb: 1\nweights: [1]\n").find("line 1"),
            std::string::npos);
  EXPECT_NE(svmErrorOf("").find("no `window_height` field"), std::string::npos);

  const std::string missing = "/nonexistent/dir/svm.yaml";
  try
  {
    HogClassifier classifier(missing);
    FAIL() << "no exception for a missing file";
  }
  catch (const std::runtime_error& e)
  {
    EXPECT_NE(std::string(e.what()).find("cannot open " + missing), std::string::npos) << e.what();
  }
}

TEST(PersonWindow, FollowsPclRounding)
{
  // PersonClassifier::evaluate with a 300 px tall person centred at (320.3, 240.7): the window
  // is 300 / 0.75 = 400 px tall, 200 px wide, its corner at floor(x - 100 + 0.5), floor(y - 200 + 0.5).
  const ImageBox w = personWindow(300.0f, 320.3f, 240.7f, 64, 128);
  EXPECT_EQ(w.height, 400);
  EXPECT_EQ(w.width, 200);
  EXPECT_EQ(w.x, 220);
  EXPECT_EQ(w.y, 41);
  const ImageBox odd = personWindow(100.0f, 50.0f, 60.0f, 64, 128);  // 133 x 67: width / 2 rounds down
  EXPECT_EQ(odd.height, 133);
  EXPECT_EQ(odd.width, 67);
  EXPECT_EQ(odd.x, 50 - 33);
  EXPECT_EQ(odd.y, 60 - 66);
}

TEST(ImageRotation, PixelsAndBoxesRoundTrip)
{
  const int w = 640, h = 480;
  for (ImageRotation r : {ImageRotation::kCounterClockwise90, ImageRotation::kClockwise90})
  {
    // The four corners of the image map onto the corners of the turned (480 x 640) image.
    for (const Eigen::Vector2f& corner :
         {Eigen::Vector2f(0, 0), Eigen::Vector2f(w - 1, 0), Eigen::Vector2f(0, h - 1), Eigen::Vector2f(w - 1, h - 1)})
    {
      const Eigen::Vector2f q = rotatePixel(corner, r, w, h);
      EXPECT_TRUE((q.x() == 0 || q.x() == h - 1) && (q.y() == 0 || q.y() == w - 1)) << q.transpose();
    }
    ImageBox upright;
    upright.x = 30;
    upright.y = 100;
    upright.width = 50;
    upright.height = 120;
    const ImageBox in_image = unrotateBox(upright, r, w, h);
    EXPECT_EQ(in_image.width, 120);
    EXPECT_EQ(in_image.height, 50);
    // The box's corner pixels turn into the upright box's corners.
    const Eigen::Vector2f a = rotatePixel(Eigen::Vector2f(in_image.x, in_image.y), r, w, h);
    const Eigen::Vector2f b =
        rotatePixel(Eigen::Vector2f(in_image.x + in_image.width - 1, in_image.y + in_image.height - 1), r, w, h);
    EXPECT_EQ(std::min(a.x(), b.x()), upright.x);
    EXPECT_EQ(std::min(a.y(), b.y()), upright.y);
    EXPECT_EQ(std::max(a.x(), b.x()), upright.x + upright.width - 1);
    EXPECT_EQ(std::max(a.y(), b.y()), upright.y + upright.height - 1);
  }
}

cv::Mat testImage()
{
  cv::Mat image(480, 640, CV_8UC3);
  cv::randu(image, cv::Scalar::all(0), cv::Scalar::all(255));
  cv::GaussianBlur(image, image, cv::Size(9, 9), 3);
  cv::rectangle(image, cv::Rect(300, 100, 60, 250), cv::Scalar(20, 200, 90), cv::FILLED);
  return image;
}

TEST(HogClassifier, RotatedImageGivesTheSameWindowAndScore)
{
  const cv::Mat image = testImage();
  cv::Mat turned;  // what a sensor on its side sees: the head at the image's right
  cv::rotate(image, turned, cv::ROTATE_90_CLOCKWISE);
  std::vector<HogClassifier> classifiers(1);
  if (fileExists(kSvmFile))
    classifiers.emplace_back(kSvmFile);
  for (const HogClassifier& classifier : classifiers)
  {
    const Eigen::Vector2f top(330, 90), bottom(331, 360), centre(330.5f, 225);
    ImageBox window;
    const double upright = classifier.score(image, top, bottom, centre, ImageRotation::kNone, &window);
    // In the turned image pixel (u, v) is at (H-1-v, u).
    auto turn = [](const Eigen::Vector2f& p) { return Eigen::Vector2f(479 - p.y(), p.x()); };
    ImageBox turned_window;
    const double sideways = classifier.score(turned, turn(top), turn(bottom), turn(centre),
                                             ImageRotation::kCounterClockwise90, &turned_window);
    EXPECT_NEAR(sideways, upright, 1e-6) << classifier.name();
    EXPECT_EQ(turned_window.width, window.height);
    EXPECT_EQ(turned_window.height, window.width);
    const cv::Mat a = classifier.prepareWindow(image, window, ImageRotation::kNone);
    const cv::Mat b = classifier.prepareWindow(turned, turned_window, ImageRotation::kCounterClockwise90);
    EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0) << classifier.name();
  }
}

TEST(HogClassifier, OpenCvWindowIsAreaAveragedAndCompletedAtTheBorder)
{
  const cv::Mat image = testImage();
  const HogClassifier classifier;
  ASSERT_EQ(classifier.windowWidth(), 64);
  ASSERT_EQ(classifier.windowHeight(), 128);
  // Inside the image: the same as cv::resize with INTER_AREA.
  ImageBox inside;
  inside.x = 100;
  inside.y = 20;
  inside.width = 150;
  inside.height = 300;
  cv::Mat expected;
  cv::resize(image(cv::Rect(100, 20, 150, 300)), expected, cv::Size(64, 128), 0, 0, cv::INTER_AREA);
  EXPECT_LE(cv::norm(classifier.prepareWindow(image, inside, ImageRotation::kNone), expected, cv::NORM_INF), 1.0);
  // Cut by the left border, its centre line in view: the missing columns mirror the visible ones
  // about that line (SourceColumns).
  ImageBox left = inside;
  left.x = -50;  // 150 wide: centre line between x = 24 and 25
  cv::Mat mirrored, completed;
  cv::flip(image(cv::Rect(50, 20, 50, 300)), mirrored, 1);  // x = -50 .. -1 take columns 99 .. 50
  cv::hconcat(mirrored, image(cv::Rect(0, 20, 100, 300)), completed);
  cv::resize(completed, expected, cv::Size(64, 128), 0, 0, cv::INTER_AREA);
  EXPECT_LE(cv::norm(classifier.prepareWindow(image, left, ImageRotation::kNone), expected, cv::NORM_INF), 1.0);
  // More than half outside (the centre line out of view): the padding repeats the first column.
  left.x = -100;
  cv::Mat padded;
  cv::copyMakeBorder(image(cv::Rect(0, 20, 50, 300)), padded, 0, 0, 100, 0, cv::BORDER_REPLICATE | cv::BORDER_ISOLATED);
  cv::resize(padded, expected, cv::Size(64, 128), 0, 0, cv::INTER_AREA);
  EXPECT_LE(cv::norm(classifier.prepareWindow(image, left, ImageRotation::kNone), expected, cv::NORM_INF), 1.0);
  // Entirely outside: black, and scored without a crash.
  ImageBox away = inside;
  away.x = 5000;
  EXPECT_EQ(cv::countNonZero(classifier.prepareWindow(image, away, ImageRotation::kNone).reshape(1)), 0);
  EXPECT_TRUE(std::isfinite(classifier.scoreWindow(classifier.prepareWindow(image, away, ImageRotation::kNone))));
  // A person with no height in the image has no score.
  EXPECT_TRUE(std::isnan(classifier.score(image, Eigen::Vector2f(10, 50), Eigen::Vector2f(10, 50),
                                          Eigen::Vector2f(10, 50), ImageRotation::kNone)));
}

TEST(HogClassifier, PclSvmScoresEqualPclPersonClassifier)
{
  REQUIRE_FILE(kSvmFile);
  REQUIRE_FILE(kCloudFile);
  const Cloud::Ptr cloud = loadPcdFile(kCloudFile);
  const cv::Mat image = imageFromOrganizedCloud(*cloud);
  pcl::PointCloud<pcl::RGB>::Ptr rgb(new pcl::PointCloud<pcl::RGB>);
  rgb->width = cloud->width;
  rgb->height = cloud->height;
  for (const auto& p : cloud->points)
  {
    pcl::RGB c;
    c.r = p.r;
    c.g = p.g;
    c.b = p.b;
    rgb->push_back(c);
  }
  rgb->width = cloud->width;
  rgb->height = cloud->height;
  pcl::people::PersonClassifier<pcl::RGB> pcl_classifier;
  ASSERT_TRUE(pcl_classifier.loadSVMFromFile(kSvmFile));
  const HogClassifier ours(kSvmFile);
  // Windows around the five people (centre u, v and pixel height) inside the image, one reaching
  // past the top and bottom (PCL's black padding there), one cut by the left border with its centre
  // out of view (black padding too).
  const float windows[][3] = {{96, 272, 280},  {190, 283, 340}, {413, 280, 320}, {342, 271, 300},
                              {528, 300, 330}, {372, 243, 180}, {300, 240, 560}, {-10, 250, 200}};
  for (const auto& w : windows)
  {
    Eigen::Vector3f centre(w[0], w[1], 1), top(w[0], w[1] - w[2] / 2, 1), bottom(w[0], w[1] + w[2] / 2, 1);
    const double reference = pcl_classifier.evaluate(rgb, bottom, top, centre, false);
    const double score = ours.score(image, top.head<2>(), bottom.head<2>(), centre.head<2>(), ImageRotation::kNone);
    EXPECT_NEAR(score, reference, 1e-5) << "window at " << w[0] << ", " << w[1];
  }
  // Cut by the left border with its centre in view: PCL's evaluate on the image widened by the
  // mirrored columns (what SourceColumns feeds the SVM instead of black).
  const float cut[3] = {20, 250, 200};
  Eigen::Vector3f centre(cut[0], cut[1], 1), top(cut[0], cut[1] - cut[2] / 2, 1),
      bottom(cut[0], cut[1] + cut[2] / 2, 1);
  ImageBox window;
  const double score =
      ours.score(image, top.head<2>(), bottom.head<2>(), centre.head<2>(), ImageRotation::kNone, &window);
  ASSERT_LT(window.x, 0);
  const int missing = -window.x, axis = window.x + window.width / 2;
  ASSERT_GT(axis, 0);
  cv::Mat mirrored, widened;
  cv::flip(image(cv::Rect(2 * axis, 0, missing, image.rows)), mirrored, 1);  // x = -missing .. -1
  cv::hconcat(mirrored, image, widened);
  pcl::PointCloud<pcl::RGB>::Ptr widened_rgb(new pcl::PointCloud<pcl::RGB>);
  for (int row = 0; row < widened.rows; ++row)
    for (int col = 0; col < widened.cols; ++col)
    {
      const cv::Vec3b& bgr = widened.at<cv::Vec3b>(row, col);
      pcl::RGB c;
      c.b = bgr[0];
      c.g = bgr[1];
      c.r = bgr[2];
      widened_rgb->push_back(c);
    }
  widened_rgb->width = widened.cols;
  widened_rgb->height = widened.rows;
  const Eigen::Vector3f shift(float(missing), 0, 0);
  Eigen::Vector3f bottom_w = bottom + shift, top_w = top + shift, centre_w = centre + shift;
  EXPECT_NEAR(score, pcl_classifier.evaluate(widened_rgb, bottom_w, top_w, centre_w, false), 1e-5);
}

// The crop of `image` that the classifiers resize for `box`, padded where it leaves the image:
// black (PCL's SVM) or the nearest row or column (OpenCV's detector), except for a box cut by a side
// border with its centre line in view, where the visible side mirrored about that line fills the
// missing columns (clamped to the visible part of the box).
cv::Mat paddedCrop(const cv::Mat& image, const ImageBox& box, bool black)
{
  cv::Mat crop(box.height, box.width, CV_8UC3, cv::Scalar::all(0));
  const int axis = box.x + box.width / 2;
  const bool mirrored = (box.x < 0 || box.x + box.width > image.cols) && axis >= 0 && axis < image.cols;
  const int first_visible = std::max(0, box.x), last_visible = std::min(image.cols, box.x + box.width) - 1;
  for (int y = 0; y < box.height; ++y)
    for (int x = 0; x < box.width; ++x)
    {
      int row = box.y + y, col = box.x + x;
      if ((col < 0 || col >= image.cols) && mirrored)
        col = std::clamp(2 * axis - 1 - col, first_visible, last_visible);
      if (!black)
      {
        row = std::clamp(row, 0, image.rows - 1);
        col = std::clamp(col, 0, image.cols - 1);
      }
      if (row >= 0 && row < image.rows && col >= 0 && col < image.cols)
        crop.at<cv::Vec3b>(y, x) = image.at<cv::Vec3b>(row, col);
    }
  return crop;
}

pcl::PointCloud<pcl::RGB>::Ptr pclImage(const cv::Mat& bgr)
{
  pcl::PointCloud<pcl::RGB>::Ptr cloud(new pcl::PointCloud<pcl::RGB>);
  cloud->points.resize(bgr.total());
  cloud->width = bgr.cols;
  cloud->height = bgr.rows;
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x)
    {
      const cv::Vec3b& px = bgr.at<cv::Vec3b>(y, x);
      pcl::RGB& c = (*cloud)(x, y);
      c.b = px[0];
      c.g = px[1];
      c.r = px[2];
    }
  return cloud;
}

// Area averaging written out tap by tap: each output pixel covers a rectangle of `crop`, each source
// row and column weighted by the share of it covered; rows summed first, then columns, each in order.
cv::Mat areaAverage(const cv::Mat& crop, int width, int height)
{
  const auto taps = [](int length, int out_length)
  {
    std::vector<std::vector<std::pair<int, float>>> of(out_length);
    const double scale = double(length) / out_length;
    for (int o = 0; o < out_length; ++o)
    {
      const double a = o * scale, b = (o + 1) * scale;
      for (int j = int(std::floor(a)); j < int(std::ceil(b)); ++j)
      {
        const double w = (std::min(b, j + 1.0) - std::max(a, double(j))) / scale;
        if (w > 1e-7)
          of[o].push_back({j, float(w)});
      }
    }
    return of;
  };
  const auto rows = taps(crop.rows, height), cols = taps(crop.cols, width);
  cv::Mat out(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y)
  {
    std::vector<float> acc(crop.cols * 3, 0.0f);
    for (const auto& [row, w] : rows[y])
      for (int k = 0; k < crop.cols * 3; ++k)
        acc[k] += w * float(crop.ptr<unsigned char>(row)[k]);
    for (int x = 0; x < width; ++x)
      for (int ch = 0; ch < 3; ++ch)
      {
        float sum = 0.0f;
        for (const auto& [col, w] : cols[x])
          sum += w * acc[col * 3 + ch];
        out.at<cv::Vec3b>(y, x)[ch] = cv::saturate_cast<unsigned char>(sum);
      }
  }
  return out;
}

// Random boxes on a noise image for the window tests: inside, leaving it on each side (by up to the
// whole box, a single column or row left in view), cut with the centre line in view (mirrored),
// smaller and larger than the window, in the image turned either way. Calls `check` with the
// rotation, the image turned upright and the box in it; then asserts that every case came up.
template <class Check>
void forRandomBoxes(const cv::Mat& image, int count, const Check& check)
{
  cv::Mat turned[2];
  cv::rotate(image, turned[0], cv::ROTATE_90_COUNTERCLOCKWISE);
  cv::rotate(image, turned[1], cv::ROTATE_90_CLOCKWISE);
  cv::RNG rng(14);
  int mirrored = 0, one_column = 0, cut[4] = {0, 0, 0, 0};
  for (int trial = 0; trial < count; ++trial)
  {
    const ImageRotation rotation = trial % 3 == 0   ? ImageRotation::kNone
                                   : trial % 3 == 1 ? ImageRotation::kCounterClockwise90
                                                    : ImageRotation::kClockwise90;
    const cv::Mat& upright = rotation == ImageRotation::kNone                 ? image
                             : rotation == ImageRotation::kCounterClockwise90 ? turned[0]
                                                                              : turned[1];
    ImageBox box;
    box.width = rng.uniform(2, 2 * upright.cols);
    box.height = rng.uniform(2, 2 * upright.rows);
    box.x = rng.uniform(-box.width + 1, upright.cols);
    box.y = rng.uniform(-box.height + 1, upright.rows);
    if (trial % 7 == 0)  // a single column in view, at the left or right border
      box.x = trial % 2 ? 1 - box.width : upright.cols - 1;
    const int axis = box.x + box.width / 2;
    mirrored += (box.x < 0 || box.x + box.width > upright.cols) && axis >= 0 && axis < upright.cols;
    one_column += box.x == 1 - box.width || box.x == upright.cols - 1;
    cut[0] += box.x < 0;
    cut[1] += box.x + box.width > upright.cols;
    cut[2] += box.y < 0;
    cut[3] += box.y + box.height > upright.rows;
    check(rotation, upright, box);
    if (::testing::Test::HasFatalFailure())
      return;
  }
  EXPECT_GT(mirrored, count / 30);
  EXPECT_GT(one_column, count / 30);
  for (int side = 0; side < 4; ++side)
    EXPECT_GT(cut[side], count / 10) << "side " << side;
}

cv::Mat noiseImage()
{
  cv::Mat image(120, 160, CV_8UC3);
  cv::randu(image, cv::Scalar::all(0), cv::Scalar::all(256));
  return image;
}

// The window the PCL SVM scores is PCL's own resize of the padded box, byte for byte, on the
// random boxes.
TEST(HogClassifier, PclWindowIsPclsResizeOfThePaddedBox)
{
  REQUIRE_FILE(kSvmFile);
  const HogClassifier classifier(kSvmFile);
  pcl::people::PersonClassifier<pcl::RGB> pcl_classifier;
  const cv::Mat image = noiseImage();
  forRandomBoxes(image, 3000,
                 [&](ImageRotation rotation, const cv::Mat& upright, const ImageBox& box)
                 {
                   pcl::PointCloud<pcl::RGB>::Ptr padded = pclImage(paddedCrop(upright, box, true));
                   pcl::PointCloud<pcl::RGB>::Ptr resized(new pcl::PointCloud<pcl::RGB>);
                   pcl_classifier.resize(padded, resized, classifier.windowWidth(), classifier.windowHeight());
                   const cv::Mat ours =
                       classifier.prepareWindow(image, unrotateBox(box, rotation, image.cols, image.rows), rotation);
                   ASSERT_EQ(ours.size(), cv::Size(classifier.windowWidth(), classifier.windowHeight()));
                   int differing = 0;
                   for (int y = 0; y < ours.rows; ++y)
                     for (int x = 0; x < ours.cols; ++x)
                     {
                       const pcl::RGB& c = (*resized)(x, y);
                       const cv::Vec3b& px = ours.at<cv::Vec3b>(y, x);
                       differing += px[0] != c.b || px[1] != c.g || px[2] != c.r;
                     }
                   ASSERT_EQ(differing, 0) << "box " << box.x << ", " << box.y << ", " << box.width << " x "
                                           << box.height << ", rotation " << int(rotation);
                 });
}

// The window OpenCV's detector scores is the padded box averaged tap by tap, byte for byte, on the
// random boxes (cv::resize's INTER_AREA sums in another order, and may differ by one).
TEST(HogClassifier, OpenCvWindowIsTheTapByTapAreaAverageOfThePaddedBox)
{
  const HogClassifier classifier;
  const cv::Mat image = noiseImage();
  forRandomBoxes(image, 1500,
                 [&](ImageRotation rotation, const cv::Mat& upright, const ImageBox& box)
                 {
                   const cv::Mat expected = areaAverage(paddedCrop(upright, box, false), classifier.windowWidth(),
                                                        classifier.windowHeight());
                   const cv::Mat ours =
                       classifier.prepareWindow(image, unrotateBox(box, rotation, image.cols, image.rows), rotation);
                   ASSERT_EQ(cv::norm(ours, expected, cv::NORM_INF), 0.0)
                       << "box " << box.x << ", " << box.y << ", " << box.width << " x " << box.height << ", rotation "
                       << int(rotation);
                 });
}

// Real people (five_people.pcd) cut by the image border (20 and 35 % of the window, left and right):
// with the missing side mirrored about the person's centre line HOG's score stays nearer their
// uncut score than with the border column repeated, and no fewer of them stay above the threshold.
TEST(HogClassifier, RealPeopleCutByTheBorderKeepTheirScore)
{
  REQUIRE_FILE(kCloudFile);
  const cv::Mat image = imageFromOrganizedCloud(*loadPcdFile(kCloudFile));
  const HogClassifier classifier;
  const float people[][3] = {{96, 272, 400}, {190, 283, 340}, {413, 280, 320}, {342, 271, 300}, {528, 300, 450}};
  double deviation_mirrored = 0.0, deviation_padded = 0.0;
  int above_mirrored = 0, above_padded = 0;
  for (const auto& p : people)
  {
    const float width = p[2] / 2;  // the 64x128 window
    const Eigen::Vector2f top(p[0], p[1] - p[2] / 2), bottom(p[0], p[1] + p[2] / 2), centre(p[0], p[1]);
    const double uncut = classifier.score(image, top, bottom, centre, ImageRotation::kNone);
    for (const float cut_fraction : {0.2f, 0.35f})
      for (const bool left : {true, false})
      {
        // Crop the image so that `cut_fraction` of the window lies beyond its left (right) border.
        const int first = left ? int(p[0] - width / 2 + cut_fraction * width) : 0;
        const int last = left ? image.cols : int(p[0] + width / 2 - cut_fraction * width);
        const cv::Mat cropped = image(cv::Range::all(), cv::Range(std::max(first, 0), std::min(last, image.cols)));
        const Eigen::Vector2f offset(float(std::max(first, 0)), 0.0f);
        ImageBox window;
        const double mirrored =
            classifier.score(cropped, top - offset, bottom - offset, centre - offset, ImageRotation::kNone, &window);
        // The same window with the border column repeated instead (what a plain pad gives).
        const cv::Rect inside =
            cv::Rect(window.x, window.y, window.width, window.height) & cv::Rect(0, 0, cropped.cols, cropped.rows);
        cv::Mat padded, resized;
        cv::copyMakeBorder(cropped(inside), padded, inside.y - window.y, window.y + window.height - inside.br().y,
                           inside.x - window.x, window.x + window.width - inside.br().x,
                           cv::BORDER_REPLICATE | cv::BORDER_ISOLATED);
        cv::resize(padded, resized, cv::Size(64, 128), 0, 0, cv::INTER_AREA);
        const double padded_score = classifier.scoreWindow(resized);
        deviation_mirrored += std::abs(mirrored - uncut);
        deviation_padded += std::abs(padded_score - uncut);
        above_mirrored += mirrored > kDefaultOpenCvHogThreshold;
        above_padded += padded_score > kDefaultOpenCvHogThreshold;
        std::printf("person at u=%.0f cut %.0f %% on the %s: uncut %.2f, mirrored %.2f, padded %.2f\n", p[0],
                    100 * cut_fraction, left ? "left" : "right", uncut, mirrored, padded_score);
      }
  }
  EXPECT_LT(deviation_mirrored, deviation_padded);
  EXPECT_GE(above_mirrored, above_padded) << "cut people above the threshold (of 20 cuts)";
}

// Real people (five_people.pcd) with the lower 45 % of their window covered by a plain box, as a
// cabinet nearer than them would: scored on the blocks the box leaves visible (the hidden ones at
// their share of an all-hidden window's score, evidence -1), each scores higher than the covered
// window does plainly, with either classifier. Nothing hidden leaves the plain score exactly, so an
// unhidden window (a cabinet standing alone) gains nothing.
TEST(HogClassifier, BlocksHiddenByANearerBoxAreScoredAsHidden)
{
  REQUIRE_FILE(kCloudFile);
  REQUIRE_FILE(kSvmFile);
  const cv::Mat image = imageFromOrganizedCloud(*loadPcdFile(kCloudFile));
  const float people[][3] = {{96, 272, 400}, {190, 283, 340}, {413, 280, 320}, {342, 271, 300}, {528, 300, 450}};
  for (const bool pcl : {false, true})
  {
    const HogClassifier classifier(pcl ? kSvmFile : std::string());
    const double hidden_score =
        pcl ? kDefaultPclSvmThreshold - kPclSvmEvidenceScale : kDefaultOpenCvHogThreshold - kOpenCvHogEvidenceScale;
    const cv::Mat nothing_hidden = cv::Mat::zeros(classifier.windowHeight(), classifier.windowWidth(), CV_8U);
    cv::Mat lower_hidden = nothing_hidden.clone();
    const int box_top = int(0.55 * classifier.windowHeight());
    lower_hidden.rowRange(box_top, lower_hidden.rows).setTo(255);
    for (const auto& p : people)
    {
      const ImageBox window = personWindow(p[2], p[0], p[1], classifier.windowWidth(), classifier.windowHeight());
      const cv::Mat prepared = classifier.prepareWindow(image, window, ImageRotation::kNone);
      EXPECT_EQ(classifier.scoreVisibleBlocks(prepared, nothing_hidden, hidden_score),
                classifier.scoreWindow(prepared));
      cv::Mat covered = prepared.clone();
      covered.rowRange(box_top, covered.rows).setTo(cv::Scalar(205, 210, 215));
      const double plain = classifier.scoreWindow(covered);
      const double visible = classifier.scoreVisibleBlocks(covered, lower_hidden, hidden_score);
      std::printf("%s, person at u=%.0f: uncovered %.2f, covered %.2f, covered on its visible blocks %.2f\n",
                  pcl ? "PCL SVM" : "OpenCV", p[0], classifier.scoreWindow(prepared), plain, visible);
      EXPECT_GT(visible, plain) << (pcl ? "PCL SVM" : "OpenCV") << ", person at u=" << p[0];
    }
    // A cabinet (a plain box on a wall) with nothing nearer: the same score.
    cv::Mat cabinet(classifier.windowHeight(), classifier.windowWidth(), CV_8UC3, cv::Scalar(150, 160, 170));
    cv::rectangle(cabinet, cv::Rect(20, 20, 24, 92), cv::Scalar(235, 235, 235), cv::FILLED);
    EXPECT_EQ(classifier.scoreVisibleBlocks(cabinet, nothing_hidden, hidden_score), classifier.scoreWindow(cabinet));
    EXPECT_EQ(classifier.scoreVisibleBlocks(cabinet, cv::Mat(), hidden_score), classifier.scoreWindow(cabinet));
  }
}

// Every block hidden: the window scores `hidden_score`, whatever it shows.
TEST(HogClassifier, AllBlocksHiddenGiveTheHiddenScore)
{
  const HogClassifier classifier;
  cv::Mat window(classifier.windowHeight(), classifier.windowWidth(), CV_8UC3);
  cv::randu(window, 0, 255);
  const cv::Mat all_hidden(classifier.windowHeight(), classifier.windowWidth(), CV_8U, cv::Scalar(255));
  EXPECT_NEAR(classifier.scoreVisibleBlocks(window, all_hidden, -3.0), -3.0, 1e-9);
}
}  // namespace

int main(int argc, char** argv)
{
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
