#pragma once
/// @file
/// Weakly compressible water (the seed paper's eqs 12, 17, 19 with n = 1, and 23-25).
///
///  continuity (17) + delta-SPH (24-25):
///    drho_a/dt = sum_b m_b v_ab . grad_a W_ab
///              + delta h c_f sum_b (m_b/rho_b) Psi_ab . grad_a W_ab,
///    Psi_ab = 2 (rho_a - rho_b) x_ab / (|x_ab|^2 + eta^2)           (Molteni & Colagrossi 2009)
///  or, by default, with the hydrostatic part of the density removed from Psi (Fourtakas et al.
///  2019, as DualSPHysics 5): rho_a - rho_b -> (rho_a - rho_a^H) - (rho_b - rho_b^H); or the
///  original delta-SPH of Antuono et al. (2010) / Marrone et al. (2011) ("antuono"):
///  Psi_ab = 2 (rho_a - rho_b) x_ab / r^2 - (<grad rho>_a + <grad rho>_b), with the
///  renormalised gradient <grad rho>_a = L_a sum_b V_b (rho_b - rho_a) grad_a W_ab, which
///  vanishes for any linear density field: it damps particle-scale noise but leaves smooth
///  fields (a hydrostatic column, the excess pore pressure of a consolidating soil) alone.  The
///  plain form of the paper diffuses the hydrostatic density gradient itself, which for the
///  caisson's c_f = 30 m/s (37% compression at 108 m depth) drives a spurious flow; the choice is
///  the parameter Water/density_diffusion, "molteni_colagrossi" is the paper's eq 25. momentum (19,
///  n = 1):
///    dv_a/dt = -sum_b m_b (p_a/rho_a^2 + p_b/rho_b^2 + Pi_ab) grad_a W_ab
///              + sum_b m_b 4 nu (x_ab . grad_a W_ab) / ((rho_a + rho_b)(r^2 + eta^2)) v_ab + g
///  Pi_ab: Monaghan's artificial viscosity, -alpha cbar mu_ab / rhobar for v_ab . x_ab < 0,
///  mu_ab = h v_ab . x_ab / (r^2 + eta^2).  The laminar term is the Morris (1997) / Lo & Shao
///  (2002) discretisation of the Newtonian stress (eqs 10-11) for nearly incompressible flow; it
///  needs no second pass over the neighbours to build velocity gradients first.
///  In a mixture (sph/mixture/mixture.h) rho is the apparent density n rho~ and the pressure is
///  that of the intrinsic density rho~ = rho/n.  The continuity equation (17) is written for the
///  apparent density; the momentum terms use the intrinsic mass m/n and density rho/n, i.e. the
///  pore water obeys the pure-water equation in intrinsic variables.  That is eq 19's
///  -grad(n p~) + p~ grad(n) = -n grad(p~) discretised as one term (a departure from the paper,
///  which discretises the two terms separately: they are large where p~ is, cancel only
///  approximately, and the remainder, proportional to p~, drives the pore water sideways along
///  walls under load).
///  Tait equation of state (12): p = B ((rho/rho0)^gamma - 1), B = rho0 c_f^2 / gamma.
///  With Water/hydrostatic_split the pressure term is -grad p_h / rho~ (exact, rho_h g below the
///  reference level) plus the pair sum above of the excess p~ - p_h (walls alike).
///
/// Walls are dummy particles (sph/boundary/walls.h) whose pressure and density were
/// extrapolated from the water (Adami et al. 2012); they enter the pressure, viscous and
/// continuity sums, not the density diffusion.

#include <string>
#include <vector>

#include "common/parameters.h"
#include "sph/core/kernel.h"
#include "sph/core/neighbour_search.h"
#include "sph/core/particles.h"

