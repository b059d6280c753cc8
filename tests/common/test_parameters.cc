// Tests of the parameter contract: parsing, range checks and the exact messages users see.
#include <catch2/catch.hpp>

#include "common/json.h"
#include "common/parameters.h"

using namespace caisson;

namespace {
struct Example {
  double density = 1000;
  double porosity = 0.4;
  int steps = 10;
  bool flag = false;
  std::string mode = "a";
  std::vector<double> g = {0, -9.81};
  void declare(ParameterVisitor& v) {
    Section s(v, "Water");
    v.real("density", density, "kg/m^3", Range::positive(), "density");
    v.real("porosity", porosity, "-", Range::open(0, 1), "porosity");
    v.integer("steps", steps, Range::closed(1, 100), "steps");
    v.flag("flag", flag, "flag");
    v.choice("mode", mode, {"a", "b"}, "mode");
    v.reals("gravity", g, "m/s^2", Range::any(), "gravity", 2);
  }
};
Example read(std::map<std::string, std::string> m) {
  Example e;
  MapParameterReader r(std::move(m));
  e.declare(r);
  return e;
}
} // namespace

TEST_CASE("Range prints its interval and tests membership", "[common][parameters]") {
  CHECK(Range::open(0, 1).to_string() == "(0, 1)");
  CHECK(Range::positive().to_string() == "(0, inf)");
  CHECK(Range::closed_open(0, 90).to_string() == "[0, 90)");
  CHECK(Range::open(0, 1).contains(0.5));
  CHECK_FALSE(Range::open(0, 1).contains(0.0));
  CHECK_FALSE(Range::open(0, 1).contains(1.0));
  CHECK(Range::closed(0, 1).contains(1.0));
  CHECK_FALSE(Range::any().contains(std::nan("")));
}

TEST_CASE("Values are parsed and checked with messages naming key and range",
          "[common][parameters]") {
  const Example e = read({{"Water/density", "998.2"},
                          {"Water/steps", "7"},
                          {"Water/flag", "yes"},
                          {"Water/mode", "b"},
                          {"Water/gravity", "0, -10"}});
  CHECK(e.density == 998.2);
  CHECK(e.steps == 7);
  CHECK(e.flag);
  CHECK(e.mode == "b");
  CHECK(e.g == std::vector<double>{0, -10});
  CHECK(e.porosity == 0.4); // untouched default

  CHECK_THROWS_WITH(read({{"Water/density", "-1000"}}),
                    "Parameter 'Water/density' = -1000 is out of the allowed range (0, inf) "
                    "[kg/m^3].");
  CHECK_THROWS_WITH(read({{"Water/porosity", "1"}}),
                    "Parameter 'Water/porosity' = 1 is out of the allowed range (0, 1).");
  CHECK_THROWS_WITH(read({{"Water/density", "abc"}}),
                    "Parameter 'Water/density' = 'abc' is not a real number; allowed range "
                    "(0, inf) [kg/m^3].");
  CHECK_THROWS_WITH(read({{"Water/steps", "2.5"}}),
                    "Parameter 'Water/steps' = '2.5' is not an integer; allowed range [1, 100].");
  CHECK_THROWS_WITH(read({{"Water/mode", "c"}}),
                    "Parameter 'Water/mode' = 'c' is not one of: a, b.");
  CHECK_THROWS_WITH(read({{"Water/flag", "maybe"}}),
                    "Parameter 'Water/flag' = 'maybe' is not one of: true, false.");
  CHECK_THROWS_WITH(read({{"Water/gravity", "1"}}),
                    "Parameter 'Water/gravity' = '1' must be a list of 2 comma-separated values "
                    "[m/s^2].");
}

TEST_CASE("Unused map entries are reported", "[common][parameters]") {
  Example e;
  MapParameterReader r(
      std::map<std::string, std::string>{{"Water/densty", "1"}, {"Water/density", "2"}});
  e.declare(r);
  REQUIRE(r.unused() == std::vector<std::string>{"Water/densty"});
}

TEST_CASE("format_real round-trips", "[common][parameters]") {
  for (double v : {0.1, 1.0 / 3.0, 1e-300, 123456789.123, -2.5e-7})
    CHECK(std::strtod(format_real(v).c_str(), nullptr) == v);
  CHECK(format_real(0.1) == "0.1");
}

