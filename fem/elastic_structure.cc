#include "fem/elastic_structure.h"

#include <stdexcept>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>
#include <deal.II/numerics/vector_tools.h>

#include <Epetra_Map.h>
#include <Epetra_MultiVector.h>
#include <Teuchos_ParameterList.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/files.h"

namespace caisson::fem {

using namespace dealii;

namespace {

/// Checks the parameters before any member is built from them.
const ElasticParameters& checked(const ElasticParameters& p) {
  p.check();
  return p;
}

/// Stress components and the von Mises stress as output fields (step-8/step-18 style).
template <int dim>
class StressPostprocessor : public DataPostprocessor<dim> {
public:
  /// hoop_modulus: E / R of the shaft's ring (0 without): its hoop stress E u_x / R is added
  /// to sigma_zz, the out-of-plane (hoop) stress.
  StressPostprocessor(const LameConstants& lame, double hoop_modulus)
      : lame_(lame)
      , hoop_modulus_(hoop_modulus) {}

  void evaluate_vector_field(const DataPostprocessorInputs::Vector<dim>& input,
                             std::vector<Vector<double>>& computed) const override {
    for (unsigned int p = 0; p < input.solution_gradients.size(); ++p) {
      SymmetricTensor<2, dim> strain;
      for (unsigned int i = 0; i < dim; ++i)
        for (unsigned int j = i; j < dim; ++j)
          strain[i][j] =
              0.5 * (input.solution_gradients[p][i][j] + input.solution_gradients[p][j][i]);
      const SymmetricTensor<2, dim> stress = get_stress(strain, lame_);
      const double sigma_zz =
          dim == 2 ? lame_.lambda_zz * trace(strain) + hoop_modulus_ * input.solution_values[p](0)
                   : 0.0;
      unsigned int k = 0;
      for (unsigned int i = 0; i < dim; ++i)
        computed[p](k++) = stress[i][i];
      for (unsigned int i = 0; i < dim; ++i)
        for (unsigned int j = i + 1; j < dim; ++j)
          computed[p](k++) = stress[i][j];
      if (dim == 2)
        computed[p](k++) = sigma_zz;
      computed[p](k++) = von_mises_stress(stress, sigma_zz);
    }
  }

  std::vector<std::string> get_names() const override {
    const char axis[] = {'x', 'y', 'z'};
    std::vector<std::string> names;
    for (unsigned int i = 0; i < dim; ++i)
      names.push_back(std::string("stress_") + axis[i] + axis[i]);
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int j = i + 1; j < dim; ++j)
        names.push_back(std::string("stress_") + axis[i] + axis[j]);
    if (dim == 2)
      names.push_back("stress_zz");
    names.push_back("von_mises");
    return names;
  }

  std::vector<DataComponentInterpretation::DataComponentInterpretation>
  get_data_component_interpretation() const override {
    return std::vector<DataComponentInterpretation::DataComponentInterpretation>(
        get_names().size(), DataComponentInterpretation::component_is_scalar);
  }

  UpdateFlags get_needed_update_flags() const override { return update_gradients | update_values; }

private:
  LameConstants lame_;
  double hoop_modulus_ = 0;
};

} // namespace

namespace internal {

/// One face of the coupling boundary as gathered from every process: its owner, the walk
/// direction (start -> end, structure on the left) and where its quadrature data are.
struct GatheredFace {
  unsigned int rank = 0;
  unsigned int local = 0;
  int boundary_id = 0;
  double start[2] = {0, 0};
  double end[2] = {0, 0};
  const double* quadrature = nullptr; ///< n_q * (x, y, nx, ny, w), in walk order
};

} // namespace internal

namespace {

using internal::GatheredFace;

/// Walks the faces into chains (see the file comment of elastic_structure.h).  Returns the
/// chains as lists of face indices and whether each is closed.
std::vector<std::pair<std::vector<unsigned int>, bool>>
chain_faces(const std::vector<GatheredFace>& faces, const double tol) {
  const unsigned int n = faces.size();
  std::vector<unsigned int> by_start(n);
  std::iota(by_start.begin(), by_start.end(), 0u);
  const auto lexicographic = [&](const double* a, const double* b) {
    return a[0] < b[0] || (a[0] == b[0] && a[1] < b[1]);
  };
  std::sort(by_start.begin(), by_start.end(), [&](unsigned int a, unsigned int b) {
    return lexicographic(faces[a].start, faces[b].start);
  });
  const auto find_start = [&](const double* p) -> int {
    auto it = std::lower_bound(by_start.begin(), by_start.end(), p[0] - tol,
                               [&](unsigned int f, double x) { return faces[f].start[0] < x; });
    for (; it != by_start.end() && faces[*it].start[0] <= p[0] + tol; ++it)
      if (std::abs(faces[*it].start[1] - p[1]) <= tol)
        return static_cast<int>(*it);
    return -1;
  };

  std::vector<int> next(n, -1);
  std::vector<bool> has_previous(n, false);
  for (unsigned int i = 0; i < n; ++i) {
    next[i] = find_start(faces[i].end);
    if (next[i] >= 0) {
      AssertThrow(!has_previous[next[i]] && next[i] != static_cast<int>(i),
                  ExcMessage("The coupling boundary branches: two faces end where face " +
                             std::to_string(next[i]) + " starts."));
      has_previous[next[i]] = true;
    }
  }

  std::vector<std::pair<std::vector<unsigned int>, bool>> chains;
  std::vector<bool> visited(n, false);
  // Open chains first, in the order of their first vertex; then the closed loops.
  std::vector<unsigned int> starts;
  for (const unsigned int i : by_start)
    if (!has_previous[i])
      starts.push_back(i);
  for (const unsigned int s : starts) {
    std::vector<unsigned int> chain;
    for (int f = static_cast<int>(s); f >= 0; f = next[f]) {
      chain.push_back(f);
      visited[f] = true;
    }
    chains.emplace_back(std::move(chain), false);
  }
  for (const unsigned int s : by_start)
    if (!visited[s]) {
      std::vector<unsigned int> chain;
      for (int f = static_cast<int>(s); !visited[f]; f = next[f]) {
        AssertThrow(f >= 0, ExcInternalError());
        chain.push_back(f);
        visited[f] = true;
      }
      chains.emplace_back(std::move(chain), true);
    }
  return chains;
}

} // namespace

LameConstants lame_constants(const ElasticParameters& p) {
  const double E = p.youngs_modulus, nu = p.poisson_ratio;
  LameConstants c;
  c.mu = E / (2.0 * (1.0 + nu));
  const double lambda = E * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
  if (p.plane_stress()) {
    c.lambda = 2.0 * c.mu * lambda / (lambda + 2.0 * c.mu); // = E nu / (1 - nu^2)
    c.lambda_zz = 0.0;
  } else {
    c.lambda = lambda;
    c.lambda_zz = lambda;
  }
  return c;
}

void write_section_resultants_csv(const std::string& path,
                                  const std::vector<SectionResultant>& sections) {
  std::ostringstream out;
  out << "height,x_min,x_max,normal_force,shear_force,bending_moment\n";
  for (const auto& s : sections)
    out << format_real(s.height) << ',' << format_real(s.x_min) << ',' << format_real(s.x_max)
        << ',' << format_real(s.normal_force) << ',' << format_real(s.shear_force) << ','
        << format_real(s.bending_moment) << '\n';
  write_file_atomically(path, out.str());
}

