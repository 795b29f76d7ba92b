#include "rgbd_people_tracking/tracking/online_adaboost.h"

#include <algorithm>
#include <cmath>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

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
constexpr double kMinAgeToReplace = 5.0;
// A variance changing by less than this fraction updates its log by a series instead of std::log.
constexpr double kMaxSeriesChange = 0.05;
// Importance stays bounded on long runs of hard samples.
constexpr double kMaxImportance = 1e3;

// Two doubles at a time (SSE2, NEON), with GCC / Clang vector extensions: the same IEEE operations
// per lane as scalar code, so the results are bit for bit those of a plain loop.
typedef double Double2 __attribute__((vector_size(16)));
typedef long long Mask2 __attribute__((vector_size(16)));
constexpr long long kEligible = -1;  // all bits set, as a vector comparison's "true"

// Unaligned views of two doubles / two masks in memory (accesses as typed as the arrays themselves,
// so the compiler knows they do not alias other members).
typedef double UnalignedDouble2 __attribute__((vector_size(16), aligned(8)));
typedef long long UnalignedMask2 __attribute__((vector_size(16), aligned(8)));

Double2 load2(const double* p)
{
  return *reinterpret_cast<const UnalignedDouble2*>(p);
}
void store2(double* p, Double2 v)
{
  *reinterpret_cast<UnalignedDouble2*>(p) = v;
}
Mask2 loadMask2(const long long* p)
{
  return *reinterpret_cast<const UnalignedMask2*>(p);
}
void storeMask2(long long* p, Mask2 v)
{
  *reinterpret_cast<UnalignedMask2*>(p) = v;
}

// Per lane: mask ? a : b.
Double2 select(Mask2 mask, Double2 a, Double2 b)
{
  return reinterpret_cast<Double2>((reinterpret_cast<Mask2>(a) & mask) | (reinterpret_cast<Mask2>(b) & ~mask));
}

// Log of a Gaussian density (for double or Double2).
template <class T>
T gaussianLogDensity(T value, T mean, T variance, T log_variance)
{
  const T d = value - mean;
  return -0.5 * (d * d / variance + log_variance + kLogTwoPi);
}

bool anyLane(Mask2 mask)
{
#ifdef __SSE2__
  return _mm_movemask_pd(reinterpret_cast<__m128d>(mask)) != 0;
#else
  return (mask[0] | mask[1]) != 0;
#endif
}

// One selector's pass over the pool (`size` members, a multiple of 4): counts the sample, weighing
// `lambda`, as a right (hit 1) or wrong (miss 1) answer of each member, then returns the member a scan
// in index order ends on when it takes each eligible member whose error wrong / (correct + wrong) is
// strictly lower (kLowest) or higher than the taken one's, errors compared as cross products.
// best_wrong / best_total start as the error to beat and end as the chosen member's; -1 when none
// beats it. Blocks of four members of which none beats the current choice (most of them) cost one
// vector comparison; lambda * 1 and lambda * 0 are exact, so a count grows by lambda or stays as it is.
template <bool kLowest>
int countAndScan(double* correct, double* wrong, const double* hit, const double* miss, double lambda,
                 const long long* eligible, size_t size, double& best_wrong, double& best_total)
{
  const Double2 lambda2 = {lambda, lambda};
  int best = -1;
  Double2 pair_best_wrong = {best_wrong, best_wrong}, pair_best_total = {best_total, best_total};
  auto count_pair = [&](size_t m)
  {
    const Double2 c = load2(correct + m) + lambda2 * load2(hit + m);
    const Double2 w = load2(wrong + m) + lambda2 * load2(miss + m);
    store2(correct + m, c);
    store2(wrong + m, w);
    const Double2 t = c + w;
    return (kLowest ? w * pair_best_total < pair_best_wrong * t : w * pair_best_total > pair_best_wrong * t) &
           loadMask2(eligible + m);
  };
  for (size_t m = 0; m < size; m += 4)
  {
    if (!anyLane(count_pair(m) | count_pair(m + 2)))
      continue;
    for (size_t k = m; k < m + 4; ++k)  // selects, not branches: which member wins is unpredictable
    {
      const double w = wrong[k], t = correct[k] + wrong[k];
      const bool beats =
          (eligible[k] != 0) & (kLowest ? w * best_total < best_wrong * t : w * best_total > best_wrong * t);
      best = beats ? static_cast<int>(k) : best;
      best_wrong = beats ? w : best_wrong;
      best_total = beats ? t : best_total;
    }
    pair_best_wrong = Double2{best_wrong, best_wrong};
    pair_best_total = Double2{best_total, best_total};
  }
  return best;
}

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
  auto random_box = [&]()
  {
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
    features_[i].positive = corners(random_box());
    features_[i].has_negative = (i % 2) == 1;  // half single boxes, half differences
    if (features_[i].has_negative)
      features_[i].negative = corners(random_box());
  }
}

