#pragma once
/// @file
/// Fixed walls made of dummy (boundary) particles, several layers thick (the kernel support).
///
/// Every step the wall particles take pressure and density from the water around them
/// (Adami, Hu & Adams 2012, J. Comput. Phys. 231:7057, eq 27):
///   p_w = [ sum_f p_f W_wf + (g - a_w) . sum_f rho_f (x_w - x_f) W_wf ] / sum_f W_wf,
///   rho_w = EOS^-1(p_w),
/// and a velocity for the viscous terms: no-slip  v_w = 2 v_wall - v~_w,  free-slip  v_w = v~_w,
/// with v~_w = sum_f v_f W_wf / sum_f W_wf.  The continuity equation uses the wall's own
/// velocity v_wall.  This gives the paper's boundary conditions I (free slip, the symmetry plane)
/// and II (no slip).  The soil's counterpart (extrapolated effective stress and velocity) is in
/// sph/soil/soil.h.

#include <cstdint>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "sph/core/kernel.h"
#include "sph/core/neighbour_search.h"
#include "sph/core/particles.h"

namespace caisson::sph {

template <int dim>
struct WaterPhase;
template <int dim>
class WaterModel;

/// Boundary condition of a wall particle.  Water is frictionless on `friction` and `coulomb`
/// walls (it sees them as free-slip); soil slides on them with the Coulomb friction angle
/// Soil/wall_friction_angle: on `friction` walls through the dummies' shear stress (capped at
/// tan(delta) |sigma_nn| of the extrapolated stress), on `coulomb` walls through a contact
/// force on each soil particle, tan(delta) times the normal force the wall exerts on it
/// (the dummies are free-slip; sph/soil/soil.h; fixed walls only: the slip is the particle's
/// own tangential velocity).
enum class WallSlip : char { no_slip = 0, free_slip = 1, friction = 2, coulomb = 3 };

/// The name of a wall condition in a scene file: "no_slip", "free_slip", "friction" or
/// "coulomb".
const char* wall_slip_name(WallSlip slip);
/// The (name, condition) pairs of `slips`, in that order: the options of a scene's wall
/// condition for ParameterVisitor::choice.
std::vector<std::pair<std::string, WallSlip>>
wall_slip_options(std::initializer_list<WallSlip> slips);

/// The dummy particles of the fixed walls.  The fields a phase extrapolates onto the walls are
/// sized only when the scene has that phase (resize_fields).
template <int dim>
struct WallPhase {
  // ---- geometry and boundary condition ----
  std::vector<Vec<dim>> x;      ///< position [m]
  std::vector<Vec<dim>> normal; ///< unit wall normal pointing into the domain
  std::vector<Vec<dim>> v_wall; ///< prescribed wall velocity [m/s]
  std::vector<double> volume;   ///< particle volume dx^dim [m^dim]
  std::vector<char> slip;       ///< WallSlip per particle
  std::vector<std::int64_t> id; ///< persistent id
  // ---- extrapolated from the water every step (Adami et al. 2012) ----
  std::vector<double> p;        ///< pressure [Pa]
  std::vector<double> rho;      ///< (intrinsic) density [kg/m^3]
  std::vector<double> m;        ///< (intrinsic) mass rho * volume [kg]
  std::vector<double> p_rho2;   ///< p / rho^2 of the pair sum (p - p_h with the split)
  std::vector<double> c;        ///< speed of sound [m/s]
  std::vector<Vec<dim>> v_visc; ///< velocity seen by the viscous terms [m/s]
  /// velocity seen by the water's continuity equation [m/s]: the wall's own at a no-slip wall;
  /// elsewhere the water's extrapolated tangential velocity with the wall's normal one
  std::vector<Vec<dim>> v_cont;
  // ---- extrapolated from the soil every step (sph/soil/soil.h) ----
  std::vector<Tensor3> soil_stress; ///< effective stress [Pa]
  std::vector<double> soil_rho;     ///< soil density [kg/m^3]
  std::vector<Vec<dim>> soil_v;     ///< velocity seen by the soil's strain rate [m/s]

  std::size_t size() const { return x.size(); }

  /// Adds one wall particle (normal: unit, into the domain).
  void push_back(const Vec<dim>& pos, const Vec<dim>& n, double vol, WallSlip s, std::int64_t pid) {
    x.push_back(pos);
    normal.push_back(n);
    v_wall.push_back(Vec<dim>::Zero());
    volume.push_back(vol);
    slip.push_back(static_cast<char>(s));
    id.push_back(pid);
  }

  /// Sizes the extrapolated fields of the phases the scene has.
  void resize_fields(bool water, bool soil) {
    const std::size_t n = water ? size() : 0;
    p.resize(n, 0.0);
    rho.resize(n, 0.0);
    m.resize(n, 0.0);
    p_rho2.resize(n, 0.0);
    c.resize(n, 0.0);
    v_visc.resize(n, Vec<dim>::Zero());
    v_cont.resize(n, Vec<dim>::Zero());
    const std::size_t s = soil ? size() : 0;
    soil_stress.resize(s, Tensor3::Zero());
    soil_rho.resize(s, 0.0);
    soil_v.resize(s, Vec<dim>::Zero());
  }

  template <class F>
  void for_each_array(F&& f) {
    f("position", x, kState | kOutput);
    f("normal", normal, kState | kOutput);
    f("wall_velocity", v_wall, kState);
    f("volume", volume, kState);
    f("slip", slip, kState | kOutput);
    f("id", id, kState | kOutput);
    f("pressure", p, kOutput);
    f("density", rho, kOutput);
    f("mass", m, kScratch);
    f("p_over_rho2", p_rho2, kScratch);
    f("sound_speed", c, kScratch);
    f("velocity", v_visc, kOutput);
    f("continuity_velocity", v_cont, kScratch);
    f("soil_stress", soil_stress, kOutput);
    f("soil_density", soil_rho, kScratch);
    f("soil_velocity", soil_v, kScratch);
  }
};

/// Extrapolates pressure, density and viscous velocity from the water to every wall particle.
template <int dim>
void extrapolate_water_to_walls(WallPhase<dim>& walls, const WaterPhase<dim>& water,
                                const CellGrid<dim>& grid, const CellList<dim>& water_cells,
                                const WendlandC2<dim>& kernel, const WaterModel<dim>& model);

} // namespace caisson::sph
