#pragma once
/// @file
/// The Wendland C2 smoothing kernel (Wendland 1995; Dehnen & Aly 2012), support radius 2h.
///
///   W(q) = alpha_d (1 - q/2)^4 (1 + 2q),  q = r/h in [0, 2],
///   alpha_2 = 7 / (4 pi h^2),  alpha_3 = 21 / (16 pi h^3).
///
/// The gradient is returned as  grad_i W_ij = x_ij * F(r),  F = (1/r) dW/dr
///   = -5 alpha_d (1 - q/2)^3 / h^2,
/// which is finite at r = 0, so no division by r is needed in the pair loops.

#include <cmath>

#include "sph/core/types.h"

namespace caisson::sph {

/// Wendland C2 kernel for dim = 2 or 3.
template <int dim>
class WendlandC2 {
  static_assert(dim == 2 || dim == 3, "Wendland C2 is implemented for dim = 2 and 3");

public:
  /// Kernel with smoothing length h [m].
  explicit WendlandC2(double h = 1.0) { set_smoothing_length(h); }

  void set_smoothing_length(double h) {
    h_ = h;
    support_ = 2.0 * h;
    support2_ = support_ * support_;
    constexpr double pi = 3.14159265358979323846;
    alpha_ = dim == 2 ? 7.0 / (4.0 * pi * h * h) : 21.0 / (16.0 * pi * h * h * h);
    inv_h_ = 1.0 / h;
    f_factor_ = -5.0 * alpha_ * inv_h_ * inv_h_;
  }

  double h() const { return h_; }
  /// Support radius 2h [m].
  double support() const { return support_; }
  double support2() const { return support2_; }

  /// W(r) [1/m^dim]; zero outside the support.
  double w(double r) const {
    const double q = r * inv_h_;
    if (q >= 2.0)
      return 0.0;
    const double t = 1.0 - 0.5 * q;
    const double t2 = t * t;
    return alpha_ * t2 * t2 * (1.0 + 2.0 * q);
  }

  /// F(r) = (1/r) dW/dr [1/m^(dim+2)]; zero outside the support.
  double f(double r) const {
    const double q = r * inv_h_;
    if (q >= 2.0)
      return 0.0;
    const double t = 1.0 - 0.5 * q;
    return f_factor_ * t * t * t;
  }

  /// W and F at once, from r^2 (the pair loops have r^2 already).
  void w_and_f(double r2, double& w_out, double& f_out) const {
    const double r = std::sqrt(r2);
    const double q = r * inv_h_;
    if (q >= 2.0) {
      w_out = f_out = 0.0;
      return;
    }
    const double t = 1.0 - 0.5 * q;
    const double t3 = t * t * t;
    f_out = f_factor_ * t3;
    w_out = alpha_ * t3 * t * (1.0 + 2.0 * q);
  }

  /// W(0), the self contribution.
  double w0() const { return alpha_; }

private:
  double h_ = 1.0, support_ = 2.0, support2_ = 4.0, alpha_ = 0.0, inv_h_ = 1.0, f_factor_ = 0.0;
};

} // namespace caisson::sph
