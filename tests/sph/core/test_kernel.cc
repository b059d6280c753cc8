// Wendland C2 kernel: normalisation, gradient against finite differences, lattice moments.
#include <catch2/catch.hpp>

#include <cmath>

#include "sph/core/kernel.h"

using namespace caisson::sph;

namespace {
/// Integral of W over the plane/space by a fine midpoint rule (exact normalisation is 1).
template <int dim>
double integral(const WendlandC2<dim>& k, double spacing) {
  const int n = static_cast<int>(std::ceil(k.support() / spacing)) + 1;
  double sum = 0;
  const double cell = std::pow(spacing, dim);
  if constexpr (dim == 2) {
    for (int i = -n; i <= n; ++i)
      for (int j = -n; j <= n; ++j)
        sum += k.w(std::hypot(i * spacing, j * spacing)) * cell;
  } else {
    for (int i = -n; i <= n; ++i)
      for (int j = -n; j <= n; ++j)
        for (int l = -n; l <= n; ++l)
          sum += k.w(std::sqrt(i * i + j * j + l * l) * spacing) * cell;
  }
  return sum;
}
} // namespace

TEST_CASE("Wendland C2 integrates to one", "[sph][kernel]") {
  // Midpoint rule of a C2 function with spacing h/40: error O(spacing^2) ~ 1e-4 relative.
  CHECK(integral(WendlandC2<2>(0.7), 0.7 / 40) == Approx(1.0).epsilon(2e-4));
  CHECK(integral(WendlandC2<3>(0.7), 0.7 / 20) == Approx(1.0).epsilon(2e-3));
}

TEST_CASE("Wendland C2 gradient factor equals dW/dr / r", "[sph][kernel]") {
  const WendlandC2<2> k(0.3);
  for (double r : {1e-4, 0.05, 0.2, 0.31, 0.55, 0.599}) {
    const double e = 1e-7;
    const double dwdr = (k.w(r + e) - k.w(r - e)) / (2 * e);
    // Central difference: error O(e^2 W''') << 1e-6 relative.
    CHECK(k.f(r) * r == Approx(dwdr).epsilon(1e-6).margin(1e-9));
    double w, f;
    k.w_and_f(r * r, w, f);
    CHECK(w == Approx(k.w(r)).epsilon(1e-14));
    CHECK(f == Approx(k.f(r)).epsilon(1e-14));
  }
  CHECK(k.w(0.6) == 0.0);
  CHECK(k.f(0.6) == 0.0);
  CHECK(k.w0() == Approx(k.w(0.0)));
}

TEST_CASE("Lattice moments of the kernel gradient approach the identity", "[sph][kernel]") {
  // sum_b V_b x_ba (x) grad_a W_ab = I for the continuous kernel; on a square lattice the
  // discrete sum deviates by a few percent at h/dx = 1.3 (the reason for the gradient
  // correction option) and by less than 0.3% at h/dx = 1.5 (independent computation:
  // apps lattice sums 0.9739 and 0.9974).
  for (auto [ratio, expected, tol] : {std::tuple{1.3, 0.9739, 2e-4}, std::tuple{1.5, 0.9974, 2e-4},
                                      std::tuple{2.0, 0.9992, 2e-4}}) {
    const double dx = 0.01;
    const WendlandC2<2> k(ratio * dx);
    double mxx = 0, mxy = 0, s0 = 0;
    for (int i = -6; i <= 6; ++i)
      for (int j = -6; j <= 6; ++j) {
        const Vec<2> xab(-i * dx, -j * dx); // x_a = 0, x_b = (i, j) dx
        const double r = xab.norm();
        const Vec<2> grad = xab * k.f(r);
        mxx += dx * dx * (-xab[0]) * grad[0];
        mxy += dx * dx * (-xab[0]) * grad[1];
        s0 += dx * dx * k.w(r);
      }
    CHECK(mxx == Approx(expected).epsilon(tol));
    CHECK(std::abs(mxy) < 1e-12);
    CHECK(s0 == Approx(1.0).epsilon(0.011));
  }
}
