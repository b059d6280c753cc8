#pragma once
/// @file
/// The soil's effective stress on a structure face, sampled by SPH interpolation (issue 14,
/// item 2): the earth pressure a wall carries, measured from the soil's own stress field
/// instead of from the per-step contact corrections (eqs 20-22).
///
/// At each sample point x on the face (the face moved by `offset` along its normal into the
/// soil) the stress is interpolated from the soil particles j the structure does not hide:
///   shepard   sigma(x) = sum_j V_j sigma_j W_j / sum_j V_j W_j
///   linear    sigma(x) = sum_j V_j sigma_j W~_j,  W~_j = W_j (b0 + b . (x_j - x)), with b0, b
///             from  sum_j V_j W~_j = 1,  sum_j V_j W~_j (x_j - x) = 0  (first-order moving
///             least squares: exact for a stress linear in space, so the value is extrapolated
///             to the face instead of averaged over the half support behind it)
/// with V_j = m_j / rho_j and W_j = W(|x - x_j|).  On a face only about half the kernel support
/// holds soil; a point whose Shepard sum sum_j V_j W_j is below `min_support` (beyond the soil's
/// edge, or where the soil has left the face) gives no sample.  The traction on the face is
/// sigma n (n the face's outward normal, pointing into the soil; tension positive), so the
/// normal effective pressure on the structure is  p_n = -n . sigma n  (compression positive) and
/// the shear stress  tau = t . sigma n  along the face's unit tangent t (from its first point to
/// its second).
///
/// Where to sample (measured in earth_pressure.prm, docs/validation.md): the soil within a
/// kernel support (2h) of a contact face is unloaded horizontally, its support truncated by the
/// structure, so points on the face (offset 0) read the at-rest thrust 28-39% low; with
/// offset = 3 dx (beyond 2h = 2.8 dx at h/dx = 1.41) the thrust agrees with the contact
/// reactions' within 2% in dry soil (the stress varies little across that strip there).
///
/// WallStressBins averages the samples over bins along a coordinate of the caller's choice
/// (depth) and over time (dt-weighted), the window the caller declares by what it adds.

#include <functional>
#include <vector>

#include "sph/core/kernel.h"
#include "sph/core/neighbour_search.h"
#include "sph/core/occluder.h"
#include "sph/soil/soil.h"

namespace caisson::sph {

/// How the stress is interpolated at a sample point.
enum class WallStressInterpolation {
  shepard, ///< normalised kernel average over the visible particles
  linear   ///< first-order moving least squares (extrapolates a linear field to the face)
};

/// Options of sample_wall_stress().
struct WallStressOptions {
  WallStressInterpolation interpolation = WallStressInterpolation::linear; ///< see the file
  double offset = 0.0;      ///< sample points moved this far along n into the soil [m]
  double min_support = 0.3; ///< smallest Shepard sum sum_j V_j W_j for a sample [-]
};

/// One sample of the soil's effective stress on a face.
struct WallStressSample {
  Vec<2> point = Vec<2>::Zero(); ///< the sample point (on the face, moved by the offset) [m]
  double normal_pressure = 0.0;  ///< p_n = -n . sigma n, compression positive [Pa]
  double shear_stress = 0.0;     ///< tau = t . sigma n [Pa]
  double support = 0.0;          ///< sum_j V_j W_j at the point [-] (about 0.5 on a flat face)
  /// In a mixture (soil.pore_pressure sized): the skeleton's share of the pore pressure at the
  /// point, (1 - n) p~, Shepard-interpolated from the soil particles [Pa]; 0 for a dry soil.
  /// The soil's contact force on a wall carries it besides sigma' (the skeleton takes (1 - n)
  /// of the water's pressure force, sph/mixture/mixture.h; the water's contact the rest), so
  /// the effective pressure from the soil's contact forces is theirs less this share.
  double skeleton_pore_pressure = 0.0;
  int neighbours = 0; ///< soil particles that entered the sum
};

/// Samples the soil stress at points spaced at most `spacing` along the face from `a` to `b`
/// (the first point at a + spacing/2 along the face, so that equal faces tile without double
/// points), with `normal` the face's unit outward normal (into the soil).  Pairs whose line
/// crosses the structure are left out when `occluder` is given (a sample point sees no soil
/// through the wall); the points are taken 1e-6 h off the face for that test.  Returns only the
/// points with support >= options.min_support.  Reads soil.x, m, rho, stress and the cell list
/// of the soil (current positions).  Throws std::invalid_argument unless spacing > 0 and the
/// normal is a unit vector.
std::vector<WallStressSample> sample_wall_stress(const SoilPhase<2>& soil, const CellGrid<2>& grid,
                                                 const CellList<2>& cells,
                                                 const WendlandC2<2>& kernel, const Vec<2>& a,
                                                 const Vec<2>& b, const Vec<2>& normal,
                                                 double spacing, const Occluder<2>* occluder,
                                                 const WallStressOptions& options = {});

/// Time-averaged wall stress in bins of a coordinate s (e.g. depth) of width `bin_width` from
/// s = 0: bin k holds k bin_width <= s < (k + 1) bin_width.  add() adds the bin means of one
/// set of samples with weight dt; mean_*() are the dt-weighted means (NaN where a bin never
/// had a sample).
class WallStressBins {
public:
  /// `bins` bins of width `bin_width` [m] (both > 0; std::invalid_argument otherwise).
  WallStressBins(double bin_width, std::size_t bins);

  /// Adds the samples of one step: their means per bin, weighted with dt [s]; `coordinate`
  /// gives each sample's s.
  void add(const std::vector<WallStressSample>& samples,
           const std::function<double(const Vec<2>&)>& coordinate, double dt);
  /// Forgets everything added so far (a new averaging window).
  void clear();

  std::size_t size() const { return time_.size(); }
  double bin_width() const { return width_; }
  /// The centre of bin k [m].
  double centre(std::size_t k) const { return (static_cast<double>(k) + 0.5) * width_; }
  /// The dt-weighted mean normal pressure of bin k [Pa] (NaN without samples).
  double mean_normal(std::size_t k) const;
  /// The dt-weighted mean shear stress of bin k [Pa] (NaN without samples).
  double mean_shear(std::size_t k) const;
  /// The summed dt of bin k [s].
  double time(std::size_t k) const { return time_[k]; }

private:
  double width_;
  std::vector<double> normal_dt_, shear_dt_, time_;
};

} // namespace caisson::sph
