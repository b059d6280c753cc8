#include "sph/contact/contact.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace caisson::sph {

void ContactParameters::declare(ParameterVisitor& v) {
  v.real("residual_penetration", residual_penetration, "-", Range::closed(0.0, 0.5),
         "varsigma of eq 20: the fraction of a penetration left after the contact force (the "
         "paper uses 0.01-0.1)");
  v.real("soil_friction", soil_friction, "-", Range::non_negative(),
         "Coulomb friction coefficient xi between soil and structure (eq 22); water is "
         "frictionless");
  v.real("distance", distance, "-", Range::open_closed(0.0, 2.0),
         "Contact distance d0 in units of the particle spacing dx");
  v.flag("truncate_support", truncate_support,
         "Block particle pairs whose line crosses the structure (support-domain truncation)");
  v.choice("near_structure_density", near_structure_density,
           {{"corrected_continuity", NearStructureDensity::corrected_continuity},
            {"shepard", NearStructureDensity::shepard},
            {"none", NearStructureDensity::none}},
           "Density of the particles whose support the structure truncates: "
           "corrected_continuity (the continuity equation with the renormalised velocity "
           "divergence, first-order exact on a one-sided support; the caisson scenes' default), "
           "shepard (the paper's eq 23 every step: a Shepard average, which diffuses the pore "
           "pressure next to the wall with a diffusivity ~ h^2/dt; the default of the other "
           "scenes) or none (the plain continuity sum)");
  v.flag("intrinsic_reinitialisation", intrinsic_reinitialisation,
         "In a mixture, eq 23 averages the pore water's intrinsic density rho/n (true) or its "
         "apparent density rho (false: mixes the porosities next to the excavated well)");
  v.flag("hydrostatic_reinitialisation", hydrostatic_reinitialisation,
         "Eq 23 averages the water's deviation from its hydrostatic density (true) or the "
         "density itself (false: the Shepard average over the one-sided support at the blade "
         "and the free surface takes the deeper neighbours' density and, repeated every step, "
         "pumps the pore pressure up)");
  v.real("step_factor", step_factor, "-", Range::open_closed(0.0, 1.0),
         "Time step <= factor * d0 / largest surface speed");
}

template <int dim>
ContactModel<dim>::ContactModel(const ContactParameters& params, double dx, double support)
    : params_(params)
    , d0_(params.distance * dx)
    , support_(support) {}

template <int dim>
void ContactModel<dim>::set_surface(const ContactSurface& surface) {
  static_assert(dim == 2 || dim == 3, "");
  surface_ = surface;
  if constexpr (dim == 2) {
    std::vector<Vec<dim>> polygon;
    for (std::size_t k = 0; k < surface.n_vertices(); ++k)
      polygon.emplace_back(surface.vertices[2 * k], surface.vertices[2 * k + 1]);
    occluder_.set_polygon(polygon, 0.05 * d0_);
  }
}

template <int dim>
void ContactModel<dim>::mark_near(ParticleArrays<dim>& p, double radius) const {
  occluder_.mark_near(p.x, radius, p.near);
  p.occluder = params_.truncate_support ? &occluder_ : nullptr;
}

template <int dim>
typename ContactModel<dim>::Closest ContactModel<dim>::closest(const Vec<dim>& x) const {
  Closest best;
  best.distance = std::numeric_limits<double>::infinity();
  if constexpr (dim == 2) {
    const std::size_t ns = surface_.n_segments();
    double best2 = std::numeric_limits<double>::infinity();
    for (std::size_t s = 0; s < ns; ++s) {
      const std::size_t e = surface_.segment_end(s);
      const Vec<2> a(surface_.vertices[2 * s], surface_.vertices[2 * s + 1]);
      const Vec<2> b(surface_.vertices[2 * e], surface_.vertices[2 * e + 1]);
      const Vec<2> ab = b - a;
      const double l2 = ab.squaredNorm();
      const double xi = l2 > 0 ? std::clamp((x - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
      const Vec<2> q = a + xi * ab;
      const double d2 = (x - q).squaredNorm();
      if (d2 < best2) {
        best2 = d2;
        best.segment = s;
        best.xi = xi;
        best.point = q;
      }
    }
    const bool in = occluder_.inside(x);
    const double d = std::sqrt(best2);
    const Vec<2> n_seg(surface_.normals[2 * best.segment], surface_.normals[2 * best.segment + 1]);
    // On a segment's interior its normal; at a vertex (a corner, the blade tip) the direction
    // from the vertex to the particle.
    const bool at_vertex = best.xi <= 0.0 || best.xi >= 1.0;
    if (at_vertex && d > 1e-12 * (d0_ + 1.0))
      best.normal = (in ? -1.0 : 1.0) * (x - best.point) / d;
    else
      best.normal = n_seg;
    best.distance = in ? -d : d;
  }
  return best;
}

template <int dim>
ContactStatistics ContactModel<dim>::apply(ParticleArrays<dim>& p, const ContactPhase phase,
                                           double dt_prev, double dt,
                                           ContactRecords& records) const {
  ContactStatistics stats;
  if constexpr (dim != 2) {
    return stats; // the contact is implemented in 2D
  } else {
    if (surface_.n_segments() == 0 || p.near.size() != p.size())
      return stats;
    const double kick = 0.5 * (dt_prev + dt);
    const double keep = 1.0 - params_.residual_penetration;
    const double xi_f = params_.soil_friction;
    const bool friction = phase == ContactPhase::soil;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!p.near[i])
        continue;
      const Closest c = closest(p.x[i]);
      if (!(c.distance < d0_ + support_))
        continue;
      const auto vs = surface_.velocity(c.segment, c.xi);
      const Vec<dim> v_surface(vs[0], vs[1]);
      const Vec<dim> v_trial = p.v_half[i] + kick * p.a[i];
      const Vec<dim> v_rel = v_trial - v_surface;
      const double d_pred = c.distance + dt * v_rel.dot(c.normal);
      if (d_pred >= d0_)
        continue;
      const double penetration = d0_ - d_pred;
      const double a_n = keep * penetration / (dt * kick);
      Vec<dim> a = a_n * c.normal;
      if (friction && xi_f > 0) {
        const Vec<dim> v_t = v_rel - v_rel.dot(c.normal) * c.normal;
        Vec<dim> a_t = -v_t / kick;
        const double cap = xi_f * a_n;
        const double at = a_t.norm();
        if (at > cap)
          a_t *= cap / at;
        a += a_t;
      }
      p.a[i] += a;
      const Vec<dim> reaction = -p.m[i] * a;
      records.add({c.point[0], c.point[1]}, {reaction[0], reaction[1]}, static_cast<int>(c.segment),
                  phase);
      ++stats.contacts;
      stats.max_penetration = std::max(stats.max_penetration, d0_ - c.distance);
    }
    return stats;
  }
}

template <int dim>
double ContactModel<dim>::time_step_limit() const {
  double vmax = 0;
  for (std::size_t k = 0; k + 1 < surface_.velocities.size(); k += 2)
    vmax = std::max(vmax, std::hypot(surface_.velocities[k], surface_.velocities[k + 1]));
  vmax += surface_.hidden_speed; // an upper bound of the surface's full speed
  return vmax > 0 ? params_.step_factor * d0_ / vmax : std::numeric_limits<double>::infinity();
}

template class ContactModel<2>;
template class ContactModel<3>;

} // namespace caisson::sph
