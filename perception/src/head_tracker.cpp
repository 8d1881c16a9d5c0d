#include "head_tracker.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "head_thinning.hpp"
#include "sonopath/core/so3.hpp"

namespace sonopath::perception {

namespace {

using core::skew;

// The grid's cells are capped so that its table can be reserved up front; a cloud larger than this many
// cells across gets coarser ones.
constexpr std::size_t kMaxCells = std::size_t{1} << 16;
constexpr std::size_t kNormalPoints = 20000;  // normals from at most this many of the head's points
// A reference point needs this many neighbours for its normal; one whose neighbours' centroid lies further
// off than this share of the radius is on an edge, one seen at a larger angle than this cosine's from its
// normal grazes the view.
constexpr int kMinNormalNeighbours = 6;
constexpr double kMaxEdgeOffset = 0.35, kMinViewCosine = 0.3;
// A step this small ends the registration: far below what the depth's noise lets it resolve.
constexpr double kConvergedRad = 1e-5, kConvergedM = 1e-5;
// The head's last motion is extrapolated over at most this many times its own duration.
constexpr double kMaxExtrapolation = 2.0;

}  // namespace

namespace detail {

void thin(const Cloud& cloud, std::size_t max_points, std::vector<Eigen::Vector3d>& out) {
  out.clear();
  const std::size_t stride = std::max<std::size_t>(1, (cloud.size() + max_points - 1) / max_points);
  for (std::size_t i = 0; i < cloud.size() && out.size() < max_points; i += stride) {
    const Eigen::Vector3d p = cloud[i].getVector3fMap().cast<double>();
    if (p.allFinite()) out.push_back(p);
  }
}

}  // namespace detail

using detail::kHeadNormalRadius_m;
using detail::thin;

void placeHeadCrop(const Body& patient, const PerceptionConfig& c, CylinderCrop& crop) {
  const Eigen::Vector3d head = patient.joint(JointId::kHead), spine = head - patient.joint(JointId::kNeck);
  const Eigen::Vector3d x =
      spine.norm() > 1e-6 ? Eigen::Vector3d(spine.normalized()) : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d y = x.unitOrthogonal();
  crop.frame.origin_m = head;
  crop.frame.rotation.col(0) = x;
  crop.frame.rotation.col(1) = y;
  crop.frame.rotation.col(2) = x.cross(y);
  crop.radius_m = c.head_radius_m;
  crop.x_min_m = -c.head_below_m;
  crop.x_max_m = c.head_above_m;
  crop.exclusion_radius_m = c.hand_exclusion_m;
}

HeadTracker::HeadTracker(const PerceptionConfig& config) : config_(config) {
  const auto ref = static_cast<std::size_t>(config_.head_reference_points);
  reference_.reserve(ref);
  normal_.reserve(kNormalPoints);
  ref_normals_.reserve(ref);
  ref_usable_.reserve(ref);
  moving_.reserve(static_cast<std::size_t>(config_.head_moving_points));
}

void HeadTracker::reset() {
  has_reference_ = false;
  misses_ = 0;
  has_motion_ = false;
}

void HeadTracker::Grid::reserve(std::size_t n) {
  points.reserve(n);
  order.reserve(n);
  start.reserve(kMaxCells + 1);
}

std::size_t HeadTracker::Grid::cellOf(const Eigen::Vector3i& c) const {
  return (static_cast<std::size_t>(c.z()) * static_cast<std::size_t>(size.y()) +
          static_cast<std::size_t>(c.y())) *
             static_cast<std::size_t>(size.x()) +
         static_cast<std::size_t>(c.x());
}

template <typename Visit>
void HeadTracker::Grid::forEachNear(const Eigen::Vector3d& p, Visit visit) const {
  const Eigen::Vector3d g = (p - origin) / cell_m;
  if (!g.allFinite() || size.prod() == 0) return;
  const Eigen::Vector3i centre = g.array().floor().cast<int>();
  const double radius2 = cell_m * cell_m;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const Eigen::Vector3i c = centre + Eigen::Vector3i(dx, dy, dz);
        if ((c.array() < 0).any() || (c.array() >= size.array()).any()) continue;
        const std::size_t cell = cellOf(c);
        for (int k = start[cell]; k < start[cell + 1]; ++k) {
          const int i = order[static_cast<std::size_t>(k)];
          const double d2 = (points[static_cast<std::size_t>(i)] - p).squaredNorm();
          if (d2 <= radius2) visit(i, d2);
        }
      }
}

int HeadTracker::Grid::nearest(const Eigen::Vector3d& p) const {
  int best = -1;
  double best_d2 = cell_m * cell_m;
  forEachNear(p, [&](int i, double d2) {
    if (d2 < best_d2) best_d2 = d2, best = i;
  });
  return best;
}

