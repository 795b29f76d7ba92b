// Appearance model of one track: Grabner and Bischof's on-line boosting ("On-line boosting and
// vision", CVPR 2006) over features of a person's colour histogram.
//
// Features (HistogramFeatureBank): the histogram of bins^3 RGB bins is a colour cube; a feature is
// the mass inside a random axis-aligned box of that cube ("how much of the person is dark red"), or
// the difference of two such boxes. One bank serves every track, so each detection's features are
// computed once per frame (a 3D summed-area table makes each feature 8 look-ups). Histograms whose
// length is not a cube are treated as a row of bins and boxes become ranges.
//
// Weak classifiers: one feature each, with running Gaussian estimates of the feature for positives
// and negatives; a sample is positive when the positive Gaussian explains it better (a class with
// no samples yet counts as uniform over [-1, 1], where every feature lies, so a classifier trained
// on positives only already rejects other colours).
//
// Strong classifier: `selectors` selectors share a pool of `weak_classifiers`; each update, every
// weak classifier scores the sample (before learning from it, so the error estimates are honest),
// each selector in turn picks the pool member with the lowest importance-weighted error not taken
// by an earlier selector, gets alpha = 0.5 ln((1 - e) / e), and passes the sample on with its
// importance raised if it was misclassified; the worst unselected pool member, once worse than
// chance, is then replaced by a new random feature. margin(x) = sum alpha_n h_n(x) approximates half the log-odds of
// "this is the track's person", so probability = sigmoid(2 margin).
#pragma once

#include <cstdint>
#include <random>
#include <vector>

namespace rgbd_people_tracking
{
class HistogramFeatureBank
{
public:
  HistogramFeatureBank() = default;
  // The same seed gives the same features.
  HistogramFeatureBank(int histogram_size, int feature_count, std::uint32_t seed);

  int histogramSize() const { return histogram_size_; }
  int size() const { return static_cast<int>(features_.size()); }
  bool empty() const { return features_.empty(); }

  // Fills `features` (size()) from a histogram of histogramSize() non-negative bins; the histogram
  // is normalized to sum 1 first. Returns false (features untouched) for a wrong size or zero mass.
  bool compute(const std::vector<float>& histogram, std::vector<float>& features) const;

private:
  struct Box
  {
    int lo[3] = {0, 0, 0};
    int hi[3] = {1, 1, 1};  // exclusive
  };
  // A box's eight corners as offsets into the summed-area table, in the order boxSum adds them.
  struct Corners
  {
    int offset[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  };
  struct Feature
  {
    Corners positive;
    bool has_negative = false;
    Corners negative;
  };
  Corners corners(const Box& box) const;
  static double boxSum(const double* integral, const Corners& corners);

  int histogram_size_ = 0;
  int dims_[3] = {0, 1, 1};
  std::vector<Feature> features_;
};

struct OnlineAdaBoostParams
{
  int weak_classifiers = 50;        // pool size
  int selectors = 10;               // weak classifiers in the strong classifier
  double min_learning_rate = 0.02;  // running Gaussians keep adapting with at least this rate
  double min_feature_sigma = 0.02;  // floor of a Gaussian's sigma (histogram mass)
};

class OnlineAdaBoost
{
public:
  // feature_count: the size of the feature bank the feature vectors come from.
  OnlineAdaBoost(int feature_count, const OnlineAdaBoostParams& params, std::uint32_t seed);

  // Learns from one sample, `features` pointing at feature_count values. `importance` > 1 weighs a
  // sample more (the tracker uses it to balance one positive against several negatives).
  void update(const float* features, bool positive, double importance = 1.0);

  double margin(const float* features) const;          // sum alpha h; 0 before any learning
  double confidence(const float* features) const;      // margin / sum alpha, in [-1, 1]
  double logProbability(const float* features) const;  // log sigmoid(2 margin), <= 0

  int samples() const { return samples_; }
  int featureOfSelector(int selector) const;  // bank index, -1 when not selected yet

  // update() runs in AVX2 registers (four doubles) when the CPU has them, else in SSE2 / NEON ones
  // (two), with the same results. For tests comparing the two, for every classifier: false forces
  // the narrow code. Returns whether the wide code exists on this CPU.
  static bool allowWideVectors(bool allow);

private:
  // Running Gaussian estimates of one class (positives or negatives) for every pool member, one
  // column each over the padded pool, so that update() runs over four members at a time. A member
  // with count 0 has no sample of the class yet.
  struct GaussianColumns
  {
    std::vector<double> mean, variance, log_variance, count;
  };
  int classify(size_t member, double value) const;  // 1 or -1
  // sum alpha h over the selectors, and sum alpha into *alpha_sum.
  double weightedVote(const float* features, double* alpha_sum) const;
  void resetWeakClassifier(int index, int feature);
  int randomUnusedFeature();

  OnlineAdaBoostParams params_;
  int feature_count_;
  std::mt19937 random_;
  size_t pool_size_ = 0;
  size_t padded_pool_size_ = 0;  // pool size rounded up to a multiple of 4
  std::vector<int> feature_;     // bank feature of each pool member (0 for padding)
  std::vector<double> age_;      // samples each member has seen since it entered the pool
  GaussianColumns positive_, negative_;
  // Importance-weighted counts of correct and wrong answers, selectors x padded pool, row-major (one
  // selector's row is contiguous: the update runs along it four members at a time).
  std::vector<double> correct_, wrong_;
  std::vector<int> selected_;
  std::vector<double> error_;  // each selector's clamped error at the last update (0.5 before any)
  int samples_ = 0;
  double min_variance_;
  std::vector<long long> in_pool_;  // padded pool size: all bits set for a real member, 0 for padding
  // Scratch of update(), padded pool size: each member's feature value, 1 / 0 for a right / wrong
  // answer on the sample (0 / 1 in miss_; 0 in both for padding), and whether a member may still be
  // selected (all bits set) or not.
  std::vector<double> value_, hit_, miss_;
  std::vector<long long> eligible_;
};
}  // namespace rgbd_people_tracking
