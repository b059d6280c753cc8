// Caisson wall section: the half model's wall in plane strain, in the structure's own frame.
//
// The documented alternative to caisson::fem::make_caisson_wall() (fem/geometry.h): the same
// geometry, the same block structure and, with the same parameters, the same quadrilateral mesh
// (structured transfinite blocks).  Generate a mesh that deal.II's GridIn reads with
//
//   gmsh -2 -format msh22 meshes/caisson_wall.geo -o meshes/caisson_wall.msh
//   gmsh -2 -format msh22 -setnumber cell_size 0.3 meshes/caisson_wall.geo -o fine.msh
//
// and read it with caisson::fem::read_gmsh().  Physical curve tags are the boundary ids of
// make_caisson_wall(); the outer face (id 0) carries no tag, and GridIn gives untagged boundary
// faces the id 0.  The physical surface (tag 1) becomes material id 1.
//
//   y = height  +--------+
//               |        |            boundary ids:
//     inner (1) |        | outer (0)    0  outer face   x = x_outer
//               |        |              1  inner face   x = x_outer - thickness
//  bevel_height +        |              2  blade bevel  (45 deg in the seed paper)
//                 \      |              3  tip flat     y = 0 (only if tip_width > 0)
//          bevel (2)\    |              4  top          y = height
//   y = 0             \__+  tip (3)
//
// Seed paper, Table 1: thickness D = 3.6 m, blade angle 45 deg, full width L = 86.4 m (the
// outer face of the half model at x = 43.2 m).  The paper does not give the wall height.

DefineConstant[
  thickness = {3.6, Name "Caisson/thickness [m]"},
  height = {40.0, Name "Caisson/height [m] (not given by the seed paper)"},
  blade_angle = {45.0, Name "Caisson/blade angle to the horizontal [deg]"},
  tip_width = {0.0, Name "Caisson/tip width [m] (0: sharp edge)"},
  x_outer = {43.2, Name "Caisson/x of the outer face [m]"},
  cell_size = {0.6, Name "Caisson/target cell size [m]"}
];

x_o = x_outer;
x_i = x_outer - thickness;
has_bevel = (tip_width < thickness);
h_b = 0;
If (has_bevel)
  h_b = (thickness - tip_width) * Tan(blade_angle * Pi / 180);
EndIf
k = Ceil(thickness / (2 * cell_size) - 1e-9);   // cells across half the thickness
If (k < 1)
  k = 1;
EndIf
n_shaft = Ceil((height - h_b) / cell_size - 1e-9);
If (n_shaft < 1)
  n_shaft = 1;
EndIf

// ---- The shaft above the bevel: 2k cells across (its bottom split at the middle).
Point(1) = {x_i, h_b, 0};               // inner corner C
Point(2) = {x_o, h_b, 0};               // outer corner B
Point(3) = {x_o, height, 0};
Point(4) = {x_i, height, 0};
Point(5) = {0.5 * (x_i + x_o), h_b, 0}; // midpoint of B-C
Line(1) = {1, 5};
Line(2) = {5, 2};
Line(3) = {2, 3};   // outer face (upper part)
Line(4) = {3, 4};   // top
Line(5) = {4, 1};   // inner face
Curve Loop(1) = {1, 2, 3, 4, 5};
Plane Surface(1) = {1};
Transfinite Curve{1, 2} = k + 1;
Transfinite Curve{4} = 2 * k + 1;
Transfinite Curve{3, 5} = n_shaft + 1;
Transfinite Surface{1} = {1, 2, 3, 4};
Recombine Surface{1};

surfaces[] = {1};
outer[] = {3};
bevel[] = {};
tip[] = {};

If (has_bevel && tip_width == 0)
  // ---- Sharp tip: the triangle A (tip), B, C in three quadrilaterals through the centroid G
  // and the side midpoints, k x k cells each.
  Point(6) = {x_o, 0, 0};                                  // A
  Point(7) = {x_o, 0.5 * h_b, 0};                          // midpoint of A-B
  Point(8) = {0.5 * (x_i + x_o), 0.5 * h_b, 0};            // midpoint of C-A
  Point(9) = {(2 * x_o + x_i) / 3, 2 * h_b / 3, 0};       // centroid G
  Line(6) = {6, 7};   // outer face (blade)
  Line(7) = {7, 2};   // outer face (blade)
  Line(8) = {1, 8};   // bevel
  Line(9) = {8, 6};   // bevel
  Line(10) = {7, 9};
  Line(11) = {5, 9};
  Line(12) = {8, 9};
  Curve Loop(2) = {6, 10, -12, 9};     // A, m_AB, G, m_CA
  Plane Surface(2) = {2};
  Curve Loop(3) = {-7, 10, -11, 2};    // B, m_AB, G, m_BC
  Plane Surface(3) = {3};
  Curve Loop(4) = {8, 12, -11, -1};    // C, m_CA, G, m_BC
  Plane Surface(4) = {4};
  Transfinite Curve{6, 7, 8, 9, 10, 11, 12} = k + 1;
  Transfinite Surface{2, 3, 4};
  Recombine Surface{2, 3, 4};
  surfaces[] += {2, 3, 4};
  outer[] += {6, 7};
  bevel[] = {8, 9};
EndIf
If (has_bevel && tip_width > 0)
  // ---- Flat tip: the trapezoid under the shaft as one block.
  Point(6) = {x_o - tip_width, 0, 0};
  Point(7) = {x_o, 0, 0};
  Line(6) = {6, 7};   // tip flat
  Line(7) = {7, 2};   // outer face (blade)
  Line(8) = {1, 6};   // bevel
  Curve Loop(2) = {6, 7, -2, -1, 8};
  Plane Surface(2) = {2};
  Transfinite Curve{6} = 2 * k + 1;
  Transfinite Curve{7, 8} = Ceil(h_b / cell_size - 1e-9) + 1;
  Transfinite Surface{2} = {6, 7, 2, 1};
  Recombine Surface{2};
  surfaces[] += {2};
  outer[] += {7};
  bevel[] = {8};
  tip[] = {6};
EndIf
If (!has_bevel)
  tip[] = {1, 2};   // the shaft's bottom is the tip
EndIf

Physical Curve(1) = {5};        // inner face
If (#bevel[] > 0)
  Physical Curve(2) = {bevel[]};
EndIf
If (#tip[] > 0)
  Physical Curve(3) = {tip[]};
EndIf
Physical Curve(4) = {4};        // top
// The outer face (id 0) stays untagged: deal.II gives untagged boundary faces the id 0.
Physical Surface(1) = {surfaces[]};
