#include "sph/mixture/drag_operator.h"

// Eigen's sparse kernels, inlined here, trip GCC 12's -Wmaybe-uninitialized inside its AVX-512
// intrinsics (a false positive in /usr/include); silenced for this file only.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/error.h"
#include "sph/core/counting_sort.h"

namespace caisson::sph {

template <int dim>
void DragOperator<dim>::begin(std::size_t n_soil, std::size_t n_water, int n_threads) {
  n_soil_ = n_soil;
  n_unknowns_ = n_soil + n_water;
  row_buffers_.resize(static_cast<std::size_t>(n_threads));
  for (auto& buffer : row_buffers_)
    buffer.clear();
  counts_.assign(n_soil, 0);
  d_.assign(n_soil, 0.0);
}

template <int dim>
void DragOperator<dim>::set_soil_row(int thread, std::size_t i, const std::vector<DragEntry>& row,
                                     double d) {
  auto& buffer = row_buffers_[static_cast<std::size_t>(thread)];
  d_[i] = d;
  counts_[i] = static_cast<int>(row.size());
  buffer.insert(buffer.end(), row.begin(), row.end());
}

template <int dim>
void DragOperator<dim>::finish() {
  const std::size_t ns = n_soil_, n_rows = d_.size();
  // Rows in order: the static schedule gives each thread a contiguous, increasing range of soil
  // particles, so the thread buffers in thread order are the soil rows in order.
  row_start_.assign(n_rows + 1, 0);
  for (std::size_t i = 0; i < ns; ++i)
    row_start_[i + 1] = row_start_[i] + counts_[i];
  const auto n_entries = static_cast<std::size_t>(row_start_[n_rows]);
  col_.resize(n_entries);
  weight_.resize(n_entries);
  // each thread's buffer at its offset (in parallel: the buffers are disjoint)
  const long n_buffers = static_cast<long>(row_buffers_.size());
  std::vector<std::size_t> offset(row_buffers_.size() + 1, 0);
  for (std::size_t t = 0; t < row_buffers_.size(); ++t)
    offset[t + 1] = offset[t] + row_buffers_[t].size();
#pragma omp parallel for schedule(static)
  for (long tt = 0; tt < n_buffers; ++tt) {
    const auto t = static_cast<std::size_t>(tt);
    std::size_t k = offset[t];
    for (const auto& e : row_buffers_[t]) {
      col_[k] = e.col;
      weight_[k] = e.weight;
      ++k;
    }
  }
  // The transpose, a counting sort by column that writes the entries' weights and rows
  // directly (deterministic: each column's entries in increasing row order), then the diagonal
  // of B^T D B, each column's sum in that order.
  const std::size_t n = n_unknowns_;
  counting_sort_starts(col_, n, col_start_);
  transposed_weight_.resize(n_entries);
  transposed_row_.resize(n_entries);
  fill_.assign(col_start_.begin(), col_start_.end() - 1);
  for (std::size_t i = 0; i < n_rows; ++i)
    for (int q = row_start_[i]; q < row_start_[i + 1]; ++q) {
      const auto e = static_cast<std::size_t>(
          fill_[static_cast<std::size_t>(col_[static_cast<std::size_t>(q)])]++);
      transposed_weight_[e] = weight_[static_cast<std::size_t>(q)];
      transposed_row_[e] = static_cast<int>(i);
    }
  diag_.resize(n);
  const long nl = static_cast<long>(n);
#pragma omp parallel for schedule(static)
  for (long kk = 0; kk < nl; ++kk) {
    const auto k = static_cast<std::size_t>(kk);
    double diagonal = 0.0;
    for (int e = col_start_[k]; e < col_start_[k + 1]; ++e) {
      const double w = transposed_weight_[static_cast<std::size_t>(e)];
      diagonal +=
          d_[static_cast<std::size_t>(transposed_row_[static_cast<std::size_t>(e)])] * w * w;
    }
    diag_[k] = diagonal;
  }
  r_.resize(n_rows);
}

template <int dim>
double DragOperator<dim>::norm_bound() const {
  // |B|_inf and |B|_1: the largest row and column sums of |B|
  const std::size_t n_rows = d_.size(), n = n_unknowns_;
  double row_max = 0.0, column_max = 0.0;
  for (std::size_t i = 0; i < n_rows; ++i) {
    double s = 0.0;
    for (int q = row_start_[i]; q < row_start_[i + 1]; ++q)
      s += std::abs(weight_[static_cast<std::size_t>(q)]);
    row_max = std::max(row_max, s);
  }
  for (std::size_t kk = 0; kk < n; ++kk) {
    double s = 0.0;
    for (int e = col_start_[kk]; e < col_start_[kk + 1]; ++e)
      s += std::abs(transposed_weight_[static_cast<std::size_t>(e)]);
    column_max = std::max(column_max, s);
  }
  return std::sqrt(row_max * column_max);
}

template <int dim>
double DragOperator<dim>::relaxation_time(const std::vector<double>& soil_mass,
                                          const std::vector<double>& water_mass) const {
  double tau = std::numeric_limits<double>::infinity();
  for (std::size_t kk = 0; kk < n_unknowns_; ++kk)
    if (diag_[kk] > 0) {
      const double mk = kk < n_soil_ ? soil_mass[kk] : water_mass[kk - n_soil_];
      tau = std::min(tau, mk / diag_[kk]);
    }
  return tau;
}

template <int dim>
void DragOperator<dim>::apply(const Vector& x, Vector& y) const {
#pragma omp parallel
  {
    apply_rows(x);
    const long n = static_cast<long>(n_unknowns_);
#pragma omp for schedule(static)
    for (long kk = 0; kk < n; ++kk) {
      const auto k = static_cast<std::size_t>(kk);
      y[k] = transposed_column(k);
    }
  }
}

template <int dim>
void DragOperator<dim>::solve_direct(const std::vector<double>& mass, double kick, const Vector& b,
                                     Vector& u) const {
  // K = M + kick B^T D B assembled (the same operator apply() applies), factorised, solved for
  // each component.
  using SpMat = Eigen::SparseMatrix<double>;
  const std::size_t n_rows = d_.size(), n = n_unknowns_;
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(weight_.size());
  for (std::size_t i = 0; i < n_rows; ++i)
    for (int q = row_start_[i]; q < row_start_[i + 1]; ++q)
      t.emplace_back(static_cast<int>(i), col_[static_cast<std::size_t>(q)],
                     weight_[static_cast<std::size_t>(q)]);
  SpMat bm(static_cast<Eigen::Index>(n_rows), static_cast<Eigen::Index>(n));
  bm.setFromTriplets(t.begin(), t.end());
  Eigen::VectorXd dk(static_cast<Eigen::Index>(n_rows));
  for (std::size_t i = 0; i < n_rows; ++i)
    dk[static_cast<Eigen::Index>(i)] = kick * d_[i];
  SpMat k_mat = SpMat(bm.transpose() * dk.asDiagonal() * bm);
  for (std::size_t k = 0; k < n; ++k)
    k_mat.coeffRef(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(k)) += mass[k];
  Eigen::VectorXd rhs(static_cast<Eigen::Index>(n));
  Eigen::SimplicialLDLT<SpMat> ldlt(k_mat);
  if (ldlt.info() != Eigen::Success)
    throw InstabilityError("Unstable: the direct drag factorisation failed (the drag "
                           "matrix is not positive definite).");
  for (int d = 0; d < dim; ++d) {
    for (std::size_t k = 0; k < n; ++k)
      rhs[static_cast<Eigen::Index>(k)] = b[k][d];
    const Eigen::VectorXd sol = ldlt.solve(rhs);
    for (std::size_t k = 0; k < n; ++k)
      u[k][d] = sol[static_cast<Eigen::Index>(k)];
  }
}

template <int dim>
double DragOperator<dim>::residual_norm(const std::vector<double>& mass, double kick,
                                        const Vector& b, const Vector& u) const {
  const std::size_t n = u.size();
  const long nl = static_cast<long>(n);
  Vector r(n), ap(n);
  apply(u, ap);
#pragma omp parallel for schedule(static)
  for (long kk = 0; kk < nl; ++kk) {
    const auto k = static_cast<std::size_t>(kk);
    ap[k] = mass[k] * u[k] + kick * ap[k];
  }
  for (std::size_t k = 0; k < n; ++k)
    r[k] = b[k] - ap[k];
  double s = 0.0;
  for (std::size_t k = 0; k < n; ++k)
    s += r[k].dot(r[k]);
  return std::sqrt(s);
}

template class DragOperator<2>;
template class DragOperator<3>;

} // namespace caisson::sph