// ---- ElasticStructure -------------------------------------------------------------------------

template <int dim>
ElasticStructure<dim>::ElasticStructure(Triangulation<dim>& tria,
                                        const ElasticParameters& parameters,
                                        const std::vector<types::boundary_id>& coupling_ids)
    : parameters_(checked(parameters))
    , lame_(lame_constants(parameters))
    , coupling_ids_(coupling_ids)
    , triangulation_(tria)
    , mpi_communicator_(tria.get_communicator())
    , mapping_(1)
    , fe_(FE_Q<dim>(static_cast<unsigned int>(parameters.fe_degree)), dim)
    , dof_handler_(tria) {
  if (parameters.gravity.size() != dim)
    throw InputError("The gravity vector has " + std::to_string(parameters.gravity.size()) +
                     " components; the structure is " + std::to_string(dim) +
                     "-dimensional and needs " + std::to_string(dim) + ".");
  for (unsigned int d = 0; d < dim; ++d)
    gravity_[d] = parameters.gravity[d];
  AssertThrow(tria.n_active_cells() > 0, ExcMessage("The triangulation has no cells."));
  if (parameters.refinements > 0)
    triangulation_.refine_global(parameters.refinements);
}

template <int dim>
ElasticStructure<dim>::~ElasticStructure() {
  // The solver objects refer to the matrix; release them first.
  direct_solver_.reset();
  amg_.reset();
  rigid_body_modes_.reset();
  dof_handler_.clear();
}

template <int dim>
void ElasticStructure<dim>::add_dirichlet_boundary(
    const types::boundary_id id, std::shared_ptr<const Function<dim>> displacement,
    const ComponentMask& mask) {
  AssertThrow(dof_handler_.n_dofs() == 0,
              ExcMessage("add_dirichlet_boundary() must come before setup_system()."));
  if (!displacement)
    displacement = std::make_shared<Functions::ZeroFunction<dim>>(dim);
  AssertThrow(displacement->n_components == dim,
              ExcMessage("A prescribed displacement needs dim components."));
  dirichlet_.push_back({id, std::move(displacement), mask});
}

template <int dim>
void ElasticStructure<dim>::setup_system() {
  AssertThrow(!dirichlet_.empty(),
              ExcMessage("The structure has no Dirichlet boundary: K is singular."));
  const std::vector<types::boundary_id> ids = triangulation_.get_boundary_ids();
  for (const auto& d : dirichlet_)
    AssertThrow(std::find(ids.begin(), ids.end(), d.id) != ids.end(),
                ExcMessage("The Dirichlet boundary id " + std::to_string(d.id) +
                           " is not a boundary id of the mesh."));

  dof_handler_.distribute_dofs(fe_);
  locally_owned_dofs_ = dof_handler_.locally_owned_dofs();
  DoFTools::extract_locally_relevant_dofs(dof_handler_, locally_relevant_dofs_);

  constraints_.clear();
  constraints_.reinit(locally_relevant_dofs_);
  DoFTools::make_hanging_node_constraints(dof_handler_, constraints_);
  for (const auto& d : dirichlet_)
    VectorTools::interpolate_boundary_values(mapping_, dof_handler_, d.id, *d.displacement,
                                             constraints_, d.mask);
  constraints_.close();

  DynamicSparsityPattern dsp(locally_relevant_dofs_);
  DoFTools::make_sparsity_pattern(dof_handler_, dsp, constraints_, false);
  SparsityTools::distribute_sparsity_pattern(dsp, locally_owned_dofs_, mpi_communicator_,
                                             locally_relevant_dofs_);
  system_matrix_.reinit(locally_owned_dofs_, locally_owned_dofs_, dsp, mpi_communicator_);
  mass_matrix_.reinit(locally_owned_dofs_, locally_owned_dofs_, dsp, mpi_communicator_);

  base_rhs_.reinit(locally_owned_dofs_, mpi_communicator_);
  traction_rhs_.reinit(locally_owned_dofs_, mpi_communicator_);
  traction_load_.reinit(locally_owned_dofs_, locally_relevant_dofs_, mpi_communicator_);
  solution_.reinit(locally_owned_dofs_, locally_relevant_dofs_, mpi_communicator_);

  direct_solver_.reset();
  amg_.reset();
  assembled_ = false;

  setup_interface();
  tractions_.assign(dim * quadrature_.size(), 0.0);
}

template <int dim>
void ElasticStructure<dim>::setup_interface() {
  AssertThrow(dim == 2, ExcMessage("The coupling interface is implemented in 2D."));
  const unsigned int n_q = fe_.degree + 1; // QGauss<dim - 1>(fe_.degree + 1)
  const unsigned int record_size = 6 + n_q * (2 * dim + 1);

  // 1. The locally owned faces of the coupling boundary, oriented along the walk.
  std::vector<std::vector<unsigned int>> walk_order; // FEFaceValues point at walk position j
  const std::vector<double> records = collect_local_faces(walk_order);

  // 2. Every process gets every face and orders them the same way.
  const std::vector<std::vector<double>> all_records =
      Utilities::MPI::all_gather(mpi_communicator_, records);
  std::vector<internal::GatheredFace> faces;
  double lo[2] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
  double hi[2] = {-lo[0], -lo[1]};
  for (unsigned int rank = 0; rank < all_records.size(); ++rank)
    for (std::size_t k = 0; k < all_records[rank].size(); k += record_size) {
      const double* r = &all_records[rank][k];
      internal::GatheredFace g;
      g.rank = rank;
      g.local = static_cast<unsigned int>(r[0]);
      g.boundary_id = static_cast<int>(r[1]);
      for (unsigned int d = 0; d < 2; ++d) {
        g.start[d] = r[2 + d];
        g.end[d] = r[4 + d];
        lo[d] = std::min({lo[d], g.start[d], g.end[d]});
        hi[d] = std::max({hi[d], g.start[d], g.end[d]});
      }
      g.quadrature = r + 6;
      faces.push_back(g);
    }
  const double tol = faces.empty() ? 0.0 : 1e-10 * std::max(hi[0] - lo[0] + hi[1] - lo[1], 1e-300);
  const FaceChains chains = chain_faces(faces, tol);

  // 3. The quadrature in chain order.
  build_quadrature(faces, chains, walk_order);

  // 4. The polyline through the face support points, if the boundary is one piece.
  polyline_ = InterfacePolyline();
  polyline_.dim = dim;
  polyline_valid_ = chains.size() == 1;
  polyline_error_ = polyline_valid_ ? ""
                                    : "The coupling boundary has " + std::to_string(chains.size()) +
                                          " connected pieces; a polyline needs exactly one.";
  if (polyline_valid_)
    build_polyline(faces, chains.front(), tol);
}

