// The cell-linked list finds exactly the brute-force neighbour set, also for particles on cell
// borders and outside the grid's interior.
#include <catch2/catch.hpp>

#include <algorithm>
#include <random>
#include <set>

#include "sph/core/neighbour_search.h"

using namespace caisson::sph;

namespace {
template <int dim>
void compare_with_brute_force(const std::vector<Vec<dim>>& x, const std::vector<Vec<dim>>& y,
                              double radius) {
  BoundingBox<dim> box = bounding_box(x);
  box.extend(bounding_box(y));
  CellGrid<dim> grid;
  grid.setup(box, radius);
  CellList<dim> list;
  list.build(grid, y);
  for (std::size_t i = 0; i < x.size(); ++i) {
    std::set<int> found, expected;
    for_each_neighbour(grid, list, x[i], radius * radius, [&](int j, const Vec<dim>& d, double r2) {
      found.insert(j);
      REQUIRE((x[i] - y[static_cast<std::size_t>(j)] - d).norm() == Approx(0).margin(1e-14));
      REQUIRE(r2 == Approx(d.squaredNorm()));
    });
    for (std::size_t j = 0; j < y.size(); ++j)
      if ((x[i] - y[j]).squaredNorm() < radius * radius)
        expected.insert(static_cast<int>(j));
    REQUIRE(found == expected);
  }
}
} // namespace

TEST_CASE("Neighbour search equals brute force on random particles", "[sph][neighbours]") {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 2.0);
  std::vector<Vec<2>> a(600), b(500);
  for (auto& p : a)
    p = Vec<2>(u(rng), 0.3 * u(rng));
  for (auto& p : b)
    p = Vec<2>(u(rng), 0.3 * u(rng));
  compare_with_brute_force<2>(a, a, 0.13);
  compare_with_brute_force<2>(a, b, 0.13); // a query phase against another phase

  std::vector<Vec<3>> c(800);
  for (auto& p : c)
    p = Vec<3>(u(rng), u(rng), 0.5 * u(rng));
  compare_with_brute_force<3>(c, c, 0.31);
}

TEST_CASE("Neighbour search is exact on cell borders", "[sph][neighbours]") {
  // Particles exactly on multiples of the cell size, and pairs exactly one radius apart (which
  // are not neighbours: the test is r < radius).
  std::vector<Vec<2>> p;
  const double r = 0.25;
  for (int i = -4; i <= 4; ++i)
    for (int j = -4; j <= 4; ++j)
      p.emplace_back(i * r, j * r * 0.5);
  compare_with_brute_force<2>(p, p, r);
  compare_with_brute_force<2>(p, p, r * 1.0000001);
}

TEST_CASE("Cell list sorts indices by cell and keeps packed positions", "[sph][neighbours]") {
  std::vector<Vec<2>> p = {{0.9, 0.1}, {0.1, 0.1}, {0.5, 0.9}, {0.1, 0.15}};
  BoundingBox<2> box = bounding_box(p);
  CellGrid<2> grid;
  grid.setup(box, 0.3);
  CellList<2> list;
  list.build(grid, p);
  for (std::size_t k = 0; k + 1 < list.size(); ++k)
    CHECK(grid.index(p[static_cast<std::size_t>(list.index()[k])]) <=
          grid.index(p[static_cast<std::size_t>(list.index()[k + 1])]));
  for (std::size_t k = 0; k < list.size(); ++k)
    CHECK(list.packed_x()[k] == p[static_cast<std::size_t>(list.index()[k])]);
  // stable: particles 1 and 3 share a cell and keep their order
  const auto& idx = list.index();
  CHECK(std::find(idx.begin(), idx.end(), 1) < std::find(idx.begin(), idx.end(), 3));
}

TEST_CASE("A grid over escaped particles is refused", "[sph][neighbours]") {
  BoundingBox<2> box;
  box.extend(Vec<2>(0, 0));
  box.extend(Vec<2>(1e12, 0));
  CellGrid<2> grid;
  CHECK_THROWS_WITH(grid.setup(box, 0.01), Catch::Contains("a particle has left the domain"));
}