namespace caisson::sph {

template <int dim>
struct WallPhase;

/// Which density-diffusion term the continuity equation carries.
enum class DensityDiffusion { none, molteni_colagrossi, fourtakas, antuono };

/// Parameters of the water phase (section "Water").
struct WaterParameters {
  double reference_density = 1000.0;  ///< rho_f0 [kg/m^3]
  double sound_speed = 30.0;          ///< c_f, numerical speed of sound at rho0 [m/s]
  double gamma = 7.0;                 ///< Tait exponent [-]
  double dynamic_viscosity = 1e-3;    ///< mu [Pa s]
  double artificial_viscosity = 0.02; ///< Monaghan alpha [-]
  DensityDiffusion density_diffusion = DensityDiffusion::fourtakas;
  double delta = 0.1;       ///< delta-SPH coefficient delta_f [-]
  int shepard_interval = 0; ///< Shepard re-initialisation every N steps (0 = never)
  /// Kernel gradient correction of the pressure term (Bonet & Lok 1999): grad W -> L_a grad W,
  /// L_a = (sum_b V_b x_ba (x) grad_a W_ab)^-1, in the antisymmetric form
  /// -sum_b m_b (p_a/rho_a^2 L_a + p_b/rho_b^2 L_b) grad_a W_ab (linear momentum is conserved).
  bool gradient_correction = false;
  /// Hydrostatic split of the pressure term: -grad p = -grad p_h - grad (p - p_h), with p_h the
  /// hydrostatic pressure of this equation of state below the model's reference level
  /// (WaterModel::hydrostatic_pressure), its gradient rho_h g applied exactly as a body force
  /// and only the excess p - p_h through the SPH pair sum (walls alike).  The symmetric pair
  /// sum of a large background pressure is a negative stiffness for the square lattice's
  /// zero-energy modes (docs/architecture.md, "Departures"), and its lattice error is the
  /// ~1% background of the uncorrected gradient; the split removes both.  It assumes the free
  /// surface is near the reference level (a tank or soil at rest, the caisson), not a collapsing
  /// column: off by default.
  bool hydrostatic_split = false;
  /// Linear artificial bulk viscosity alpha_b (Landshoff / von Neumann-Richtmyer's linear term):
  /// a viscous pressure q_a = -alpha_b rho~_a c_a h (div v)_a added to the pressure of the pair
  /// sum (not to the pore pressure p or the EPWP), (div v)_a = -(1/rho_a) sum_b m_b v_ab .
  /// grad_a W_ab (the continuity sum, walls included), computed in a pass of its own before the
  /// pair loop.  It damps the compression waves of the water: the decay rate of a sound wave of
  /// wavenumber k is alpha_b h c k^2 / 2 (at the lattice scale k = pi/dx, h = 1.41 dx: 2.2
  /// alpha_b c / h), and moves no mass.  So, unlike a density diffusion (delta-SPH), it cannot
  /// drain a quasi-static excess pore pressure: under undrained loading the pore water's
  /// divergence is only (n/K_f) dp/dt, and q / p ~ alpha_b n h / (c T) for a load of duration T
  /// (5e-5 for the caisson's blade with c_f = 1480 m/s, alpha_b = 0.1, T = 1 s).  0 = off
  /// (default).  A departure from the seed paper (docs/architecture.md).
  double bulk_viscosity = 0.0;

  void declare(ParameterVisitor& v);
  /// Re-checks the ranges (for structs filled in code); throws InputError.
  void check() const;
};

/// The Tait equation of state, eq 12.
class TaitEquationOfState {
public:
  TaitEquationOfState() = default;
  TaitEquationOfState(double rho0, double c0, double gamma);

  /// p(rho) [Pa].
  double pressure(double rho) const {
    const double r = rho * inv_rho0_;
    return b_ * (power(r) - 1.0);
  }
  /// rho(p), the inverse (p > -B) [kg/m^3].
  double density(double p) const;
  /// Speed of sound c(rho) = c0 (rho/rho0)^((gamma-1)/2) [m/s].
  double sound_speed(double rho) const;

