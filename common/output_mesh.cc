#include "common/output_mesh.h"

#include <cctype>
#include <cmath>
#include <set>
#include <stdexcept>

namespace caisson {

void OutputMesh::check() const {
  const auto fail = [&](const std::string& what) {
    throw std::invalid_argument("OutputMesh '" + name + "': " + what);
  };
  if (name.empty())
    fail("no name");
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_'))
      fail("the name must be letters, digits and '_'");
  if (points.size() % 2 != 0)
    fail("an odd number of point coordinates");
  if (connectivity.size() % static_cast<std::size_t>(nodes_per_cell()) != 0)
    fail("the connectivity is not whole cells");
  for (int k : connectivity)
    if (k < 0 || static_cast<std::size_t>(k) >= n_points())
      fail("point index " + std::to_string(k) + " out of range");
  std::set<std::string> names;
  for (const Field& f : fields) {
    if (f.name.empty() || !names.insert(f.name).second)
      fail("field names must be unique and not empty ('" + f.name + "')");
    if (f.components != 1 && f.components != 3 && f.components != 9)
      fail("field '" + f.name + "' has " + std::to_string(f.components) +
           " components (1, 3 or 9)");
    const std::size_t n = f.cell ? n_cells() : n_points();
    if (f.values.size() != n * static_cast<std::size_t>(f.components))
      fail("field '" + f.name + "' has " + std::to_string(f.values.size()) + " values, not " +
           std::to_string(n * static_cast<std::size_t>(f.components)));
  }
}

OutputMesh outline_mesh(const std::string& name, const ContactSurface& surface) {
  OutputMesh m;
  m.name = name;
  m.cell_type = OutputMesh::CellType::line;
  const std::size_t n = surface.n_vertices();
  const std::size_t n_segments = surface.n_segments();
  m.points = surface.vertices;
  OutputMesh::Field velocity{"velocity", 3, false, std::vector<double>(3 * n, 0.0)};
  for (std::size_t i = 0; i < n && 2 * i + 1 < surface.velocities.size(); ++i) {
    velocity.values[3 * i] = surface.velocities[2 * i];
    velocity.values[3 * i + 1] = surface.velocities[2 * i + 1];
  }
  OutputMesh::Field normal{"normal", 3, true, {}};
  OutputMesh::Field boundary_id{"boundary_id", 1, true, {}};
  const bool ids = surface.segment_boundary_id.size() == n_segments;
  for (std::size_t s = 0; s < n_segments; ++s) {
    m.connectivity.push_back(static_cast<int>(s));
    m.connectivity.push_back(static_cast<int>(surface.segment_end(s)));
    const bool has_normal = 2 * s + 1 < surface.normals.size();
    normal.values.insert(normal.values.end(), {has_normal ? surface.normals[2 * s] : 0.0,
                                               has_normal ? surface.normals[2 * s + 1] : 0.0, 0.0});
    boundary_id.values.push_back(ids ? surface.segment_boundary_id[s] : -1.0);
  }
  if (!surface.closed && n > 2) {
    // the closing segment (the top of the caisson wall), from the last vertex to the first
    m.connectivity.push_back(static_cast<int>(n - 1));
    m.connectivity.push_back(0);
    const double dx = surface.vertices[0] - surface.vertices[2 * (n - 1)];
    const double dy = surface.vertices[1] - surface.vertices[2 * (n - 1) + 1];
    const double length = std::hypot(dx, dy);
    normal.values.insert(normal.values.end(),
                         {length > 0 ? dy / length : 0.0, length > 0 ? -dx / length : 0.0, 0.0});
    boundary_id.values.push_back(-1.0);
  }
  m.fields = {std::move(velocity), std::move(normal), std::move(boundary_id)};
  m.check();
  return m;
}

} // namespace caisson
