// Fluid domain around the paper's profiled rod (truncated cone, x from the small end
// x = 0 to the large end x = L), half domain y >= 0, for Gmsh >= 4.6 (built-in kernel).
// A block-structured hexahedral O-grid, the same topology as aerorod's built-in mesher:
// in every cross-section a core quad Q around the axis, a ring of three blocks between
// Q and the rod circle, and a ring of three blocks between the rod circle and the far
// field. Along the rod (0 < x < L) only the outer ring exists, its inner face being the
// cone; up- and downstream of the rod all three are meshed, ending on the rod's end faces.
// Physical groups: surfaces "rod" (cone + both end faces), "farfield" (outer cylinder +
// caps), "symmetry" (y = 0); volume "fluid". Regenerate the .msh with scripts/mesh.sh.
//
//   gmsh -3 -bin -setnumber nc 8 meshes/rod_fluid.geo -o meshes/rod_fluid.msh
//
// (A tetrahedral mesh of the same domain converges only to a residual drop of about
// 1e-2 at second order, the windward stagnation region oscillating: see docs/meshes.md.)

DefineConstant[
  L   = {0.098, Name "Rod/Length (m)"},
  D0  = {0.003, Name "Rod/Small-end diameter (m)"},
  D1  = {0.005, Name "Rod/Large-end diameter (m)"},
  Rff = {12,    Name "Domain/Far-field radius (mean diameters)"},
  Ext = {5,     Name "Domain/Axial extent beyond each end (mean diameters)"},
  nc  = {8,     Name "Mesh/Cells per 45 degrees of circumference"},
  nr  = {20,    Name "Mesh/Cells from the rod to the far field"},
  nq  = {3,     Name "Mesh/Cells from the core to the rod circle (end regions)"},
  nx  = {20,    Name "Mesh/Cells along the rod"},
  ne  = {8,     Name "Mesh/Cells from each rod end to the far-field cap"},
  h1  = {1e-4,  Name "Mesh/First cell height at the rod (m)"}
];

Dm = 0.5 * (D0 + D1);
R  = Rff * Dm;
xs[] = {-Ext * Dm, 0, L, L + Ext * Dm};
rs[] = {0.5 * D0, 0.5 * D0, 0.5 * D1, 0.5 * D1};
th[] = {0, Pi / 4, 3 * Pi / 4, Pi};   // angle from +z towards +y

// Geometric growth q of the radial spacing from h1 over (R - r): h1 (q^nr - 1)/(q - 1).
q = 1.2;
For it In {1:60}
  q = (1 + (R - 0.5 * Dm) * (q - 1) / h1)^(1 / nr);
EndFor

// Points of station k: 100(k+1) + 0 axis, 1..4 rod circle, 5..8 far field, 9..12 core.
For k In {0:3}
  b = 100 * (k + 1); x = xs[k]; r = rs[k];
  Point(b) = {x, 0, 0};
  For j In {0:3}
    Point(b + 1 + j) = {x, r * Sin(th[j]), r * Cos(th[j])};
    Point(b + 5 + j) = {x, R * Sin(th[j]), R * Cos(th[j])};
  EndFor
  Point(b + 9)  = {x, 0, 0.55 * r};
  Point(b + 10) = {x, 0.4 * r, 0.4 * r};
  Point(b + 11) = {x, 0.4 * r, -0.4 * r};
  Point(b + 12) = {x, 0, -0.55 * r};
EndFor

// Curves of station k, 1000(k+1) + : 1..3 rod arcs, 4..6 far-field arcs, 7..10 radial
// lines rod -> far field, 11..13 core edges, 14 core edge on y = 0, 15..18 core -> rod.
// Arcs and core edges run with the angle, radial lines outwards.
For k In {0:3}
  b = 100 * (k + 1); c = 1000 * (k + 1);
  For j In {0:2}
    Circle(c + 1 + j) = {b + 1 + j, b, b + 2 + j};
    Circle(c + 4 + j) = {b + 5 + j, b, b + 6 + j};
    Line(c + 11 + j) = {b + 9 + j, b + 10 + j};
    n = (j == 1) ? 2 * nc + 1 : nc + 1;
    Transfinite Curve{c + 1 + j, c + 4 + j, c + 11 + j} = n;
  EndFor
  Line(c + 14) = {b + 12, b + 9};
  Transfinite Curve{c + 14} = 2 * nc + 1;
  For j In {0:3}
    Line(c + 7 + j) = {b + 1 + j, b + 5 + j};
    Transfinite Curve{c + 7 + j} = nr + 1 Using Progression q;
    Line(c + 15 + j) = {b + 9 + j, b + 1 + j};
    Transfinite Curve{c + 15 + j} = nq + 1;
  EndFor
EndFor