  double b() const { return b_; }
  double rho0() const { return rho0_; }
  double c0() const { return c0_; }
  double gamma() const { return gamma_; }

private:
  double power(double r) const {
    if (gamma7_) {
      const double r2 = r * r;
      return r2 * r2 * r2 * r;
    }
    return std::pow(r, gamma_);
  }
  double rho0_ = 1000, inv_rho0_ = 1e-3, c0_ = 30, gamma_ = 7, b_ = 0;
  bool gamma7_ = true;
};

/// The water particles: the common arrays plus pressure and the per-step scratch arrays.
template <int dim>
struct WaterPhase : ParticleArrays<dim> {
  std::vector<double> p;          ///< pressure [Pa] (from the EOS at the integer level); in a
                                  ///< mixture the pore water pressure of the intrinsic density
  std::vector<double> c;          ///< speed of sound [m/s] (scratch)
  std::vector<double> p_rho2;     ///< p~ / rho~^2 of the pair sum (scratch; the intrinsic pressure
                                  ///< and density; p~ - p_h with the hydrostatic split)
  std::vector<double> rho_diff;   ///< the density the delta-SPH term diffuses (scratch)
  std::vector<Mat<dim>> L;        ///< kernel gradient correction matrix (scratch, only if used)
  std::vector<double> volume;     ///< m / rho (scratch, only with the gradient correction)
  std::vector<Vec<dim>> grad_rho; ///< renormalised density gradient (scratch, Antuono term)
  // ---- mixture only (empty otherwise): rho is the apparent density n rho~ ----
  std::vector<double> n;        ///< porosity, interpolated from the soil (eq 15) [-]
  std::vector<double> rho_i;    ///< intrinsic density rho / n (scratch) [kg/m^3]
  std::vector<double> m_i;      ///< intrinsic mass m / n (scratch) [kg]
  std::vector<Vec<dim>> a_p;    ///< the pressure term's acceleration -grad(p~)/rho~ (scratch)
  std::vector<double> epwp;     ///< excess pore water pressure p - p_hydrostatic [Pa]
  std::vector<Vec<dim>> a_drag; ///< drag acceleration of the last step [m/s^2]
  // ---- Mixture/pore_density = rate only (empty otherwise) ----
  std::vector<double> rho_t;      ///< intrinsic density rho~ at the integer level [kg/m^3]
  std::vector<double> rho_t_half; ///< rho~ at the half level [kg/m^3]
  std::vector<double> drho_t;     ///< its rate, the mixture's storage equation [kg/m^3/s]
  std::vector<Vec<dim>> v_s;      ///< the soil's velocity at the particle (scratch) [m/s]

  template <class F>
  void for_each_array(F&& f) {
    ParticleArrays<dim>::for_each_array(f);
    f("pressure", p, kOutput);
    f("sound_speed", c, kScratch);
    f("p_over_rho2", p_rho2, kScratch);
    f("diffused_density", rho_diff, kScratch);
    f("gradient_correction", L, kScratch);
    f("volume", volume, kScratch);
    f("density_gradient", grad_rho, kScratch);
    f("porosity", n, kOutput);
    f("intrinsic_density", rho_i, kOutput);
    f("intrinsic_mass", m_i, kScratch);
    f("pressure_acceleration", a_p, kScratch);
    f("excess_pore_pressure", epwp, kOutput);
    f("drag_acceleration", a_drag, kState);
    f("intrinsic_density_state", rho_t, kState);
    f("intrinsic_density_half", rho_t_half, kState);
    f("intrinsic_density_rate", drho_t, kState);
    f("soil_velocity", v_s, kScratch);
  }
  /// Sizes the per-particle arrays that are not part of ParticleArrays::push_back; the
  /// mixture fields only when `porous`.
  void resize_fields(bool porous = false) {
    const std::size_t n_p = this->size();
    p.resize(n_p, 0.0);
    c.resize(n_p, 0.0);
    p_rho2.resize(n_p, 0.0);
    rho_diff.resize(n_p, 0.0);
    L.resize(n_p, Mat<dim>::Identity());
    const std::size_t m = porous ? n_p : 0;
    n.resize(m, 1.0);
    rho_i.resize(m, 0.0);
    m_i.resize(m, 0.0);
    a_p.resize(m, Vec<dim>::Zero());
    epwp.resize(m, 0.0);
  }
  /// Whether the phase is the pore water of a mixture (it has a porosity field).
  bool porous() const { return !n.empty(); }
  /// Whether the intrinsic density is a state of its own (Mixture/pore_density = rate).
  bool rate_pore_density() const { return !rho_t.empty() && rho_t.size() == this->size(); }
  /// Intrinsic density of particle k: rho / n, or the integrated rho~ (rate_pore_density).
  double intrinsic_density(std::size_t k) const {
    if (rate_pore_density())
      return rho_t[k];
    return n.empty() ? this->rho[k] : this->rho[k] / n[k];
  }
  /// Mixture/pore_density = rate: sizes rho~ and starts it at rho / n (both time levels; the
  /// porosity must be up to date).  Does nothing where it is already sized (a restart).
  void initialise_pore_density() {
    if (rate_pore_density())
      return;
    const std::size_t n_p = this->size();
    rho_t.resize(n_p);
    rho_t_half.resize(n_p);
    drho_t.assign(n_p, 0.0);
    for (std::size_t k = 0; k < n_p; ++k) {
      rho_t[k] = this->rho[k] / n[k];
      rho_t_half[k] = this->rho_half[k] / n[k];
    }
  }
};

/// What a rate evaluation reports for the time-step criteria.
struct RateStatistics {
  double max_signal_speed = 0.0; ///< max_a (c_a + |v_a|) [m/s]
  int max_signal_particle = -1;
  double max_acceleration = 0.0; ///< max_a |a_a| [m/s^2]
  int max_acceleration_particle = -1;
  void merge(const RateStatistics& o);
  /// Takes particle `particle`'s signal speed and acceleration magnitude into the maxima.
  void observe(int particle, double signal_speed, double acceleration) {
    merge({signal_speed, particle, acceleration, particle});
  }
};

/// The water model: parameters, equation of state, gravity and the density-diffusion
/// reference level.
template <int dim>
class WaterModel {
public:
  WaterModel(const WaterParameters& params, const Vec<dim>& gravity, double reference_level);

