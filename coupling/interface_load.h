#pragma once
/// @file
/// What the FE structures (FemStructure, PlateStructure) share between the contact load and the
/// FE solve: the mean of the interface tractions over a sub-cycling interval, and the relaxed
/// displacement update of one solve.  deal.II-free.

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

namespace caisson::coupling {

/// The sum of the interface tractions of the coupling steps since the last solve, and their
/// mean at the solve (Structure/FE/average_loads, Plate/average_loads).
class TractionAverage {
public:
  /// n traction components, nothing summed.
  void reset(std::size_t n) {
    sum_.assign(n, 0.0);
    count_ = 0;
  }
  /// Adds one step's tractions (sized as reset()).
  void add(const std::vector<double>& tractions) {
    for (std::size_t i = 0; i < sum_.size(); ++i)
      sum_[i] += tractions[i];
    ++count_;
  }
  /// The mean of the tractions added since the last call into `mean` (sized as reset()), and
  /// a new interval.  Needs at least one add().
  void take_mean(std::vector<double>& mean) {
    const double scale = 1.0 / count_;
    for (std::size_t i = 0; i < mean.size(); ++i)
      mean[i] = sum_[i] * scale;
    std::fill(sum_.begin(), sum_.end(), 0.0);
    count_ = 0;
  }

  /// Restart: the sums and the number of steps summed, and their inverse.
  const std::vector<double>& sum() const { return sum_; }
  int count() const { return count_; }
  void restore(std::vector<double> sum, int count) {
    sum_ = std::move(sum);
    count_ = count;
  }

private:
  std::vector<double> sum_;
  int count_ = 0;
};

/// The displacement after one FE solve with the static solution u_static, `interval` after the
/// previous solve: tau du/dt = u_static - u, u += min(1, interval / tau) (u_static - u)
/// (tau = 0: u = u_static), and rate = the increment / interval (0 for interval 0), held until
/// the next solve.
inline void relax_displacement(std::vector<double>& u, std::vector<double>& rate,
                               const std::vector<double>& u_static, double interval, double tau) {
  const double beta = tau > 0 ? std::min(1.0, interval / tau) : 1.0;
  for (std::size_t i = 0; i < u_static.size(); ++i) {
    const double step = beta * (u_static[i] - u[i]);
    rate[i] = interval > 0 ? step / interval : 0.0;
    u[i] = beta == 1.0 ? u_static[i] : u[i] + step;
  }
}

} // namespace caisson::coupling