template <int dim>
std::vector<double>
ElasticStructure<dim>::collect_local_faces(std::vector<std::vector<unsigned int>>& walk_order) {
  const QGauss<dim - 1> face_quadrature(fe_.degree + 1);
  const unsigned int n_q = face_quadrature.size();
  FEFaceValues<dim> fe_face_values(mapping_, fe_, face_quadrature,
                                   update_quadrature_points | update_normal_vectors |
                                       update_JxW_values);
  local_faces_.clear();
  walk_order.clear();
  std::vector<double> records;
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned())
      continue;
    for (const unsigned int f : cell->face_indices()) {
      const auto face = cell->face(f);
      if (!face->at_boundary() || std::find(coupling_ids_.begin(), coupling_ids_.end(),
                                            face->boundary_id()) == coupling_ids_.end())
        continue;
      fe_face_values.reinit(cell, f);
      const Tensor<1, dim> n = fe_face_values.normal_vector(0);
      Tensor<1, dim> walk; // counter-clockwise tangent: the structure on the left
      walk[0] = -n[1];
      walk[1] = n[0];
      const bool reversed = (face->vertex(1) - face->vertex(0)) * walk < 0;
      const Point<dim> start = reversed ? face->vertex(1) : face->vertex(0);
      const Point<dim> end = reversed ? face->vertex(0) : face->vertex(1);
      std::vector<unsigned int> order(n_q);
      std::iota(order.begin(), order.end(), 0u);
      std::sort(order.begin(), order.end(), [&](unsigned int a, unsigned int b) {
        return (fe_face_values.quadrature_point(a) - start) * (end - start) <
               (fe_face_values.quadrature_point(b) - start) * (end - start);
      });

      records.push_back(local_faces_.size());
      records.push_back(face->boundary_id());
      for (unsigned int d = 0; d < dim; ++d)
        records.push_back(start[d]);
      for (unsigned int d = 0; d < dim; ++d)
        records.push_back(end[d]);
      for (const unsigned int q : order) {
        for (unsigned int d = 0; d < dim; ++d)
          records.push_back(fe_face_values.quadrature_point(q)[d]);
        for (unsigned int d = 0; d < dim; ++d)
          records.push_back(fe_face_values.normal_vector(q)[d]);
        records.push_back(fe_face_values.JxW(q));
      }
      LocalFace local;
      local.cell = cell;
      local.face_no = f;
      local_faces_.push_back(local);
      walk_order.push_back(std::move(order));
    }
  }
  return records;
}

template <int dim>
void ElasticStructure<dim>::build_quadrature(
    const std::vector<internal::GatheredFace>& faces, const FaceChains& chains,
    const std::vector<std::vector<unsigned int>>& walk_order) {
  const unsigned int n_q = fe_.degree + 1;
  quadrature_ = InterfaceQuadrature();
  quadrature_.dim = dim;
  const unsigned int my_rank = Utilities::MPI::this_mpi_process(mpi_communicator_);
  unsigned int n_global_faces = 0;
  for (const auto& chain : chains)
    for (const unsigned int f : chain.first) {
      const unsigned int g = n_global_faces++;
      for (unsigned int j = 0; j < n_q; ++j) {
        const double* q = faces[f].quadrature + j * (2 * dim + 1);
        for (unsigned int d = 0; d < dim; ++d)
          quadrature_.points.push_back(q[d]);
        for (unsigned int d = 0; d < dim; ++d)
          quadrature_.normals.push_back(q[dim + d]);
        quadrature_.weights.push_back(q[2 * dim]);
        quadrature_.face.push_back(static_cast<int>(g));
        quadrature_.boundary_id.push_back(faces[f].boundary_id);
      }
      if (faces[f].rank == my_rank) {
        LocalFace& local = local_faces_[faces[f].local];
        local.global_face = g;
        local.quadrature_index.assign(n_q, 0);
        for (unsigned int j = 0; j < n_q; ++j)
          local.quadrature_index[walk_order[faces[f].local][j]] = g * n_q + j;
      }
    }
}

template <int dim>
void ElasticStructure<dim>::build_polyline(const std::vector<internal::GatheredFace>& faces,
                                           const std::pair<std::vector<unsigned int>, bool>& chain,
                                           const double tol) {
  const unsigned int p = fe_.degree;
  const unsigned int my_rank = Utilities::MPI::this_mpi_process(mpi_communicator_);
  // The support coordinates s in [0, 1] along a face, ascending.
  std::vector<double> s_values;
  for (const auto& s : fe_.get_unit_face_support_points())
    s_values.push_back(s[0]);
  std::sort(s_values.begin(), s_values.end());
  s_values.erase(std::unique(s_values.begin(), s_values.end(),
                             [](double a, double b) { return std::abs(a - b) < 1e-12; }),
                 s_values.end());
  AssertThrow(s_values.size() == p + 1, ExcInternalError());

  polyline_.closed = chain.second;
  std::vector<types::global_dof_index> face_dofs(fe_.n_dofs_per_face());
  for (unsigned int position = 0; position < chain.first.size(); ++position) {
    const internal::GatheredFace& gf = faces[chain.first[position]];
    const bool last_open = !polyline_.closed && position + 1 == chain.first.size();
    const unsigned int n_reported = last_open ? p + 1 : p;
    std::vector<Point<dim>> positions;
    for (unsigned int j = 0; j < n_reported; ++j) {
      Point<dim> x;
      for (unsigned int d = 0; d < dim; ++d)
        x[d] = gf.start[d] + s_values[j] * (gf.end[d] - gf.start[d]);
      positions.push_back(x);
      for (unsigned int d = 0; d < dim; ++d)
        polyline_.points.push_back(x[d]);
    }
    for (unsigned int j = 0; j < p; ++j)
      polyline_.segment_boundary_id.push_back(gf.boundary_id);

    if (gf.rank != my_rank)
      continue;
    // The DoFs of these vertices: the face DoFs whose support point is there.
    LocalFace& local = local_faces_[gf.local];
    const auto face = local.cell->face(local.face_no);
    face->get_dof_indices(face_dofs);
    const auto& unit_support = fe_.get_unit_face_support_points();
    for (unsigned int j = 0; j < n_reported; ++j) {
      local.vertex_index.push_back(position * p + j);
      for (unsigned int c = 0; c < dim; ++c) {
        types::global_dof_index dof = numbers::invalid_dof_index;
        for (unsigned int i = 0; i < face_dofs.size(); ++i) {
          if (fe_.face_system_to_component_index(i).first != c)
            continue;
          const Point<dim> x =
              face->vertex(0) + unit_support[i][0] * (face->vertex(1) - face->vertex(0));
          if (x.distance(positions[j]) <= tol)
            dof = face_dofs[i];
        }
        AssertThrow(dof != numbers::invalid_dof_index, ExcInternalError());
        local.vertex_dofs.push_back(dof);
      }
    }
  }
}

