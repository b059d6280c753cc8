#pragma once
/// @file
/// Published reference data the validation scenes compare against, each with its source
/// (shared/reference/validation.md holds the same tables).

#include <array>
#include <cmath>
#include <vector>

namespace caisson::app::reference {

/// Martin & Moyce (1952), Phil. Trans. R. Soc. A 244:312, Table 2 (column of width a, height
/// 2a): surge front Z = x/a against T = t sqrt(2 g / a).
struct MartinMoyce {
  static constexpr std::array<double, 15> T = {0.41, 0.84, 1.19, 1.43, 1.63, 1.83, 1.98, 2.20,
                                               2.32, 2.51, 2.65, 2.83, 2.98, 3.11, 3.33};
  static constexpr std::array<double, 15> Z = {1.11, 1.22, 1.44, 1.67, 1.89, 2.11, 2.33, 2.56,
                                               2.78, 3.00, 3.22, 3.44, 3.67, 3.89, 4.11};
};

/// Terzaghi one-dimensional consolidation (validation.md section 2): excess pore pressure
/// u/u0 at Z = z/H_dr (from the drained face) and T_v = c_v t / H_dr^2, and the degree of
/// consolidation U(T_v); series with M = pi (2m + 1)/2 summed until the terms fall below 1e-14.
inline double terzaghi_u(double Z, double Tv) {
  double sum = 0.0;
  for (int m = 0; m < 100000; ++m) {
    const double M = 3.14159265358979323846 * (2 * m + 1) / 2;
    const double term = 2.0 / M * std::sin(M * Z) * std::exp(-M * M * Tv);
    sum += term;
    if (std::exp(-M * M * Tv) < 1e-14 && m > 10)
      break;
  }
  return sum;
}
inline double terzaghi_degree(double Tv) {
  double sum = 0.0;
  for (int m = 0; m < 100000; ++m) {
    const double M = 3.14159265358979323846 * (2 * m + 1) / 2;
    const double term = 2.0 / (M * M) * std::exp(-M * M * Tv);
    sum += term;
    if (term < 1e-15 && m > 10)
      break;
  }
  return 1.0 - sum;
}

/// Linear interpolation in a table (x ascending); clamps outside.
inline double interpolate(const std::vector<double>& x, const std::vector<double>& y, double at) {
  if (x.empty())
    return NAN;
  if (at <= x.front())
    return y.front();
  if (at >= x.back())
    return y.back();
  std::size_t k = 1;
  while (x[k] < at)
    ++k;
  const double w = (at - x[k - 1]) / (x[k] - x[k - 1]);
  return (1 - w) * y[k - 1] + w * y[k];
}

} // namespace caisson::app::reference
