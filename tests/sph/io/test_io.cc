// Particle output and checkpoints (sph/io): the HDF5 round trip of a phase's fields, and a
// checkpoint that restores a particle system bit-for-bit.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <type_traits>

#include "common/error.h"
#include "sph/core/lattice.h"
#include "sph/io/checkpoint.h"
#include "sph/io/hdf5_file.h"
#include "sph/io/particle_output.h"

using namespace caisson;
using namespace caisson::sph;
namespace fs = std::filesystem;

namespace {

/// An empty directory below the build tree for one test.
std::string scratch_dir(const std::string& name) {
  const fs::path dir = fs::path(CAISSON_BINARY_DIR) / "test-io" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

/// Water in a tank with walls, 0.2 x 0.1 m, dx = 0.01 m, settling under gravity from
/// jittered positions (so that every field is non-trivial).
std::unique_ptr<ParticleSystem<2>> water_tank(unsigned seed) {
  const double dx = 0.01;
  KernelParameters kp;
  TimeSteppingParameters tp;
  auto sys = std::make_unique<ParticleSystem<2>>(dx, kp, tp, Vec<2>(0, -9.81));
  WaterParameters wp;
  wp.sound_speed = 20;
  sys->water_model = std::make_unique<WaterModel<2>>(wp, sys->gravity(), 0.1);
  sys->water = std::make_unique<WaterPhase<2>>();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.1 * dx, 0.1 * dx);
  std::int64_t id = 0;
  const Vec<2> lo(0, 0), hi(0.2, 0.1);
  for (const auto& p : lattice_in_box<2>(lo, hi, dx))
    sys->water->push_back(p + Vec<2>(jitter(rng), jitter(rng)), 1000 * dx * dx, 1000, id++);
  sys->walls = std::make_unique<WallPhase<2>>();
  const auto points = tank_walls<2>(lo, Vec<2>(0.2, 0.15), dx, 3);
  const auto normals = normals_towards_box<2>(points, lo, Vec<2>(0.2, 0.15));
  for (std::size_t k = 0; k < points.size(); ++k)
    sys->walls->push_back(points[k], normals[k], dx * dx,
                          k % 2 ? WallSlip::no_slip : WallSlip::free_slip, id++);
  sys->initialise();
  return sys;
}

void step(ParticleSystem<2>& sys) {
  sys.update_neighbours();
  sys.compute_rates();
  const auto c = sys.choose_time_step();
  sys.integrate(c.dt, c.criterion);
  sys.check_state();
}

/// Every array of two phases of the same type is equal element by element.
template <class Phase>
void check_equal(Phase& a, Phase& b) {
  std::vector<std::vector<double>> flat_a, flat_b;
  std::vector<std::string> names;
  const auto flatten = [](auto& array) {
    std::vector<double> out;
    using T = typename std::remove_reference_t<decltype(array)>::value_type;
    for (const auto& e : array) {
      if constexpr (std::is_arithmetic_v<T>)
        out.push_back(static_cast<double>(e));
      else
        for (int j = 0; j < static_cast<int>(T::SizeAtCompileTime); ++j)
          out.push_back(e.data()[j]);
    }
    return out;
  };
  a.for_each_array([&](const char* name, auto& array, unsigned) {
    names.push_back(name);
    flat_a.push_back(flatten(array));
  });
  b.for_each_array([&](const char*, auto& array, unsigned) { flat_b.push_back(flatten(array)); });
  for (std::size_t k = 0; k < names.size(); ++k) {
    INFO("array " << names[k]);
    CHECK(flat_a[k] == flat_b[k]);
  }
}

} // namespace

