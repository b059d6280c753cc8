// A tiny program against the installed caisson-sim: the parameter contract and the version
// (common), a lattice, the kernel and a particle system (sph).
#include <cmath>
#include <iostream>
#include <map>
#include <string>

#include "common/parameters.h"
#include "common/version.h"
#include "sph/core/kernel.h"
#include "sph/core/lattice.h"
#include "sph/solver/system.h"

int main() {
  using namespace caisson;
  sph::KernelParameters kernel;
  MapParameterReader reader(std::map<std::string, std::string>{{"smoothing_ratio", "1.5"}});
  kernel.declare(reader);
  const double dx = 0.1;
  const sph::WendlandC2<2> w(kernel.smoothing_ratio * dx);
  const auto points = sph::lattice_in_box<2>(sph::Vec<2>(0, 0), sph::Vec<2>(1, 1), dx);
  double sum = 0; // the lattice sum of W dx^2 at the box centre: 1 to within a few per cent
  for (const auto& p : points)
    sum += w.w((p - sph::Vec<2>(0.5, 0.5)).norm()) * dx * dx;
  // a particle system checks its parameters with the library's messages
  sph::TimeSteppingParameters time;
  time.min_dt = 2 * time.max_dt;
  std::string refused;
  try {
    sph::ParticleSystem<2> system(dx, kernel, time, sph::Vec<2>(0, -9.81), "Box/dx");
  } catch (const InputError& e) {
    refused = e.what();
  }
  std::cout << version_line() << "\n";
  std::cout << "points " << points.size() << ", kernel sum " << sum << "\n";
  std::cout << "refused: " << refused << "\n";
  return std::abs(sum - 1.0) < 0.05 && points.size() == 100 &&
                 refused.find("Time/min_dt") != std::string::npos
             ? 0
             : 1;
}
