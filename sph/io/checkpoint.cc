#include "sph/io/checkpoint.h"

#include <filesystem>
#include <type_traits>

#include "common/error.h"
#include "common/parameters.h"
#include "sph/io/hdf5_file.h"

namespace caisson::sph::io {

namespace {

constexpr double kFormat = 1.0; ///< layout version of the checkpoint files

template <class T>
constexpr bool is_native_v = std::is_same_v<T, double> || std::is_same_v<T, std::int64_t> ||
                             std::is_same_v<T, char> || std::is_same_v<T, int>;

/// Writes one per-particle array: integers and doubles as they are, Eigen fixed-size values
/// (vectors, matrices, tensors) flattened to doubles in their storage order.
template <class T>
void write_any(const Hdf5Handle& g, const std::string& name, const std::vector<T>& a) {
  if constexpr (is_native_v<T>) {
    write_array(g, name, a);
  } else {
    constexpr auto k = static_cast<std::size_t>(T::SizeAtCompileTime);
    std::vector<double> flat(a.size() * k);
    for (std::size_t i = 0; i < a.size(); ++i)
      for (std::size_t j = 0; j < k; ++j)
        flat[i * k + j] = a[i].data()[j];
    write_array(g, name, flat);
  }
}

template <class T>
void read_any(const Hdf5Handle& g, const std::string& name, std::vector<T>& a) {
  if constexpr (is_native_v<T>) {
    read_array(g, name, a);
  } else {
    constexpr auto k = static_cast<std::size_t>(T::SizeAtCompileTime);
    std::vector<double> flat;
    read_array(g, name, flat);
    if (flat.size() % k != 0)
      throw InputError("Restart: checkpoint array '" + name + "' has " +
                       std::to_string(flat.size()) + " values, not a multiple of " +
                       std::to_string(k) + ".");
    a.resize(flat.size() / k);
    for (std::size_t i = 0; i < a.size(); ++i)
      for (std::size_t j = 0; j < k; ++j)
        a[i].data()[j] = flat[i * k + j];
  }
}

template <class Phase>
void write_phase(const Hdf5Handle& file, const std::string& name, Phase& phase) {
  const Hdf5Handle g = file.create_group(name);
  const std::size_t n = phase.size();
  write_attribute(g, "count", static_cast<double>(n));
  phase.for_each_array([&](const char* field, auto& array, unsigned) {
    if (array.size() == n)
      write_any(g, field, array);
  });
}

template <class Phase>
void read_phase(const Hdf5Handle& file, const std::string& name, Phase& phase,
                const std::string& path) {
  const Hdf5Handle g = file.open_group(name);
  const auto n = static_cast<std::size_t>(read_attribute(g, "count"));
  phase.for_each_array([&](const char* field, auto& array, unsigned) {
    if (g.has(field))
      read_any(g, field, array);
    else
      array.clear(); // not sized when the checkpoint was written
    if (!array.empty() && array.size() != n)
      throw InputError("Restart: array '" + name + "/" + field + "' of '" + path + "' has " +
                       std::to_string(array.size()) + " entries, the phase " + std::to_string(n) +
                       " particles.");
  });
  if (phase.size() != n)
    throw InputError("Restart: phase '" + name + "' of '" + path + "' has no positions.");
}

std::vector<char> to_chars(const std::string& s) {
  return std::vector<char>(s.begin(), s.end());
}

Hdf5Handle open_checkpoint(const std::string& path) {
  if (!std::filesystem::is_regular_file(path))
    throw InputError("Restart: checkpoint '" + path + "' not found.");
  try {
    Hdf5Handle f = Hdf5Handle::open_file(path);
    if (read_attribute(f, "format") != kFormat)
      throw InputError("Restart: '" + path + "' has checkpoint format " +
                       format_real(read_attribute(f, "format")) + "; this program reads " +
                       format_real(kFormat) + ".");
    return f;
  } catch (const std::runtime_error& e) {
    if (dynamic_cast<const InputError*>(&e))
      throw;
    throw InputError("Restart: '" + path + "' is not a checkpoint of this program (" +
                     std::string(e.what()) + ").");
  }
}

} // namespace

template <int dim>
void write_checkpoint(const std::string& path, ParticleSystem<dim>& system,
                      const StateArchive& state, const std::string& scene_type) {
  const std::string tmp = path + ".tmp";
  {
    const Hdf5Handle f = Hdf5Handle::create_file(tmp);
    write_attribute(f, "format", kFormat);
    write_attribute(f, "time", system.time());
    write_attribute(f, "step", static_cast<double>(system.step_count()));
    write_attribute(f, "previous_dt", system.previous_dt());
    write_attribute(f, "dt_criterion",
                    system.dt_criterion().empty() ? std::string("-") : system.dt_criterion());
    write_attribute(f, "scene_type", scene_type);
    if (system.water)
      write_phase(f, "water", *system.water);
    if (system.soil)
      write_phase(f, "soil", *system.soil);
    if (system.walls)
      write_phase(f, "walls", *system.walls);
    if (system.contact) {
      // The surface the contact model holds is the one of the last step (the structure has
      // moved on since): a scene may use it before the next step sets a new one.
      const ContactSurface& c = system.contact->surface();
      const Hdf5Handle g = f.create_group("contact_surface");
      write_attribute(g, "dim", static_cast<double>(c.dim));
      write_attribute(g, "closed", c.closed ? 1.0 : 0.0);
      write_array(g, "vertices", c.vertices);
      write_array(g, "velocities", c.velocities);
      write_array(g, "normals", c.normals);
      write_array(g, "segment_boundary_id", c.segment_boundary_id);
      write_attribute(g, "hidden_speed", c.hidden_speed);
    }
    const Hdf5Handle g = f.create_group("state");
    for (const auto& [name, values] : state.reals())
      write_array(g, name, values);
    const Hdf5Handle t = f.create_group("texts");
    for (const auto& [name, text] : state.texts())
      write_array(t, name, to_chars(text));
  }
  std::filesystem::rename(tmp, path);
}

CheckpointHeader read_checkpoint_header(const std::string& path) {
  const Hdf5Handle f = open_checkpoint(path);
  CheckpointHeader h;
  h.time = read_attribute(f, "time");
  h.step = static_cast<long>(read_attribute(f, "step"));
  h.scene_type = read_string_attribute(f, "scene_type");
  return h;
}

template <int dim>
void read_checkpoint(const std::string& path, ParticleSystem<dim>& system, StateArchive& state) {
  const Hdf5Handle f = open_checkpoint(path);
  const auto phase = [&](const char* name, auto* p) {
    if (static_cast<bool>(p) != f.has(name))
      throw InputError(std::string("Restart: the scene ") + (p ? "has" : "has no") + " phase '" +
                       name + "' and the checkpoint '" + path + "' " + (p ? "has not" : "has") +
                       " (another scene or other parameters?).");
    if (p)
      read_phase(f, name, *p, path);
  };
  phase("water", system.water.get());
  phase("soil", system.soil.get());
  phase("walls", system.walls.get());
  std::string criterion = read_string_attribute(f, "dt_criterion");
  if (criterion == "-")
    criterion.clear();
  system.set_clock(read_attribute(f, "time"), static_cast<long>(read_attribute(f, "step")),
                   read_attribute(f, "previous_dt"), criterion);
  if (static_cast<bool>(system.contact) != f.has("contact_surface"))
    throw InputError(std::string("Restart: the scene ") +
                     (system.contact
                          ? "has a structure contact and the checkpoint '" + path + "' has none."
                          : "has no structure contact and the checkpoint '" + path + "' has one."));
  if (system.contact) {
    const Hdf5Handle g = f.open_group("contact_surface");
    ContactSurface c;
    c.dim = static_cast<int>(read_attribute(g, "dim"));
    c.closed = read_attribute(g, "closed") != 0.0;
    read_array(g, "vertices", c.vertices);
    read_array(g, "velocities", c.velocities);
    read_array(g, "normals", c.normals);
    read_array(g, "segment_boundary_id", c.segment_boundary_id);
    // absent from checkpoints written before Structure/FE/contact_velocity (the surface then
    // carried its full velocity)
    if (H5Aexists(g.id(), "hidden_speed") > 0)
      c.hidden_speed = read_attribute(g, "hidden_speed");
    system.set_structure_surface(c);
  }
  state = StateArchive();
  const Hdf5Handle g = f.open_group("state");
  const Hdf5Handle t = f.open_group("texts");
  const auto names = [](const Hdf5Handle& group) {
    std::vector<std::string> out;
    H5G_info_t info;
    H5Gget_info(group.id(), &info);
    for (hsize_t k = 0; k < info.nlinks; ++k) {
      const ssize_t len = H5Lget_name_by_idx(group.id(), ".", H5_INDEX_NAME, H5_ITER_INC, k,
                                             nullptr, 0, H5P_DEFAULT);
      std::string s(static_cast<std::size_t>(len) + 1, '\0');
      H5Lget_name_by_idx(group.id(), ".", H5_INDEX_NAME, H5_ITER_INC, k, s.data(), s.size(),
                         H5P_DEFAULT);
      s.resize(static_cast<std::size_t>(len));
      out.push_back(s);
    }
    return out;
  };
  for (const auto& name : names(g)) {
    std::vector<double> v;
    read_array(g, name, v);
    state.put(name, std::move(v));
  }
  for (const auto& name : names(t)) {
    std::vector<char> c;
    read_array(t, name, c);
    state.put_text(name, std::string(c.begin(), c.end()));
  }
}

template void write_checkpoint<2>(const std::string&, ParticleSystem<2>&, const StateArchive&,
                                  const std::string&);
template void read_checkpoint<2>(const std::string&, ParticleSystem<2>&, StateArchive&);

} // namespace caisson::sph::io
