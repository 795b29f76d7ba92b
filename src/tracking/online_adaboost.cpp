#include "rgbd_people_tracking/tracking/online_adaboost.h"

#include <algorithm>
#include <cmath>

namespace rgbd_people_tracking
{
namespace
{
constexpr double kLogTwoPi = 1.8378770664093453;
// Density of a class with no samples: uniform over [-1, 1].
constexpr double kLogUniformDensity = -0.6931471805599453;
// Errors are clamped away from 0 and 1 so that one perfect selector cannot dominate (alpha <= 2.3).
constexpr double kMinError = 0.01;
// A pool member is only replaced after this many samples, and only when worse than chance.
constexpr int kMinAgeToReplace = 5;
// Importance stays bounded on long runs of hard samples.
constexpr double kMaxImportance = 1e3;

int cubeRoot(int n)
{
  int b = static_cast<int>(std::lround(std::cbrt(static_cast<double>(n))));
  return (b >= 2 && b * b * b == n) ? b : 0;
}
}  // namespace

HistogramFeatureBank::HistogramFeatureBank(int histogram_size, int feature_count, std::uint32_t seed)
  : histogram_size_(std::max(histogram_size, 0))
{
  if (histogram_size_ < 2 || feature_count <= 0)
    return;
  const int b = cubeRoot(histogram_size_);
  if (b > 0)
    dims_[0] = dims_[1] = dims_[2] = b;
  else
  {
    dims_[0] = histogram_size_;
    dims_[1] = dims_[2] = 1;
  }
  std::mt19937 random(seed);
  auto random_box = [&]() {
    Box box;
    bool whole = true;
    for (int axis = 0; axis < 3; ++axis)
    {
      const int n = dims_[axis];
      const int length = std::uniform_int_distribution<int>(1, n)(random);
      const int start = std::uniform_int_distribution<int>(0, n - length)(random);
      box.lo[axis] = start;
      box.hi[axis] = start + length;
      whole = whole && length == n;
    }
    if (whole)  // the whole cube always holds mass 1: shrink one axis
    {
      const int axis = std::uniform_int_distribution<int>(0, dims_[0] > 1 && dims_[1] > 1 ? 2 : 0)(random);
      box.hi[axis] = box.lo[axis] + dims_[axis] / 2;
    }
    return box;
  };
  features_.resize(feature_count);
  for (int i = 0; i < feature_count; ++i)
  {
    features_[i].positive = random_box();
    features_[i].has_negative = (i % 2) == 1;  // half single boxes, half differences
    if (features_[i].has_negative)
      features_[i].negative = random_box();
  }
}

double HistogramFeatureBank::boxSum(const std::vector<double>& integral, const Box& box) const
{
  // integral has (d0 + 1)(d1 + 1)(d2 + 1) entries; I(i, j, k) = sum of bins below (i, j, k).
  const int s1 = dims_[2] + 1, s0 = (dims_[1] + 1) * s1;
  auto at = [&](int i, int j, int k) { return integral[i * s0 + j * s1 + k]; };
  const int* lo = box.lo;
  const int* hi = box.hi;
  return at(hi[0], hi[1], hi[2]) - at(lo[0], hi[1], hi[2]) - at(hi[0], lo[1], hi[2]) - at(hi[0], hi[1], lo[2]) +
         at(lo[0], lo[1], hi[2]) + at(lo[0], hi[1], lo[2]) + at(hi[0], lo[1], lo[2]) - at(lo[0], lo[1], lo[2]);
}

bool HistogramFeatureBank::compute(const std::vector<float>& histogram, std::vector<float>& features) const
{
  if (features_.empty() || static_cast<int>(histogram.size()) != histogram_size_)
    return false;
  double total = 0.0;
  for (float v : histogram)
    total += v;
  if (!(total > 0.0) || !std::isfinite(total))
    return false;
  const double scale = 1.0 / total;
  const int d0 = dims_[0], d1 = dims_[1], d2 = dims_[2];
  const int s1 = d2 + 1, s0 = (d1 + 1) * s1;
  std::vector<double> integral(static_cast<size_t>(d0 + 1) * s0, 0.0);
  for (int i = 0; i < d0; ++i)
    for (int j = 0; j < d1; ++j)
      for (int k = 0; k < d2; ++k)
      {
        const double bin = histogram[(i * d1 + j) * d2 + k] * scale;
        integral[(i + 1) * s0 + (j + 1) * s1 + (k + 1)] = bin + integral[i * s0 + (j + 1) * s1 + (k + 1)] +
                                                          integral[(i + 1) * s0 + j * s1 + (k + 1)] +
                                                          integral[(i + 1) * s0 + (j + 1) * s1 + k] -
                                                          integral[i * s0 + j * s1 + (k + 1)] -
                                                          integral[i * s0 + (j + 1) * s1 + k] -
                                                          integral[(i + 1) * s0 + j * s1 + k] + integral[i * s0 + j * s1 + k];
      }
  features.resize(features_.size());
  for (size_t f = 0; f < features_.size(); ++f)
  {
    double value = boxSum(integral, features_[f].positive);
    if (features_[f].has_negative)
      value -= boxSum(integral, features_[f].negative);
    features[f] = static_cast<float>(value);
  }
  return true;
}

OnlineAdaBoost::OnlineAdaBoost(int feature_count, const OnlineAdaBoostParams& params, std::uint32_t seed)
  : params_(params), feature_count_(std::max(feature_count, 0)), random_(seed)
{
  const int pool_size = std::min(std::max(params_.weak_classifiers, 1), std::max(feature_count_, 1));
  const int selectors = std::min(std::max(params_.selectors, 1), pool_size);
  min_variance_ = std::max(params_.min_feature_sigma * params_.min_feature_sigma, 1e-12);
  pool_.resize(feature_count_ > 0 ? pool_size : 0);
  // The first pool members are distinct bank features in random order.
  std::vector<int> order(feature_count_);
  for (int i = 0; i < feature_count_; ++i)
    order[i] = i;
  std::shuffle(order.begin(), order.end(), random_);
  for (size_t m = 0; m < pool_.size(); ++m)
    pool_[m].feature = order[m];
  correct_.assign(selectors * pool_.size(), 1.0);
  wrong_.assign(selectors * pool_.size(), 1.0);
  selected_.assign(selectors, -1);
  alpha_.assign(selectors, 0.0);
  predictions_.resize(pool_.size());
  taken_.resize(pool_.size());
}

double OnlineAdaBoost::logDensity(const RunningGaussian& gaussian, double value) const
{
  if (gaussian.count == 0)
    return kLogUniformDensity;
  const double d = value - gaussian.mean;
  return -0.5 * (d * d / gaussian.variance + gaussian.log_variance + kLogTwoPi);
}

int OnlineAdaBoost::classify(const WeakClassifier& weak, double value) const
{
  return logDensity(weak.positive, value) >= logDensity(weak.negative, value) ? 1 : -1;
}

void OnlineAdaBoost::learn(RunningGaussian& gaussian, double value) const
{
  ++gaussian.count;
  const double rate = std::max(1.0 / gaussian.count, params_.min_learning_rate);
  if (gaussian.count == 1)
  {
    gaussian.mean = value;
    gaussian.variance = min_variance_;
  }
  else
  {
    const double d = value - gaussian.mean;
    const double previous = gaussian.variance;
    gaussian.mean += rate * d;
    gaussian.variance = std::max((1.0 - rate) * (previous + rate * d * d), min_variance_);
    // Most updates change the variance by a few percent: a second-order series of the log is then
    // accurate to 1e-4 and far cheaper than std::log, which would dominate the update.
    const double relative = (gaussian.variance - previous) / previous;
    if (std::abs(relative) < 0.05)
    {
      gaussian.log_variance += relative - 0.5 * relative * relative;
      return;
    }
  }
  gaussian.log_variance = std::log(gaussian.variance);
}

void OnlineAdaBoost::resetWeakClassifier(int index, int feature)
{
  pool_[index] = WeakClassifier();
  pool_[index].feature = feature;
  const size_t pool_size = pool_.size();
  for (size_t n = 0; n < selected_.size(); ++n)
    correct_[n * pool_size + index] = wrong_[n * pool_size + index] = 1.0;
}

int OnlineAdaBoost::randomUnusedFeature()
{
  std::uniform_int_distribution<int> pick(0, feature_count_ - 1);
  if (static_cast<int>(pool_.size()) >= feature_count_)
    return pick(random_);
  for (;;)
  {
    const int feature = pick(random_);
    bool used = false;
    for (const WeakClassifier& weak : pool_)
      used = used || weak.feature == feature;
    if (!used)
      return feature;
  }
}

void OnlineAdaBoost::update(const float* features, bool positive, double importance)
{
  if (pool_.empty() || !features)
    return;
  const int label = positive ? 1 : -1;
  const size_t pool_size = pool_.size();
  for (size_t m = 0; m < pool_size; ++m)
  {
    WeakClassifier& weak = pool_[m];
    const double value = features[weak.feature];
    predictions_[m] = classify(weak, value);
    learn(positive ? weak.positive : weak.negative, value);
    ++weak.age;
  }

  double lambda = std::min(std::max(importance, 1e-6), kMaxImportance);
  std::fill(taken_.begin(), taken_.end(), 0);
  alpha_sum_ = 0.0;
  for (size_t n = 0; n < selected_.size(); ++n)
  {
    double* correct = &correct_[n * pool_size];
    double* wrong = &wrong_[n * pool_size];
    for (size_t m = 0; m < pool_size; ++m)
    {
      const bool right = predictions_[m] == label;
      correct[m] += right ? lambda : 0.0;
      wrong[m] += right ? 0.0 : lambda;
    }
    // Lowest error wrong / (correct + wrong) among the untaken, compared without dividing.
    int best = -1;
    double best_wrong = 1.0, best_total = 0.0;
    for (size_t m = 0; m < pool_size; ++m)
    {
      const double total = correct[m] + wrong[m];
      if (!taken_[m] && (best < 0 || wrong[m] * best_total < best_wrong * total))
      {
        best = static_cast<int>(m);
        best_wrong = wrong[m];
        best_total = total;
      }
    }
    taken_[best] = 1;
    selected_[n] = best;
    const double error = std::min(std::max(best_wrong / best_total, kMinError), 1.0 - kMinError);
    alpha_[n] = error < 0.5 ? 0.5 * std::log((1.0 - error) / error) : 0.0;
    alpha_sum_ += alpha_[n];
    lambda *= (predictions_[best] == label) ? 1.0 / (2.0 * (1.0 - error)) : 1.0 / (2.0 * error);
    lambda = std::min(lambda, kMaxImportance);
  }

  // Replace the worst unselected pool member when it is worse than chance, by its error in the first
  // selector (which sees the samples with their plain importance, not boosted).
  int worst = -1;
  double worst_wrong = 1.0, worst_total = 2.0;  // error 0.5
  for (size_t m = 0; m < pool_size; ++m)
  {
    if (taken_[m] || pool_[m].age < kMinAgeToReplace)
      continue;
    const double total = correct_[m] + wrong_[m];
    if (wrong_[m] * worst_total > worst_wrong * total)
    {
      worst = static_cast<int>(m);
      worst_wrong = wrong_[m];
      worst_total = total;
    }
  }
  if (worst >= 0)
    resetWeakClassifier(worst, randomUnusedFeature());
  ++samples_;
}

double OnlineAdaBoost::margin(const float* features) const
{
  if (!features || samples_ == 0)
    return 0.0;
  double sum = 0.0;
  for (size_t n = 0; n < selected_.size(); ++n)
  {
    if (selected_[n] < 0 || alpha_[n] == 0.0)
      continue;
    const WeakClassifier& weak = pool_[selected_[n]];
    sum += alpha_[n] * classify(weak, features[weak.feature]);
  }
  return sum;
}

double OnlineAdaBoost::confidence(const float* features) const
{
  return alpha_sum_ > 0.0 ? margin(features) / alpha_sum_ : 0.0;
}

double OnlineAdaBoost::logProbability(const float* features) const
{
  const double x = 2.0 * margin(features);
  return x > 0.0 ? -std::log1p(std::exp(-x)) : x - std::log1p(std::exp(x));
}

int OnlineAdaBoost::featureOfSelector(int selector) const
{
  if (selector < 0 || selector >= static_cast<int>(selected_.size()) || selected_[selector] < 0)
    return -1;
  return pool_[selected_[selector]].feature;
}
}  // namespace rgbd_people_tracking