// Axial curves of segment k (station k -> k+1), 10000(k+1) + : 1..4 rod circle,
// 5..8 far field, 9..12 core (not along the rod). End segments grade towards the rod.
For k In {0:2}
  b = 100 * (k + 1); a = 10000 * (k + 1);
  g = (k == 0) ? 1 / 1.15 : 1.15;
  If (k == 1)
    g = 1;
  EndIf
  n = (k == 1) ? nx + 1 : ne + 1;
  For j In {1:8}
    Line(a + j) = {b + j, b + 100 + j};
    Transfinite Curve{a + j} = n Using Progression g;
  EndFor
  If (k != 1)
    For j In {9:12}
      Line(a + j) = {b + j, b + 100 + j};
      Transfinite Curve{a + j} = n Using Progression g;
    EndFor
  EndIf
EndFor

// Cross-section faces of station k, 100000(k+1) + : 1..3 outer ring, 4..6 inner ring, 7 core.
For k In {0:3}
  c = 1000 * (k + 1); s = 100000 * (k + 1);
  For j In {0:2}
    Curve Loop(s + 1 + j) = {c + 1 + j, c + 8 + j, -(c + 4 + j), -(c + 7 + j)};
    Plane Surface(s + 1 + j) = {s + 1 + j};
    Curve Loop(s + 4 + j) = {c + 11 + j, c + 16 + j, -(c + 1 + j), -(c + 15 + j)};
    Plane Surface(s + 4 + j) = {s + 4 + j};
  EndFor
  Curve Loop(s + 7) = {c + 11, c + 12, c + 13, c + 14};
  Plane Surface(s + 7) = {s + 7};
EndFor

// Lateral faces of segment k, 500000 + 100 k + : 1..3 rod circle, 4..6 far field,
// 7..10 radial planes; end segments also 11..13 core edges, 14..17 core -> rod planes,
// 18 core edge on y = 0.
For k In {0:2}
  c = 1000 * (k + 1); d = c + 1000; a = 10000 * (k + 1); s = 500000 + 100 * k;
  For j In {0:2}
    Curve Loop(s + 1 + j) = {c + 1 + j, a + 2 + j, -(d + 1 + j), -(a + 1 + j)};
    Surface(s + 1 + j) = {s + 1 + j};
    Curve Loop(s + 4 + j) = {c + 4 + j, a + 6 + j, -(d + 4 + j), -(a + 5 + j)};
    Surface(s + 4 + j) = {s + 4 + j};
  EndFor
  For j In {0:3}
    Curve Loop(s + 7 + j) = {c + 7 + j, a + 5 + j, -(d + 7 + j), -(a + 1 + j)};
    Surface(s + 7 + j) = {s + 7 + j};
  EndFor
  If (k != 1)
    For j In {0:2}
      Curve Loop(s + 11 + j) = {c + 11 + j, a + 10 + j, -(d + 11 + j), -(a + 9 + j)};
      Surface(s + 11 + j) = {s + 11 + j};
    EndFor
    For j In {0:3}
      Curve Loop(s + 14 + j) = {c + 15 + j, a + 1 + j, -(d + 15 + j), -(a + 9 + j)};
      Surface(s + 14 + j) = {s + 14 + j};
    EndFor
    Curve Loop(s + 18) = {c + 14, a + 9, -(d + 14), -(a + 12)};
    Surface(s + 18) = {s + 18};
  EndIf
EndFor

// Volumes of segment k, 10(k+1) + : 1..3 outer ring, 4..6 inner ring, 7 core.
fluid[] = {};
For k In {0:2}
  s0 = 100000 * (k + 1); s1 = s0 + 100000; l = 500000 + 100 * k; v = 10 * (k + 1);
  For j In {0:2}
    Surface Loop(v + 1 + j) = {s0 + 1 + j, s1 + 1 + j, l + 1 + j, l + 4 + j, l + 7 + j, l + 8 + j};
    Volume(v + 1 + j) = {v + 1 + j};
    fluid[] += {v + 1 + j};
  EndFor
  If (k != 1)
    For j In {0:2}
      Surface Loop(v + 4 + j) = {s0 + 4 + j, s1 + 4 + j, l + 11 + j, l + 1 + j, l + 14 + j, l + 15 + j};
      Volume(v + 4 + j) = {v + 4 + j};
      fluid[] += {v + 4 + j};
    EndFor
    Surface Loop(v + 7) = {s0 + 7, s1 + 7, l + 11, l + 12, l + 13, l + 18};
    Volume(v + 7) = {v + 7};
    fluid[] += {v + 7};
  EndIf
EndFor

Transfinite Surface "*";
Recombine Surface "*";
Transfinite Volume "*";

rod[] = {500101, 500102, 500103, 200004, 200005, 200006, 200007,
         300004, 300005, 300006, 300007};
far[] = {};
sym[] = {};
For k In {0:2}
  s = 500000 + 100 * k;
  far[] += {s + 4, s + 5, s + 6};
  sym[] += {s + 7, s + 10};
  If (k != 1)
    sym[] += {s + 14, s + 17, s + 18};
  EndIf
EndFor
For j In {1:7}
  far[] += {100000 + j, 400000 + j};
EndFor

Physical Surface("rod") = rod[];
Physical Surface("farfield") = far[];
Physical Surface("symmetry") = sym[];
Physical Volume("fluid") = fluid[];

Mesh.MshFileVersion = 4.1;