TEST_CASE("Json writes ordered objects, escapes strings and maps non-finite to null",
          "[common][json]") {
  Json j = Json::object();
  j["b"] = 1;
  j["a"] = "x\"y";
  j["c"]["d"] = std::nan("");
  j["e"] = Json(std::vector<double>{1.5, 2});
  CHECK(j.dump(-1) == "{\"b\": 1,\"a\": \"x\\\"y\",\"c\": {\"d\": null},\"e\": [1.5, 2]}");
}

TEST_CASE("The range checker re-checks a struct filled in code with the readers' messages",
          "[common][parameters]") {
  Example e;
  CHECK_NOTHROW(check_ranges(e, ""));
  e.porosity = 1.5;
  CHECK_THROWS_WITH(check_ranges(e, ""),
                    "Parameter 'Water/porosity' = 1.5 is out of the allowed range (0, 1).");
  e = Example();
  e.steps = 0;
  CHECK_THROWS_WITH(check_ranges(e, "Scene"),
                    "Parameter 'Scene/Water/steps' = 0 is out of the allowed range [1, 100].");
  e = Example();
  e.mode = "z";
  CHECK_THROWS_WITH(check_ranges(e, ""), "Parameter 'Water/mode' = 'z' is not one of: a, b.");
  e = Example();
  e.g = {1, 2, 3};
  CHECK_THROWS_WITH(check_ranges(e, ""), Catch::Contains("must be a list of 2"));
  e = Example();
  e.density = std::nan("");
  CHECK_THROWS_AS(check_ranges(e, ""), InputError);
}

TEST_CASE("trim, with_section and the reader's texts", "[common][parameters]") {
  CHECK(trim("  a b \t\r\n") == "a b");
  CHECK(trim(" \t ").empty());
  CHECK(trim("x") == "x");
  CHECK(with_section("Structure/Motion", "mode") == "Structure/Motion/mode");
  CHECK(with_section("", "mode") == "mode");
  struct Named {
    std::string label = "x";
    void declare(ParameterVisitor& v) { v.text("label", label, "a label"); }
  } n;
  MapParameterReader r(std::map<std::string, std::string>{{"label", "  caisson run \t"}});
  n.declare(r);
  CHECK(n.label == "caisson run");
}

TEST_CASE("A list with an empty entry is refused by its position", "[common][parameters]") {
  const Range positive = Range::positive();
  CHECK(parse_reals("A/list", "7, 27", "m", positive, 0) == std::vector<double>{7, 27});
  CHECK(parse_reals("A/list", "  ", "m", positive, 0).empty()); // the empty list
  CHECK_THROWS_WITH(parse_reals("A/list", "7,,27", "m", positive, 0),
                    "Parameter 'A/list' = '7,,27': entry 2 is empty; expected comma-separated "
                    "values [m] in (0, inf).");
  CHECK_THROWS_WITH(parse_reals("A/list", "7,27,", "m", positive, 0),
                    Catch::Contains("entry 3 is empty"));
  CHECK_THROWS_WITH(parse_reals("A/list", ",7", "m", positive, 0),
                    Catch::Contains("entry 1 is empty"));
  CHECK_THROWS_AS(parse_reals("A/list", "7, ,27", "m", positive, 0), InputError);
}

TEST_CASE("A choice read as an enum, and the name of an enum value", "[common][parameters]") {
  enum class Colour { red, green, blue };
  const std::vector<std::pair<std::string, Colour>> options{
      {"red", Colour::red}, {"green", Colour::green}, {"blue", Colour::blue}};
  CHECK(choice_name(options, Colour::green) == "green");
  CHECK(choice_name({{"red", Colour::red}}, Colour::blue).empty());
  struct Chosen {
    Colour colour = Colour::red;
    std::vector<std::pair<std::string, Colour>> options;
    void declare(ParameterVisitor& v) { v.choice("colour", colour, options, "a colour"); }
  } c{Colour::red, options};
  MapParameterReader r(std::map<std::string, std::string>{{"colour", " blue "}});
  c.declare(r);
  CHECK(c.colour == Colour::blue);
  CHECK(choice_name(options, c.colour) == "blue");
  CHECK_NOTHROW(check_ranges(c, "Scene"));
}
