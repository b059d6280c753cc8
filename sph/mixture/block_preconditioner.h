#pragma once
/// @file
/// The block preconditioner of the implicit drag solve, and the dense SPD inversion of its
/// blocks.
///
/// The operator's stiff part kick B^T D B acts on the relative velocity of the phases; its
/// near-null space is the co-moving motion, which the diagonal cannot see.  Block Jacobi over
/// spatial aggregates holds the co-moving and the relative motion of every co-located pair
/// exactly: both phases' unknowns in cells of a given edge, each pore-water particle in the
/// block of the soil particle it is closest to, each block's part of M + kick B^T D B assembled
/// from the rows of B, factorised by Cholesky and inverted.  With an overlap > 0 the cells
/// overlap (every unknown joins each cell whose box grown by the overlap holds it) and the
/// blocks' inverses are added (additive Schwarz, still symmetric positive definite).  The
/// diagonal (Jacobi) is the special case of blocks of one unknown.

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

#include "sph/core/types.h"
#include "sph/mixture/conjugate_gradients.h"
#include "sph/mixture/drag_operator.h"

namespace caisson::sph {

/// The scratch of invert_spd_block (kept by the caller to reuse its memory).
struct SpdInverseScratch {
  std::vector<double> column, lower_inverse;
};

/// Inverts the symmetric positive definite s x s matrix `a` (row-major, only its lower
/// triangle read) in place: on return `a` holds the whole symmetric inverse.  The Cholesky
/// factor A = L L^T (right-looking, on the lower triangle), X = L^-1 row by row, and
/// A^-1 = X^T X from the rank-one terms of the rows of X; every inner loop runs along a
/// contiguous row as an axpy, so that it vectorises and has no chain of dependent additions.
/// Throws std::domain_error, naming the pivot, if a pivot is not positive (the matrix is not
/// positive definite, or round-off made it so); `a` is then partly overwritten.
void invert_spd_block(double* a, std::size_t s, SpdInverseScratch& scratch);

template <int dim>
class BlockPreconditioner {
public:
  using Vector = std::vector<Vec<dim>>;

  /// The blocks of M + kick B^T D B (M = diag(mass)) over cells of edge `edge`, grown by
  /// `overlap` on every side (0: disjoint), grouping the soil unknowns by their positions
  /// soil_x and each water unknown with the soil particle of the row of B where it has its
  /// largest weight (water_x where it has none).  A block whose factorisation meets a
  /// non-positive pivot falls back to its diagonal.
  void build(const DragOperator<dim>& drag, const Vector& soil_x, const Vector& water_x,
             const std::vector<double>& mass, double kick, double edge, double overlap);
  /// The blocks of the dual operator S = K^-1 + B M^-1 B^T (DualDragOperator) over the rows of
  /// B: the rows grouped by their soil particles' positions soil_x into cells of edge `edge`
  /// grown by `overlap`, each block of S assembled and inverted.  Keeps the residual weights.
  void build_dual(const DragOperator<dim>& drag, const Vector& soil_x,
                  const std::vector<double>& inverse_mass,
                  const std::vector<double>& inverse_stiffness, double edge, double overlap);
  /// The CG's residual norm becomes sqrt(sum_k (weight_k |r_k|)^2) (the dual solve's weights
  /// K: |K r| bounds the unknowns' residual |b - (M + B^T K B) u| = |B^T K r| by
  /// DragOperator::norm_bound |K r|); build and build_diagonal clear them.
  void set_residual_weights(std::vector<double> weight) { residual_weight_ = std::move(weight); }
  /// Jacobi: blocks of one unknown, 1 / (mass_k + kick diagonal_k).
  void build_diagonal(const std::vector<double>& mass, double kick,
                      const std::vector<double>& diagonal);

  std::size_t n_blocks() const { return block_start_.size() - 1; }
  /// Unknowns in the largest block.
  std::size_t largest_block() const { return largest_; }

  // ---- the preconditioner interface of conjugate_gradients ----

  /// Each thread's scratch.
  struct Workspace {
    std::vector<double> y, z; ///< a block's vector and product, component by component
  };
  /// The number of partial sums update_and_apply gives.
  std::size_t n_chunks() const {
    return overlapping_ ? (n_unknowns_ + unknowns_per_chunk - 1) / unknowns_per_chunk
                        : (n_blocks() + blocks_per_chunk - 1) / blocks_per_chunk;
  }
  /// Called by every thread of a parallel region: update(k) for every unknown k (the CG's
  /// update of r[k]), z = P^-1 r, and the partial sums of r . z and r . r over fixed chunks (of
  /// blocks with disjoint blocks, fused with the block products; of unknowns with overlapping
  /// ones).
  template <class Update>
  void update_and_apply(const Update& update, const Vector& r, Vector& z,
                        std::vector<double>& part_rz, std::vector<double>& part_rr,
                        Workspace& workspace) const;

  // ---- the block product (public for its unit test) ----

