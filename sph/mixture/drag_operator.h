#pragma once
/// @file
/// The Darcy drag operator B^T D B of the mixture (sph/mixture/mixture.h gives its physics):
/// B maps the velocities of all unknowns (the soil particles, then the water particles) to the
/// relative velocities r at the drag points, one row per soil particle with water around it;
/// D = diag(V_i C_i) >= 0.
///
/// The mixture fills the rows (their weights are the two phases' Shepard interpolants); this
/// class stores them row by row (CSR) and column by column (the transpose), both in an order
/// fixed by the particle indices alone, and applies the operator with sums whose order does not
/// depend on the number of threads.  So every product, and every solve built on them, is
/// bit-for-bit the same for any thread count.

#include <cstddef>
#include <vector>

#include "sph/core/types.h"

namespace caisson::sph {

/// One entry of a row of B: the unknown (soil k < n_soil, water n_soil + a) and its weight.
struct DragEntry {
  int col;
  double weight;
};

template <int dim>
class DragOperator {
public:
  using Vector = std::vector<Vec<dim>>;

  // ---- assembly (every step, by MixtureModel::compute_pore_pressure) ----

  /// Starts an assembly over n_soil + n_water unknowns with n_soil (empty) soil rows and one
  /// row buffer for each of n_threads threads.
  void begin(std::size_t n_soil, std::size_t n_water, int n_threads);
  /// Soil row i with the factor d = D_i.  Call from a `#pragma omp for schedule(static)` loop
  /// over i in a team of begin's n_threads threads (`thread` = omp_get_thread_num()): each
  /// thread then holds a contiguous, increasing range of rows, which finish() joins in order.
  void set_soil_row(int thread, std::size_t i, const std::vector<DragEntry>& row, double d);
  /// Ends the assembly: the rows in order, the transpose and the diagonal of B^T D B.
  void finish();

  // ---- the assembled operator ----

  std::size_t n_unknowns() const { return n_unknowns_; }
  std::size_t n_rows() const { return d_.size(); }
  /// Entries of B (the drag's particle pairs).
  std::size_t n_entries() const { return col_.size(); }
  /// D of row `row`.
  double row_factor(std::size_t row) const { return d_[row]; }
  /// The diagonal (B^T D B)_kk.
  const std::vector<double>& diagonal() const { return diag_; }
  /// The entries of column k are e in [column_begin(k), column_end(k)), in increasing row
  /// order: entry_row(e) is the row, entry_weight(e) the weight.
  int column_begin(std::size_t k) const { return col_start_[k]; }
  int column_end(std::size_t k) const { return col_start_[k + 1]; }
  int entry_row(int e) const { return transposed_row_[static_cast<std::size_t>(e)]; }
  double entry_weight(int e) const { return transposed_weight_[static_cast<std::size_t>(e)]; }
  /// The entries of row i are e in [row_begin(i), row_end(i)): row_entry_column(e) is the
  /// column (the unknown), row_entry_weight(e) the weight.
  int row_begin(std::size_t i) const { return row_start_[i]; }
  int row_end(std::size_t i) const { return row_start_[i + 1]; }
  int row_entry_column(int e) const { return col_[static_cast<std::size_t>(e)]; }
  double row_entry_weight(int e) const { return weight_[static_cast<std::size_t>(e)]; }
  /// An upper bound of the spectral norm of B, sqrt(|B|_1 |B|_inf) (the largest column and row
  /// sums of |B|; computed on each call, one pass over the entries).
  double norm_bound() const;
  /// The relaxation time min_k m_k / (B^T D B)_kk over the unknowns with drag [s] (infinity
  /// where none has).
  double relaxation_time(const std::vector<double>& soil_mass,
                         const std::vector<double>& water_mass) const;

  // ---- products and the direct solve ----

