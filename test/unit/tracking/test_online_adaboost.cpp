// On-line boosting on colour-histogram features must learn to tell two people's clothes apart.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <random>

#include "rgbd_people_tracking/tracking/online_adaboost.h"
#include "synthetic_histograms.h"

using rgbd_people_tracking::HistogramFeatureBank;
using rgbd_people_tracking::OnlineAdaBoost;
using rgbd_people_tracking::OnlineAdaBoostParams;

using rgbd_people_tracking::test::kBins;
using rgbd_people_tracking::test::kBlue;
using rgbd_people_tracking::test::kDark;
using rgbd_people_tracking::test::kGreen;
using rgbd_people_tracking::test::kRed;
using rgbd_people_tracking::test::personHistogram;

TEST(HistogramFeatureBank, FeaturesAreBoxMassesOrTheirDifferencesAndRepeatable)
{
  std::mt19937 random(3);
  const HistogramFeatureBank bank(kBins * kBins * kBins, 100, 42), same(kBins * kBins * kBins, 100, 42);
  const std::vector<float> histogram = personHistogram(random, kRed, kBlue);
  std::vector<float> features, again;
  ASSERT_TRUE(bank.compute(histogram, features));
  ASSERT_TRUE(same.compute(histogram, again));
  ASSERT_EQ(features.size(), 100u);
  EXPECT_EQ(features, again);
  bool some_non_zero = false;
  for (size_t i = 0; i < features.size(); ++i)
  {
    const float lo = (i % 2) ? -1.0f : 0.0f;  // odd features are differences of two boxes
    EXPECT_GE(features[i], lo - 1e-6f);
    EXPECT_LE(features[i], 1.0f + 1e-6f);
    some_non_zero = some_non_zero || std::abs(features[i]) > 0.05f;
  }
  EXPECT_TRUE(some_non_zero);

  // Scale does not matter (normalized inside); wrong sizes and empty mass are refused.
  std::vector<float> doubled = histogram;
  for (float& v : doubled)
    v *= 2.0f;
  std::vector<float> scaled;
  ASSERT_TRUE(bank.compute(doubled, scaled));
  for (size_t i = 0; i < features.size(); ++i)
    EXPECT_NEAR(scaled[i], features[i], 1e-5f);
  EXPECT_FALSE(bank.compute(std::vector<float>(27, 1.0f), features));
  EXPECT_FALSE(bank.compute(std::vector<float>(64, 0.0f), features));
}

TEST(HistogramFeatureBank, HistogramsThatAreNotACubeUseBinRanges)
{
  const HistogramFeatureBank bank(10, 20, 1);
  std::vector<float> histogram(10, 0.0f);
  histogram[3] = 1.0f;
  std::vector<float> features;
  ASSERT_TRUE(bank.compute(histogram, features));
  ASSERT_EQ(features.size(), 20u);
  for (float f : features)
    EXPECT_TRUE(f == 0.0f || std::abs(std::abs(f) - 1.0f) < 1e-6f) << f;
}

TEST(OnlineAdaBoost, UntrainedClassifierHasNoOpinion)
{
  OnlineAdaBoost classifier(100, OnlineAdaBoostParams(), 5);
  std::vector<float> features(100, 0.3f);
  EXPECT_EQ(classifier.margin(features.data()), 0.0);
  EXPECT_EQ(classifier.confidence(features.data()), 0.0);
  EXPECT_NEAR(classifier.logProbability(features.data()), std::log(0.5), 1e-12);
}

TEST(OnlineAdaBoost, LearnsToSeparateTwoColourDistributions)
{
  // Same trousers, different shirts: the classifier has to find the shirt features.
  std::mt19937 random(11);
  const HistogramFeatureBank bank(kBins * kBins * kBins, 200, 1);
  OnlineAdaBoost classifier(bank.size(), OnlineAdaBoostParams(), 2);
  std::vector<float> features;
  for (int frame = 0; frame < 40; ++frame)
  {
    ASSERT_TRUE(bank.compute(personHistogram(random, kRed, kBlue), features));
    classifier.update(features.data(), true);
    ASSERT_TRUE(bank.compute(personHistogram(random, kGreen, kBlue), features));
    classifier.update(features.data(), false);
  }
  int correct = 0;
  double log_probability_positive = 0.0, log_probability_negative = 0.0;
  const int tests = 200;
  for (int k = 0; k < tests; ++k)
  {
    ASSERT_TRUE(bank.compute(personHistogram(random, kRed, kBlue), features));
    correct += classifier.margin(features.data()) > 0.0;
    log_probability_positive += classifier.logProbability(features.data()) / tests;
    ASSERT_TRUE(bank.compute(personHistogram(random, kGreen, kBlue), features));
    correct += classifier.margin(features.data()) < 0.0;
    log_probability_negative += classifier.logProbability(features.data()) / tests;
  }
  EXPECT_GE(correct, 0.97 * 2 * tests);
  EXPECT_GT(log_probability_positive, std::log(0.9));
  EXPECT_LT(log_probability_negative, std::log(0.1));
  for (int n = 0; n < OnlineAdaBoostParams().selectors; ++n)
    EXPECT_GE(classifier.featureOfSelector(n), 0);
}