HistogramFeatureBank::Corners HistogramFeatureBank::corners(const Box& box) const
{
  // integral has (d0 + 1)(d1 + 1)(d2 + 1) entries; I(i, j, k) = sum of bins below (i, j, k).
  const int s1 = dims_[2] + 1, s0 = (dims_[1] + 1) * s1;
  auto at = [&](int i, int j, int k) { return i * s0 + j * s1 + k; };
  const int* lo = box.lo;
  const int* hi = box.hi;
  return {{at(hi[0], hi[1], hi[2]), at(lo[0], hi[1], hi[2]), at(hi[0], lo[1], hi[2]), at(hi[0], hi[1], lo[2]),
           at(lo[0], lo[1], hi[2]), at(lo[0], hi[1], lo[2]), at(hi[0], lo[1], lo[2]), at(lo[0], lo[1], lo[2])}};
}

double HistogramFeatureBank::boxSum(const std::vector<double>& integral, const Corners& c) const
{
  const int* o = c.offset;
  return integral[o[0]] - integral[o[1]] - integral[o[2]] - integral[o[3]] + integral[o[4]] + integral[o[5]] +
         integral[o[6]] - integral[o[7]];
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
        integral[(i + 1) * s0 + (j + 1) * s1 + (k + 1)] =
            bin + integral[i * s0 + (j + 1) * s1 + (k + 1)] + integral[(i + 1) * s0 + j * s1 + (k + 1)] +
            integral[(i + 1) * s0 + (j + 1) * s1 + k] - integral[i * s0 + j * s1 + (k + 1)] -
            integral[i * s0 + (j + 1) * s1 + k] - integral[(i + 1) * s0 + j * s1 + k] + integral[i * s0 + j * s1 + k];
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
  pool_size_ = feature_count_ > 0 ? pool_size : 0;
  // Columns padded to blocks of four; a padding member is never eligible and never counts a sample.
  padded_pool_size_ = (pool_size_ + 3) / 4 * 4;
  feature_.assign(padded_pool_size_, 0);
  age_.assign(padded_pool_size_, 0.0);
  for (GaussianColumns* columns : {&positive_, &negative_})
    for (std::vector<double>* column : {&columns->mean, &columns->variance, &columns->log_variance, &columns->count})
      column->assign(padded_pool_size_, 0.0);
  // The first pool members are distinct bank features in random order.
  std::vector<int> order(feature_count_);
  for (int i = 0; i < feature_count_; ++i)
    order[i] = i;
  std::shuffle(order.begin(), order.end(), random_);
  std::copy(order.begin(), order.begin() + pool_size_, feature_.begin());
  correct_.assign(selectors * padded_pool_size_, 1.0);
  wrong_.assign(selectors * padded_pool_size_, 1.0);
  selected_.assign(selectors, -1);
  alpha_.assign(selectors, 0.0);
  in_pool_.assign(padded_pool_size_, 0);
  std::fill(in_pool_.begin(), in_pool_.begin() + pool_size_, kEligible);
  value_.assign(padded_pool_size_, 0.0);
  hit_.assign(padded_pool_size_, 0.0);
  miss_.assign(padded_pool_size_, 0.0);
  eligible_.assign(padded_pool_size_, 0);
}

