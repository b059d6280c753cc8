#pragma once
/// @file
/// Structure-of-arrays particle storage.
///
/// Every phase (water, soil, wall dummies) is a plain struct of contiguous std::vector arrays,
/// one element per particle.  A phase lists its arrays in `for_each_array(f)`, calling
/// `f(name, array, flags)` for each; generic code (reordering by cell, removing particles,
/// checkpoints, HDF5 output) goes through that list, so a field added to a phase is
/// automatically reordered, removed, checkpointed and (if flagged) written.
///
/// Optional fields of a phase are empty vectors when the scene does not use them; the generic
/// operations skip arrays whose size differs from the particle count.

#include <cstdint>
#include <string>
#include <vector>

#include "sph/core/types.h"

namespace caisson::sph {
template <int dim>
class Occluder;
}

namespace caisson::sph {

/// Flags of a particle array.
enum ArrayFlags : unsigned {
  kScratch = 0,      ///< recomputed every step: neither written nor checkpointed
  kState = 1u << 0,  ///< part of the time-integration state: checkpointed
  kOutput = 1u << 1, ///< written to the particle output files
};

/// The arrays every particle phase has.  Time levels follow the leapfrog scheme of
/// sph/solver/integrator.h: `x` at the integer level n, `v_half`/`rho_half` at n - 1/2,
/// `v`/`rho` the predicted values at n used by the rate evaluation and by the output.
template <int dim>
struct ParticleArrays {
  std::vector<Vec<dim>> x;      ///< position [m]
  std::vector<Vec<dim>> v;      ///< velocity at the integer level (predicted) [m/s]
  std::vector<Vec<dim>> v_half; ///< velocity at the half level [m/s]
  std::vector<Vec<dim>> a;      ///< acceleration (rate) [m/s^2]
  std::vector<double> m;        ///< mass [kg] (per unit length^(3-dim))
  std::vector<double> rho;      ///< density at the integer level (predicted) [kg/m^3]
  std::vector<double> rho_half; ///< density at the half level [kg/m^3]
  std::vector<double> drho;     ///< density rate [kg/m^3/s]
  std::vector<std::int64_t> id; ///< persistent particle id (survives reordering and removal)
  std::vector<char> near;       ///< within a kernel support of a structure (scratch; only with one)
  /// The structure that truncates the supports of this phase's particles (null: none).
  const Occluder<dim>* occluder = nullptr;

  /// Number of particles.
  std::size_t size() const { return x.size(); }

  template <class F>
  void for_each_array(F&& f) {
    f("position", x, kState | kOutput);
    f("velocity", v, kState | kOutput);
    f("velocity_half", v_half, kState);
    f("acceleration", a, kState);
    f("mass", m, kState | kOutput);
    f("density", rho, kState | kOutput);
    f("density_half", rho_half, kState);
    f("density_rate", drho, kState);
    f("id", id, kState | kOutput);
    f("near_structure", near, kScratch);
  }

  /// Adds one particle at rest with mass m and density rho.
  void push_back(const Vec<dim>& pos, double mass, double density, std::int64_t pid) {
    x.push_back(pos);
    v.push_back(Vec<dim>::Zero());
    v_half.push_back(Vec<dim>::Zero());
    a.push_back(Vec<dim>::Zero());
    m.push_back(mass);
    rho.push_back(density);
    rho_half.push_back(density);
    drho.push_back(0.0);
    id.push_back(pid);
  }
};

/// Applies `new[k] = old[perm[k]]` to every array of `phase` that has one entry per particle.
template <class Phase>
void permute_particles(Phase& phase, const std::vector<int>& perm) {
  const std::size_t n = phase.size();
  phase.for_each_array([&](const char*, auto& array, unsigned) {
    if (array.size() != n)
      return;
    using Array = std::remove_reference_t<decltype(array)>;
    Array tmp(n);
    for (std::size_t k = 0; k < n; ++k)
      tmp[k] = array[static_cast<std::size_t>(perm[k])];
    array.swap(tmp);
  });
}

/// Removes the particles with `remove[i] != 0` from every per-particle array (order kept).
template <class Phase>
void erase_particles(Phase& phase, const std::vector<char>& remove) {
  const std::size_t n = phase.size();
  phase.for_each_array([&](const char*, auto& array, unsigned) {
    if (array.size() != n)
      return;
    std::size_t k = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (!remove[i])
        array[k++] = array[i];
    array.resize(k);
  });
}

} // namespace caisson::sph