  const WaterParameters& parameters() const { return params_; }

  /// In a mixture: the fraction of the delta-SPH term kept between pore-water particles (n < 1).
  /// The term diffuses the pore pressure like a drainage without drag, with the diffusivity
  /// delta h c_f (0.65 m^2/s in the consolidation scene, ~9 m^2/s in the caisson scene, against
  /// consolidation coefficients of 1e-3 to 1e-1 m^2/s), so it is off in the pores by default
  /// (MixtureParameters::pore_water_diffusion).
  void set_pore_diffusion_factor(double f) { pore_diffusion_ = f; }
  /// Particles flagged near a structure (ParticleArrays::near) integrate the continuity
  /// equation with the renormalised divergence, drho_a/dt = rho_a L_a sum_b V_b (v_a - v_b) .
  /// grad_a W_ab (walls included), which is exact for a linear velocity field on the one-sided
  /// support next to the structure, instead of the plain sum (Contact/near_structure_density =
  /// corrected_continuity; ParticleSystem sets it).
  void set_corrected_continuity_near_structure(bool on) { corrected_near_ = on; }
  const TaitEquationOfState& eos() const { return eos_; }
  const Vec<dim>& gravity() const { return gravity_; }

  /// Hydrostatic pressure at x below the reference level, for the weakly compressible water of
  /// this equation of state (dp/dz = rho(p) g integrated exactly):
  ///   p = B [ (1 + (gamma-1)/gamma rho0 g d / B)^(gamma/(gamma-1)) - 1 ],  d = depth >= 0,
  /// which tends to rho0 g d for rho0 g d << B (0.5% above it at the bottom of a column with
  /// c_f = 10 sqrt(g H); 23% above it at 108 m depth with c_f = 30 m/s).
  double hydrostatic_pressure(const Vec<dim>& x) const;
  /// The density of that hydrostatic state, rho0 (1 + (gamma-1)/gamma rho0 g d / B)^(1/(gamma-1)).
  double hydrostatic_density(const Vec<dim>& x) const;
  /// Depth of x below the reference level along g (0 above it).
  double depth(const Vec<dim>& x) const;
  /// The reference level (height along -g of the hydrostatic state's free surface) [m].
  double reference_level() const { return reference_level_; }
  /// Moves the reference level (the free water level as it is now, e.g. measured each step by
  /// the scene): the hydrostatic state, the excess pore pressure, the split and the delta-SPH
  /// reference follow it.  Throws std::invalid_argument for a value that is not finite.
  void set_reference_level(double level);

  /// Pressure, speed of sound, p/rho^2 and (if used) the hydrostatic density of every particle.
  void update_pressure(WaterPhase<dim>& w) const;

