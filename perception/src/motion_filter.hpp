#pragma once
// A 3-vector and its rate, Kalman-filtered under white acceleration (continuous: the rate's variance grows by
// q·dt, q = a²·1 s for an RMS acceleration a), measured through any linear view of the vector; and the
// fixed-interval (Rauch–Tung–Striebel) smoother over the steps it recorded. Fixed-size, no allocation.

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace sonopath::perception::detail {

class MotionFilter {
 public:
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  using Mat6 = Eigen::Matrix<double, 6, 6>;

  // What the smoother needs of one step: the prior (after the prediction), the posterior, the transition.
  struct Step {
    Vec6 prior_x, post_x;
    Mat6 prior_p, post_p;
    double dt = 0;
    bool start = false;  // the first step of a run: nothing before it is smoothed into it
  };

  void start(const Eigen::Vector3d& value, const Eigen::Matrix3d& value_cov,
             const Eigen::Matrix3d& rate_cov) {
    x_.setZero();
    x_.head<3>() = value;
    p_.setZero();
    p_.topLeftCorner<3, 3>() = value_cov;
    p_.bottomRightCorner<3, 3>() = rate_cov;
    step_ = {x_, x_, p_, p_, 0.0, true};
  }

  // accel_density: q per direction (m²/s³ for a position).
  void predict(double dt, const Eigen::Matrix3d& accel_density) {
    Mat6 f = Mat6::Identity();
    f.topRightCorner<3, 3>().diagonal().setConstant(dt);
    Mat6 q;
    q << dt * dt * dt / 3 * accel_density, dt * dt / 2 * accel_density, dt * dt / 2 * accel_density,
        dt * accel_density;
    x_ = f * x_;
    p_ = f * p_ * f.transpose() + q;
    step_ = {x_, x_, p_, p_, dt, false};
  }

  // z = h·value + noise of covariance r.
  template <int K>
  void update(const Eigen::Matrix<double, K, 3>& h, const Eigen::Matrix<double, K, 1>& z,
              const Eigen::Matrix<double, K, K>& r) {
    const Eigen::Matrix<double, K, 6> hx =
        (Eigen::Matrix<double, K, 6>() << h, Eigen::Matrix<double, K, 3>::Zero()).finished();
    const Eigen::Matrix<double, K, K> s = hx * p_ * hx.transpose() + r;
    const Eigen::Matrix<double, 6, K> k = p_ * hx.transpose() * s.inverse();
    x_ += k * (z - hx * x_);
    const Mat6 i_kh = Mat6::Identity() - k * hx;
    p_ = i_kh * p_ * i_kh.transpose() + k * r * k.transpose();  // Joseph form: stays symmetric, positive
    step_.post_x = x_;
    step_.post_p = p_;
  }
  void update(const Eigen::Vector3d& z, const Eigen::Matrix3d& r) {
    update<3>(Eigen::Matrix3d::Identity(), z, r);
  }

  Eigen::Vector3d value() const { return x_.head<3>(); }
  Eigen::Matrix3d valueCovariance() const { return p_.topLeftCorner<3, 3>(); }
  const Step& step() const { return step_; }

  // Smooths a run of steps in place (their post_x/post_p become the smoothed ones), newest last. A step
  // marked start cuts the run: what precedes it is smoothed on its own.
  template <typename Steps, typename Get>
  static void smooth(Steps& steps, Get get) {
    for (std::size_t k = steps.size(); k-- > 1;) {
      Step& next = get(steps[k]);
      if (next.start) continue;
      Step& cur = get(steps[k - 1]);
      Mat6 f = Mat6::Identity();
      f.topRightCorner<3, 3>().diagonal().setConstant(next.dt);
      const Mat6 c = cur.post_p * f.transpose() * next.prior_p.ldlt().solve(Mat6::Identity());
      cur.post_x += c * (next.post_x - next.prior_x);
      cur.post_p += c * (next.post_p - next.prior_p) * c.transpose();
    }
  }

 private:
  Vec6 x_ = Vec6::Zero();
  Mat6 p_ = Mat6::Identity();
  Step step_;
};

}  // namespace sonopath::perception::detail