template <int dim>
void ElasticStructure<dim>::assemble_system() {
  AssertThrow(dof_handler_.n_dofs() > 0, ExcMessage("Call setup_system() first."));
  system_matrix_ = 0;
  base_rhs_ = 0;
  mass_matrix_ = 0;

  const QGauss<dim> quadrature(fe_.degree + 1);
  FEValues<dim> fe_values(mapping_, fe_, quadrature,
                          update_values | update_gradients | update_JxW_values);
  const unsigned int dofs_per_cell = fe_.n_dofs_per_cell();
  const unsigned int n_q = quadrature.size();
  FullMatrix<double> cell_matrix(dofs_per_cell, dofs_per_cell);
  FullMatrix<double> cell_mass(dofs_per_cell, dofs_per_cell);
  Vector<double> cell_rhs(dofs_per_cell);
  std::vector<types::global_dof_index> local_dof_indices(dofs_per_cell);
  const double lambda = lame_.lambda, mu = lame_.mu, rho = parameters_.density;
  const double hoop = hoop_stiffness();

  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned())
      continue;
    cell_matrix = 0;
    cell_mass = 0;
    cell_rhs = 0;
    fe_values.reinit(cell);
    for (unsigned int i = 0; i < dofs_per_cell; ++i) {
      const unsigned int component_i = fe_.system_to_component_index(i).first;
      for (unsigned int j = 0; j < dofs_per_cell; ++j) {
        const unsigned int component_j = fe_.system_to_component_index(j).first;
        for (unsigned int q = 0; q < n_q; ++q)
          cell_matrix(i, j) +=
              ((fe_values.shape_grad(i, q)[component_i] * fe_values.shape_grad(j, q)[component_j] *
                lambda) +
               (fe_values.shape_grad(i, q)[component_j] * fe_values.shape_grad(j, q)[component_i] *
                mu) +
               ((component_i == component_j)
                    ? (fe_values.shape_grad(i, q) * fe_values.shape_grad(j, q) * mu)
                    : 0.0)) *
              fe_values.JxW(q);
        // the shaft's ring: an elastic foundation E / R^2 on the x (radial) displacement
        if (hoop > 0 && component_i == 0 && component_j == 0)
          for (unsigned int q = 0; q < n_q; ++q)
            cell_matrix(i, j) +=
                hoop * fe_values.shape_value(i, q) * fe_values.shape_value(j, q) * fe_values.JxW(q);
      }
      for (unsigned int q = 0; q < n_q; ++q)
        cell_rhs(i) += fe_values.shape_value(i, q) * rho * gravity_[component_i] * fe_values.JxW(q);
      for (unsigned int j = 0; j < dofs_per_cell; ++j)
        if (fe_.system_to_component_index(j).first == component_i)
          for (unsigned int q = 0; q < n_q; ++q)
            cell_mass(i, j) +=
                rho * fe_values.shape_value(i, q) * fe_values.shape_value(j, q) * fe_values.JxW(q);
    }
    cell->get_dof_indices(local_dof_indices);
    constraints_.distribute_local_to_global(cell_matrix, cell_rhs, local_dof_indices,
                                            system_matrix_, base_rhs_);
    constraints_.distribute_local_to_global(cell_mass, local_dof_indices, mass_matrix_);
  }
  mass_matrix_.compress(VectorOperation::add);
  system_matrix_.compress(VectorOperation::add);
  base_rhs_.compress(VectorOperation::add);

  setup_solver();
  assemble_traction_load();
  assembled_ = true;
}

template <int dim>
void ElasticStructure<dim>::setup_solver() {
  Timer timer;
  direct_solver_.reset();
  amg_.reset();
  if (parameters_.solver == LinearSolver::direct) {
    direct_solver_ = std::make_unique<TrilinosWrappers::SolverDirect>(
        solver_control_, TrilinosWrappers::SolverDirect::AdditionalData(false, "Amesos_Klu"));
    direct_solver_->initialize(system_matrix_);
  } else {
    TrilinosWrappers::PreconditionAMG::AdditionalData data;
    data.elliptic = true;
    data.higher_order_elements = fe_.degree > 1;
    data.smoother_sweeps = 2;
    data.aggregation_threshold = 0.02;
    DoFTools::extract_constant_modes(dof_handler_, ComponentMask(dim, true), data.constant_modes);
    Teuchos::ParameterList list;
    std::unique_ptr<Epetra_MultiVector> translations;
    data.set_parameters(list, translations, system_matrix_);
    // The rigid-body modes as the near null space (deal.II 9.4 takes only the translations
    // from AdditionalData): translations and rotations about the mesh centre.  Rotations cut
    // the CG iterations of a slender, bending-dominated wall several times.
    std::map<types::global_dof_index, Point<dim>> support_points;
    DoFTools::map_dofs_to_support_points(mapping_, dof_handler_, support_points);
    Point<dim> centre;
    for (const auto& v : triangulation_.get_vertices())
      centre += v / static_cast<double>(triangulation_.n_vertices());
    const unsigned int n_modes = dim == 2 ? 3 : 6;
    const Epetra_Map& map = system_matrix_.trilinos_matrix().DomainMap();
    rigid_body_modes_ = std::make_unique<Epetra_MultiVector>(map, n_modes);
    std::vector<types::global_dof_index> dofs(fe_.n_dofs_per_cell());
    for (const auto& cell : dof_handler_.active_cell_iterators()) {
      if (!cell->is_locally_owned())
        continue;
      cell->get_dof_indices(dofs);
      for (unsigned int i = 0; i < dofs.size(); ++i) {
        if (!locally_owned_dofs_.is_element(dofs[i]))
          continue;
        const int row = map.LID(static_cast<TrilinosWrappers::types::int_type>(dofs[i]));
        const unsigned int c = fe_.system_to_component_index(i).first;
        const Tensor<1, dim> r = support_points.at(dofs[i]) - centre;
        (*rigid_body_modes_)[c][row] = 1.0;
        if (dim == 2) {
          (*rigid_body_modes_)[2][row] = c == 0 ? -r[1] : r[0];
        } else {
          // Rotation k: (e_k x r)_c = r_b for k = a, -r_a for k = b, with a = c+1, b = c+2
          // (mod 3); `% dim` only keeps the 2D instantiation in range.
          const unsigned int a = (c + 1) % dim, b = (c + 2) % dim;
          (*rigid_body_modes_)[dim + a][row] = r[b];
          (*rigid_body_modes_)[dim + b][row] = -r[a];
        }
      }
    }
    list.set("null space: type", "pre-computed");
    list.set("null space: dimension", static_cast<int>(n_modes));
    list.set("null space: vectors", rigid_body_modes_->Values());
    amg_ = std::make_unique<TrilinosWrappers::PreconditionAMG>();
    amg_->initialize(system_matrix_, list);
  }
  setup_solver_seconds_ = timer.wall_time();
}

template <int dim>
const InterfaceQuadrature& ElasticStructure<dim>::interface_quadrature() const {
  AssertThrow(dof_handler_.n_dofs() > 0, ExcMessage("Call setup_system() first."));
  return quadrature_;
}

template <int dim>
const InterfacePolyline& ElasticStructure<dim>::interface_polyline() const {
  AssertThrow(dof_handler_.n_dofs() > 0, ExcMessage("Call setup_system() first."));
  AssertThrow(polyline_valid_, ExcMessage(polyline_error_));
  return polyline_;
}

template <int dim>
void ElasticStructure<dim>::set_interface_tractions(const std::vector<double>& tractions) {
  AssertThrow(dof_handler_.n_dofs() > 0, ExcMessage("Call setup_system() first."));
  AssertThrow(tractions.size() == dim * quadrature_.size(),
              ExcDimensionMismatch(tractions.size(), dim * quadrature_.size()));
  for (const double t : tractions)
    AssertThrow(std::isfinite(t), ExcMessage("An interface traction is not finite."));
  tractions_ = tractions;
  assemble_traction_load();
}

