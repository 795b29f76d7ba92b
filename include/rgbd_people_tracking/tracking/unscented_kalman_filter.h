// Unscented Kalman filter of one person on the floor: state (x, y, vx, vy), constant-velocity
// motion with white acceleration noise, position measurements. Time is seconds (double).
//
// The model is linear, so a UKF gives the Kalman filter's answer; it is a UKF anyway (the paper's
// choice) so that other motion or measurement models drop in, and because one measurement model here
// is not a plain matrix: a detection taken `lag` seconds before the filter's time is predicted
// through the motion model run backwards (retrodiction), which handles late frames from another
// sensor without rolling the filter back.
#pragma once

#include <Eigen/Core>

namespace rgbd_people_tracking
{
// Merwe's scaled sigma points. alpha = 1, kappa = 0 gives no negative weight (W0 = 0 for the mean),
// better conditioned than the textbook alpha = 1e-3, whose centre weight is about -1e6.
struct SigmaPointParams
{
  double alpha = 1.0;
  double beta = 2.0;  // 2 is optimal for Gaussian priors
  double kappa = 0.0;
};

class UnscentedKalmanFilter
{
public:
  static constexpr int kStateSize = 4;
  static constexpr int kMeasurementSize = 2;
  static constexpr int kSigmaPoints = 2 * kStateSize + 1;
  using State = Eigen::Matrix<double, kStateSize, 1>;
  using Covariance = Eigen::Matrix<double, kStateSize, kStateSize>;
  using Measurement = Eigen::Matrix<double, kMeasurementSize, 1>;
  using MeasurementCovariance = Eigen::Matrix<double, kMeasurementSize, kMeasurementSize>;
  using CrossCovariance = Eigen::Matrix<double, kStateSize, kMeasurementSize>;

  // What the filter expects of a measurement, computed once and reused for gating and the update.
  struct MeasurementPrediction
  {
    Measurement mean = Measurement::Zero();
    MeasurementCovariance covariance = MeasurementCovariance::Identity();   // innovation covariance S
    MeasurementCovariance information = MeasurementCovariance::Identity();  // S^-1
    CrossCovariance cross_covariance = CrossCovariance::Zero();             // state-measurement
    double log_det_covariance = 0.0;
    double lag = 0.0;

    double mahalanobisSquared(const Measurement& z) const;
  };

  // process_noise_acceleration: sigma of the white acceleration (m/s^2, spectral density sigma^2);
  // measurement_noise: sigma of a detection's position on each axis (m).
  UnscentedKalmanFilter(double process_noise_acceleration = 1.0, double measurement_noise = 0.1,
                        const SigmaPointParams& sigma_points = SigmaPointParams());

  void setNoise(double process_noise_acceleration, double measurement_noise);
  void initialize(const Eigen::Vector2d& position, double position_sigma, double velocity_sigma);
  void initialize(const State& state, const Covariance& covariance);

  // Moves the filter forward by dt seconds (dt <= 0 does nothing: use a lagged measurement instead).
  void predict(double dt);

  // The measurement expected for a detection taken `lag` >= 0 seconds before the filter's time.
  MeasurementPrediction predictMeasurement(double lag = 0.0) const;

  // Kalman update with a prediction from predictMeasurement() on the current state.
  void update(const Measurement& z, const MeasurementPrediction& prediction);
  void update(const Measurement& z, double lag = 0.0) { update(z, predictMeasurement(lag)); }

  const State& state() const { return state_; }
  const Covariance& covariance() const { return covariance_; }
  Eigen::Vector2d position() const { return state_.head<2>(); }
  Eigen::Vector2d velocity() const { return state_.tail<2>(); }

  // The motion and measurement models and the process noise they accumulate over dt.
  static State motionModel(const State& x, double dt);
  static Measurement measurementModel(const State& x);
  Covariance processNoise(double dt) const;
  MeasurementCovariance measurementNoise() const;

private:
  using SigmaPoints = Eigen::Matrix<double, kStateSize, kSigmaPoints>;
  SigmaPoints sigmaPoints() const;
  void makeCovarianceSafe();

  double acceleration_variance_;
  double measurement_variance_;
  double lambda_;
  double mean_weights_[kSigmaPoints];
  double covariance_weights_[kSigmaPoints];
  State state_ = State::Zero();
  Covariance covariance_ = Covariance::Identity();
};
}  // namespace rgbd_people_tracking
