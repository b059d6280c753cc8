#include "sph/io/particle_output.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "common/files.h"
#include "common/parameters.h"
#include "sph/io/hdf5_file.h"

namespace caisson::sph::io {

namespace fs = std::filesystem;

namespace {

std::string step_name(long step) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "step_%08ld", step);
  return buf;
}

template <class T>
struct XdmfType;
template <>
struct XdmfType<double> {
  static constexpr const char* number = "Float";
  static constexpr int precision = 8;
};
template <>
struct XdmfType<std::int64_t> {
  static constexpr const char* number = "Int";
  static constexpr int precision = 8;
};
template <>
struct XdmfType<int> {
  static constexpr const char* number = "Int";
  static constexpr int precision = 4;
};
template <>
struct XdmfType<char> {
  static constexpr const char* number = "Char";
  static constexpr int precision = 1;
};

std::string data_item(const std::string& file, const std::string& path, std::size_t n, int width,
                      const char* number, int precision) {
  std::ostringstream s;
  s << "<DataItem Dimensions=\"" << n;
  if (width > 1)
    s << " " << width;
  s << "\" NumberType=\"" << number << "\" Precision=\"" << precision << "\" Format=\"HDF\">"
    << file << ":" << path << "</DataItem>";
  return s.str();
}

/// The <Grid> of one block at one output time, in the index.
using GridXml = std::pair<std::string, std::string>; // (block name, the grid's XML)

/// Writes one phase's output fields into `file` and appends its <Grid> (with its <Time>) to
/// `grids`.
template <int dim, class Phase>
void write_phase(const Hdf5Handle& file, const std::string& h5_name, const std::string& name,
                 Phase& phase, const std::string& time, std::vector<GridXml>& grids) {
  std::ostringstream xml;
  const std::size_t n = phase.size();
  const Hdf5Handle group = file.create_group(name);
  write_attribute(group, "count", static_cast<double>(n));
  if (n == 0)
    return; // an empty phase has no grid in the index (ParaView rejects empty grids)
  // One vertex cell per particle: without an explicit connectivity ParaView's Xdmf3 readers
  // make no cells, and a grid of points without cells shows nothing.
  std::vector<int> vertices(n);
  for (std::size_t i = 0; i < n; ++i)
    vertices[i] = static_cast<int>(i);
  write_array(group, "connectivity", vertices);
  xml << "      <Grid Name=\"" << name << "\" GridType=\"Uniform\">\n"
      << "        <Time Value=\"" << time << "\"/>\n"
      << "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n
      << "\" NodesPerElement=\"1\">"
      << data_item(h5_name, "/" + name + "/connectivity", n, 1, "Int", 4) << "</Topology>\n";
  phase.for_each_array([&](const char* field, auto& array, unsigned flags) {
    if (!(flags & kOutput) || array.size() != n)
      return;
    using T = typename std::remove_reference_t<decltype(array)>::value_type;
    const std::string path = "/" + name + "/" + field;
    if constexpr (std::is_same_v<T, Vec<dim>>) {
      if (std::string(field) == "position") {
        write_array<dim>(group, field, array, dim);
        xml << "        <Geometry GeometryType=\"" << (dim == 2 ? "XY" : "XYZ") << "\">"
            << data_item(h5_name, path, n, dim, "Float", 8) << "</Geometry>\n";
      } else {
        write_array<dim>(group, field, array, 3);
        xml << "        <Attribute Name=\"" << field
            << "\" AttributeType=\"Vector\" Center=\"Node\">"
            << data_item(h5_name, path, n, 3, "Float", 8) << "</Attribute>\n";
      }
    } else if constexpr (std::is_same_v<T, Tensor3>) {
      write_array(group, field, array);
      xml << "        <Attribute Name=\"" << field << "\" AttributeType=\"Tensor\" Center=\"Node\">"
          << data_item(h5_name, path, n, 9, "Float", 8) << "</Attribute>\n";
    } else if constexpr (std::is_arithmetic_v<T>) {
      write_array(group, field, array);
      xml << "        <Attribute Name=\"" << field << "\" AttributeType=\"Scalar\" Center=\"Node\">"
          << data_item(h5_name, path, n, 1, XdmfType<T>::number, XdmfType<T>::precision)
          << "</Attribute>\n";
    }
  });
  xml << "      </Grid>\n";
  grids.emplace_back(name, xml.str());
}