  /// y = B^T D B x.
  void apply(const Vector& x, Vector& y) const;
  /// The first half of a product, r = D B x into the operator's scratch: call from every thread
  /// of a parallel region (it is an `omp for`); transposed_column then gives B^T r.
  void apply_rows(const Vector& x) const {
    const long nr = static_cast<long>(d_.size());
#pragma omp for schedule(static)
    for (long ii = 0; ii < nr; ++ii) {
      const auto i = static_cast<std::size_t>(ii);
      r_[i] = d_[i] * row_sum(i, x);
    }
  }
  /// Entry k of B^T x for a vector x over the rows.
  Vec<dim> column_sum(std::size_t k, const Vector& x) const {
    return gather_sum(transposed_weight_.data(), transposed_row_.data(), col_start_[k],
                      col_start_[k + 1], x);
  }
  /// Entry i of B y for a vector y over the unknowns.
  Vec<dim> row_sum(std::size_t i, const Vector& y) const {
    return gather_sum(weight_.data(), col_.data(), row_start_[i], row_start_[i + 1], y);
  }
  /// Entry k of B^T r, r of the last apply_rows.
  Vec<dim> transposed_column(std::size_t k) const {
    return column_sum(k, r_);
  }
  /// Solves (M + kick B^T D B) u = b exactly for every component (Eigen's SimplicialLDLT of the
  /// assembled matrix, AMD ordering); throws InstabilityError if the factorisation fails.
  void solve_direct(const std::vector<double>& mass, double kick, const Vector& b, Vector& u) const;
  /// |b - (M + kick B^T D B) u|.
  double residual_norm(const std::vector<double>& mass, double kick, const Vector& b,
                       const Vector& u) const;

private:
  /// sum_{e in [begin, end)} w[e] x[index[e]], in four independent partial sums: one
  /// accumulator would make every entry wait for the previous addition (that latency chain,
  /// not the memory, bounded the drag's B and B^T passes).
  static Vec<dim> gather_sum(const double* w, const int* index, int begin, int end,
                             const Vector& x) {
    Vec<dim> s0 = Vec<dim>::Zero(), s1 = s0, s2 = s0, s3 = s0;
    int e = begin;
    for (; e + 3 < end; e += 4) {
      s0 += w[e] * x[static_cast<std::size_t>(index[e])];
      s1 += w[e + 1] * x[static_cast<std::size_t>(index[e + 1])];
      s2 += w[e + 2] * x[static_cast<std::size_t>(index[e + 2])];
      s3 += w[e + 3] * x[static_cast<std::size_t>(index[e + 3])];
    }
    for (; e < end; ++e)
      s0 += w[e] * x[static_cast<std::size_t>(index[e])];
    return (s0 + s1) + (s2 + s3);
  }

  std::size_t n_soil_ = 0, n_unknowns_ = 0;
  // B row by row: one row per soil particle; columns k < n_soil are soil, k >= n_soil water
  std::vector<int> row_start_, col_;
  std::vector<double> weight_;
  std::vector<double> d_; ///< D per row
  // the transpose: column k's entries are [col_start_[k], col_start_[k + 1]) of the arrays
  // below; fill_ is finish()'s scratch
  std::vector<int> col_start_, fill_;
  std::vector<double> diag_;              ///< (B^T D B)_kk
  std::vector<double> transposed_weight_; ///< weight_ in column order
  std::vector<int> transposed_row_;       ///< the row of each entry, in column order
  mutable Vector r_;                      ///< scratch: D B x
  // the assembly: each thread's soil rows and their lengths; the threads' buffers
  // are kept between steps (their growth by reallocation cost ~3% of the caisson step)
  std::vector<std::vector<DragEntry>> row_buffers_;
  std::vector<int> counts_;
};

/// M + kick B^T D B (M = diag(mass)), the operator of conjugate_gradients.
template <int dim>
struct ShiftedDragOperator {
  const DragOperator<dim>& drag;
  const std::vector<double>& mass;
  double kick;

  void prepare(const std::vector<Vec<dim>>& x) const { drag.apply_rows(x); }
  Vec<dim> row(std::size_t k, const std::vector<Vec<dim>>& x) const {
    return mass[k] * x[k] + kick * drag.transposed_column(k);
  }
};

/// The drag system in its dual (Schur complement) form, the operator of conjugate_gradients
/// over the rows of B.  With K = kick D, the unknowns' system (M + B^T K B) u = b is solved
/// through the drag impulses lambda = K B u of the rows:
///      S lambda = B M^-1 b,   S = K^-1 + B M^-1 B^T,   u = M^-1 (b - B^T lambda).
/// S is symmetric positive definite and its condition is bounded by that of B M^-1 B^T however
/// stiff the drag is (K^-1 -> 0 for k -> 0), where M + B^T K B's grows like K / M.  A row
/// without entries (a soil particle without water around it, D = 0) is given K^-1 = 1: it is
/// decoupled, and its impulse stays 0.
template <int dim>
struct DualDragOperator {
  const DragOperator<dim>& drag;
  const std::vector<double>& inverse_mass;      ///< 1 / m_k of the unknowns
  const std::vector<double>& inverse_stiffness; ///< K_i^-1 of the rows
  std::vector<Vec<dim>>& scratch;               ///< M^-1 B^T x, over the unknowns

  void prepare(const std::vector<Vec<dim>>& x) const {
    const long n = static_cast<long>(drag.n_unknowns());
#pragma omp for schedule(static)
    for (long kk = 0; kk < n; ++kk) {
      const auto k = static_cast<std::size_t>(kk);
      scratch[k] = inverse_mass[k] * drag.column_sum(k, x);
    }
  }
  Vec<dim> row(std::size_t i, const std::vector<Vec<dim>>& x) const {
    return inverse_stiffness[i] * x[i] + drag.row_sum(i, scratch);
  }
};

} // namespace caisson::sph
