#include "sph/io/particle_output.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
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

/// Writes one phase's output fields into `file` and appends its <Grid> to `xml`.
template <int dim, class Phase>
void write_phase(const Hdf5Handle& file, const std::string& h5_name, const std::string& name,
                 Phase& phase, std::ostringstream& xml) {
  const std::size_t n = phase.size();
  const Hdf5Handle group = file.create_group(name);
  write_attribute(group, "count", static_cast<double>(n));
  if (n == 0)
    return; // an empty phase has no grid in the index (ParaView rejects empty grids)
  xml << "      <Grid Name=\"" << name << "\" GridType=\"Uniform\">\n"
      << "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\"/>\n";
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
}

} // namespace

template <int dim>
ParticleOutput<dim>::ParticleOutput(std::string directory)
    : directory_(std::move(directory)) {
  fs::create_directories(fs::path(directory_) / "particles");
}

template <int dim>
void ParticleOutput<dim>::write(ParticleSystem<dim>& system) {
  const std::string name = step_name(system.step_count());
  const std::string h5_name = "particles/" + name + ".h5";
  const fs::path h5_path = fs::path(directory_) / h5_name;
  const std::string tmp = h5_path.string() + ".tmp";
  std::ostringstream xml;
  xml << "    <Grid Name=\"" << name << "\" GridType=\"Collection\" CollectionType=\"Spatial\">\n"
      << "      <Time Value=\"" << format_real(system.time()) << "\"/>\n";
  {
    const Hdf5Handle file = Hdf5Handle::create_file(tmp);
    write_attribute(file, "time", system.time());
    write_attribute(file, "step", static_cast<double>(system.step_count()));
    if (system.water)
      write_phase<dim>(file, h5_name, "water", *system.water, xml);
    if (system.soil)
      write_phase<dim>(file, h5_name, "soil", *system.soil, xml);
    if (system.walls)
      write_phase<dim>(file, h5_name, "walls", *system.walls, xml);
  }
  fs::rename(tmp, h5_path);
  xml << "    </Grid>\n";
  // Keep one entry per step (a restart may write the same step again).
  while (!entries_.empty() && entries_.back().step >= system.step_count())
    entries_.pop_back();
  entries_.push_back({system.step_count(), system.time(), xml.str()});
  write_file_atomically((fs::path(directory_) / "particles" / (name + ".xmf")).string(),
                        entries_.back().xml);
  write_index();
}

template <int dim>
void ParticleOutput<dim>::write_index() const {
  std::ostringstream s;
  s << "<?xml version=\"1.0\" ?>\n"
    << "<Xdmf Version=\"3.0\">\n  <Domain>\n"
    << "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& e : entries_)
    s << e.xml;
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
    entries_.push_back({step, t, ss.str()});
  }
  write_index();
}

template class ParticleOutput<2>;
template class ParticleOutput<3>;

} // namespace caisson::sph::io