/// Writes one mesh (a structure's outline or FE mesh) into `file` and appends its <Grid>.
void write_mesh(const Hdf5Handle& file, const std::string& h5_name, const OutputMesh& mesh,
                const std::string& time, std::vector<GridXml>& grids) {
  std::ostringstream xml;
  mesh.check();
  const Hdf5Handle group = file.create_group(mesh.name);
  const std::size_t n = mesh.n_points(), cells = mesh.n_cells();
  write_attribute(group, "count", static_cast<double>(n));
  if (n == 0 || cells == 0)
    return; // no grid in the index (as for an empty phase)
  const auto width = static_cast<std::size_t>(mesh.nodes_per_cell());
  write_table(group, "position", mesh.points, 2);
  write_table(group, "connectivity", mesh.connectivity, width);
  const std::string path = "/" + mesh.name + "/";
  xml << "      <Grid Name=\"" << mesh.name << "\" GridType=\"Uniform\">\n"
      << "        <Time Value=\"" << time << "\"/>\n"
      << "        <Topology TopologyType=\""
      << (mesh.cell_type == OutputMesh::CellType::line ? "Polyline" : "Quadrilateral")
      << "\" NumberOfElements=\"" << cells << "\" NodesPerElement=\"" << width << "\">"
      << data_item(h5_name, path + "connectivity", cells, static_cast<int>(width), "Int", 4)
      << "</Topology>\n"
      << "        <Geometry GeometryType=\"XY\">"
      << data_item(h5_name, path + "position", n, 2, "Float", 8) << "</Geometry>\n";
  for (const OutputMesh::Field& f : mesh.fields) {
    write_table(group, f.name, f.values, static_cast<std::size_t>(f.components));
    const char* type = f.components == 1 ? "Scalar" : (f.components == 3 ? "Vector" : "Tensor");
    xml << "        <Attribute Name=\"" << f.name << "\" AttributeType=\"" << type << "\" Center=\""
        << (f.cell ? "Cell" : "Node") << "\">"
        << data_item(h5_name, path + f.name, f.cell ? cells : n, f.components, "Float", 8)
        << "</Attribute>\n";
  }
  xml << "      </Grid>\n";
  grids.emplace_back(mesh.name, xml.str());
}

/// The grids of an index fragment (particles/step_N.xmf: the grids of one output time, one
/// after the other).  A fragment written before the grids carried their own <Time> (inside one
/// spatial collection with the time) gets `time` added to each grid.
std::vector<GridXml> parse_fragment(const std::string& text, const std::string& time) {
  std::vector<GridXml> grids;
  std::istringstream in(text);
  std::string line;
  bool inside = false, has_time = false;
  GridXml grid;
  const std::string open = "<Grid Name=\"", close = "</Grid>";
  while (std::getline(in, line)) {
    const std::size_t first = line.find_first_not_of(' ');
    const std::string trimmed = first == std::string::npos ? "" : line.substr(first);
    if (!inside) {
      if (trimmed.rfind(open, 0) == 0 &&
          trimmed.find("GridType=\"Uniform\"") != std::string::npos) {
        inside = true;
        has_time = false;
        grid.first = trimmed.substr(open.size(), trimmed.find('"', open.size()) - open.size());
        grid.second = "      " + trimmed + "\n";
      }
      continue;
    }
    if (trimmed == close) {
      if (!has_time) {
        const std::size_t end_of_first = grid.second.find('\n') + 1;
        grid.second.insert(end_of_first, "        <Time Value=\"" + time + "\"/>\n");
      }
      grid.second += "      </Grid>\n";
      grids.push_back(grid);
      inside = false;
      continue;
    }
    has_time = has_time || trimmed.rfind("<Time ", 0) == 0;
    grid.second += "        " + trimmed + "\n";
  }
  return grids;
}

} // namespace

template <int dim>
ParticleOutput<dim>::ParticleOutput(std::string directory)
    : directory_(std::move(directory)) {
  fs::create_directories(fs::path(directory_) / "particles");
}

