#pragma once
/// @file
/// Linear elasticity of a structure (the deformable caisson, the clamped plate), static or
/// dynamic (Newmark), in the style of the deal.II tutorials step-8 / step-18 / step-40: one
/// problem class with setup_system(), assemble_system(), solve() (or start_dynamics() and
/// solve_dynamic()) and output_results().
///
/// The structure is loaded by its self-weight rho g and by tractions given at the quadrature
/// points of its *coupling boundary* (a set of boundary ids); it is held by Dirichlet
/// boundaries (clamped or a prescribed displacement).  The stiffness matrix, the self-weight
/// and the Dirichlet lift are assembled once; the factorisation (Amesos KLU) or the AMG
/// preconditioner is built once; every later solve() only assembles the traction load and
/// re-solves.  Matrices and vectors are Trilinos' (MPI-ready: the class runs on a serial,
/// parallel::shared or parallel::distributed triangulation, over the triangulation's
/// communicator).
///
/// ## The coupling contract (common/interface_data.h), dim = 2
///
/// - interface_quadrature(): the Gauss points (fe_degree + 1 per face) of the faces on the
///   coupling boundary ids, in the structure's reference configuration, with outward unit
///   normals and JxW.  Faces are numbered along the boundary: each connected piece of the
///   coupling boundary is walked counter-clockwise (the structure on the left); an open piece
///   starts at its end that no face precedes, pieces are taken in the order of their first
///   vertex (x, then y), and the points within a face follow the walk.  For the caisson wall
///   (ids 0..3) this is one open chain from the top of the inner face down the inner face, the
///   bevel, the tip and up the outer face.  The order is the same on every process and for any
///   partition.
/// - set_interface_tractions(t): t_q per quadrature point (dim values per point, same order);
///   the load vector is F_i = sum_q phi_i(x_q) . t_q JxW_q with exactly these points and
///   weights, so the nodal forces have the resultant sum_q t_q JxW_q and the moment
///   sum_q x_q x t_q JxW_q exactly (the elements reproduce linear fields).
/// - interface_polyline(): the coupling boundary (it must be one connected piece) as a polyline
///   through the face support points (for Q2: the two vertices and the mid-side point of every
///   face), in the order of the walk; `closed` when the coupling boundary is a closed loop.
///   Segment k lies on the face of boundary id segment_boundary_id[k].
/// - interface_displacements(): u at every polyline vertex (dim values per vertex), the nodal
///   values of the FE solution; interface_nodal_forces(): the assembled traction load at the
///   same vertices (their sum and moment are the traction resultant, see above).
///
/// All of these arrays are the same, complete arrays on every process; the functions that
/// compute them from the solution are collective.
///
/// ## Conventions
/// Plane strain (default) or plane stress (ElasticParameters::plane).  Stress components are
/// Cauchy stresses, tension positive; in plane strain sigma_zz = lambda (eps_xx + eps_yy), in
/// plane stress sigma_zz = 0; the von Mises stress includes sigma_zz.  With
/// ElasticParameters::hoop_radius R > 0 the section is one of a circular shaft: an elastic
/// foundation E / R^2 per unit volume acts on u_x (the ring's hoop force), and the out-of-plane
/// stress sigma_zz (the hoop direction) adds the ring's hoop stress E u_x / R.

#include <deal.II/base/function.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/point.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>
#include <deal.II/distributed/tria_base.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/component_mask.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "common/interface_data.h"
#include "common/output_mesh.h"
#include "fem/parameters.h"

class Epetra_MultiVector;

