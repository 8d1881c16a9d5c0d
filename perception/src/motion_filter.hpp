#pragma once
// A 3-vector and its rate, Kalman-filtered under white acceleration (continuous: the rate's variance grows by
// q·dt, q = a²·1 s for an RMS acceleration a), measured through any linear view of the vector; and the
// fixed-interval (Rauch–Tung–Striebel) smoother over the steps it recorded. Fixed-size, no allocation.
// Optionally `Biases` more states, each a random walk (variance growing by q_b·dt) that measurements may add
// to what they see of the vector: a sensor's offset learned alongside it.

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace sonopath::perception::detail {

template <int Biases>
class BasicMotionFilter {
 public:
  static constexpr int kDim = 6 + Biases;
  using Vec = Eigen::Matrix<double, kDim, 1>;
  using Mat = Eigen::Matrix<double, kDim, kDim>;
  using BiasMat = Eigen::Matrix<double, Biases, Biases>;

  // What the smoother needs of one step: the prior (after the prediction), the posterior, the transition.
  struct Step {
    Vec prior_x, post_x;
    Mat prior_p, post_p;
    double dt = 0;
    bool start = false;  // the first step of a run: nothing before it is smoothed into it
  };

  void start(const Eigen::Vector3d& value, const Eigen::Matrix3d& value_cov, const Eigen::Matrix3d& rate_cov,
             const BiasMat& bias_cov = BiasMat::Zero()) {
    x_.setZero();
    x_.template head<3>() = value;
    p_.setZero();
    p_.template topLeftCorner<3, 3>() = value_cov;
    p_.template block<3, 3>(3, 3) = rate_cov;
    p_.template bottomRightCorner<Biases, Biases>() = bias_cov;
    step_ = {x_, x_, p_, p_, 0.0, true};
  }

  // accel_density: q per direction (m²/s³ for a position); bias_density: the biases' q_b.
  void predict(double dt, const Eigen::Matrix3d& accel_density,
               const BiasMat& bias_density = BiasMat::Zero()) {
    const Mat f = transition(dt);
    Mat q = Mat::Zero();
    q.template topLeftCorner<6, 6>() << dt * dt * dt / 3 * accel_density, dt * dt / 2 * accel_density,
        dt * dt / 2 * accel_density, dt * accel_density;
    q.template bottomRightCorner<Biases, Biases>() = dt * bias_density;
    x_ = f * x_;
    p_ = f * p_ * f.transpose() + q;
    step_ = {x_, x_, p_, p_, dt, false};
  }

  // z = h·value + h_bias·biases + noise of covariance r.
  template <int K>
  void update(const Eigen::Matrix<double, K, 3>& h, const Eigen::Matrix<double, K, 1>& z,
              const Eigen::Matrix<double, K, K>& r,
              const Eigen::Matrix<double, K, Biases>& h_bias = Eigen::Matrix<double, K, Biases>::Zero()) {
    Eigen::Matrix<double, K, kDim> hx = Eigen::Matrix<double, K, kDim>::Zero();
    hx.template leftCols<3>() = h;
    hx.template rightCols<Biases>() = h_bias;
    const Eigen::Matrix<double, K, K> s = hx * p_ * hx.transpose() + r;
    const Eigen::Matrix<double, kDim, K> k = p_ * hx.transpose() * s.inverse();
    x_ += k * (z - hx * x_);
    const Mat i_kh = Mat::Identity() - k * hx;
    p_ = i_kh * p_ * i_kh.transpose() + k * r * k.transpose();  // Joseph form: stays symmetric, positive
    step_.post_x = x_;
    step_.post_p = p_;
  }
  void update(const Eigen::Vector3d& z, const Eigen::Matrix3d& r) {
    update<3>(Eigen::Matrix3d::Identity(), z, r);
  }

  Eigen::Vector3d value() const { return x_.template head<3>(); }
  const Vec& state() const { return x_; }
  Eigen::Matrix3d valueCovariance() const { return p_.template topLeftCorner<3, 3>(); }
  const Step& step() const { return step_; }

  // Smooths a run of steps in place (their post_x/post_p become the smoothed ones), newest last. A step
  // marked start cuts the run: what precedes it is smoothed on its own.
  template <typename Steps, typename Get>
  static void smooth(Steps& steps, Get get) {
    for (std::size_t k = steps.size(); k-- > 1;) {
      Step& next = get(steps[k]);
      if (next.start) continue;
      Step& cur = get(steps[k - 1]);
      const Mat c = cur.post_p * transition(next.dt).transpose() * next.prior_p.ldlt().solve(Mat::Identity());
      cur.post_x += c * (next.post_x - next.prior_x);
      cur.post_p += c * (next.post_p - next.prior_p) * c.transpose();
    }
  }

 private:
  static Mat transition(double dt) {
    Mat f = Mat::Identity();
    f.template block<3, 3>(0, 3).diagonal().setConstant(dt);
    return f;
  }

  Vec x_ = Vec::Zero();
  Mat p_ = Mat::Identity();
  Step step_;
};

using MotionFilter = BasicMotionFilter<0>;

}  // namespace sonopath::perception::detail