template <int dim>
void ParticleOutput<dim>::write(ParticleSystem<dim>& system,
                                const std::vector<OutputMesh>& meshes) {
  const std::string name = step_name(system.step_count());
  const std::string h5_name = "particles/" + name + ".h5";
  const fs::path h5_path = fs::path(directory_) / h5_name;
  const std::string tmp = h5_path.string() + ".tmp";
  std::set<std::string> names = {"water", "soil", "walls"};
  for (const OutputMesh& mesh : meshes) {
    mesh.check();
    if (!names.insert(mesh.name).second)
      throw std::invalid_argument("ParticleOutput: two blocks named '" + mesh.name +
                                  "' (the phases are water, soil, walls)");
  }
  const std::string time = format_real(system.time());
  std::vector<GridXml> grids;
  {
    const Hdf5Handle file = Hdf5Handle::create_file(tmp);
    write_attribute(file, "time", system.time());
    write_attribute(file, "step", static_cast<double>(system.step_count()));
    if (system.water)
      write_phase<dim>(file, h5_name, "water", *system.water, time, grids);
    if (system.soil)
      write_phase<dim>(file, h5_name, "soil", *system.soil, time, grids);
    if (system.walls)
      write_phase<dim>(file, h5_name, "walls", *system.walls, time, grids);
    for (const OutputMesh& mesh : meshes)
      write_mesh(file, h5_name, mesh, time, grids);
  }
  fs::rename(tmp, h5_path);
  // Keep one entry per step (a restart may write the same step again).
  while (!entries_.empty() && entries_.back().step >= system.step_count())
    entries_.pop_back();
  entries_.push_back({system.step_count(), system.time(), grids});
  std::string fragment;
  for (const auto& g : grids)
    fragment += g.second;
  write_file_atomically((fs::path(directory_) / "particles" / (name + ".xmf")).string(), fragment);
  write_index();
}

template <int dim>
void ParticleOutput<dim>::write_index() const {
  // One temporal collection per block (in the order the blocks first appear), so that the
  // XDMF readers keep one block of the same name over time (a block name repeated in every
  // time step of a temporal collection of spatial collections is made unique per time step).
  std::vector<std::string> blocks;
  for (const auto& e : entries_)
    for (const auto& g : e.grids)
      if (std::find(blocks.begin(), blocks.end(), g.first) == blocks.end())
        blocks.push_back(g.first);
  std::ostringstream s;
  s << "<?xml version=\"1.0\" ?>\n"
    << "<Xdmf Version=\"3.0\">\n  <Domain>\n"
    << "  <Grid Name=\"run\" GridType=\"Collection\" CollectionType=\"Spatial\">\n";
  for (const std::string& block : blocks) {
    s << "    <Grid Name=\"" << block
      << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const auto& e : entries_)
      for (const auto& g : e.grids)
        if (g.first == block)
          s << g.second;
    s << "    </Grid>\n";
  }
  s << "  </Grid>\n  </Domain>\n</Xdmf>\n";
  write_file_atomically((fs::path(directory_) / "particles.xdmf").string(), s.str());
}

template <int dim>
void ParticleOutput<dim>::truncate_after(double time) {
  entries_.clear();
  const fs::path dir = fs::path(directory_) / "particles";
  std::vector<fs::path> fragments;
  for (const auto& f : fs::directory_iterator(dir))
    if (f.path().extension() == ".xmf")
      fragments.push_back(f.path());
  std::sort(fragments.begin(), fragments.end());
  for (const auto& frag : fragments) {
    const fs::path h5 = fs::path(frag).replace_extension(".h5");
    double t = 0;
    long step = 0;
    {
      const Hdf5Handle file = Hdf5Handle::open_file(h5.string());
      t = read_attribute(file, "time");
      step = static_cast<long>(read_attribute(file, "step"));
    }
    if (t > time * (1 + 1e-12) + 1e-300) {
      fs::remove(frag);
      fs::remove(h5);
      continue;
    }
    std::ifstream in(frag);
    std::stringstream ss;
    ss << in.rdbuf();
    entries_.push_back({step, t, parse_fragment(ss.str(), format_real(t))});
  }
  write_index();
}

template class ParticleOutput<2>;
template class ParticleOutput<3>;

} // namespace caisson::sph::io