int OnlineAdaBoost::classify(size_t member, double value) const
{
  auto log_density = [&](const GaussianColumns& g)
  {
    return g.count[member] == 0.0
               ? kLogUniformDensity
               : gaussianLogDensity(value, g.mean[member], g.variance[member], g.log_variance[member]);
  };
  return log_density(positive_) >= log_density(negative_) ? 1 : -1;
}

void OnlineAdaBoost::resetWeakClassifier(int index, int feature)
{
  feature_[index] = feature;
  age_[index] = 0.0;
  for (GaussianColumns* columns : {&positive_, &negative_})
    columns->mean[index] = columns->variance[index] = columns->log_variance[index] = columns->count[index] = 0.0;
  for (size_t n = 0; n < selected_.size(); ++n)
    correct_[n * padded_pool_size_ + index] = wrong_[n * padded_pool_size_ + index] = 1.0;
}

int OnlineAdaBoost::randomUnusedFeature()
{
  std::uniform_int_distribution<int> pick(0, feature_count_ - 1);
  if (static_cast<int>(pool_size_) >= feature_count_)
    return pick(random_);
  for (;;)
  {
    const int feature = pick(random_);
    if (std::find(feature_.begin(), feature_.begin() + pool_size_, feature) == feature_.begin() + pool_size_)
      return feature;
  }
}