void HeadTracker::Grid::build(double cell) {
  size.setZero();
  start.assign(1, 0);
  order.clear();
  if (points.empty()) return;
  Eigen::Vector3d lo = points.front(), hi = lo;
  for (const auto& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  cell_m = cell;
  const auto cells = [&] { return Eigen::Vector3i(((hi - lo) / cell_m).array().floor().cast<int>() + 1); };
  while (cells().cast<double>().prod() > static_cast<double>(kMaxCells)) cell_m *= 1.25;
  origin = lo;
  size = cells();
  const auto n = static_cast<std::size_t>(size.prod());
  const auto cellOfPoint = [&](const Eigen::Vector3d& p) {
    return cellOf(((p - lo) / cell_m).array().floor().cast<int>().min(size.array() - 1));
  };
  // Counting sort by cell: counts, their prefix sums (each cell's first slot), the points placed.
  start.assign(n + 1, 0);
  for (const auto& p : points) ++start[cellOfPoint(p) + 1];
  for (std::size_t c = 0; c < n; ++c) start[c + 1] += start[c];
  order.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    order[static_cast<std::size_t>(start[cellOfPoint(points[i])]++)] = static_cast<int>(i);
  // Placing advanced each cell's start to the next one's: shifted back.
  for (std::size_t c = n; c-- > 0;) start[c + 1] = start[c];
  start[0] = 0;
}

void HeadTracker::takeReference(const Cloud& head) {
  thin(head, static_cast<std::size_t>(config_.head_reference_points), reference_.points);
  reference_.build(config_.head_correspondence_m);
  thin(head, kNormalPoints, normal_.points);
  normal_.build(kHeadNormalRadius_m);
  ref_normals_.clear();
  ref_usable_.clear();
  for (const auto& p : reference_.points) {
    // The neighbours within the radius: the plane's normal is their covariance's least eigenvector.
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d outer = Eigen::Matrix3d::Zero();
    int n = 0;
    normal_.forEachNear(p, [&](int i, double) {
      const Eigen::Vector3d& q = normal_.points[static_cast<std::size_t>(i)];
      sum += q;
      outer += q * q.transpose();
      ++n;
    });
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    bool usable = n >= kMinNormalNeighbours;
    if (usable) {
      const Eigen::Vector3d mean = sum / n;
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(outer / n - mean * mean.transpose());
      normal = eig.eigenvectors().col(0);
      if (normal.dot(p) > 0) normal = -normal;  // toward the camera, at the origin
      // The surface's edge in this view (its neighbours to one side) and where the view grazes it: as the
      // head turns, points beyond them come into view that the reference lacks; matched to the edge, they
      // would hold the rotation back, so a match there is none (Turk and Levoy's boundary rule).
      usable = (mean - p).norm() <= kMaxEdgeOffset * normal_.cell_m &&
               -normal.dot(p.normalized()) >= kMinViewCosine;
    }
    ref_normals_.push_back(normal);
    ref_usable_.push_back(usable);
  }
  has_reference_ = !reference_.points.empty();
}
std::optional<HeadRegistration> HeadTracker::registerToReference(const Cloud& moving,
                                                                 const HeadRegistration& guess) {
  if (!has_reference_) return std::nullopt;
  thin(moving, static_cast<std::size_t>(config_.head_moving_points), moving_);
  if (moving_.empty()) return std::nullopt;
  const double scale = config_.head_residual_scale_m;
  HeadRegistration r = guess;
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  using Mat6 = Eigen::Matrix<double, 6, 6>;
  Mat6 a;
  Vec6 b;
  double sum_we2 = 0, sum_w = 0;
  // One pass at the current pose: the normal equations of the point-to-plane residuals (robust Cauchy
  // weights), linearised about the moved points' centroid (well conditioned, unlike the camera's origin).
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  const auto pass = [&] {
    a.setZero();
    b.setZero();
    sum_we2 = sum_w = 0;
    r.matched = 0;
    centre.setZero();
    for (const auto& p : moving_) centre += r.rotation * p + r.translation_m;
    centre /= static_cast<double>(moving_.size());
    for (const auto& p : moving_) {
      const Eigen::Vector3d q = r.rotation * p + r.translation_m;
      const int i = reference_.nearest(q);
      if (i < 0 || !ref_usable_[static_cast<std::size_t>(i)]) continue;
      const Eigen::Vector3d& n = ref_normals_[static_cast<std::size_t>(i)];
      const double e = n.dot(q - reference_.points[static_cast<std::size_t>(i)]);
      const double w = 1.0 / (1.0 + (e / scale) * (e / scale));
      Vec6 j;
      j << (q - centre).cross(n), n;
      a += w * j * j.transpose();
      b += w * e * j;
      sum_we2 += w * e * e;
      sum_w += w;
      ++r.matched;
    }
  };
  // Gauss–Newton with the matches renewed every step. About a round head's own axis the surface barely
  // constrains the turn and the steps wander by a fraction of a degree as the matches change; the fit's σ
  // and the floor cover that (docs/conventions.md). Damping them (Levenberg–Marquardt) was tried: steps
  // taken back on a cost that jumps as the matches change leave the turn short.
  for (int it = 0; it < config_.head_iterations; ++it) {
    pass();
    if (r.matched < 6) return std::nullopt;
    const Vec6 step = -a.ldlt().solve(b);
    if (!step.allFinite()) return std::nullopt;
    const Eigen::Matrix3d turn = core::quaternionFromRotationVector(step.head<3>()).toRotationMatrix();
    r.rotation = turn * r.rotation;
    r.translation_m = turn * (r.translation_m - centre) + centre + step.tail<3>();
    if (step.head<3>().norm() < kConvergedRad && step.tail<3>().norm() < kConvergedM) break;
  }
  pass();
  if (r.matched < std::max(6, config_.head_min_points) ||
      r.matched < config_.head_min_matched_fraction * static_cast<double>(moving_.size()))
    return std::nullopt;
  r.rms_m = std::sqrt(sum_we2 / sum_w);
  if (!(r.rms_m <= config_.head_max_rms_m)) return std::nullopt;
  // The rotation's covariance from the fit: σ² (JᵀWJ)⁻¹, σ² from the weighted residuals.
  const double sigma2 = sum_we2 / std::max(1.0, sum_w - 6.0);
  const Mat6 cov = sigma2 * a.ldlt().solve(Mat6::Identity());
  r.rotation_covariance_rad2 = cov.topLeftCorner<3, 3>();
  if (!r.rotation_covariance_rad2.allFinite()) return std::nullopt;
  return r;
}

std::optional<HeadRotation> HeadTracker::track(const Cloud& head, std::int64_t timestamp_usec) {
  const auto miss = [&]() -> std::optional<HeadRotation> {
    if (++misses_ > config_.head_max_misses) has_reference_ = false;
    has_motion_ = false;
    return std::nullopt;
  };
  const double floor2 = config_.head_rotation_floor_rad * config_.head_rotation_floor_rad;
  HeadRotation out;
  if (static_cast<int>(head.size()) < config_.head_min_points) return miss();
  if (!has_reference_) {
    takeReference(head);
    if (static_cast<int>(reference_.points.size()) < config_.head_min_points) {
      has_reference_ = false;
      return miss();
    }
    ++reference_id_;
    base_.setIdentity();
    last_ = {};
    misses_ = 0;
    last_usec_ = timestamp_usec;
    out.reference = reference_id_;
    out.covariance_rad2 = floor2 * Eigen::Matrix3d::Identity();
    return out;
  }
  // Start from the last registration moved on by the head's last motion, kept up for this frame's interval.
  HeadRegistration guess = last_;
  const double dt_s = 1e-6 * static_cast<double>(timestamp_usec - last_usec_);
  if (has_motion_ && dt_s > 0 && motion_s_ > 0) {
    const double share = std::min(dt_s / motion_s_, kMaxExtrapolation);
    const Eigen::AngleAxisd turn(motion_rotation_);
    const Eigen::Matrix3d r = Eigen::AngleAxisd(share * turn.angle(), turn.axis()).toRotationMatrix();
    guess.translation_m = last_.rotation * (share * motion_translation_m_) + last_.translation_m;
    guess.rotation = last_.rotation * r;
  }
  const auto reg = registerToReference(head, guess);
  if (!reg) return miss();
  // This frame's points to the last frame's: the last registration undone after this one.
  const Eigen::Matrix3d last_inverse = last_.rotation.transpose();
  motion_rotation_ = last_inverse * reg->rotation;
  motion_translation_m_ = last_inverse * (reg->translation_m - last_.translation_m);
  motion_s_ = dt_s;
  has_motion_ = dt_s > 0;
  last_usec_ = timestamp_usec;
  misses_ = 0;
  out.reference = reference_id_;
  out.points = reg->matched;
  out.rms_m = reg->rms_m;
  const Eigen::Matrix3d cov = base_ * reg->rotation_covariance_rad2 * base_.transpose();
  if (Eigen::AngleAxisd(reg->rotation).angle() > config_.head_renew_rad) {
    // Turned far from the reference: this frame becomes the next, linked to it by this registration,
    // whose error every later frame now shares.
    base_ = base_ * reg->rotation;
    takeReference(head);
    last_ = {};
    out.to_reference = base_;
    out.covariance_rad2 = floor2 * Eigen::Matrix3d::Identity();
    out.renewal_covariance_rad2 = cov + floor2 * Eigen::Matrix3d::Identity();
    return out;
  }
  last_ = *reg;
  out.to_reference = base_ * reg->rotation;
  out.covariance_rad2 = cov + floor2 * Eigen::Matrix3d::Identity();
  return out;
}

}  // namespace sonopath::perception