TEST_CASE("A phase's output fields survive the HDF5 round trip exactly", "[sph][io]") {
  auto sys = water_tank(1);
  for (int k = 0; k < 3; ++k)
    step(*sys);
  sys->refresh_output_fields();
  const std::string dir = scratch_dir("output");
  io::ParticleOutput<2> out(dir);
  out.write(*sys);
  CHECK(out.size() == 1);
  char name[32];
  std::snprintf(name, sizeof(name), "step_%08ld", sys->step_count());
  const std::string h5 = dir + "/particles/" + name + ".h5";
  REQUIRE(fs::exists(h5));
  REQUIRE(fs::exists(dir + "/particles.xdmf"));

  const auto file = io::Hdf5Handle::open_file(h5);
  CHECK(io::read_attribute(file, "time") == sys->time());
  CHECK(io::read_attribute(file, "step") == static_cast<double>(sys->step_count()));
  const auto& w = *sys->water;
  const auto g = file.open_group("water");
  CHECK(io::read_attribute(g, "count") == static_cast<double>(w.size()));
  std::vector<Vec<2>> x;
  io::read_array<2>(g, "position", x);
  CHECK(x == w.x);
  std::vector<Vec<3>> v; // vectors are written with 3 components, z = 0
  io::read_array<3>(g, "velocity", v);
  REQUIRE(v.size() == w.size());
  for (std::size_t a = 0; a < w.size(); ++a) {
    CHECK(v[a][0] == w.v[a][0]);
    CHECK(v[a][1] == w.v[a][1]);
    CHECK(v[a][2] == 0.0);
  }
  std::vector<double> rho, p, m;
  io::read_array(g, "density", rho);
  io::read_array(g, "pressure", p);
  io::read_array(g, "mass", m);
  CHECK(rho == w.rho);
  CHECK(p == w.p);
  CHECK(m == w.m);
  std::vector<std::int64_t> id;
  io::read_array(g, "id", id);
  CHECK(id == w.id);
  std::vector<char> slip;
  io::read_array(file.open_group("walls"), "slip", slip);
  CHECK(slip == sys->walls->slip);
  // a scratch field is not written
  CHECK_FALSE(g.has("sound_speed"));
  // each phase's Polyvertex topology has an explicit connectivity 0..N-1
  std::vector<int> vertices;
  io::read_array(g, "connectivity", vertices);
  REQUIRE(vertices.size() == w.size());
  for (std::size_t a = 0; a < w.size(); ++a)
    CHECK(vertices[a] == static_cast<int>(a));
  {
    std::ifstream in(dir + "/particles.xdmf");
    const std::string xdmf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    CHECK(xdmf.find("<Grid Name=\"water\"") != std::string::npos);
    CHECK(xdmf.find("NodesPerElement=\"1\"><DataItem") != std::string::npos);
    CHECK(xdmf.find(":/water/connectivity</DataItem></Topology>") != std::string::npos);
  }

  // restart: outputs after the given time are dropped; a mesh goes into the same time step
  step(*sys);
  ContactSurface square;
  square.closed = false; // closed by outline_mesh()
  square.vertices = {0, 0, 1, 0, 1, 1, 0, 1};
  square.velocities = {0, -1, 0, -1, 0, -1, 0, -1};
  square.normals = {0, -1, 1, 0, 0, 1};
  square.segment_boundary_id = {0, 1, 2};
  out.write(*sys, {outline_mesh("box", square)});
  CHECK(out.size() == 2);
  {
    std::snprintf(name, sizeof(name), "step_%08ld", sys->step_count());
    const auto f2 = io::Hdf5Handle::open_file(dir + "/particles/" + name + ".h5");
    const auto box = f2.open_group("box");
    std::vector<double> normal, id;
    io::read_array(box, "boundary_id", id);
    CHECK(id == std::vector<double>{0, 1, 2, -1});
    std::ifstream in(dir + "/particles.xdmf");
    const std::string xdmf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    CHECK(xdmf.find("<Grid Name=\"box\"") != std::string::npos);
    CHECK(xdmf.find("TopologyType=\"Polyline\" NumberOfElements=\"4\" NodesPerElement=\"2\"") !=
          std::string::npos);
  }
  CHECK_THROWS_AS(out.write(*sys, {outline_mesh("water", square)}), std::invalid_argument);
  // a restart at the last output rebuilds the same index from the fragments
  const auto read_index = [&]() {
    std::ifstream in(dir + "/particles.xdmf");
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  const std::string index = read_index();
  {
    io::ParticleOutput<2> same(dir);
    same.truncate_after(sys->time());
    CHECK(same.size() == 2);
    CHECK(read_index() == index);
  }
  io::ParticleOutput<2> again(dir);
  again.truncate_after(io::read_attribute(file, "time"));
  CHECK(again.size() == 1);
  CHECK(read_index().find("<Grid Name=\"box\"") == std::string::npos);
}

TEST_CASE("A checkpoint restores the particles, the clock and the state bit-for-bit",
          "[sph][io][restart]") {
  auto run = water_tank(2);
  for (int k = 0; k < 25; ++k) // past a reorder (every 20 steps)
    step(*run);
  StateArchive state;
  state.put("scene.value", 0.1 + 0.2);
  state.put("scene.array", std::vector<double>{1.0 / 3.0, -0.0, 1e-300});
  state.put_count("scene.count", 123456789);
  state.put_text("run.parameters", "subsection A\n  set b = c\nend\n");
  state.put_named("scene.figures", {{"first", 1.5}, {"second", -2.25}});
  const std::string dir = scratch_dir("checkpoint");
  const std::string path = dir + "/step.h5";
  io::write_checkpoint(path, *run, state, "tank");
  CHECK_FALSE(fs::exists(path + ".tmp"));

  const auto header = io::read_checkpoint_header(path);
  CHECK(header.time == run->time());
  CHECK(header.step == run->step_count());
  CHECK(header.scene_type == "tank");

  auto restored = water_tank(3); // other jitter: everything must come from the file
  StateArchive read;
  io::read_checkpoint(path, *restored, read);
  CHECK(restored->time() == run->time());
  CHECK(restored->step_count() == run->step_count());
  CHECK(restored->previous_dt() == run->previous_dt());
  CHECK(restored->dt_criterion() == run->dt_criterion());
  check_equal(*run->water, *restored->water);
  check_equal(*run->walls, *restored->walls);
  CHECK(read.reals() == state.reals());
  CHECK(read.texts() == state.texts());
  CHECK(read.count("scene.count") == 123456789);
  CHECK(read.named("scene.figures") == state.named("scene.figures"));

  // the continuation is the uninterrupted run
  for (int k = 0; k < 5; ++k) {
    step(*run);
    step(*restored);
  }
  check_equal(*run->water, *restored->water);
  CHECK(restored->time() == run->time());
}

TEST_CASE("A file that is not a checkpoint is refused by name", "[sph][io][restart]") {
  const std::string dir = scratch_dir("bad_checkpoint");
  CHECK_THROWS_WITH(io::read_checkpoint_header(dir + "/none.h5"),
                    "Restart: checkpoint '" + dir + "/none.h5' not found.");
  std::ofstream(dir + "/text.h5") << "not hdf5\n";
  CHECK_THROWS_AS(io::read_checkpoint_header(dir + "/text.h5"), InputError);
  CHECK_THROWS_WITH(io::read_checkpoint_header(dir + "/text.h5"),
                    "Restart: '" + dir +
                        "/text.h5' is not an HDF5 file, so not a checkpoint of "
                        "this program.");
  // a checkpoint of a system without walls does not fit one with walls
  auto sys = water_tank(4);
  auto bare = water_tank(4);
  bare->walls.reset();
  io::write_checkpoint(dir + "/bare.h5", *bare, StateArchive(), "tank");
  StateArchive state;
  CHECK_THROWS_WITH(io::read_checkpoint(dir + "/bare.h5", *sys, state),
                    Catch::Contains("the scene has phase 'walls' and the checkpoint"));
}

TEST_CASE("A damaged or truncated checkpoint is refused by name in one line",
          "[sph][io][restart]") {
  auto run = water_tank(5);
  step(*run);
  StateArchive state;
  state.put_text("run.parameters", "subsection A\n  set b = c\nend\n");
  const std::string dir = scratch_dir("damaged_checkpoint");
  const std::string path = dir + "/step.h5";
  io::write_checkpoint(path, *run, state, "tank");
  CHECK(io::read_checkpoint_text(path, "run.parameters") == state.text("run.parameters"));
  CHECK(io::read_checkpoint_text(path, "no.such.text").empty());

  // where the values of water/pressure lie in the file (a contiguous dataset)
  haddr_t offset = HADDR_UNDEF;
  {
    const auto f = io::Hdf5Handle::open_file(path);
    const hid_t ds = H5Dopen2(f.id(), "water/pressure", H5P_DEFAULT);
    offset = H5Dget_offset(ds);
    H5Dclose(ds);
  }
  REQUIRE(offset != HADDR_UNDEF);
  const auto damage = [&](const std::string& target, std::streamoff at) {
    fs::copy_file(path, target, fs::copy_options::overwrite_existing);
    std::fstream file(target, std::ios::in | std::ios::out | std::ios::binary);
    file.seekp(at);
    const char byte = 0x5a;
    file.write(&byte, 1);
  };
  const std::string flipped = dir + "/flipped.h5";
  damage(flipped, static_cast<std::streamoff>(offset) + 3);
  CHECK_THROWS_AS(io::read_checkpoint_header(flipped), InputError);
  CHECK_THROWS_WITH(io::read_checkpoint_header(flipped),
                    "Restart: checkpoint '" + flipped +
                        "' is damaged: dataset 'water/pressure' does not match its checksum (the "
                        "file was changed after it was written); use another checkpoint.");
  StateArchive read;
  auto other = water_tank(5);
  CHECK_THROWS_AS(io::read_checkpoint(flipped, *other, read), InputError);

  // truncated: one line naming the file (HDF5's own trace is off)
  const std::string truncated = dir + "/truncated.h5";
  fs::copy_file(path, truncated, fs::copy_options::overwrite_existing);
  fs::resize_file(truncated, fs::file_size(path) / 2);
  CHECK_THROWS_WITH(io::read_checkpoint_header(truncated),
                    Catch::StartsWith("Restart: '" + truncated +
                                      "' cannot be read as a checkpoint: it is truncated or "
                                      "damaged"));
  // the intact file still reads
  CHECK(io::read_checkpoint_header(path).scene_type == "tank");
}
