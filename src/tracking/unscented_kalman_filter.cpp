#include "rgbd_people_tracking/tracking/unscented_kalman_filter.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rgbd_people_tracking
{
namespace
{
// Smallest variance any state or innovation component keeps, so that the filter never becomes
// overconfident enough to make a Cholesky factorisation or an inverse fail.
constexpr double kMinVariance = 1e-10;

template <int N>
Eigen::Matrix<double, N, N> symmetrized(const Eigen::Matrix<double, N, N>& m)
{
  return 0.5 * (m + m.transpose());
}

// Lower Cholesky factor of a symmetric matrix that should be positive definite. Rounding can make it
// slightly indefinite: retry with growing diagonal jitter, and as a last resort factor only its
// (absolute) diagonal, which keeps the spread of the sigma points sane instead of producing NaN.
template <int N>
Eigen::Matrix<double, N, N> robustCholesky(const Eigen::Matrix<double, N, N>& m)
{
  using Matrix = Eigen::Matrix<double, N, N>;
  const Matrix sym = symmetrized<N>(m);
  const double scale = std::max(sym.diagonal().cwiseAbs().maxCoeff(), kMinVariance);
  double jitter = 0.0;
  for (int attempt = 0; attempt < 8; ++attempt)
  {
    Eigen::LLT<Matrix> llt(sym + jitter * Matrix::Identity());
    if (llt.info() == Eigen::Success)
    {
      const Matrix lower = llt.matrixL();
      if (lower.allFinite())
        return lower;
    }
    jitter = (jitter == 0.0) ? scale * 1e-12 : jitter * 100.0;
  }
  Matrix lower = Matrix::Zero();
  for (int i = 0; i < N; ++i)
  {
    const double v = sym(i, i);
    lower(i, i) = std::sqrt(std::isfinite(v) ? std::max(std::abs(v), kMinVariance) : 1.0);
  }
  return lower;
}
}  // namespace

double UnscentedKalmanFilter::MeasurementPrediction::mahalanobisSquared(const Measurement& z) const
{
  const Measurement innovation = z - mean;
  return innovation.dot(information * innovation);
}

UnscentedKalmanFilter::UnscentedKalmanFilter(double process_noise_acceleration, double measurement_noise,
                                             const SigmaPointParams& sigma_points)
{
  setNoise(process_noise_acceleration, measurement_noise);
  const double n = kStateSize;
  lambda_ = sigma_points.alpha * sigma_points.alpha * (n + sigma_points.kappa) - n;
  if (!(n + lambda_ > 0.0))
    throw std::invalid_argument("UnscentedKalmanFilter: alpha^2 (n + kappa) must be positive");
  mean_weights_[0] = lambda_ / (n + lambda_);
  covariance_weights_[0] = mean_weights_[0] + (1.0 - sigma_points.alpha * sigma_points.alpha + sigma_points.beta);
  for (int i = 1; i < kSigmaPoints; ++i)
    mean_weights_[i] = covariance_weights_[i] = 0.5 / (n + lambda_);
}

void UnscentedKalmanFilter::setNoise(double process_noise_acceleration, double measurement_noise)
{
  acceleration_variance_ = process_noise_acceleration * process_noise_acceleration;
  measurement_variance_ = std::max(measurement_noise * measurement_noise, kMinVariance);
}

void UnscentedKalmanFilter::initialize(const Eigen::Vector2d& position, double position_sigma, double velocity_sigma)
{
  State state;
  state << position, 0.0, 0.0;
  Covariance covariance = Covariance::Zero();
  covariance.diagonal() << position_sigma * position_sigma, position_sigma * position_sigma,
      velocity_sigma * velocity_sigma, velocity_sigma * velocity_sigma;
  initialize(state, covariance);
}

void UnscentedKalmanFilter::initialize(const State& state, const Covariance& covariance)
{
  state_ = state;
  covariance_ = covariance;
  makeCovarianceSafe();
}

UnscentedKalmanFilter::State UnscentedKalmanFilter::motionModel(const State& x, double dt)
{
  State next = x;
  next.head<2>() += dt * x.tail<2>();
  return next;
}

UnscentedKalmanFilter::Measurement UnscentedKalmanFilter::measurementModel(const State& x)
{
  return x.head<2>();
}

// Continuous white acceleration integrated over dt: predicting twice by dt/2 adds the same noise as
// once by dt, so frames from several sensors at different rates do not change the result.
UnscentedKalmanFilter::Covariance UnscentedKalmanFilter::processNoise(double dt) const
{
  const double q = acceleration_variance_;
  const double dt2 = dt * dt;
  Covariance noise = Covariance::Zero();
  for (int axis = 0; axis < 2; ++axis)
  {
    noise(axis, axis) = q * dt2 * dt / 3.0;
    noise(axis, axis + 2) = noise(axis + 2, axis) = q * dt2 / 2.0;
    noise(axis + 2, axis + 2) = q * dt;
  }
  return noise;
}

UnscentedKalmanFilter::MeasurementCovariance UnscentedKalmanFilter::measurementNoise() const
{
  return measurement_variance_ * MeasurementCovariance::Identity();
}

UnscentedKalmanFilter::SigmaPoints UnscentedKalmanFilter::sigmaPoints() const
{
  const Covariance spread = robustCholesky<kStateSize>((kStateSize + lambda_) * covariance_);
  SigmaPoints points;
  points.col(0) = state_;
  for (int i = 0; i < kStateSize; ++i)
  {
    points.col(1 + i) = state_ + spread.col(i);
    points.col(1 + kStateSize + i) = state_ - spread.col(i);
  }
  return points;
}

void UnscentedKalmanFilter::predict(double dt)
{
  if (!(dt > 0.0) || !std::isfinite(dt))
    return;
  SigmaPoints points = sigmaPoints();
  State mean = State::Zero();
  for (int i = 0; i < kSigmaPoints; ++i)
  {
    points.col(i) = motionModel(points.col(i), dt);
    mean += mean_weights_[i] * points.col(i);
  }
  Covariance covariance = processNoise(dt);
  for (int i = 0; i < kSigmaPoints; ++i)
  {
    const State d = points.col(i) - mean;
    covariance += covariance_weights_[i] * d * d.transpose();
  }
  state_ = mean;
  covariance_ = covariance;
  makeCovarianceSafe();
}

UnscentedKalmanFilter::MeasurementPrediction UnscentedKalmanFilter::predictMeasurement(double lag) const
{
  MeasurementPrediction prediction;
  prediction.lag = (lag > 0.0 && std::isfinite(lag)) ? lag : 0.0;
  const SigmaPoints points = sigmaPoints();
  Eigen::Matrix<double, kMeasurementSize, kSigmaPoints> measured;
  Measurement mean = Measurement::Zero();
  for (int i = 0; i < kSigmaPoints; ++i)
  {
    measured.col(i) = measurementModel(motionModel(points.col(i), -prediction.lag));
    mean += mean_weights_[i] * measured.col(i);
  }
  // A lagged detection also carries the process noise between its time and the filter's.
  MeasurementCovariance covariance = measurementNoise();
  if (prediction.lag > 0.0)
    covariance += processNoise(prediction.lag).topLeftCorner<kMeasurementSize, kMeasurementSize>();
  CrossCovariance cross = CrossCovariance::Zero();
  for (int i = 0; i < kSigmaPoints; ++i)
  {
    const Measurement dz = measured.col(i) - mean;
    covariance += covariance_weights_[i] * dz * dz.transpose();
    cross += covariance_weights_[i] * (points.col(i) - state_) * dz.transpose();
  }
  covariance = symmetrized<kMeasurementSize>(covariance);
  for (int i = 0; i < kMeasurementSize; ++i)
    covariance(i, i) = std::max(covariance(i, i), kMinVariance);
  prediction.mean = mean;
  prediction.covariance = covariance;
  prediction.cross_covariance = cross;
  const double det = covariance.determinant();
  if (det > 0.0 && std::isfinite(det))
  {
    prediction.information = covariance.inverse();
    prediction.log_det_covariance = std::log(det);
  }
  else
  {
    // Not invertible despite the floor (a huge or NaN covariance): treat the axes as independent.
    prediction.information.setZero();
    prediction.log_det_covariance = 0.0;
    for (int i = 0; i < kMeasurementSize; ++i)
    {
      const double v = std::isfinite(covariance(i, i)) ? covariance(i, i) : 1e12;
      prediction.information(i, i) = 1.0 / v;
      prediction.log_det_covariance += std::log(v);
    }
  }
  return prediction;
}

void UnscentedKalmanFilter::update(const Measurement& z, const MeasurementPrediction& prediction)
{
  if (!z.allFinite())
    return;
  const CrossCovariance gain = prediction.cross_covariance * prediction.information;
  const State corrected = state_ + gain * (z - prediction.mean);
  const Covariance covariance = covariance_ - gain * prediction.covariance * gain.transpose();
  if (!corrected.allFinite() || !covariance.allFinite())
    return;
  state_ = corrected;
  covariance_ = covariance;
  makeCovarianceSafe();
}

void UnscentedKalmanFilter::makeCovarianceSafe()
{
  if (!state_.allFinite())
    state_ = state_.unaryExpr([](double v) { return std::isfinite(v) ? v : 0.0; });
  covariance_ = symmetrized<kStateSize>(covariance_);
  for (int i = 0; i < kStateSize; ++i)
    if (!std::isfinite(covariance_(i, i)) || covariance_(i, i) < kMinVariance)
      covariance_(i, i) = std::isfinite(covariance_(i, i)) ? kMinVariance : 1e6;
  if (!covariance_.allFinite())
  {
    const Eigen::Matrix<double, kStateSize, 1> diagonal = covariance_.diagonal();
    covariance_ = diagonal.asDiagonal();
  }
}
}  // namespace rgbd_people_tracking
