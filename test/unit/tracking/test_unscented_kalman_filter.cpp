// The UKF on a constant-velocity model must reproduce the linear Kalman filter exactly, grow its
// uncertainty while predicting, shrink it on updates and stay finite on bad covariances.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "rgbd_people_tracking/tracking/unscented_kalman_filter.h"

using rgbd_people_tracking::UnscentedKalmanFilter;
using State = UnscentedKalmanFilter::State;
using Covariance = UnscentedKalmanFilter::Covariance;

namespace
{
Eigen::Matrix4d constantVelocityMatrix(double dt)
{
  Eigen::Matrix4d f = Eigen::Matrix4d::Identity();
  f(0, 2) = f(1, 3) = dt;
  return f;
}

Covariance someCovariance()
{
  Covariance p;
  p << 0.04, 0.01, 0.02, 0.0,  //
      0.01, 0.09, 0.0, 0.03,   //
      0.02, 0.0, 0.5, 0.05,    //
      0.0, 0.03, 0.05, 0.7;
  return p;
}
}  // namespace

TEST(UnscentedKalmanFilter, PredictionMovesAtConstantVelocity)
{
  UnscentedKalmanFilter ukf(1.0, 0.1);
  State x;
  x << 1.0, -2.0, 1.5, 0.5;
  ukf.initialize(x, someCovariance());
  ukf.predict(0.4);
  EXPECT_NEAR(ukf.state()(0), 1.0 + 0.4 * 1.5, 1e-12);
  EXPECT_NEAR(ukf.state()(1), -2.0 + 0.4 * 0.5, 1e-12);
  EXPECT_NEAR(ukf.state()(2), 1.5, 1e-12);
  EXPECT_NEAR(ukf.state()(3), 0.5, 1e-12);
}

