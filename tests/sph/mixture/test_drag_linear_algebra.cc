// The linear algebra of the implicit drag solve: the dense SPD block inversion against Eigen's
// LLT, the blocks' float product, and the conjugate gradients template against Eigen's direct
// solve.
#include <catch2/catch.hpp>

#include <omp.h>

// Eigen's dense kernels trip GCC 12's -Wmaybe-uninitialized inside its AVX-512 intrinsics (a
// false positive in /usr/include, as in sph/mixture/drag_operator.cc); silenced for this file.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/Cholesky>
#include <Eigen/Dense>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "sph/mixture/block_preconditioner.h"
#include "sph/mixture/conjugate_gradients.h"

using namespace caisson;
using namespace caisson::sph;

namespace {

/// Uniform in [-1, 1) from a fixed 64-bit LCG (the same numbers on every platform).
struct Random {
  std::uint64_t state = 12345;
  double operator()() {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) / 9007199254740992.0 * 2.0 - 1.0;
  }
};

/// A random symmetric positive definite s x s matrix: G G^T + s I.
Eigen::MatrixXd random_spd(int s, Random& rnd) {
  Eigen::MatrixXd g(s, s);
  for (int i = 0; i < s; ++i)
    for (int j = 0; j < s; ++j)
      g(i, j) = rnd();
  return g * g.transpose() + s * Eigen::MatrixXd::Identity(s, s);
}

/// The row-major copy of `a` with its strict upper triangle overwritten by `junk` (the
/// inversion reads the lower triangle only).
std::vector<double> lower_row_major(const Eigen::MatrixXd& a, double junk) {
  const auto s = static_cast<std::size_t>(a.rows());
  std::vector<double> out(s * s);
  for (std::size_t i = 0; i < s; ++i)
    for (std::size_t j = 0; j < s; ++j)
      out[i * s + j] = j > i ? junk : a(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
  return out;
}

/// A dense symmetric operator in the form conjugate_gradients takes.
struct DenseOperator {
  const Eigen::MatrixXd& a;
  void prepare(const std::vector<Vec<2>>&) const {}
  Vec<2> row(std::size_t k, const std::vector<Vec<2>>& x) const {
    Vec<2> v = Vec<2>::Zero();
    for (std::size_t j = 0; j < x.size(); ++j)
      v += a(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(j)) * x[j];
    return v;
  }
};

/// A banded SPD matrix with a wide spread of diagonal entries (so that Jacobi matters).
Eigen::MatrixXd banded_spd(int n, Random& rnd) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    a(i, i) = 4.0 * (1.0 + 100.0 * (i % 7));
    for (int j = i + 1; j < std::min(n, i + 4); ++j)
      a(i, j) = a(j, i) = 0.5 * rnd();
  }
  return a;
}

} // namespace

TEST_CASE("invert_spd_block gives the inverse Eigen's LLT gives", "[sph][mixture][linalg]") {
  Random rnd;
  SpdInverseScratch scratch;
  for (const int s : {1, 2, 8, 50}) {
    CAPTURE(s);
    const Eigen::MatrixXd a = random_spd(s, rnd);
    std::vector<double> m = lower_row_major(a, 1e30);
    invert_spd_block(m.data(), static_cast<std::size_t>(s), scratch);
    const Eigen::MatrixXd expected =
        a.llt().solve(Eigen::MatrixXd::Identity(s, s)); // Eigen's Cholesky
    double error = 0.0, asymmetry = 0.0;
    for (int i = 0; i < s; ++i)
      for (int j = 0; j < s; ++j) {
        const double v = m[static_cast<std::size_t>(i * s + j)];
        error = std::max(error, std::abs(v - expected(i, j)));
        asymmetry = std::max(asymmetry, std::abs(v - m[static_cast<std::size_t>(j * s + i)]));
      }
    CHECK(error < 1e-13 * expected.cwiseAbs().maxCoeff());
    CHECK(asymmetry == 0.0); // the full symmetric inverse, mirrored
  }
}

TEST_CASE("invert_spd_block refuses a matrix that is not positive definite",
          "[sph][mixture][linalg]") {
  SpdInverseScratch scratch;
  // symmetric, indefinite: the second pivot is 1 - 4 = -3
  std::vector<double> m = {1.0, 2.0, 2.0, 1.0};
  CHECK_THROWS_AS(invert_spd_block(m.data(), 2, scratch), std::domain_error);
  m = {1.0, 2.0, 2.0, 1.0};
  CHECK_THROWS_WITH(invert_spd_block(m.data(), 2, scratch),
                    Catch::Contains("not positive definite") && Catch::Contains("pivot 1"));
  std::vector<double> zero = {0.0};
  CHECK_THROWS_WITH(invert_spd_block(zero.data(), 1, scratch), Catch::Contains("pivot 0 is 0"));
}