TEST(OnlineAdaBoost, TrainedOnPositivesOnlyItStillPrefersItsOwnColours)
{
  // A person alone in view gives no negatives; the classifier must still score a stranger lower.
  std::mt19937 random(12);
  const HistogramFeatureBank bank(kBins * kBins * kBins, 200, 1);
  OnlineAdaBoost classifier(bank.size(), OnlineAdaBoostParams(), 3);
  std::vector<float> features;
  for (int frame = 0; frame < 30; ++frame)
  {
    ASSERT_TRUE(bank.compute(personHistogram(random, kDark, kBlue), features));
    classifier.update(features.data(), true);
  }
  int own_scored_higher = 0;
  for (int k = 0; k < 100; ++k)
  {
    ASSERT_TRUE(bank.compute(personHistogram(random, kDark, kBlue), features));
    const double own = classifier.confidence(features.data());
    ASSERT_TRUE(bank.compute(personHistogram(random, kRed, kGreen), features));
    const double stranger = classifier.confidence(features.data());
    own_scored_higher += own > stranger;
    EXPECT_LT(stranger, 0.0);
  }
  EXPECT_GE(own_scored_higher, 95);
}

TEST(OnlineAdaBoost, SmallPoolsAndBanksAreClamped)
{
  OnlineAdaBoostParams params;
  params.weak_classifiers = 100;
  params.selectors = 50;
  OnlineAdaBoost classifier(8, params, 1);  // pool and selectors cannot exceed the 8 features
  std::vector<float> positive(8, 0.8f), negative(8, 0.1f);
  for (int k = 0; k < 10; ++k)
  {
    classifier.update(positive.data(), true);
    classifier.update(negative.data(), false);
  }
  EXPECT_GT(classifier.margin(positive.data()), 0.0);
  EXPECT_LT(classifier.margin(negative.data()), 0.0);
  EXPECT_EQ(classifier.featureOfSelector(8), -1);
}

// Margins and chosen features of classifiers of several pool sizes (one not a multiple of the
// vector width) trained on a stream of five people, each person in turn the positive.
std::vector<double> trainingTrace(int weak_classifiers, int selectors)
{
  std::mt19937 random(11);
  const Eigen::Vector3d clothes[5][2] = {
      {kRed, kBlue}, {kGreen, kDark}, {kBlue, kBlue}, {kDark, kRed}, {kGreen, kGreen}};
  const HistogramFeatureBank bank(kBins * kBins * kBins, 200, 5);
  OnlineAdaBoostParams params;
  params.weak_classifiers = weak_classifiers;
  params.selectors = selectors;
  OnlineAdaBoost classifier(bank.size(), params, 9);
  std::vector<double> trace;
  std::vector<float> features;
  for (int frame = 0; frame < 60; ++frame)
    for (int person = 0; person < 5; ++person)
    {
      if (!bank.compute(personHistogram(random, clothes[person][0], clothes[person][1]), features))
        ADD_FAILURE() << "feature bank refused a person's histogram";
      const bool positive = person == frame % 5;
      classifier.update(features.data(), positive, positive ? 4.0 : 1.0);
      trace.push_back(classifier.margin(features.data()));
      trace.push_back(classifier.confidence(features.data()));
    }
  for (int n = 0; n < selectors; ++n)
    trace.push_back(classifier.featureOfSelector(n));
  return trace;
}

// Tracks must not depend on the CPU: the AVX2 and the SSE2 / NEON code compute the same bits.
TEST(OnlineAdaBoost, WideAndNarrowVectorCodeGiveTheSameClassifier)
{
  if (!OnlineAdaBoost::allowWideVectors(true))
    GTEST_SKIP() << "this CPU has no AVX2: update() has only one code path here";
  struct RestoreWideVectors
  {
    ~RestoreWideVectors() { OnlineAdaBoost::allowWideVectors(true); }
  } restore;
  const int sizes[][2] = {{50, 10}, {13, 5}, {200, 30}};
  for (const auto& size : sizes)
  {
    OnlineAdaBoost::allowWideVectors(true);
    const std::vector<double> wide = trainingTrace(size[0], size[1]);
    OnlineAdaBoost::allowWideVectors(false);
    const std::vector<double> narrow = trainingTrace(size[0], size[1]);
    ASSERT_EQ(wide.size(), narrow.size());
    size_t differences = 0;
    for (size_t i = 0; i < wide.size(); ++i)
      differences += !(wide[i] == narrow[i]);
    EXPECT_EQ(differences, 0u) << "pool " << size[0] << ", " << size[1] << " selectors";
  }
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