TEST(UnscentedKalmanFilter, PredictionCovarianceMatchesLinearKalmanFilterAndGrows)
{
  UnscentedKalmanFilter ukf(0.8, 0.1);
  ukf.initialize(State::Zero(), someCovariance());
  const double dt = 0.25;
  const Eigen::Matrix4d f = constantVelocityMatrix(dt);
  const Covariance expected = f * someCovariance() * f.transpose() + ukf.processNoise(dt);
  ukf.predict(dt);
  EXPECT_LT((ukf.covariance() - expected).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_GT(ukf.covariance()(0, 0), someCovariance()(0, 0));
  EXPECT_GT(ukf.covariance()(1, 1), someCovariance()(1, 1));
  EXPECT_GT(ukf.covariance().trace(), someCovariance().trace());
}

TEST(UnscentedKalmanFilter, ProcessNoiseIsIndependentOfHowTimeIsSplit)
{
  // Frames of several sensors split the same interval differently: the result must not depend on it.
  UnscentedKalmanFilter once(1.0, 0.1), in_steps(1.0, 0.1);
  once.initialize(Eigen::Vector2d(0.0, 0.0), 0.1, 1.0);
  in_steps.initialize(Eigen::Vector2d(0.0, 0.0), 0.1, 1.0);
  once.predict(0.3);
  for (int i = 0; i < 3; ++i)
    in_steps.predict(0.1);
  EXPECT_LT((once.covariance() - in_steps.covariance()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(UnscentedKalmanFilter, UpdateMatchesLinearKalmanFilterAndReducesCovariance)
{
  UnscentedKalmanFilter ukf(1.0, 0.2);
  State x;
  x << 0.0, 0.0, 1.0, 0.0;
  ukf.initialize(x, someCovariance());
  const Eigen::Vector2d z(0.3, -0.1);

  Eigen::Matrix<double, 2, 4> h = Eigen::Matrix<double, 2, 4>::Zero();
  h(0, 0) = h(1, 1) = 1.0;
  const Eigen::Matrix2d s = h * someCovariance() * h.transpose() + 0.04 * Eigen::Matrix2d::Identity();
  const Eigen::Matrix<double, 4, 2> k = someCovariance() * h.transpose() * s.inverse();
  const State expected_state = x + k * (z - h * x);
  const Covariance expected_covariance = (Eigen::Matrix4d::Identity() - k * h) * someCovariance();

  const auto prediction = ukf.predictMeasurement();
  EXPECT_LT((prediction.covariance - s).cwiseAbs().maxCoeff(), 1e-12);
  ukf.update(z, prediction);
  EXPECT_LT((ukf.state() - expected_state).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((ukf.covariance() - expected_covariance).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT(ukf.covariance().determinant(), someCovariance().determinant());
  EXPECT_LT(ukf.covariance()(0, 0), someCovariance()(0, 0));
  EXPECT_LT(ukf.covariance()(1, 1), someCovariance()(1, 1));
}

TEST(UnscentedKalmanFilter, ConvergesToTheVelocityOfNoisyConstantVelocityMeasurements)
{
  UnscentedKalmanFilter ukf(0.5, 0.05);
  ukf.initialize(Eigen::Vector2d(0.0, 0.0), 0.05, 1.0);
  const Eigen::Vector2d velocity(1.2, -0.4);
  // Deterministic "noise": alternating offsets of the measurement noise's size.
  for (int k = 1; k <= 90; ++k)
  {
    ukf.predict(1.0 / 30.0);
    const double offset = (k % 2 ? 0.04 : -0.04);
    ukf.update(Eigen::Vector2d(velocity.x() * k / 30.0 + offset, velocity.y() * k / 30.0 - offset));
  }
  EXPECT_NEAR(ukf.velocity().x(), velocity.x(), 0.1);
  EXPECT_NEAR(ukf.velocity().y(), velocity.y(), 0.1);
}

TEST(UnscentedKalmanFilter, LaggedMeasurementIsPredictedBackwardsAlongTheVelocity)
{
  UnscentedKalmanFilter ukf(1.0, 0.1);
  State x;
  x << 2.0, 1.0, 1.0, -1.0;
  ukf.initialize(x, 0.01 * Covariance::Identity());
  const auto now = ukf.predictMeasurement(0.0);
  const auto before = ukf.predictMeasurement(0.2);
  EXPECT_NEAR(before.mean.x(), 2.0 - 0.2, 1e-12);
  EXPECT_NEAR(before.mean.y(), 1.0 + 0.2, 1e-12);
  // More uncertain: velocity uncertainty and process noise over the lag.
  EXPECT_GT(before.covariance.determinant(), now.covariance.determinant());

  // A measurement exactly where the person was 0.2 s ago confirms the current state.
  const State prior = ukf.state();
  ukf.update(Eigen::Vector2d(1.8, 1.2), before);
  EXPECT_LT((ukf.state() - prior).norm(), 1e-9);
  EXPECT_LT(ukf.covariance()(0, 0), 0.01);
}

TEST(UnscentedKalmanFilter, StaysFiniteOnIndefiniteCovarianceAndIgnoresBadInput)
{
  UnscentedKalmanFilter ukf(1.0, 0.1);
  Covariance bad = Covariance::Identity();
  bad(0, 1) = bad(1, 0) = 3.0;  // not positive definite
  bad(3, 3) = -1.0;
  ukf.initialize(State::Zero(), bad);
  ukf.predict(0.1);
  ukf.update(Eigen::Vector2d(0.1, 0.0));
  EXPECT_TRUE(ukf.state().allFinite());
  EXPECT_TRUE(ukf.covariance().allFinite());

  const State before = ukf.state();
  ukf.update(Eigen::Vector2d(std::nan(""), 0.0));
  ukf.predict(std::nan(""));
  ukf.predict(-1.0);
  EXPECT_EQ(ukf.state(), before);
}

TEST(UnscentedKalmanFilter, MahalanobisDistanceOfThePrediction)
{
  UnscentedKalmanFilter ukf(1.0, 0.1);
  ukf.initialize(State::Zero(), 1e-12 * Covariance::Identity());
  const auto prediction = ukf.predictMeasurement();
  // Essentially only measurement noise: 0.2 m away is 2 sigma, squared distance 4.
  EXPECT_NEAR(prediction.mahalanobisSquared(Eigen::Vector2d(0.2, 0.0)), 4.0, 1e-6);
  EXPECT_NEAR(prediction.log_det_covariance, 2.0 * std::log(0.01), 1e-6);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