TEST_CASE("conjugate_gradients solves an SPD system as Eigen's direct solve does, for any "
          "thread count",
          "[sph][mixture][linalg]") {
  Random rnd;
  const int n = 300; // several chunks of 128 unknowns and of 16 blocks
  const Eigen::MatrixXd a = banded_spd(n, rnd);
  std::vector<Vec<2>> b(static_cast<std::size_t>(n));
  for (auto& v : b)
    v = Vec<2>(rnd(), rnd());
  // Jacobi: the preconditioner of one-unknown blocks, M = 0 and the diagonal with kick 1
  std::vector<double> zero(static_cast<std::size_t>(n), 0.0), diagonal(zero.size());
  for (int k = 0; k < n; ++k)
    diagonal[static_cast<std::size_t>(k)] = a(k, k);
  BlockPreconditioner<2> jacobi;
  jacobi.build_diagonal(zero, 1.0, diagonal);
  double b_norm = 0.0;
  for (const auto& v : b)
    b_norm += v.squaredNorm();
  b_norm = std::sqrt(b_norm);
  const double target = 1e-12 * b_norm;

  const auto solve = [&](int threads) {
    std::vector<Vec<2>> u(b.size(), Vec<2>::Zero());
    const int before = omp_get_max_threads();
    omp_set_num_threads(threads);
    const CgResult result = conjugate_gradients(DenseOperator{a}, jacobi, b, u, target, 1000);
    omp_set_num_threads(before);
    CHECK(result.residual_norm <= target);
    CHECK(result.iterations > 1);
    CHECK(result.iterations < 100);
    return u;
  };
  const std::vector<Vec<2>> u1 = solve(1);

  // against Eigen's direct (LLT) solve, component by component
  const Eigen::LLT<Eigen::MatrixXd> llt(a);
  double error = 0.0, scale = 0.0;
  for (int d = 0; d < 2; ++d) {
    Eigen::VectorXd rhs(n);
    for (int k = 0; k < n; ++k)
      rhs[k] = b[static_cast<std::size_t>(k)][d];
    const Eigen::VectorXd x = llt.solve(rhs);
    for (int k = 0; k < n; ++k) {
      error = std::max(error, std::abs(u1[static_cast<std::size_t>(k)][d] - x[k]));
      scale = std::max(scale, std::abs(x[k]));
    }
  }
  CHECK(error < 1e-10 * scale);

  // The fixed chunks make the result independent of the number of threads, bit for bit.
  const std::vector<Vec<2>> u2 = solve(2), u3 = solve(3);
  bool same = true;
  for (std::size_t k = 0; k < u1.size(); ++k)
    same = same && u1[k] == u2[k] && u1[k] == u3[k];
  CHECK(same);
}

TEST_CASE("conjugate_gradients stops at once when the start solves the system",
          "[sph][mixture][linalg]") {
  const Eigen::MatrixXd a = 2.0 * Eigen::MatrixXd::Identity(3, 3);
  std::vector<Vec<2>> b = {Vec<2>(2, 4), Vec<2>(-2, 0), Vec<2>(6, 2)};
  std::vector<Vec<2>> u = {Vec<2>(1, 2), Vec<2>(-1, 0), Vec<2>(3, 1)};
  std::vector<double> zero(3, 0.0), diagonal(3, 2.0);
  BlockPreconditioner<2> jacobi;
  jacobi.build_diagonal(zero, 1.0, diagonal);
  const CgResult result = conjugate_gradients(DenseOperator{a}, jacobi, b, u, 1e-14, 10);
  CHECK(result.iterations == 0);
  CHECK(result.residual_norm == 0.0);
}

TEST_CASE("The blocks' float product is the float-rounded inverse applied exactly",
          "[sph][mixture][linalg]") {
  // BlockPreconditioner::block_product applies a block's inverse from its float copy (column
  // stride padded to 8): it must equal the product of the float-rounded matrix to double
  // round-off (so the preconditioner is a fixed symmetric matrix, as CG needs), and the double
  // product to the float rounding of the entries (2^-24 relative per entry).  Sizes: one to
  // four register-held accumulators (s <= 32) and the general loop (40).
  using P = BlockPreconditioner<2>;
  Random rnd;
  for (const std::size_t s : {std::size_t{1}, std::size_t{5}, std::size_t{8}, std::size_t{16},
                              std::size_t{23}, std::size_t{32}, std::size_t{40}}) {
    CAPTURE(s);
    const Eigen::MatrixXd a = random_spd(static_cast<int>(s), rnd).inverse();
    const std::size_t ld = P::padded(s);
    CHECK(ld % 8 == 0);
    CHECK(ld >= s);
    CHECK(ld < s + 8);
    std::vector<float> af(s * ld, 0.0f);
    for (std::size_t q = 0; q < s; ++q)
      for (std::size_t i = 0; i < ld; ++i)
        af[q * ld + i] =
            i < s
                ? static_cast<float>(a(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(q)))
                : 0.0f;
    std::vector<double> y(2 * s), z(2 * ld, -7.0);
    for (auto& v : y)
      v = rnd();
    P::block_product(af.data(), s, y.data(), z.data());
    double exact_error = 0.0, rounding_error = 0.0;
    for (std::size_t c = 0; c < 2; ++c)
      for (std::size_t i = 0; i < s; ++i) {
        double rounded = 0.0, exact = 0.0, magnitude = 0.0;
        for (std::size_t q = 0; q < s; ++q) {
          const double aiq = a(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(q));
          rounded += static_cast<double>(af[q * ld + i]) * y[c * s + q];
          exact += aiq * y[c * s + q];
          magnitude += std::abs(aiq * y[c * s + q]);
        }
        const double zi = z[c * ld + i];
        exact_error = std::max(exact_error, std::abs(zi - rounded) / (magnitude + 1e-300));
        rounding_error = std::max(rounding_error, std::abs(zi - exact) / (magnitude + 1e-300));
      }
    CHECK(exact_error < 1e-14);     // double round-off of an s-term sum
    CHECK(rounding_error < 6.0e-8); // 2^-24 = 5.96e-8 per entry, relative to sum |a y|
    CHECK(rounding_error > 0.0);    // it really is the float copy
  }
}
