#include "sph/soil/wall_stress.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Dense>

namespace caisson::sph {

std::vector<WallStressSample> sample_wall_stress(const SoilPhase<2>& soil, const CellGrid<2>& grid,
                                                 const CellList<2>& cells,
                                                 const WendlandC2<2>& kernel, const Vec<2>& a,
                                                 const Vec<2>& b, const Vec<2>& normal,
                                                 double spacing, const Occluder<2>* occluder,
                                                 const WallStressOptions& options) {
  if (!(spacing > 0))
    throw std::invalid_argument("sample_wall_stress: spacing must be positive");
  if (!(std::abs(normal.norm() - 1.0) < 1e-9))
    throw std::invalid_argument("sample_wall_stress: the normal must be a unit vector");
  std::vector<WallStressSample> samples;
  const Vec<2> ab = b - a;
  const double length = ab.norm();
  if (!(length > 0) || soil.size() == 0)
    return samples;
  const Vec<2> tangent = ab / length;
  const int n_points = std::max(1, static_cast<int>(std::ceil(length / spacing - 1e-9)));
  const double step = length / n_points;
  const bool occlude = occluder != nullptr && !occluder->empty();
  const double lift = 1e-6 * kernel.h();
  for (int k = 0; k < n_points; ++k) {
    const Vec<2> x = a + ((k + 0.5) * step) * tangent + options.offset * normal;
    const Vec<2> x_test = x + lift * normal;
    // Moments of the visible neighbours: Shepard sums and the linear MLS system.
    double sum_w = 0.0, sum_share = 0.0;
    const bool mixture =
        soil.pore_pressure.size() == soil.size() && soil.porosity.size() == soil.size();
    Tensor3 sum_sigma = Tensor3::Zero();
    Eigen::Matrix3d moments = Eigen::Matrix3d::Zero();
    struct Term {
      Vec<2> r;
      double vw;
      std::size_t j;
    };
    std::vector<Term> terms;
    for_each_neighbour(grid, cells, x, kernel.support2(),
                       [&](int jj, const Vec<2>& xij, double r2) {
                         const auto j = static_cast<std::size_t>(jj);
                         const Vec<2> r = -xij; // x_j - x
                         if (occlude && occluder->blocked(x_test, soil.x[j]))
                           return;
                         const double vw = soil.m[j] / soil.rho[j] * kernel.w(std::sqrt(r2));
                         if (vw <= 0)
                           return;
                         sum_w += vw;
                         sum_sigma += vw * soil.stress[j];
                         if (mixture)
                           sum_share += vw * (1.0 - soil.porosity[j]) * soil.pore_pressure[j];
                         const Eigen::Vector3d p(1.0, r[0], r[1]);
                         moments += vw * (p * p.transpose());
                         terms.push_back({r, vw, j});
                       });
    if (!(sum_w >= options.min_support))
      continue;
    Tensor3 sigma = sum_sigma / sum_w;
    if (options.interpolation == WallStressInterpolation::linear) {
      // b = M^-1 e1; a singular M (one row of particles) falls back to Shepard.
      const Eigen::FullPivLU<Eigen::Matrix3d> lu(moments);
      if (lu.isInvertible()) {
        const Eigen::Vector3d beta = lu.solve(Eigen::Vector3d(1.0, 0.0, 0.0));
        Tensor3 s = Tensor3::Zero();
        for (const Term& t : terms)
          s += t.vw * (beta[0] + beta[1] * t.r[0] + beta[2] * t.r[1]) * soil.stress[t.j];
        sigma = s;
      }
    }
    const Mat<2> s2 = sigma.topLeftCorner<2, 2>();
    const Vec<2> traction = s2 * normal;
    WallStressSample sample;
    sample.point = x;
    sample.normal_pressure = -normal.dot(traction);
    sample.shear_stress = tangent.dot(traction);
    sample.support = sum_w;
    sample.skeleton_pore_pressure = sum_share / sum_w;
    sample.neighbours = static_cast<int>(terms.size());
    samples.push_back(sample);
  }
  return samples;
}

WallStressBins::WallStressBins(double bin_width, std::size_t bins)
    : width_(bin_width)
    , normal_dt_(bins, 0.0)
    , shear_dt_(bins, 0.0)
    , time_(bins, 0.0) {
  if (!(bin_width > 0) || bins == 0)
    throw std::invalid_argument("WallStressBins: needs a positive bin width and at least a bin");
}

void WallStressBins::add(const std::vector<WallStressSample>& samples,
                         const std::function<double(const Vec<2>&)>& coordinate, double dt) {
  const std::size_t n = time_.size();
  std::vector<double> normal(n, 0.0), shear(n, 0.0);
  std::vector<int> count(n, 0);
  for (const auto& s : samples) {
    const double c = coordinate(s.point);
    if (!(c >= 0))
      continue;
    const auto k = static_cast<std::size_t>(std::floor(c / width_));
    if (k >= n)
      continue;
    normal[k] += s.normal_pressure;
    shear[k] += s.shear_stress;
    ++count[k];
  }
  for (std::size_t k = 0; k < n; ++k)
    if (count[k] > 0) {
      normal_dt_[k] += normal[k] / count[k] * dt;
      shear_dt_[k] += shear[k] / count[k] * dt;
      time_[k] += dt;
    }
}

void WallStressBins::clear() {
  std::fill(normal_dt_.begin(), normal_dt_.end(), 0.0);
  std::fill(shear_dt_.begin(), shear_dt_.end(), 0.0);
  std::fill(time_.begin(), time_.end(), 0.0);
}

double WallStressBins::mean_normal(std::size_t k) const {
  return time_[k] > 0 ? normal_dt_[k] / time_[k] : std::numeric_limits<double>::quiet_NaN();
}

double WallStressBins::mean_shear(std::size_t k) const {
  return time_[k] > 0 ? shear_dt_[k] / time_[k] : std::numeric_limits<double>::quiet_NaN();
}

} // namespace caisson::sph
