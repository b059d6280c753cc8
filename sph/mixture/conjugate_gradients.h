#pragma once
/// @file
/// Preconditioned conjugate gradients whose result does not depend on the number of threads.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace caisson::sph {

/// What conjugate_gradients did.
struct CgResult {
  int iterations = 0;         ///< CG iterations
  double residual_norm = 0.0; ///< |b - A u| of the last iterate (the recursive residual)
};

/// parts[c] = the sum of f(k) over the unknowns k of chunk c, [c chunk, (c + 1) chunk) within
/// [0, n), added in order: the partial sums of a thread-count independent inner product.  An
/// `omp for` over the chunks: call from every thread of a parallel region.
template <class F>
void chunked_sums(std::size_t n, std::size_t chunk, std::vector<double>& parts, const F& f) {
  const long n_chunks = static_cast<long>((n + chunk - 1) / chunk);
#pragma omp for schedule(static)
  for (long cc = 0; cc < n_chunks; ++cc) {
    const auto c = static_cast<std::size_t>(cc);
    double part = 0.0;
    const std::size_t end = std::min(n, (c + 1) * chunk);
    for (std::size_t k = c * chunk; k < end; ++k)
      part += f(k);
    parts[c] = part;
  }
}

/// Preconditioned conjugate gradients on the symmetric positive definite system A u = b from
/// the given u, until |r| <= target or after max_iterations.
///
/// The unknowns are vectors V (Eigen's: one CG for all components together, its inner products
/// over all of them).  `a`, the operator, provides
///   - `void prepare(const std::vector<V>& x) const`: called by every thread of the solve's
///     parallel region before the rows of A x are asked for (an `omp for`, or nothing),
///   - `V row(std::size_t k, const std::vector<V>& x) const`: (A x)_k;
/// `m`, the preconditioner, applies z = M^-1 r fused with the CG's update of r:
///   - `struct Workspace`: each thread's scratch,
///   - `std::size_t n_chunks() const`: the number of its partial sums,
///   - `void update_and_apply(update, r, z, part_rz, part_rr, workspace) const`: called by
///     every thread, calls update(k) for every unknown k once before it reads r[k], sets
///     z = M^-1 r and part_rz[c], part_rr[c] to the sums of r . z and r . r over its chunk c.
///
/// The whole solve runs in one OpenMP parallel region; every sum is taken over fixed chunks (of
/// unknowns here, the preconditioner's own there) and the chunks' partial sums are added in
/// order by one thread, so the result does not depend on the number of threads.
template <class V, class Operator, class Preconditioner>
CgResult conjugate_gradients(const Operator& a, const Preconditioner& m, const std::vector<V>& b,
                             std::vector<V>& u, double target, int max_iterations) {
  constexpr std::size_t unknowns_per_chunk = 128;
  const std::size_t n = u.size();
  const std::size_t col_chunks = (n + unknowns_per_chunk - 1) / unknowns_per_chunk;
  std::vector<V> r(n), z(n), p(n), ap(n);
  std::vector<double> part_xap(col_chunks), part_rz(m.n_chunks()), part_rr(m.n_chunks());
  const auto sum = [](const std::vector<double>& parts) {
    double s = 0.0;
    for (const double v : parts)
      s += v;
    return s;
  };
  CgResult result;
  const long nl = static_cast<long>(n);
#pragma omp parallel
  {
    typename Preconditioner::Workspace workspace;
    // The scalars of the iteration: every thread computes them itself from the same partial
    // sums, in the same order, so they are the same in every thread (no `single` and its
    // barrier: the partial sums are complete after the barrier of the loop that wrote them, and
    // are not written again before two more barriers).
    int it = 0;
    double rz = 0.0, alpha = 0.0, beta = 0.0, r_norm = 0.0;
    // ap = A x, with the chunks' partial sums of x . ap
    const auto apply = [&](const std::vector<V>& x) {
      a.prepare(x);
      chunked_sums(n, unknowns_per_chunk, part_xap, [&](std::size_t k) {
        ap[k] = a.row(k, x);
        return x[k].dot(ap[k]);
      });
    };
    // the CG's update of unknown k: r = b - ap (first), then u += alpha p and r -= alpha ap
    const auto first_update = [&](std::size_t k) { r[k] = b[k] - ap[k]; };
    const auto update = [&](std::size_t k) {
      u[k] += alpha * p[k];
      r[k] -= alpha * ap[k];
    };
    apply(u);
    m.update_and_apply(first_update, r, z, part_rz, part_rr, workspace);
#pragma omp for schedule(static)
    for (long kk = 0; kk < nl; ++kk)
      p[static_cast<std::size_t>(kk)] = z[static_cast<std::size_t>(kk)];
    rz = sum(part_rz);
    r_norm = std::sqrt(sum(part_rr));
    bool done = !(r_norm > target) || it >= max_iterations;
    while (!done) {
      apply(p);
      alpha = rz / sum(part_xap);
      m.update_and_apply(update, r, z, part_rz, part_rr, workspace);
      const double rz_new = sum(part_rz);
      beta = rz_new / rz;
      rz = rz_new;
      r_norm = std::sqrt(sum(part_rr));
      ++it;
      done = !(r_norm > target) || it >= max_iterations;
#pragma omp for schedule(static)
      for (long kk = 0; kk < nl; ++kk) {
        const auto k = static_cast<std::size_t>(kk);
        p[k] = z[k] + beta * p[k];
      }
    }
#pragma omp single
    {
      result.iterations = it;
      result.residual_norm = r_norm;
    }
  }
  return result;
}

} // namespace caisson::sph
