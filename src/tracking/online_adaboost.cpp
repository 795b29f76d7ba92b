#include "rgbd_people_tracking/tracking/online_adaboost.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

// On x86-64 the update is compiled twice, with AVX2 (four doubles per instruction) and for the
// baseline (SSE2: two), and run in the widest form the CPU supports. No FMA in either, so both
// compute the same bits.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define RGBD_PT_AVX2_PATH 1
#endif

// Every helper that takes or returns vectors is always inlined (also at -O0): compiled once for the
// baseline, a helper would pass 32-byte vectors in memory where the AVX2 code expects registers.
// So GCC's warning about that ABI difference concerns none of them. (Vector parameters are passed
// by reference: GCC's note on their ABI is not silenced by the pragma.)
#define RGBD_PT_VECTOR_HELPER __attribute__((always_inline)) inline
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"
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

// Two or four doubles at a time, with GCC / Clang vector extensions: the same IEEE operations per
// lane as scalar code, so the results are bit for bit those of a plain loop, whichever the width.
// Double2 is one SSE2 (or NEON) register; Double4 one AVX2 register, used only in AVX2 code (without
// AVX2 the compiler would emulate it through memory).
typedef double Double2 __attribute__((vector_size(16)));
typedef double Double4 __attribute__((vector_size(32)));
template <class Vector>
using MaskOf = decltype(Vector{} < Vector{});  // 64-bit integer lanes, all bits set where true
typedef MaskOf<Double2> Mask2;
typedef MaskOf<Double4> Mask4;
constexpr long long kEligible = -1;  // all bits set, as a vector comparison's "true"
template <class Vector>
constexpr size_t kLanes = sizeof(Vector) / sizeof(double);

// x in every lane (x - 0 is x for every x, -0 and NaN included, so the compiler drops the subtraction).
template <class Vector>
RGBD_PT_VECTOR_HELPER Vector broadcast(double x)
{
  return x - Vector{};
}

// Unaligned views of vectors in the double arrays, as typed as the arrays themselves (so the compiler
// knows that stores through them change no pointer or size); masks are copied (memcpy: one move).
template <class Vector>
struct UnalignedOf;
template <>
struct UnalignedOf<Double2>
{
  typedef double Type __attribute__((vector_size(16), aligned(8)));
};
template <>
struct UnalignedOf<Double4>
{
  typedef double Type __attribute__((vector_size(32), aligned(8)));
};