template <int dim>
void ElasticStructure<dim>::assemble_traction_load() {
  traction_rhs_ = 0;
  TrilinosWrappers::MPI::Vector load(locally_owned_dofs_, mpi_communicator_);
  const QGauss<dim - 1> face_quadrature(fe_.degree + 1);
  FEFaceValues<dim> fe_face_values(mapping_, fe_, face_quadrature, update_values);
  const unsigned int dofs_per_cell = fe_.n_dofs_per_cell();
  Vector<double> cell_rhs(dofs_per_cell);
  std::vector<types::global_dof_index> local_dof_indices(dofs_per_cell);

  for (const LocalFace& face : local_faces_) {
    fe_face_values.reinit(face.cell, face.face_no);
    cell_rhs = 0;
    for (unsigned int q = 0; q < face_quadrature.size(); ++q) {
      // The weights of the interface quadrature itself: the load is sum_q t_q JxW_q exactly.
      const unsigned int k = face.quadrature_index[q];
      const double JxW = quadrature_.weights[k];
      for (unsigned int i = 0; i < dofs_per_cell; ++i) {
        if (!fe_.has_support_on_face(i, face.face_no))
          continue;
        const unsigned int c = fe_.system_to_component_index(i).first;
        cell_rhs(i) += fe_face_values.shape_value(i, q) * tractions_[k * dim + c] * JxW;
      }
    }
    face.cell->get_dof_indices(local_dof_indices);
    constraints_.distribute_local_to_global(cell_rhs, local_dof_indices, traction_rhs_);
    load.add(local_dof_indices, cell_rhs);
  }
  traction_rhs_.compress(VectorOperation::add);
  load.compress(VectorOperation::add);
  traction_load_ = load;
}

template <int dim>
void ElasticStructure<dim>::set_body_force_scale(const double s) {
  if (!std::isfinite(s))
    throw std::invalid_argument("ElasticStructure: the body force scale " + std::to_string(s) +
                                " is not finite");
  body_scale_ = s;
}

template <int dim>
void ElasticStructure<dim>::solve() {
  AssertThrow(assembled_, ExcMessage("Call assemble_system() before solve()."));
  Timer timer;
  TrilinosWrappers::MPI::Vector rhs(base_rhs_);
  if (body_scale_ != 1.0)
    rhs *= body_scale_;
  rhs += traction_rhs_;
  TrilinosWrappers::MPI::Vector x(locally_owned_dofs_, mpi_communicator_);
  if (direct_solver_) {
    direct_solver_->solve(x, rhs);
    last_solver_iterations_ = 0;
  } else {
    const double rhs_norm = rhs.l2_norm();
    last_solver_iterations_ = 0;
    if (rhs_norm > 0) {
      // The last solution is a good initial guess in a coupled run.
      for (const auto i : locally_owned_dofs_)
        x(i) = solution_(i);
      x.compress(VectorOperation::insert);
      SolverControl control(10000, parameters_.solver_tolerance * rhs_norm);
      SolverCG<TrilinosWrappers::MPI::Vector> cg(control);
      cg.solve(system_matrix_, x, rhs, *amg_);
      last_solver_iterations_ = control.last_step();
    }
  }
  constraints_.distribute(x);
  solution_ = x;
  last_solve_seconds_ = timer.wall_time();
}

template <int dim>
TrilinosWrappers::MPI::Vector
ElasticStructure<dim>::owned_copy(const TrilinosWrappers::MPI::Vector& ghosted) const {
  TrilinosWrappers::MPI::Vector owned(locally_owned_dofs_, mpi_communicator_);
  for (const auto i : locally_owned_dofs_)
    owned(i) = ghosted(i);
  owned.compress(VectorOperation::insert);
  return owned;
}

template <int dim>
void ElasticStructure<dim>::start_dynamics(const double beta, const double gamma) {
  AssertThrow(assembled_, ExcMessage("Call assemble_system() before start_dynamics()."));
  // Unconditional stability needs 2 beta >= gamma >= 1/2; beta >= (gamma + 1/2)^2 / 4 (which
  // implies 2 beta >= gamma) also damps the highest modes.
  if (!(gamma >= 0.5) || !(beta >= 0.25 * (gamma + 0.5) * (gamma + 0.5) - 1e-12))
    throw InputError("Newmark parameters beta = " + format_real(beta) +
                     ", gamma = " + format_real(gamma) +
                     " are not unconditionally stable with high-frequency damping: need gamma >= "
                     "1/2 and beta >= (gamma + 1/2)^2 / 4.");
  if (parameters_.solver != LinearSolver::direct)
    throw InputError("Structure dynamics needs Structure/solver = direct (got 'cg_amg').");
  if (constraints_.has_inhomogeneities())
    throw InputError("Structure dynamics needs homogeneous Dirichlet boundaries (the frame "
                     "carries the prescribed motion).");
  beta_ = beta;
  gamma_ = gamma;
  velocity_.reinit(locally_owned_dofs_, mpi_communicator_);
  acceleration_.reinit(locally_owned_dofs_, mpi_communicator_);
  factored_a_ = 0;
  dynamic_ = true;
}

template <int dim>
void ElasticStructure<dim>::solve_dynamic(const double dt) {
  AssertThrow(dynamic_, ExcMessage("Call start_dynamics() before solve_dynamic()."));
  AssertThrow(dt > 0 && std::isfinite(dt), ExcMessage("solve_dynamic: dt must be positive"));
  Timer timer;
  const double a0 = 1.0 / (beta_ * dt * dt), a2 = 1.0 / (beta_ * dt), a3 = 0.5 / beta_ - 1.0;
  TrilinosWrappers::MPI::Vector u_old = owned_copy(solution_);
  // r = f_{n+1} + M (a0 u_n + a2 v_n + a3 a_n)
  TrilinosWrappers::MPI::Vector history(u_old), rhs(base_rhs_), tmp(u_old);
  history *= a0;
  history.add(a2, velocity_, a3, acceleration_);
  mass_matrix_.vmult(tmp, history);
  if (body_scale_ != 1.0)
    rhs *= body_scale_;
  rhs += traction_rhs_;
  rhs += tmp;
  if (!effective_solver_ || std::abs(a0 - factored_a_) > refactor_tolerance_ * factored_a_)
    factorise_effective(a0);
  TrilinosWrappers::MPI::Vector x(u_old), r(rhs);
  if (a0 == factored_a_) {
    effective_solver_->solve(x, rhs);
  } else {
    // (K + a_f M) x_{k+1} = rhs - (a0 - a_f) M x_k, from x_0 = u_n.
    const double delta = a0 - factored_a_;
    TrilinosWrappers::MPI::Vector x_new(u_old);
    bool converged = false;
    for (int k = 0; k < 40 && !converged; ++k) {
      mass_matrix_.vmult(tmp, x);
      r = rhs;
      r.add(-delta, tmp);
      effective_solver_->solve(x_new, r);
      tmp = x_new;
      tmp -= x;
      converged = tmp.l2_norm() <= 1e-14 * std::max(x_new.l2_norm(), 1e-300);
      x = x_new;
    }
    if (!converged) {
      factorise_effective(a0);
      effective_solver_->solve(x, rhs);
    }
  }
  constraints_.distribute(x);
  // a_{n+1} = a0 (u_{n+1} - u_n) - a2 v_n - a3 a_n;  v_{n+1} = v_n + dt ((1 - g) a_n + g a_{n+1})
  TrilinosWrappers::MPI::Vector a_new(x);
  a_new -= u_old;
  a_new *= a0;
  a_new.add(-a2, velocity_, -a3, acceleration_);
  velocity_.add(dt * (1.0 - gamma_), acceleration_, dt * gamma_, a_new);
  acceleration_ = a_new;
  solution_ = x;
  last_solver_iterations_ = 0;
  last_solve_seconds_ = timer.wall_time();
}

template <int dim>
void ElasticStructure<dim>::factorise_effective(const double a) {
  effective_matrix_.copy_from(system_matrix_);
  effective_matrix_.add(a, mass_matrix_);
  effective_solver_ = std::make_unique<TrilinosWrappers::SolverDirect>(
      effective_control_, TrilinosWrappers::SolverDirect::AdditionalData(false, "Amesos_Klu"));
  effective_solver_->initialize(effective_matrix_);
  factored_a_ = a;
  ++n_factorisations_;
}