  /// The column stride of the float copy of a block of s unknowns: s rounded up to a multiple
  /// of 8 (one 512-bit vector of doubles), the padding zero.
  static std::size_t padded(std::size_t s) { return (s + 7) / 8 * 8; }
  /// z = A y for one block's symmetric s x s inverse A, stored in float with column stride
  /// padded(s) (the preconditioner needs no more precision, and the products read half the
  /// memory; the products are exact in double arithmetic, so the preconditioner stays a fixed
  /// symmetric matrix).  y holds the block's vector component by component (y[c s + q]), z gets
  /// the product the same way with stride padded(s).  A's column q (= row q) is added times
  /// y_q: axpys along the contiguous column, into accumulators that stay in registers for the
  /// usual block sizes (up to 32 unknowns).
  static void block_product(const float* a, std::size_t s, const double* y, double* z) {
    switch (padded(s) / 8) {
    case 1:
      return block_product_fixed<1>(a, s, y, z);
    case 2:
      return block_product_fixed<2>(a, s, y, z);
    case 3:
      return block_product_fixed<3>(a, s, y, z);
    case 4:
      return block_product_fixed<4>(a, s, y, z);
    default:
      break;
    }
    const std::size_t ld = padded(s);
    for (std::size_t i = 0; i < dim * ld; ++i)
      z[i] = 0.0;
    for (std::size_t q = 0; q < s; ++q) {
      const float* col = a + q * ld;
      for (int c = 0; c < dim; ++c) {
        const double yq = y[static_cast<std::size_t>(c) * s + q];
        double* zc = z + static_cast<std::size_t>(c) * ld;
#pragma omp simd
        for (std::size_t i = 0; i < ld; ++i)
          zc[i] += static_cast<double>(col[i]) * yq;
      }
    }
  }
  template <std::size_t NV>
  static void block_product_fixed(const float* a, std::size_t s, const double* y, double* z) {
    constexpr std::size_t ld = 8 * NV;
    double acc[dim][ld] = {};
    for (std::size_t q = 0; q < s; ++q) {
      const float* col = a + q * ld;
      double yq[dim];
      for (int c = 0; c < dim; ++c)
        yq[c] = y[static_cast<std::size_t>(c) * s + q];
      for (int c = 0; c < dim; ++c)
#pragma omp simd
        for (std::size_t i = 0; i < ld; ++i)
          acc[c][i] += static_cast<double>(col[i]) * yq[c];
    }
    for (int c = 0; c < dim; ++c)
      for (std::size_t i = 0; i < ld; ++i)
        z[static_cast<std::size_t>(c) * ld + i] = acc[c][i];
  }

private:
  static constexpr std::size_t unknowns_per_chunk = 128, blocks_per_chunk = 16;

  /// Groups the unknowns, at their grouping positions, into the blocks.
  void group(const Vector& at, double edge, double overlap);
  /// The weight of unknown k in the residual norm (1 unless build_dual gave weights).
  double residual_weight(std::size_t k) const {
    return residual_weight_.empty() ? 1.0 : residual_weight_[k];
  }
  /// Places every block's (zeroed) s x s inverse in inverse_ and sets largest_; returns the
  /// number of blocks.
  std::size_t size_inverses();
  /// Sizes the inverses, then for every block (in parallel, each thread with its own scratch
  /// made ready by prepare(scratch)) assemble(members, s, a, scratch) fills the zeroed block
  /// `a`'s lower triangle and the block is inverted.
  template <class Prepare, class Assemble>
  void invert_blocks(const Prepare& prepare, const Assemble& assemble);
  /// inverse_f_ = inverse_ rounded to float (the products' copy).
  void store_single();
  /// Assembles and inverts every block of M + kick B^T D B.
  void factorise(const DragOperator<dim>& drag, const std::vector<double>& mass, double kick);
  template <class Update>
  void update_and_apply_overlapping(const Update& update, const Vector& r, Vector& z,
                                    std::vector<double>& part_rz, std::vector<double>& part_rr,
                                    Workspace& workspace) const;

  /// Gathers r over the members of block g (component by component) into the workspace, returns
  /// the block's size.
  std::size_t gather_block(std::size_t g, const Vector& r, Workspace& ws) const {
    const auto begin = static_cast<std::size_t>(block_start_[g]);
    const auto s = static_cast<std::size_t>(block_start_[g + 1]) - begin;
    ws.y.resize(dim * largest_);
    ws.z.resize(dim * padded(largest_));
    for (std::size_t i = 0; i < s; ++i) {
      const Vec<dim>& ri = r[static_cast<std::size_t>(block_member_[begin + i])];
      for (int c = 0; c < dim; ++c)
        ws.y[static_cast<std::size_t>(c) * s + i] = ri[c];
    }
    return s;
  }
  /// Component i of the last block product as a vector.
  static Vec<dim> product_entry(const Workspace& ws, std::size_t s, std::size_t i) {
    const std::size_t ld = padded(s);
    Vec<dim> v;
    for (int c = 0; c < dim; ++c)
      v[c] = ws.z[static_cast<std::size_t>(c) * ld + i];
    return v;
  }