template <class Vector>
RGBD_PT_VECTOR_HELPER Vector load(const double* p)
{
  return *reinterpret_cast<const typename UnalignedOf<Vector>::Type*>(p);
}
template <class Vector>
RGBD_PT_VECTOR_HELPER void store(double* p, const Vector& v)
{
  *reinterpret_cast<typename UnalignedOf<Vector>::Type*>(p) = v;
}
template <class Vector>
RGBD_PT_VECTOR_HELPER MaskOf<Vector> loadMask(const long long* p)
{
  MaskOf<Vector> v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <class Mask>
RGBD_PT_VECTOR_HELPER void storeMask(long long* p, const Mask& v)
{
  std::memcpy(p, &v, sizeof v);
}

// Per lane: mask ? a : b.
template <class Vector>
RGBD_PT_VECTOR_HELPER Vector select(const MaskOf<Vector>& mask, const Vector& a, const Vector& b)
{
  typedef MaskOf<Vector> Mask;
  return reinterpret_cast<Vector>((reinterpret_cast<Mask>(a) & mask) | (reinterpret_cast<Mask>(b) & ~mask));
}

// Log of a Gaussian density (for double or a vector).
template <class T>
RGBD_PT_VECTOR_HELPER T gaussianLogDensity(const T& value, const T& mean, const T& variance, const T& log_variance)
{
  const T d = value - mean;
  return -0.5 * (d * d / variance + log_variance + kLogTwoPi);
}

RGBD_PT_VECTOR_HELPER bool anyLane(const Mask2& mask)
{
#ifdef __SSE2__
  return _mm_movemask_pd(reinterpret_cast<__m128d>(mask)) != 0;
#else
  return (mask[0] | mask[1]) != 0;
#endif
}
RGBD_PT_VECTOR_HELPER bool anyLane(const Mask4& mask)
{
  return anyLane(Mask2{mask[0], mask[1]} | Mask2{mask[2], mask[3]});
}

// Raw pointers to one class's Gaussian columns.
struct ColumnPointers
{
  double *mean, *variance, *log_variance, *count;
};

// Log density of the feature values of the members m, m + 1, ... under their Gaussians of one class;
// uniform for a member with no sample of the class yet.
template <class Vector>
RGBD_PT_VECTOR_HELPER Vector classLogDensity(const ColumnPointers& g, size_t m, const Vector& value)
{
  return select(load<Vector>(g.count + m) == broadcast<Vector>(0.0), broadcast<Vector>(kLogUniformDensity),
                gaussianLogDensity(value, load<Vector>(g.mean + m), load<Vector>(g.variance + m),
                                   load<Vector>(g.log_variance + m)));
}

// One selector's pass over the pool (`size` members, a multiple of 4): counts the sample, weighing
// `lambda`, as a right (hit 1) or wrong (miss 1) answer of each member, then returns the member a scan
// in index order ends on when it takes each eligible member whose error wrong / (correct + wrong) is
// strictly lower (kLowest) or higher than the taken one's, errors compared as cross products.
// best_wrong / best_total start as the error to beat and end as the chosen member's; -1 when none
// beats it. Blocks of four members of which none beats the current choice (most of them) cost one
// test; lambda * 1 and lambda * 0 are exact, so a count grows by lambda or stays as it is.
// countAndScan's counting of one vector of members from m on, and which of them beat the choice
// (best_wrong / best_total) so far.
template <bool kLowest, class Vector>
RGBD_PT_VECTOR_HELPER MaskOf<Vector> countAndCompare(double* correct, double* wrong, const double* hit,
                                                     const double* miss, const Vector& lambdas,
                                                     const long long* eligible, size_t m, const Vector& best_wrong,
                                                     const Vector& best_total)
{
  const Vector c = load<Vector>(correct + m) + lambdas * load<Vector>(hit + m);
  const Vector w = load<Vector>(wrong + m) + lambdas * load<Vector>(miss + m);
  store(correct + m, c);
  store(wrong + m, w);
  const Vector t = c + w;
  return (kLowest ? w * best_total < best_wrong * t : w * best_total > best_wrong * t) & loadMask<Vector>(eligible + m);
}

template <bool kLowest, class Vector>
RGBD_PT_VECTOR_HELPER int countAndScan(double* correct, double* wrong, const double* hit, const double* miss,
                                       double lambda, const long long* eligible, size_t size, double& best_wrong,
                                       double& best_total)
{
  typedef MaskOf<Vector> Mask;
  const Vector lambdas = broadcast<Vector>(lambda);
  int best = -1;
  Vector block_best_wrong = broadcast<Vector>(best_wrong), block_best_total = broadcast<Vector>(best_total);
  for (size_t m = 0; m < size; m += 4)
  {
    Mask beats_block =
        countAndCompare<kLowest>(correct, wrong, hit, miss, lambdas, eligible, m, block_best_wrong, block_best_total);
    if (kLanes<Vector> == 2)
      beats_block |= countAndCompare<kLowest>(correct, wrong, hit, miss, lambdas, eligible, m + 2, block_best_wrong,
                                              block_best_total);
    if (!anyLane(beats_block))
      continue;
    for (size_t k = m; k < m + 4; ++k)  // in index order, each member against the choice so far
    {
      const double w = wrong[k], t = correct[k] + wrong[k];
      const bool beats =
          (eligible[k] != 0) & (kLowest ? w * best_total < best_wrong * t : w * best_total > best_wrong * t);
      best = beats ? static_cast<int>(k) : best;
      best_wrong = beats ? w : best_wrong;
      best_total = beats ? t : best_total;
    }
    block_best_wrong = broadcast<Vector>(best_wrong);
    block_best_total = broadcast<Vector>(best_total);
  }
  return best;
}

// What an update works on: the classifier's arrays, as raw pointers (the loops' stores through
// them then cannot be taken to change the vectors themselves).
struct PoolArrays
{
  size_t padded_size, selectors;
  const double* value;  // each member's feature value on the sample
  const long long* in_pool;
  ColumnPointers positives, negatives;
  double *age, *hit, *miss, *correct, *wrong;
  long long* eligible;
  int* selected;
  double* error;
  double min_learning_rate, min_variance;
};

// The update (online_adaboost.h), Vector's lanes at a time; returns the member to replace, or -1.
template <class Vector>
RGBD_PT_VECTOR_HELPER int learnSample(const PoolArrays& pool, bool positive, double importance)
{
  typedef MaskOf<Vector> Mask;
  constexpr size_t kWidth = kLanes<Vector>;
  // Every member scores the sample (before learning from it), then its Gaussian of the sample's class
  // learns it.
  const Vector one = broadcast<Vector>(1.0), zero = broadcast<Vector>(0.0);
  const Vector min_rate = broadcast<Vector>(pool.min_learning_rate);
  const Vector min_variance = broadcast<Vector>(pool.min_variance);
  const Vector max_series_change = broadcast<Vector>(kMaxSeriesChange);
  const ColumnPointers& learner = positive ? pool.positives : pool.negatives;
  for (size_t m = 0; m < pool.padded_size; m += kWidth)
  {
    const Vector value = load<Vector>(pool.value + m);
    const Mask says_positive = classLogDensity(pool.positives, m, value) >= classLogDensity(pool.negatives, m, value);
    const Mask real = loadMask<Vector>(pool.in_pool + m);
    const Mask right = (positive ? says_positive : ~says_positive) & real;
    store(pool.hit + m, select(right, one, zero));
    store(pool.miss + m, select(real & ~right, one, zero));
    store(pool.age + m, load<Vector>(pool.age + m) + one);

    // Running mean and variance with rate max(1 / count, min_learning_rate). The first sample needs
    // no case of its own: mean and variance are still 0, so rate 1 sets the mean to the sample and the
    // variance to the floor exactly, and the relative change is infinite (std::log below).
    const Vector count = load<Vector>(learner.count + m) + one;
    const Vector inverse_count = one / count;
    const Vector rate = select(inverse_count < min_rate, min_rate, inverse_count);
    const Vector mean = load<Vector>(learner.mean + m), previous = load<Vector>(learner.variance + m);
    const Vector d = value - mean;
    Vector variance = (one - rate) * (previous + rate * d * d);
    variance = select(variance < min_variance, min_variance, variance);
    // Most updates change the variance by a few percent: a second-order series of the log is then
    // accurate to 1e-4 and far cheaper than std::log, which would dominate the update.
    const Vector relative = (variance - previous) / previous;
    const Mask series = (relative < max_series_change) & (relative > -max_series_change);
    store(learner.count + m, count);
    store(learner.mean + m, mean + rate * d);
    store(learner.variance + m, variance);
    store(learner.log_variance + m, load<Vector>(learner.log_variance + m) + (relative - 0.5 * relative * relative));
    const Mask needs_log = ~series & real;
    if (anyLane(needs_log))
      for (size_t k = m; k < m + kWidth; ++k)
        if (needs_log[k - m])
          learner.log_variance[k] = std::log(learner.variance[k]);
  }

  double lambda = std::min(std::max(importance, 1e-6), kMaxImportance);
  std::copy(pool.in_pool, pool.in_pool + pool.padded_size, pool.eligible);
  for (size_t n = 0; n < pool.selectors; ++n)
  {
    double* correct = pool.correct + n * pool.padded_size;
    double* wrong = pool.wrong + n * pool.padded_size;
    // Lowest error among the untaken; any total (>= 2) beats the start.
    double best_wrong = 1.0, best_total = 0.0;
    int best = countAndScan<true, Vector>(correct, wrong, pool.hit, pool.miss, lambda, pool.eligible, pool.padded_size,
                                          best_wrong, best_total);
    if (best < 0)  // only with a NaN importance: the first untaken, as a plain scan would choose
    {
      best = static_cast<int>(std::find(pool.eligible, pool.eligible + pool.padded_size, kEligible) - pool.eligible);
      best_wrong = wrong[best];
      best_total = correct[best] + wrong[best];
    }
    pool.eligible[best] = 0;
    pool.selected[n] = best;
    // The weight alpha is only needed by margin(), so it is computed there: a track learns ~10
    // samples a frame but is scored against one or two detections, and a std::log per selector per
    // update was 6 % of the update's instructions.
    const double error = std::min(std::max(best_wrong / best_total, kMinError), 1.0 - kMinError);
    pool.error[n] = error;
    lambda *= pool.hit[best] != 0.0 ? 1.0 / (2.0 * (1.0 - error)) : 1.0 / (2.0 * error);
    lambda = std::min(lambda, kMaxImportance);
  }

  // The worst unselected pool member is replaced when it is worse than chance, by its error in the
  // first selector (which sees the samples with their plain importance, not boosted).
  const Vector min_age = broadcast<Vector>(kMinAgeToReplace);
  for (size_t m = 0; m < pool.padded_size; m += kWidth)
    storeMask(pool.eligible + m, loadMask<Vector>(pool.eligible + m) & (load<Vector>(pool.age + m) >= min_age));
  double worst_wrong = 1.0, worst_total = 2.0;  // error 0.5
  return countAndScan<false, Vector>(pool.correct, pool.wrong, pool.hit, pool.miss, 0.0, pool.eligible,
                                     pool.padded_size, worst_wrong, worst_total);
}

#ifdef RGBD_PT_AVX2_PATH
__attribute__((target("avx2"))) int learnSampleAvx2(const PoolArrays& pool, bool positive, double importance)
{
  return learnSample<Double4>(pool, positive, importance);
}
#endif

bool cpuHasAvx2()
{
#ifdef RGBD_PT_AVX2_PATH
  // (__builtin_cpu_init: in case the first update runs in a static constructor, before libgcc's.)
  static const bool has_avx2 = []
  {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return has_avx2;
#else
  return false;
#endif
}

std::atomic<bool> wide_vectors_allowed{true};  // OnlineAdaBoost::allowWideVectors

// learnSample in the widest vectors the CPU has (and the tests allow).
int learnSampleWidest(const PoolArrays& pool, bool positive, double importance)
{
#ifdef RGBD_PT_AVX2_PATH
  if (cpuHasAvx2() && wide_vectors_allowed.load(std::memory_order_relaxed))
    return learnSampleAvx2(pool, positive, importance);
#endif
  return learnSample<Double2>(pool, positive, importance);
}

// A selector's weight alpha = 0.5 ln((1 - e) / e) from its clamped error e; 0 at or above chance.
double selectorWeight(double error)
{
  return error < 0.5 ? 0.5 * std::log((1.0 - error) / error) : 0.0;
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

inline double HistogramFeatureBank::boxSum(const double* integral, const Corners& c)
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
    double value = boxSum(integral.data(), features_[f].positive);
    if (features_[f].has_negative)
      value -= boxSum(integral.data(), features_[f].negative);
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
  error_.assign(selectors, 0.5);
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
  for (size_t m = 0; m < pool_size_; ++m)
    value_[m] = features[feature_[m]];
  auto columns = [](GaussianColumns& g) {
    return ColumnPointers{g.mean.data(), g.variance.data(), g.log_variance.data(), g.count.data()};
  };
  const PoolArrays pool{
      padded_pool_size_,  selected_.size(), value_.data(),    in_pool_.data(), columns(positive_),
      columns(negative_), age_.data(),      hit_.data(),      miss_.data(),    correct_.data(),
      wrong_.data(),      eligible_.data(), selected_.data(), error_.data(),   params_.min_learning_rate,
      min_variance_};
  const int worst = learnSampleWidest(pool, positive, importance);
  if (worst >= 0)
    resetWeakClassifier(worst, randomUnusedFeature());
  ++samples_;
}

double OnlineAdaBoost::weightedVote(const float* features, double* alpha_sum) const
{
  double sum = 0.0;
  *alpha_sum = 0.0;
  for (size_t n = 0; n < selected_.size(); ++n)
  {
    const double alpha = selected_[n] < 0 ? 0.0 : selectorWeight(error_[n]);
    *alpha_sum += alpha;
    if (alpha == 0.0)
      continue;
    const size_t member = selected_[n];
    sum += alpha * classify(member, features[feature_[member]]);
  }
  return sum;
}

double OnlineAdaBoost::margin(const float* features) const
{
  if (!features || samples_ == 0)
    return 0.0;
  double alpha_sum;
  return weightedVote(features, &alpha_sum);
}

double OnlineAdaBoost::confidence(const float* features) const
{
  if (!features || samples_ == 0)
    return 0.0;
  double alpha_sum;
  const double sum = weightedVote(features, &alpha_sum);
  return alpha_sum > 0.0 ? sum / alpha_sum : 0.0;
}

double OnlineAdaBoost::logProbability(const float* features) const
{
  const double x = 2.0 * margin(features);
  return x > 0.0 ? -std::log1p(std::exp(-x)) : x - std::log1p(std::exp(x));
}

bool OnlineAdaBoost::allowWideVectors(bool allow)
{
  wide_vectors_allowed = allow;
  return cpuHasAvx2();
}

int OnlineAdaBoost::featureOfSelector(int selector) const
{
  if (selector < 0 || selector >= static_cast<int>(selected_.size()) || selected_[selector] < 0)
    return -1;
  return feature_[selected_[selector]];
}
}  // namespace rgbd_people_tracking