template <int dim>
std::vector<double> ElasticStructure<dim>::interface_velocities() const {
  const InterfacePolyline& polyline = interface_polyline();
  std::vector<double> values(polyline.points.size(), 0.0);
  if (!dynamic_)
    return values;
  TrilinosWrappers::MPI::Vector v(locally_owned_dofs_, locally_relevant_dofs_, mpi_communicator_);
  v = velocity_;
  for (const LocalFace& face : local_faces_)
    for (unsigned int j = 0; j < face.vertex_index.size(); ++j)
      for (unsigned int c = 0; c < dim; ++c)
        values[face.vertex_index[j] * dim + c] = v(face.vertex_dofs[j * dim + c]);
  return sum_over_processes(std::move(values));
}

template <int dim>
double ElasticStructure<dim>::kinetic_energy() const {
  if (!dynamic_)
    return 0.0;
  TrilinosWrappers::MPI::Vector mv(velocity_);
  mass_matrix_.vmult(mv, velocity_);
  return 0.5 * (mv * velocity_);
}

template <int dim>
double ElasticStructure<dim>::strain_energy() const {
  const TrilinosWrappers::MPI::Vector u = owned_copy(solution_);
  TrilinosWrappers::MPI::Vector ku(u);
  system_matrix_.vmult(ku, u);
  return 0.5 * (ku * u);
}

template <int dim>
double ElasticStructure<dim>::load_work() const {
  const TrilinosWrappers::MPI::Vector u = owned_copy(solution_);
  TrilinosWrappers::MPI::Vector f(base_rhs_);
  if (body_scale_ != 1.0)
    f *= body_scale_;
  f += traction_rhs_;
  return f * u;
}

template <int dim>
std::vector<double> ElasticStructure<dim>::dynamic_state_values() const {
  std::vector<double> values;
  if (!dynamic_)
    return values;
  for (const auto i : locally_owned_dofs_)
    values.push_back(velocity_(i));
  for (const auto i : locally_owned_dofs_)
    values.push_back(acceleration_(i));
  values.push_back(factored_a_); // the next step iterates on the same factorisation
  return values;
}

template <int dim>
void ElasticStructure<dim>::set_dynamic_state_values(const std::vector<double>& values) {
  if (!dynamic_)
    return;
  const std::size_t n = locally_owned_dofs_.n_elements();
  AssertThrow(values.size() == 2 * n + 1,
              ExcMessage("set_dynamic_state_values: " + std::to_string(values.size()) +
                         " values for 2 x " + std::to_string(n) + " locally owned DoFs + 1"));
  std::size_t k = 0;
  for (const auto i : locally_owned_dofs_)
    velocity_(i) = values[k++];
  for (const auto i : locally_owned_dofs_)
    acceleration_(i) = values[k++];
  velocity_.compress(VectorOperation::insert);
  acceleration_.compress(VectorOperation::insert);
  if (values[k] > 0 && values[k] != factored_a_)
    factorise_effective(values[k]);
}

template <int dim>
std::vector<double> ElasticStructure<dim>::solution_values() const {
  std::vector<double> values;
  values.reserve(locally_owned_dofs_.n_elements());
  for (const auto i : locally_owned_dofs_)
    values.push_back(solution_(i));
  return values;
}

template <int dim>
void ElasticStructure<dim>::set_solution_values(const std::vector<double>& values) {
  AssertThrow(values.size() == locally_owned_dofs_.n_elements(),
              ExcMessage("set_solution_values: " + std::to_string(values.size()) + " values for " +
                         std::to_string(locally_owned_dofs_.n_elements()) +
                         " locally owned DoFs (a checkpoint of another mesh or FE degree?)"));
  TrilinosWrappers::MPI::Vector x(locally_owned_dofs_, mpi_communicator_);
  std::size_t k = 0;
  for (const auto i : locally_owned_dofs_)
    x(i) = values[k++];
  x.compress(VectorOperation::insert);
  solution_ = x;
}

template <int dim>
std::vector<double> ElasticStructure<dim>::sum_over_processes(std::vector<double> local) const {
  std::vector<double> sums(local.size());
  Utilities::MPI::sum(local, mpi_communicator_, sums);
  return sums;
}

template <int dim>
std::vector<double> ElasticStructure<dim>::interface_displacements() const {
  const InterfacePolyline& polyline = interface_polyline();
  std::vector<double> values(polyline.points.size(), 0.0);
  for (const LocalFace& face : local_faces_)
    for (unsigned int j = 0; j < face.vertex_index.size(); ++j)
      for (unsigned int c = 0; c < dim; ++c)
        values[face.vertex_index[j] * dim + c] = solution_(face.vertex_dofs[j * dim + c]);
  return sum_over_processes(std::move(values));
}

template <int dim>
std::vector<double> ElasticStructure<dim>::interface_nodal_forces() const {
  const InterfacePolyline& polyline = interface_polyline();
  std::vector<double> values(polyline.points.size(), 0.0);
  for (const LocalFace& face : local_faces_)
    for (unsigned int j = 0; j < face.vertex_index.size(); ++j)
      for (unsigned int c = 0; c < dim; ++c)
        values[face.vertex_index[j] * dim + c] = traction_load_(face.vertex_dofs[j * dim + c]);
  return sum_over_processes(std::move(values));
}

template <int dim>
Tensor<1, dim> ElasticStructure<dim>::reaction_force(const types::boundary_id id) const {
  AssertThrow(assembled_, ExcMessage("Call assemble_system() and solve() first."));
  // The DoFs on boundary `id`, from the faces of locally owned and ghost cells (so that every
  // DoF of an owned cell that lies on the boundary is found).
  std::set<types::global_dof_index> on_boundary;
  std::vector<types::global_dof_index> face_dofs(fe_.n_dofs_per_face());
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (cell->is_artificial())
      continue;
    for (const unsigned int f : cell->face_indices())
      if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == id) {
        cell->face(f)->get_dof_indices(face_dofs);
        on_boundary.insert(face_dofs.begin(), face_dofs.end());
      }
  }

  const QGauss<dim> quadrature(fe_.degree + 1);
  FEValues<dim> fe_values(mapping_, fe_, quadrature,
                          update_values | update_gradients | update_JxW_values);
  const FEValuesExtractors::Vector displacement(0);
  std::vector<SymmetricTensor<2, dim>> strains(quadrature.size());
  std::vector<Tensor<1, dim>> displacements(quadrature.size());
  const double hoop = hoop_stiffness();
  std::vector<types::global_dof_index> dofs(fe_.n_dofs_per_cell());
  std::set<types::global_dof_index> counted; // the traction load of each owned DoF once
  Tensor<1, dim> reaction;
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned())
      continue;
    fe_values.reinit(cell);
    fe_values[displacement].get_function_symmetric_gradients(solution_, strains);
    if (hoop > 0)
      fe_values[displacement].get_function_values(solution_, displacements);
    cell->get_dof_indices(dofs);
    for (unsigned int i = 0; i < dofs.size(); ++i) {
      if (on_boundary.count(dofs[i]) == 0)
        continue;
      const unsigned int c = fe_.system_to_component_index(i).first;
      double r = 0;
      for (unsigned int q = 0; q < quadrature.size(); ++q) {
        const SymmetricTensor<2, dim> stress = get_stress(strains[q], lame_);
        double stress_grad = 0;
        for (unsigned int d = 0; d < dim; ++d)
          stress_grad += stress[c][d] * fe_values.shape_grad(i, q)[d];
        if (hoop > 0 && c == 0) // the ring's force on the DoF belongs to the residual
          stress_grad += hoop * displacements[q][0] * fe_values.shape_value(i, q);
        r += (stress_grad -
              body_scale_ * parameters_.density * gravity_[c] * fe_values.shape_value(i, q)) *
             fe_values.JxW(q);
      }
      reaction[c] += r;
      if (locally_owned_dofs_.is_element(dofs[i]) && counted.insert(dofs[i]).second)
        reaction[c] -= traction_load_(dofs[i]);
    }
  }
  return Utilities::MPI::sum(reaction, mpi_communicator_);
}