  std::size_t n_unknowns_ = 0, largest_ = 0;
  // the unknowns of block g are block_member_[block_start_[g] .. block_start_[g + 1]), the
  // inverse of its part of M + kick B^T D B (row-major, s x s, symmetric) starts at
  // inverse_[inverse_start_[g]]
  std::vector<int> block_start_{0}, block_member_;
  std::vector<std::size_t> inverse_start_;
  std::vector<double> inverse_;  ///< the inverses as computed (build time only)
  std::vector<float> inverse_f_; ///< the inverses the products use (block_product's layout)
  std::vector<std::size_t> padded_start_; ///< where block g starts in inverse_f_
  // with overlapping blocks: the places of unknown k in block_member_ are
  // place_[place_start_[k] .. place_start_[k + 1]), w_ the blocks' results (scratch)
  bool overlapping_ = false;
  std::vector<int> place_start_, place_;
  std::vector<double> residual_weight_; ///< empty: 1 (build_dual's weights otherwise)
  mutable Vector w_;
};

// ---- template implementation ---------------------------------------------------------------

template <int dim>
template <class Update>
void BlockPreconditioner<dim>::update_and_apply(const Update& update, const Vector& r, Vector& z,
                                                std::vector<double>& part_rz,
                                                std::vector<double>& part_rr,
                                                Workspace& workspace) const {
  if (overlapping_) {
    update_and_apply_overlapping(update, r, z, part_rz, part_rr, workspace);
    return;
  }
  const std::size_t nb = n_blocks();
  const long nbc = static_cast<long>((nb + blocks_per_chunk - 1) / blocks_per_chunk);
#pragma omp for schedule(static)
  for (long cc = 0; cc < nbc; ++cc) {
    const auto c = static_cast<std::size_t>(cc);
    double prz = 0.0, prr = 0.0;
    const std::size_t end = std::min(nb, (c + 1) * blocks_per_chunk);
    for (std::size_t g = c * blocks_per_chunk; g < end; ++g) {
      const auto begin = static_cast<std::size_t>(block_start_[g]);
      for (int i = block_start_[g]; i < block_start_[g + 1]; ++i)
        update(static_cast<std::size_t>(block_member_[static_cast<std::size_t>(i)]));
      // z = A_g^-1 r on the block (the stored inverse, symmetric)
      const std::size_t s = gather_block(g, r, workspace);
      block_product(inverse_f_.data() + padded_start_[g], s, workspace.y.data(),
                    workspace.z.data());
      for (std::size_t i = 0; i < s; ++i) {
        const auto k = static_cast<std::size_t>(block_member_[begin + i]);
        const Vec<dim> v = product_entry(workspace, s, i);
        z[k] = v;
        prz += r[k].dot(v);
        if (residual_weight_.empty())
          prr += r[k].squaredNorm();
        else
          prr += (residual_weight_[k] * residual_weight_[k]) * r[k].squaredNorm();
      }
    }
    part_rz[c] = prz;
    part_rr[c] = prr;
  }
}

/// With overlapping blocks (additive Schwarz, z = sum_g R_g^T A_g^-1 R_g r): the update with
/// r . r over the unknowns, every block's product into w_, then each unknown adds its places.
template <int dim>
template <class Update>
void BlockPreconditioner<dim>::update_and_apply_overlapping(const Update& update, const Vector& r,
                                                            Vector& z, std::vector<double>& part_rz,
                                                            std::vector<double>& part_rr,
                                                            Workspace& workspace) const {
  const std::size_t n = n_unknowns_;
  const long nbl = static_cast<long>(n_blocks());
  chunked_sums(n, unknowns_per_chunk, part_rr, [&](std::size_t k) {
    update(k);
    const double w = residual_weight(k);
    return (w * w) * r[k].squaredNorm();
  });
#pragma omp for schedule(static)
  for (long gg = 0; gg < nbl; ++gg) {
    const auto g = static_cast<std::size_t>(gg);
    const auto begin = static_cast<std::size_t>(block_start_[g]);
    const std::size_t s = gather_block(g, r, workspace);
    block_product(inverse_f_.data() + padded_start_[g], s, workspace.y.data(), workspace.z.data());
    for (std::size_t i = 0; i < s; ++i)
      w_[begin + i] = product_entry(workspace, s, i);
  }
  chunked_sums(n, unknowns_per_chunk, part_rz, [&](std::size_t k) {
    Vec<dim> v = Vec<dim>::Zero();
    for (int e = place_start_[k]; e < place_start_[k + 1]; ++e)
      v += w_[static_cast<std::size_t>(place_[static_cast<std::size_t>(e)])];
    z[k] = v;
    return r[k].dot(v);
  });
}

} // namespace caisson::sph
