#pragma once
// The fast path from the neck cloud to the trajectory (perception.method = fast), for the live loop: instead
// of smoothing every point (PCL MLS), meshing and slicing the whole neck (CGAL), fit the skin only where the
// trajectory needs it. In the scan frame's cylindrical coordinates (x along the neck, arc length s = r̄·θ
// from the +y side, radius r from the x-axis) the skin is a height field r(x, s). At each trajectory abscissa
// x_i a weighted least-squares fit of r over a window (u, v) = ((x − x_i)/w_x, s/w_s) — MLS with its
// reference plane fixed to the scan line — gives the skin point (x_i, r, 0) and the inward normal from the
// fit's slopes. The window is wide in s so that it bridges the strip the probe and arm hide on the scan
// line: the skin beside the probe carries the fit across, one-sided if need be, up to fast_max_gap_m from the
// nearest measured point. Over that width the neck's cross-section is no quadratic in s about the skeleton's
// axis, so where the skin is measured on both sides of the scan line close to it the fit is quadratic in u
// and cubic in v (1, u, v, u², uv, v², v³, uv²): with a quadratic alone the slopes, hence the normals, came
// out 2° off; with these terms they are as good as the reference's. Across a hidden strip or from one side
// the cubic extrapolates wildly, and the quadratic (the first six terms) is fitted instead.
//
// Every point is visited a few times per frame, not once per abscissa: the points are binned into columns
// along x (w_x/5 wide) holding the moments of the normal equations, weighted in s by each point's own
// (1 − v²)²; each abscissa sums the columns in its window weighted by (1 − u²)² at the column's centre and
// shifts the sum to its own origin. Outliers are reweighted on the points: each is tested against the fit of
// its nearest abscissa and left out of (or put back into) its column's moments, three passes (beyond
// max(2.5σ, 1.5 mm) outside the skin, twice that inside it, since the probe, fingers and hair stand outside).
// The buffers are sized once and reused: fit() allocates nothing unless the crop outgrows them.

#include <Eigen/Core>
#include <array>
#include <vector>

#include "sonopath/core/scan_frame.hpp"
#include "sonopath/perception/perception_config.hpp"
#include "sonopath/perception/recording.hpp"
#include "trajectory_builder.hpp"

namespace sonopath::perception {

class ScanLineFit {
 public:
  static constexpr int kBasisSize = 8;
  using Coefficients = Eigen::Matrix<double, kBasisSize, 1>;

  explicit ScanLineFit(const PerceptionConfig& config);

  // Room for this many neck points without allocating.
  void reserve(std::size_t points);

  // `neck` in the frame's parent (camera) frame, e.g. CylinderCrop::apply's output, into `out` (cleared
  // first). Invalid, with the first abscissa that failed and why, unless every trajectory point is measured
  // well enough.
  void fit(const Cloud& neck, const core::ScanFrame& frame, BuiltTrajectory& out);

  // fit()'s two stages, apart for the benchmarks. bin: the +y half into the columns; false, with `out`'s
  // reason set, when too little lies near the scan line. solve: the fits, the reweighting and the trajectory.
  [[nodiscard]] bool bin(const Cloud& neck, const core::ScanFrame& frame, BuiltTrajectory& out);
  void solve(const core::ScanFrame& frame, BuiltTrajectory& out);

 private:
  // Moments of one column: Σw ξ^a v^b (a ≤ 4, b ≤ 6) for the normal matrix, Σw ρ ξ^a v^b (a ≤ 2, b ≤ 3) for
  // its right-hand side and Σw ρ², where ξ = (x − x_ref)/w_x, ρ = r − r̄ and w = (1 − v²)².
  static constexpr int kGram = 5 * 7, kRhs = 3 * 4, kMoments = kGram + kRhs + 1;
  struct Column {
    std::array<double, kMoments> m{};
    int points = 0;        // inliers, unweighted
    bool changed = false;  // by the last reweighting
    // The points nearest the scan line on either side: the largest v < 0 (−2 for none), the least v ≥ 0.
    double v_below = -2, v_above = 2;
  };
  struct Sample {
    double x, v, rho, w;  // abscissa (m), s/w_s, r − r̄ (m), the weight in s
    double u;             // (x − x_nearest)/w_x
    int column, nearest;  // its column and nearest trajectory abscissa
    bool inlier;
  };
  struct AbscissaFit {
    Coefficients c = Coefficients::Zero();
    double rms_m = 0;
    int points = 0;
    bool solved = false;
    bool cubic = false;
  };

  void accumulate(const Sample& p, double sign);
  void fitAbscissa(int i);
  bool reweight();  // true when some point changed sides; marks the columns it changed
  bool windowChanged(int i) const;
  double nearestGap(int i) const;
  double columnCentre(int c) const { return x_lo_m_ + (c + 0.5) * column_m_; }
  // The columns whose centres lie within the window of abscissa i (maybe with zero weight at the ends).
  std::pair<int, int> windowColumns(int i) const;

  PerceptionConfig config_;
  double column_m_, x_lo_m_, x_ref_m_;
  double r_bar_m_ = 0;
  std::vector<Sample> samples_;
  std::vector<double> radii_;  // scratch for r̄
  std::vector<Column> columns_;
  std::vector<AbscissaFit> fits_;
  std::vector<Eigen::Vector2d> column_nearest_;  // per column: (x, s) of the inlier nearest the scan line
};

// One-off convenience: a fresh ScanLineFit's result.
BuiltTrajectory fitScanLine(const Cloud& neck, const core::ScanFrame& frame, const PerceptionConfig& config);

}  // namespace sonopath::perception