void OnlineAdaBoost::update(const float* features, bool positive, double importance)
{
  if (pool_size_ == 0 || !features)
    return;
  // Every member scores the sample (before learning from it), then its Gaussian of the sample's class
  // learns it: two members at a time, the lanes computing what the scalar formulas would.
  for (size_t m = 0; m < pool_size_; ++m)
    value_[m] = features[feature_[m]];
  const Double2 one = {1.0, 1.0}, zero = {0.0, 0.0};
  const Double2 uniform = {kLogUniformDensity, kLogUniformDensity};
  const Double2 min_rate = {params_.min_learning_rate, params_.min_learning_rate};
  const Double2 min_variance = {min_variance_, min_variance_};
  const Double2 max_series_change = {kMaxSeriesChange, kMaxSeriesChange};
  // Raw column pointers: the loop's stores then cannot be taken to change the vectors themselves.
  struct Columns
  {
    double *mean, *variance, *log_variance, *count;
  };
  auto columns = [](GaussianColumns& g) {
    return Columns{g.mean.data(), g.variance.data(), g.log_variance.data(), g.count.data()};
  };
  const Columns positives = columns(positive_), negatives = columns(negative_);
  const Columns learner = positive ? positives : negatives;
  const double* values = value_.data();
  const long long* in_pool = in_pool_.data();
  double* hit = hit_.data();
  double* miss = miss_.data();
  double* age = age_.data();
  auto log_density = [&](const Columns& g, size_t m, Double2 value)
  {
    return select(load2(g.count + m) == zero, uniform,
                  gaussianLogDensity(value, load2(g.mean + m), load2(g.variance + m), load2(g.log_variance + m)));
  };
  for (size_t m = 0; m < padded_pool_size_; m += 2)
  {
    const Double2 value = load2(values + m);
    const Mask2 says_positive = log_density(positives, m, value) >= log_density(negatives, m, value);
    const Mask2 real = loadMask2(in_pool + m);
    const Mask2 right = (positive ? says_positive : ~says_positive) & real;
    store2(hit + m, select(right, one, zero));
    store2(miss + m, select(real & ~right, one, zero));
    store2(age + m, load2(age + m) + one);

    // Running mean and variance with rate max(1 / count, min_learning_rate). The first sample needs
    // no case of its own: mean and variance are still 0, so rate 1 sets the mean to the sample and the
    // variance to the floor exactly, and the relative change is infinite (std::log below).
    const Double2 count = load2(learner.count + m) + one;
    const Double2 inverse_count = one / count;
    const Double2 rate = select(inverse_count < min_rate, min_rate, inverse_count);
    const Double2 mean = load2(learner.mean + m), previous = load2(learner.variance + m);
    const Double2 d = value - mean;
    Double2 variance = (one - rate) * (previous + rate * d * d);
    variance = select(variance < min_variance, min_variance, variance);
    // Most updates change the variance by a few percent: a second-order series of the log is then
    // accurate to 1e-4 and far cheaper than std::log, which would dominate the update.
    const Double2 relative = (variance - previous) / previous;
    const Mask2 series = (relative < max_series_change) & (relative > -max_series_change);
    store2(learner.count + m, count);
    store2(learner.mean + m, mean + rate * d);
    store2(learner.variance + m, variance);
    store2(learner.log_variance + m, load2(learner.log_variance + m) + (relative - 0.5 * relative * relative));
    const Mask2 needs_log = ~series & real;
    if (anyLane(needs_log))
      for (size_t k = m; k < m + 2; ++k)
        if (needs_log[k - m])
          learner.log_variance[k] = std::log(learner.variance[k]);
  }

  double lambda = std::min(std::max(importance, 1e-6), kMaxImportance);
  std::copy(in_pool_.begin(), in_pool_.end(), eligible_.begin());
  alpha_sum_ = 0.0;
  for (size_t n = 0; n < selected_.size(); ++n)
  {
    double* correct = &correct_[n * padded_pool_size_];
    double* wrong = &wrong_[n * padded_pool_size_];
    // Lowest error among the untaken; any total (>= 2) beats the start.
    double best_wrong = 1.0, best_total = 0.0;
    int best = countAndScan<true>(correct, wrong, hit_.data(), miss_.data(), lambda, eligible_.data(),
                                  padded_pool_size_, best_wrong, best_total);
    if (best < 0)  // only with a NaN importance: the first untaken, as a plain scan would choose
    {
      best = static_cast<int>(std::find(eligible_.begin(), eligible_.end(), kEligible) - eligible_.begin());
      best_wrong = wrong[best];
      best_total = correct[best] + wrong[best];
    }
    eligible_[best] = 0;
    selected_[n] = best;
    const double error = std::min(std::max(best_wrong / best_total, kMinError), 1.0 - kMinError);
    alpha_[n] = error < 0.5 ? 0.5 * std::log((1.0 - error) / error) : 0.0;
    alpha_sum_ += alpha_[n];
    lambda *= hit_[best] != 0.0 ? 1.0 / (2.0 * (1.0 - error)) : 1.0 / (2.0 * error);
    lambda = std::min(lambda, kMaxImportance);
  }

  // Replace the worst unselected pool member when it is worse than chance, by its error in the first
  // selector (which sees the samples with their plain importance, not boosted).
  const Double2 min_age = {kMinAgeToReplace, kMinAgeToReplace};
  for (size_t m = 0; m < padded_pool_size_; m += 2)
    storeMask2(&eligible_[m], loadMask2(&eligible_[m]) & (load2(&age_[m]) >= min_age));
  double worst_wrong = 1.0, worst_total = 2.0;  // error 0.5
  const int worst = countAndScan<false>(correct_.data(), wrong_.data(), hit_.data(), miss_.data(), 0.0,
                                        eligible_.data(), padded_pool_size_, worst_wrong, worst_total);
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
    const size_t member = selected_[n];
    sum += alpha_[n] * classify(member, features[feature_[member]]);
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
  return feature_[selected_[selector]];
}
}  // namespace rgbd_people_tracking