namespace caisson::fem {

namespace internal {
struct GatheredFace;
} // namespace internal

/// The Lamé constants of the elastic law in the model's plane.
struct LameConstants {
  double lambda = 0;    ///< in-plane lambda: lambda of the material (plane strain, 3D) or
                        ///< 2 mu lambda / (lambda + 2 mu) (plane stress) [Pa]
  double mu = 0;        ///< shear modulus [Pa]
  double lambda_zz = 0; ///< sigma_zz = lambda_zz tr(eps) in 2D: lambda (strain), 0 (stress)
};

/// The Lamé constants of `p` (E, nu and the plane assumption).
LameConstants lame_constants(const ElasticParameters& p);

/// The in-plane stress lambda tr(eps) I + 2 mu eps of a strain.
template <int dim>
dealii::SymmetricTensor<2, dim> get_stress(const dealii::SymmetricTensor<2, dim>& strain,
                                           const LameConstants& c) {
  return c.lambda * dealii::trace(strain) * dealii::unit_symmetric_tensor<dim>() +
         2.0 * c.mu * strain;
}

/// The von Mises stress of an in-plane stress and the out-of-plane normal stress sigma_zz
/// (pass 0 in 3D, where sigma_zz is part of `stress`).
template <int dim>
double von_mises_stress(const dealii::SymmetricTensor<2, dim>& stress, const double sigma_zz) {
  double s[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  for (unsigned int i = 0; i < dim; ++i)
    for (unsigned int j = 0; j < dim; ++j)
      s[i][j] = stress[i][j];
  if (dim == 2)
    s[2][2] = sigma_zz;
  const double d01 = s[0][0] - s[1][1], d12 = s[1][1] - s[2][2], d20 = s[2][2] - s[0][0];
  return std::sqrt(0.5 * (d01 * d01 + d12 * d12 + d20 * d20) +
                   3.0 * (s[0][1] * s[0][1] + s[1][2] * s[1][2] + s[2][0] * s[2][0]));
}

/// The resultants of the stresses over a horizontal cut y = height across a vertical wall,
/// per unit out-of-plane length (2D).
struct SectionResultant {
  double height = 0;         ///< y of the cut [m]
  double x_min = 0;          ///< left end of the cut (inner face) [m]
  double x_max = 0;          ///< right end of the cut (outer face) [m]
  double normal_force = 0;   ///< N = int sigma_yy dx, tension positive [N/m]
  double shear_force = 0;    ///< V = int sigma_xy dx [N/m]
  double bending_moment = 0; ///< M = int sigma_yy (x - x_mid) dx, x_mid = (x_min+x_max)/2 [N]
};

/// Writes section resultants as CSV (columns height, x_min, x_max, N, V, M) to `path`,
/// atomically.  Writes from the calling process: under MPI call it on one process only
/// (section_resultants() returns the same values on every process).
void write_section_resultants_csv(const std::string& path,
                                  const std::vector<SectionResultant>& sections);

/// The linear-elastic structure; see the file comment.  Instantiated for dim = 2.
///
/// Use: construct on a coarse mesh; add_dirichlet_boundary() for every support;
/// setup_system(); assemble_system(); then, every coupling step, set_interface_tractions()
/// and solve().
template <int dim>
class ElasticStructure {
public:
  /// Keeps a reference to `tria` (which must outlive this object), refines it
  /// `parameters.refinements` times and stores the coupling boundary ids.  Throws InputError if
  /// the parameters fail ElasticParameters::check() or gravity does not have dim components.
  ElasticStructure(dealii::Triangulation<dim>& tria, const ElasticParameters& parameters,
                   const std::vector<dealii::types::boundary_id>& coupling_boundary_ids);
  ~ElasticStructure();
  ElasticStructure(const ElasticStructure&) = delete;
  ElasticStructure& operator=(const ElasticStructure&) = delete;

  /// Holds boundary `id`: the displacement components selected by `mask` (all by default) are
  /// prescribed as `displacement` (dim components; zero, i.e. clamped, by default).  Call
  /// before setup_system().
  void add_dirichlet_boundary(dealii::types::boundary_id id,
                              std::shared_ptr<const dealii::Function<dim>> displacement = nullptr,
                              const dealii::ComponentMask& mask = dealii::ComponentMask());

  /// Distributes the DoFs, builds the constraints, the sparsity pattern and the interface data
  /// (quadrature, polyline and their DoF maps).
  void setup_system();
  /// Assembles the stiffness matrix, the self-weight and the Dirichlet lift (once), and builds
  /// the factorisation or the AMG preconditioner that every solve() reuses.
  void assemble_system();

  /// The quadrature of the coupling boundary (after setup_system()).
  const InterfaceQuadrature& interface_quadrature() const;
  /// Sets the tractions t_q at the interface quadrature points (dim values per point, the
  /// same full array on every process) [Pa] and assembles their load vector.  Until called,
  /// the tractions are zero.
  void set_interface_tractions(const std::vector<double>& tractions);
  /// Solves K u = f_self-weight + f_tractions with the factorisation or preconditioner of
  /// assemble_system(); collective.
  void solve();
  /// Scales the self-weight load of the following solves (and of the reactions): the body force
  /// is s rho g.  A structure carried by a frame that accelerates vertically with a_y (up
  /// positive) under gravity (0, -g) feels rho (g + a_y) downwards in that frame: s = (g + a_y) /
  /// g.  Assumes homogeneous Dirichlet boundaries (the Dirichlet lift is scaled with the
  /// self-weight).  Default 1; throws std::invalid_argument unless finite.
  void set_body_force_scale(double s);
  /// The scale of set_body_force_scale().
  double body_force_scale() const { return body_scale_; }

  /// Switches to structural dynamics, M u'' + K u = f, integrated by Newmark's method with
  /// (beta, gamma) from the current solution at rest (u' = 0, u'' = 0: right after solve() of
  /// the self-weight this is an equilibrium).  M is the consistent mass matrix of `density`.
  /// beta = 1/4, gamma = 1/2 is the average-acceleration rule (energy-conserving); gamma > 1/2,
  /// beta = (gamma + 1/2)^2 / 4 damps the highest modes.  Needs the direct solver and
  /// homogeneous Dirichlet boundaries.
  void start_dynamics(double beta, double gamma);
  /// Whether start_dynamics() was called.
  bool dynamic() const { return dynamic_; }
  /// One Newmark step of length dt under the self-weight and the current tractions;
  /// collective.  The effective matrix K + M / (beta dt^2) is factorised once and again only
  /// when dt changes by more than 1%; in between the exact system is solved by the iteration
  /// (K + a_f M) x_{k+1} = r - (a - a_f) M x_k with the factorised a_f (it contracts by
  /// |a - a_f| / a_f per sweep, to 1e-14 relative).
  void solve_dynamic(double dt);
  /// The velocity at every polyline vertex (dim values per vertex) [m/s]; zero without
  /// dynamics; collective.
  std::vector<double> interface_velocities() const;
  /// Kinetic energy 1/2 v^T M v and strain energy 1/2 u^T K u [J per unit thickness in 2D];
  /// collective.
  double kinetic_energy() const;
  double strain_energy() const;
  /// The work potential of the loads, f^T u (self-weight and tractions) [J]; collective.
  double load_work() const;
  /// The relative change of 1 / (beta dt^2) beyond which solve_dynamic() refactorises
  /// (default 0.01; 0: at every change of dt).
  void set_refactorisation_tolerance(double tolerance) { refactor_tolerance_ = tolerance; }
  /// Number of factorisations of the effective matrix so far (dynamics).
  unsigned int n_dynamic_factorisations() const { return n_factorisations_; }

  /// The coupling boundary as a polyline (after setup_system()); throws if the coupling
  /// boundary is not one connected piece.
  const InterfacePolyline& interface_polyline() const;
  /// The displacement at every polyline vertex (dim values per vertex) [m]; collective.
  std::vector<double> interface_displacements() const;
  /// The nodal forces of the traction load at every polyline vertex (dim values per vertex)
  /// [N per unit thickness in 2D]; collective.
  std::vector<double> interface_nodal_forces() const;

  /// The force that the support `id` exerts on the structure, sum over the DoFs on that
  /// boundary of the residual int sigma(u) : grad(phi_i) - (self-weight + traction load)_i; at
  /// equilibrium the reactions of all supports and the loads add up to zero.  Collective.
  dealii::Tensor<1, dim> reaction_force(dealii::types::boundary_id id) const;
  /// The displacement at a point of the structure (reference configuration); collective.
  /// Throws if no process finds the point in the mesh.
  dealii::Tensor<1, dim> point_displacement(const dealii::Point<dim>& p) const;
  /// Section resultants for horizontal cuts y = heights[i] across a vertical wall (2D), from the
  /// stresses at Gauss points along the cut, cell by cell (a cut along a row of cell edges
  /// takes the cells above it).  Collective.  Throws InputError for a height that cuts no cell.
  std::vector<SectionResultant> section_resultants(const std::vector<double>& heights) const;
  /// The largest von Mises stress over all Gauss points (fe_degree + 1 per direction) [Pa];
  /// collective.
  double max_von_mises_stress() const;

  /// Writes `dir`/structure-<step>.vtu (displacement, stress_xx, stress_yy, stress_xy,
  /// stress_zz, von_mises, subdomain; the step zero-padded to 5 digits) and rewrites the index
  /// `dir`/structure.pvd with every step written so far (pvd_records()).  The points are the
  /// undeformed mesh moved by `offset` (e.g. the frame's translation, so that the mesh lies in
  /// the world frame; the displacement field gives the deformed shape).  Collective; creates
  /// `dir`.
  void output_results(const std::string& dir, unsigned int step, double time,
                      const dealii::Tensor<1, dim>& offset = dealii::Tensor<1, dim>());
  /// The same fields on this process's cells as a mesh of quadrilaterals named `name` (2D: each
  /// cell subdivided fe_degree times per direction, as in the VTU; points per cell not shared
  /// with the neighbours), the points moved by `offset`; vectors with 3 components (z = 0).
  OutputMesh output_mesh(const std::string& name,
                         const dealii::Tensor<1, dim>& offset = dealii::Tensor<1, dim>()) const;
  /// The (time, file name) of every VTU in structure.pvd, and their restart (the index then
  /// continues from these).
  const std::vector<std::pair<double, std::string>>& pvd_records() const { return pvd_records_; }
  void set_pvd_records(std::vector<std::pair<double, std::string>> records) {
    pvd_records_ = std::move(records);
  }

  /// The solution with ghost entries (locally relevant DoFs) [m].
  const dealii::TrilinosWrappers::MPI::Vector& solution() const { return solution_; }
  /// Restart: the locally owned solution values in DoF order (a serial run: all of them), and
  /// the inverse (which also restores the initial guess of the next iterative solve).
  std::vector<double> solution_values() const;
  void set_solution_values(const std::vector<double>& values);
  /// Restart of a dynamic structure: the locally owned velocity and acceleration values and the
  /// factorised 1 / (beta dt^2) (concatenated), and the inverse (which refactorises there, so
  /// that the continuation is bit-for-bit).
  std::vector<double> dynamic_state_values() const;
  void set_dynamic_state_values(const std::vector<double>& values);
  /// The DoF handler.
  const dealii::DoFHandler<dim>& dof_handler() const { return dof_handler_; }
  /// The (refined) triangulation.
  const dealii::Triangulation<dim>& triangulation() const { return triangulation_; }
  /// The finite element.
  const dealii::FESystem<dim>& fe() const { return fe_; }
  /// The mapping (bilinear; the cells have straight edges).
  const dealii::Mapping<dim>& mapping() const { return mapping_; }
  /// The Lamé constants of the material.
  const LameConstants& lame() const { return lame_; }
  /// The ring's foundation modulus E / R^2 per unit volume on the x displacement [Pa/m^2]
  /// (ElasticParameters::hoop_radius; 0 without a ring).  It is part of the stiffness matrix,
  /// hence of strain_energy() (which then includes the ring's hoop energy) and of
  /// reaction_force()'s residual.
  double hoop_stiffness() const {
    const double R = parameters_.hoop_radius;
    return R > 0 ? parameters_.youngs_modulus / (R * R) : 0.0;
  }
  /// E / R [Pa/m]: the ring's hoop stress per unit x displacement, added to sigma_zz (0 without
  /// a ring).
  double hoop_modulus() const { return hoop_stiffness() * parameters_.hoop_radius; }
  /// The parameters.
  const ElasticParameters& parameters() const { return parameters_; }
  /// The number of degrees of freedom.
  dealii::types::global_dof_index n_dofs() const { return dof_handler_.n_dofs(); }
  /// Wall time of the factorisation or preconditioner set-up in assemble_system() [s].
  double setup_solver_seconds() const { return setup_solver_seconds_; }
  /// Wall time of the last solve(), right-hand side and solution update included [s].
  double last_solve_seconds() const { return last_solve_seconds_; }
  /// CG iterations of the last solve() (0 for the direct solver).
  unsigned int last_solver_iterations() const { return last_solver_iterations_; }

private:
  /// A locally owned face of the coupling boundary and where its data go in the global arrays.
  struct LocalFace {
    typename dealii::DoFHandler<dim>::active_cell_iterator cell;
    unsigned int face_no = 0;
    unsigned int global_face = 0;
    std::vector<unsigned int> quadrature_index; ///< global index of FEFaceValues point q
    std::vector<unsigned int> vertex_index;     ///< polyline vertices this face reports
    std::vector<dealii::types::global_dof_index> vertex_dofs; ///< dim DoFs per such vertex
  };
  struct Dirichlet {
    dealii::types::boundary_id id;
    std::shared_ptr<const dealii::Function<dim>> displacement;
    dealii::ComponentMask mask;
  };

  /// The faces of the coupling boundary as chains of indices into the gathered faces, and
  /// whether each chain is closed.
  using FaceChains = std::vector<std::pair<std::vector<unsigned int>, bool>>;

  /// The interface data of setup_system(): the quadrature, the polyline and their DoF maps.
  void setup_interface();
  /// setup_interface(), step 1: the locally owned faces of the coupling boundary (local_faces_)
  /// and their records for the gather (id, boundary id, start, end, then x, normal, JxW of
  /// each point in walk order); walk_order[f][j] = the FEFaceValues point at walk position j.
  std::vector<double> collect_local_faces(std::vector<std::vector<unsigned int>>& walk_order);
  /// Step 3: the quadrature in chain order and the local faces' quadrature indices.
  void build_quadrature(const std::vector<internal::GatheredFace>& faces, const FaceChains& chains,
                        const std::vector<std::vector<unsigned int>>& walk_order);
  /// Step 4: the polyline through the face support points of the one chain, and the local
  /// faces' vertex DoFs (support points matched within `tol`).
  void build_polyline(const std::vector<internal::GatheredFace>& faces,
                      const std::pair<std::vector<unsigned int>, bool>& chain, double tol);
  void setup_solver();
  void assemble_traction_load();
  /// Factorises K + a M (dynamics).
  void factorise_effective(double a);
  /// The locally owned entries of a ghosted vector as a vector without ghosts.
  dealii::TrilinosWrappers::MPI::Vector
  owned_copy(const dealii::TrilinosWrappers::MPI::Vector& ghosted) const;
  /// Sums `local` over the processes (each entry is written by one process).
  std::vector<double> sum_over_processes(std::vector<double> local) const;

  ElasticParameters parameters_;
  LameConstants lame_;
  dealii::Tensor<1, dim> gravity_;
  double body_scale_ = 1.0; ///< set_body_force_scale()
  std::vector<dealii::types::boundary_id> coupling_ids_;
  std::vector<Dirichlet> dirichlet_;

  dealii::Triangulation<dim>& triangulation_;
  MPI_Comm mpi_communicator_;
  dealii::MappingQ<dim> mapping_;
  dealii::FESystem<dim> fe_;
  dealii::DoFHandler<dim> dof_handler_;
  dealii::IndexSet locally_owned_dofs_;
  dealii::IndexSet locally_relevant_dofs_;
  dealii::AffineConstraints<double> constraints_;

  dealii::TrilinosWrappers::SparseMatrix system_matrix_;
  dealii::TrilinosWrappers::MPI::Vector base_rhs_;      ///< self-weight + Dirichlet lift
  dealii::TrilinosWrappers::MPI::Vector traction_rhs_;  ///< traction load, constraints applied
  dealii::TrilinosWrappers::MPI::Vector traction_load_; ///< traction load, ghosted, no constraints
  dealii::TrilinosWrappers::MPI::Vector solution_;      ///< ghosted
  dealii::TrilinosWrappers::SparseMatrix mass_matrix_;  ///< consistent mass (dynamics)
  dealii::TrilinosWrappers::SparseMatrix effective_matrix_; ///< K + a_f M (dynamics)
  std::unique_ptr<dealii::TrilinosWrappers::SolverDirect> effective_solver_;
  dealii::TrilinosWrappers::MPI::Vector velocity_;     ///< u' (owned entries)
  dealii::TrilinosWrappers::MPI::Vector acceleration_; ///< u'' (owned entries)
  dealii::SolverControl effective_control_;
  bool dynamic_ = false;
  double beta_ = 0.25, gamma_ = 0.5;
  double factored_a_ = 0; ///< a_f = 1 / (beta dt_f^2) of the factorisation
  double refactor_tolerance_ = 0.01;
  unsigned int n_factorisations_ = 0;

  dealii::SolverControl solver_control_;
  std::unique_ptr<dealii::TrilinosWrappers::SolverDirect> direct_solver_;
  std::unique_ptr<dealii::TrilinosWrappers::PreconditionAMG> amg_;
  std::unique_ptr<Epetra_MultiVector> rigid_body_modes_; ///< near null space of the AMG
  bool assembled_ = false;

  InterfaceQuadrature quadrature_;
  InterfacePolyline polyline_;
  bool polyline_valid_ = false;
  std::string polyline_error_;
  std::vector<double> tractions_;
  std::vector<LocalFace> local_faces_;

  std::vector<std::pair<double, std::string>> pvd_records_;
  double setup_solver_seconds_ = 0;
  double last_solve_seconds_ = 0;
  unsigned int last_solver_iterations_ = 0;
};

} // namespace caisson::fem