template <int dim>
Tensor<1, dim> ElasticStructure<dim>::point_displacement(const Point<dim>& p) const {
  Tensor<1, dim> value;
  double found = 0;
  const auto cell_and_point = GridTools::find_active_cell_around_point(mapping_, dof_handler_, p);
  if (cell_and_point.first != dof_handler_.end() && cell_and_point.first->is_locally_owned()) {
    const Quadrature<dim> quadrature(
        GeometryInfo<dim>::project_to_unit_cell(cell_and_point.second));
    FEValues<dim> fe_values(mapping_, fe_, quadrature, update_values);
    fe_values.reinit(cell_and_point.first);
    std::vector<Tensor<1, dim>> values(1);
    fe_values[FEValuesExtractors::Vector(0)].get_function_values(solution_, values);
    value = values[0];
    found = 1;
  }
  value = Utilities::MPI::sum(value, mpi_communicator_);
  found = Utilities::MPI::sum(found, mpi_communicator_);
  AssertThrow(found > 0, ExcMessage("The point is not in the structure."));
  return value / found;
}

template <int dim>
std::vector<SectionResultant>
ElasticStructure<dim>::section_resultants(const std::vector<double>& heights) const {
  AssertThrow(dim == 2, ExcMessage("Section resultants are implemented in 2D."));
  AssertThrow(assembled_, ExcMessage("Call assemble_system() and solve() first."));
  double y_lo = std::numeric_limits<double>::max(), y_hi = -y_lo;
  for (const auto& cell : triangulation_.active_cell_iterators())
    if (cell->is_locally_owned())
      for (const unsigned int v : cell->vertex_indices()) {
        y_lo = std::min(y_lo, cell->vertex(v)[1]);
        y_hi = std::max(y_hi, cell->vertex(v)[1]);
      }
  y_lo = Utilities::MPI::min(y_lo, mpi_communicator_);
  y_hi = Utilities::MPI::max(y_hi, mpi_communicator_);
  const double tol = 1e-12 * (y_hi - y_lo);

  const QGauss<1> line_quadrature(fe_.degree + 2);
  const FEValuesExtractors::Vector displacement(0);
  std::vector<SectionResultant> results;
  for (const double height : heights) {
    if (!(height >= y_lo - tol && height <= y_hi + tol))
      throw InputError("The section height y = " + format_real(height) +
                       " m is outside the structure, which spans y = " + format_real(y_lo) +
                       " .. " + format_real(y_hi) + " m.");
    const double y = std::min(std::max(height, y_lo), y_hi);
    const bool at_top = y >= y_hi;
    double sums[3] = {0, 0, 0}; // N, V, int sigma_yy x dx
    double x_min = std::numeric_limits<double>::max(), x_max = -x_min;
    for (const auto& cell : dof_handler_.active_cell_iterators()) {
      if (!cell->is_locally_owned())
        continue;
      double c_lo = std::numeric_limits<double>::max(), c_hi = -c_lo;
      for (const unsigned int v : cell->vertex_indices()) {
        c_lo = std::min(c_lo, cell->vertex(v)[1]);
        c_hi = std::max(c_hi, cell->vertex(v)[1]);
      }
      // Half-open: a cut along a row of cell edges belongs to the cells above it.
      if (!(at_top ? c_hi >= y_hi : (c_lo <= y && y < c_hi)))
        continue;
      // The cut through the (straight-edged, convex) cell: where y crosses its edges.
      double xa = std::numeric_limits<double>::max(), xb = -xa;
      for (const unsigned int l : cell->line_indices()) {
        const Point<dim> a = cell->line(l)->vertex(0), b = cell->line(l)->vertex(1);
        if (a[1] == b[1]) {
          if (a[1] == y) {
            xa = std::min({xa, a[0], b[0]});
            xb = std::max({xb, a[0], b[0]});
          }
        } else if ((a[1] - y) * (b[1] - y) <= 0) {
          const double x = a[0] + (y - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
          xa = std::min(xa, x);
          xb = std::max(xb, x);
        }
      }
      if (!(xb - xa > tol))
        continue;
      std::vector<Point<dim>> unit_points;
      std::vector<double> x_values, weights;
      for (unsigned int j = 0; j < line_quadrature.size(); ++j) {
        Point<dim> x;
        x[0] = xa + (xb - xa) * line_quadrature.point(j)[0];
        x[1] = y;
        unit_points.push_back(
            GeometryInfo<dim>::project_to_unit_cell(mapping_.transform_real_to_unit_cell(cell, x)));
        x_values.push_back(x[0]);
        weights.push_back((xb - xa) * line_quadrature.weight(j));
      }
      FEValues<dim> fe_values(mapping_, fe_, Quadrature<dim>(unit_points, weights),
                              update_gradients);
      fe_values.reinit(cell);
      std::vector<SymmetricTensor<2, dim>> strains(unit_points.size());
      fe_values[displacement].get_function_symmetric_gradients(solution_, strains);
      for (unsigned int j = 0; j < unit_points.size(); ++j) {
        const SymmetricTensor<2, dim> stress = get_stress(strains[j], lame_);
        sums[0] += stress[1][1] * weights[j];
        sums[1] += stress[0][1] * weights[j];
        sums[2] += stress[1][1] * x_values[j] * weights[j];
      }
      x_min = std::min(x_min, xa);
      x_max = std::max(x_max, xb);
    }
    Utilities::MPI::sum(ArrayView<const double>(sums, 3), mpi_communicator_,
                        ArrayView<double>(sums, 3));
    SectionResultant r;
    r.height = height;
    r.x_min = Utilities::MPI::min(x_min, mpi_communicator_);
    r.x_max = Utilities::MPI::max(x_max, mpi_communicator_);
    if (r.x_min > r.x_max) // a cut through a sharp tip: no width
      r.x_min = r.x_max = std::numeric_limits<double>::quiet_NaN();
    r.normal_force = sums[0];
    r.shear_force = sums[1];
    r.bending_moment = std::isnan(r.x_min) ? 0.0 : sums[2] - 0.5 * (r.x_min + r.x_max) * sums[0];
    results.push_back(r);
  }
  return results;
}

template <int dim>
double ElasticStructure<dim>::max_von_mises_stress() const {
  AssertThrow(assembled_, ExcMessage("Call assemble_system() and solve() first."));
  const QGauss<dim> quadrature(fe_.degree + 1);
  FEValues<dim> fe_values(mapping_, fe_, quadrature, update_gradients | update_values);
  std::vector<SymmetricTensor<2, dim>> strains(quadrature.size());
  std::vector<Tensor<1, dim>> displacements(quadrature.size());
  const double hoop_modulus = this->hoop_modulus();
  double largest = 0;
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned())
      continue;
    fe_values.reinit(cell);
    fe_values[FEValuesExtractors::Vector(0)].get_function_symmetric_gradients(solution_, strains);
    if (hoop_modulus > 0)
      fe_values[FEValuesExtractors::Vector(0)].get_function_values(solution_, displacements);
    for (unsigned int q = 0; q < strains.size(); ++q) {
      // the out-of-plane stress: plane strain's, plus the ring's hoop stress E u_x / R
      const double sigma_zz =
          dim == 2 ? lame_.lambda_zz * trace(strains[q]) + hoop_modulus * displacements[q][0] : 0.0;
      largest = std::max(largest, von_mises_stress(get_stress(strains[q], lame_), sigma_zz));
    }
  }
  return Utilities::MPI::max(largest, mpi_communicator_);
}