  /// Density rate and acceleration of every water particle from its water neighbours and the
  /// wall dummies (`walls` may be null).  Writes w.drho and w.a (gravity included).
  RateStatistics compute_rates(WaterPhase<dim>& w, const CellGrid<dim>& grid,
                               const CellList<dim>& water_cells, const WallPhase<dim>* walls,
                               const CellList<dim>* wall_cells,
                               const WendlandC2<dim>& kernel) const;

  /// Shepard re-initialisation of the density, eq 23 (water neighbours only); shifts the
  /// half-level density by the same amount.
  void shepard_filter(WaterPhase<dim>& w, const CellGrid<dim>& grid,
                      const CellList<dim>& water_cells, const WendlandC2<dim>& kernel) const;

private:
  /// The corrections compute_rates needs before its pair loop: L (the gradient correction, the
  /// Antuono term or the corrected continuity next to a structure) and the density gradient
  /// (Antuono).  Returns whether any particle uses the corrected continuity.
  bool prepare_corrections(WaterPhase<dim>& w, const CellGrid<dim>& grid,
                           const CellList<dim>& water_cells, const WallPhase<dim>* walls,
                           const CellList<dim>* wall_cells, const WendlandC2<dim>& kernel) const;
  void compute_gradient_correction(WaterPhase<dim>& w, const CellGrid<dim>& grid,
                                   const CellList<dim>& water_cells, const WallPhase<dim>* walls,
                                   const CellList<dim>* wall_cells,
                                   const WendlandC2<dim>& kernel) const;
  /// Water/bulk_viscosity: adds q_a / rho~_a^2 to p_rho2 (the pair sum's pressure), q_a =
  /// -alpha_b rho~_a c_a h (div v)_a from the continuity sum of the current state.
  void add_bulk_viscosity(WaterPhase<dim>& w, const CellGrid<dim>& grid,
                          const CellList<dim>& water_cells, const WallPhase<dim>* walls,
                          const CellList<dim>* wall_cells, const WendlandC2<dim>& kernel) const;
  /// L (as compute_gradient_correction gives it, bit for bit) and the renormalised density
  /// gradient grad_rho of Antuono's term, in one pass over the neighbours.
  void compute_density_gradient(WaterPhase<dim>& w, const CellGrid<dim>& grid,
                                const CellList<dim>& water_cells, const WallPhase<dim>* walls,
                                const CellList<dim>* wall_cells,
                                const WendlandC2<dim>& kernel) const;

  WaterParameters params_;
  double pore_diffusion_ = 0.0;
  bool corrected_near_ = false;
  TaitEquationOfState eos_;
  Vec<dim> gravity_;
  double g_norm_;
  double reference_level_;
};

/// Mixture/pore_density = rate: the leapfrog kick of the intrinsic density, rho~_half +=
/// (dt_prev + dt)/2 drho~ (as leapfrog_kick does for rho); nothing where it is not a state.
template <int dim>
void pore_density_kick(WaterPhase<dim>& w, double dt_prev, double dt);
/// Mixture/pore_density = rate: the drift's prediction rho~ = rho~_half + dt/2 drho~.
template <int dim>
void pore_density_drift(WaterPhase<dim>& w, double dt);

/// The free water level over the vertical band lower <= x[0] <= upper (2D: a band of columns;
/// the first coordinate is horizontal, the last one vertical and g points down it): the area the
/// water fills per unit width of the band on top of `bottom`,
///   level = bottom + sum_a V_a w(x_a) / integral of w,   V_a = m_a / rho_a,
/// with w = 1 inside the band, tapering linearly to 0 over `taper` beyond each end, so that a
/// particle crossing an end moves the level continuously.  V_a is the apparent volume (the share
/// of the mixture a pore-water particle stands for), so the sum counts the soil's pores and the
/// free water above it alike: the level of the water surface.  The sum runs in index order (the
/// result does not depend on the thread count).  Throws std::invalid_argument unless
/// lower < upper and taper >= 0.
template <int dim>
double free_water_level(const WaterPhase<dim>& w, double lower, double upper, double taper,
                        double bottom);

} // namespace caisson::sph
