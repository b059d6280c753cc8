// The output-mesh contract (common/output_mesh.h): a contact surface's outline and the checks.
#include <catch2/catch.hpp>

#include <stdexcept>

#include "common/output_mesh.h"

using namespace caisson;

TEST_CASE("outline_mesh closes an open surface across its ends", "[common][output]") {
  ContactSurface s;
  s.closed = false;
  s.vertices = {0, 2, 0, 0, 1, 0, 1, 2}; // down, across, up: the structure on the left
  s.velocities = {0, -1, 0, -1, 0, -1, 0, -1};
  s.normals = {-1, 0, 0, -1, 1, 0};
  s.segment_boundary_id = {1, 3, 0};
  const OutputMesh m = outline_mesh("caisson", s);
  CHECK(m.n_points() == 4);
  REQUIRE(m.n_cells() == 4);
  CHECK(m.connectivity == std::vector<int>{0, 1, 1, 2, 2, 3, 3, 0});
  REQUIRE(m.fields.size() == 3);
  CHECK(m.fields[0].name == "velocity");
  CHECK(m.fields[0].values == std::vector<double>{0, -1, 0, 0, -1, 0, 0, -1, 0, 0, -1, 0});
  CHECK(m.fields[1].name == "normal");
  CHECK(m.fields[1].cell);
  // the closing segment from (1, 2) to (0, 2): its right-hand normal points up, outward
  CHECK(m.fields[1].values == std::vector<double>{-1, 0, 0, 0, -1, 0, 1, 0, 0, 0, 1, 0});
  CHECK(m.fields[2].values == std::vector<double>{1, 3, 0, -1});

  s.closed = true;
  s.normals.insert(s.normals.end(), {0, 1});
  s.segment_boundary_id.push_back(4);
  CHECK(outline_mesh("caisson", s).n_cells() == 4); // already closed: no extra segment
}

TEST_CASE("OutputMesh::check names what does not fit", "[common][output]") {
  OutputMesh m;
  m.name = "wall";
  m.cell_type = OutputMesh::CellType::quadrilateral;
  m.points = {0, 0, 1, 0, 1, 1, 0, 1};
  m.connectivity = {0, 1, 2, 3};
  m.fields = {{"von_mises", 1, false, {1, 2, 3, 4}}, {"id", 1, true, {7}}};
  CHECK_NOTHROW(m.check());
  OutputMesh bad = m;
  bad.connectivity[2] = 4;
  CHECK_THROWS_WITH(bad.check(), Catch::Contains("point index 4 out of range"));
  bad = m;
  bad.fields[0].values.pop_back();
  CHECK_THROWS_WITH(bad.check(), Catch::Contains("field 'von_mises' has 3 values, not 4"));
  bad = m;
  bad.fields[1].components = 2;
  CHECK_THROWS_AS(bad.check(), std::invalid_argument);
  bad = m;
  bad.name = "a/b";
  CHECK_THROWS_AS(bad.check(), std::invalid_argument);
  bad = m;
  bad.fields[1].name = "von_mises";
  CHECK_THROWS_WITH(bad.check(), Catch::Contains("unique"));
}