namespace {

/// DataOut whose patches can be moved (the world frame) and read back (the mesh output).
template <int dim>
class MovableDataOut : public DataOut<dim> {
public:
  /// Adds `offset` to every patch point (the corners and, where the mapping stored them, the
  /// interior points, the last dim rows of the data table).
  void move(const Tensor<1, dim>& offset) {
    for (auto& patch : this->patches) {
      for (auto& v : patch.vertices)
        v += offset;
      if (patch.points_are_available)
        for (unsigned int d = 0; d < dim; ++d)
          for (unsigned int q = 0; q < patch.data.n_cols(); ++q)
            patch.data(patch.data.n_rows() - dim + d, q) += offset[d];
    }
  }
  const std::vector<DataOutBase::Patch<dim, dim>>& patch_list() const { return this->patches; }
  std::vector<std::string> names() const { return this->get_dataset_names(); }
};

/// The output fields on the locally owned cells: displacement, the stresses, the subdomain.
template <int dim>
void add_output_fields(MovableDataOut<dim>& data_out, const DoFHandler<dim>& dof_handler,
                       const TrilinosWrappers::MPI::Vector& solution,
                       const DataPostprocessor<dim>& stress, const Vector<float>& subdomain,
                       const Mapping<dim>& mapping, const unsigned int degree) {
  data_out.attach_dof_handler(dof_handler);
  data_out.add_data_vector(solution, std::vector<std::string>(dim, "displacement"),
                           DataOut<dim>::type_dof_data,
                           std::vector<DataComponentInterpretation::DataComponentInterpretation>(
                               dim, DataComponentInterpretation::component_is_part_of_vector));
  data_out.add_data_vector(solution, stress);
  data_out.add_data_vector(subdomain, "subdomain");
  data_out.build_patches(mapping, degree);
}

} // namespace

template <int dim>
void ElasticStructure<dim>::output_results(const std::string& dir, const unsigned int step,
                                           const double time, const Tensor<1, dim>& offset) {
  const unsigned int rank = Utilities::MPI::this_mpi_process(mpi_communicator_);
  if (rank == 0)
    std::filesystem::create_directories(dir);
  MPI_Barrier(mpi_communicator_);

  MovableDataOut<dim> data_out;
  const StressPostprocessor<dim> stress(lame_, hoop_modulus());
  Vector<float> subdomain(triangulation_.n_active_cells());
  for (auto& s : subdomain)
    s = static_cast<float>(rank);
  add_output_fields(data_out, dof_handler_, solution_, stress, subdomain, mapping_, fe_.degree);
  data_out.move(offset);

  const std::string name = "structure-" + Utilities::int_to_string(step, 5) + ".vtu";
  data_out.write_vtu_in_parallel(dir + "/" + name, mpi_communicator_);
  // the records are in time order (a restart may write the same time again)
  while (!pvd_records_.empty() && pvd_records_.back().first >= time)
    pvd_records_.pop_back();
  pvd_records_.emplace_back(time, name);
  if (rank == 0) {
    std::ostringstream pvd;
    DataOutBase::write_pvd_record(pvd, pvd_records_);
    write_file_atomically(dir + "/structure.pvd", pvd.str());
  }
}

template <int dim>
OutputMesh ElasticStructure<dim>::output_mesh(const std::string& name,
                                              const Tensor<1, dim>& offset) const {
  AssertThrow(dim == 2, ExcMessage("output_mesh: 2D only"));
  MovableDataOut<dim> data_out;
  const StressPostprocessor<dim> stress(lame_, hoop_modulus());
  Vector<float> subdomain(triangulation_.n_active_cells());
  for (auto& s : subdomain)
    s = static_cast<float>(Utilities::MPI::this_mpi_process(mpi_communicator_));
  add_output_fields(data_out, dof_handler_, solution_, stress, subdomain, mapping_, fe_.degree);
  data_out.move(offset);

  OutputMesh mesh;
  mesh.name = name;
  mesh.cell_type = OutputMesh::CellType::quadrilateral;
  const std::vector<std::string> names = data_out.names();
  // the displacement's dim components become one vector of 3; every other dataset a scalar
  std::vector<OutputMesh::Field> fields;
  std::vector<std::pair<std::size_t, unsigned int>> slot; // dataset -> (field, component)
  for (unsigned int k = 0; k < names.size(); ++k) {
    if (k > 0 && names[k] == names[k - 1] && names[k] == "displacement") {
      slot.emplace_back(fields.size() - 1, slot.back().second + 1);
      continue;
    }
    fields.push_back({names[k], names[k] == "displacement" ? 3 : 1, false, {}});
    slot.emplace_back(fields.size() - 1, 0);
  }
  for (const auto& patch : data_out.patch_list()) {
    const unsigned int n = patch.n_subdivisions, side = n + 1;
    const auto first = static_cast<int>(mesh.n_points());
    for (unsigned int j = 0; j < side; ++j)
      for (unsigned int i = 0; i < side; ++i) {
        const unsigned int q = i + side * j;
        if (patch.points_are_available) {
          for (unsigned int d = 0; d < dim; ++d)
            mesh.points.push_back(patch.data(patch.data.n_rows() - dim + d, q));
        } else {
          const double s = static_cast<double>(i) / n, t = static_cast<double>(j) / n;
          for (unsigned int d = 0; d < dim; ++d)
            mesh.points.push_back(
                (1 - s) * (1 - t) * patch.vertices[0][d] + s * (1 - t) * patch.vertices[1][d] +
                (1 - s) * t * patch.vertices[2][d] + s * t * patch.vertices[3][d]);
        }
        for (auto& f : fields)
          f.values.resize(f.values.size() + static_cast<std::size_t>(f.components), 0.0);
        for (unsigned int k = 0; k < names.size(); ++k) {
          auto& f = fields[slot[k].first];
          f.values[f.values.size() - static_cast<std::size_t>(f.components) + slot[k].second] =
              patch.data(k, q);
        }
      }
    for (unsigned int j = 0; j < n; ++j)
      for (unsigned int i = 0; i < n; ++i) {
        const int a = first + static_cast<int>(i + side * j);
        const int side_i = static_cast<int>(side);
        mesh.connectivity.insert(mesh.connectivity.end(), {a, a + 1, a + 1 + side_i, a + side_i});
      }
  }
  mesh.fields = std::move(fields);
  mesh.check();
  return mesh;
}

template class ElasticStructure<2>;

} // namespace caisson::fem
