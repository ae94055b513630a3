// Test fixture: the fluid domain of meshes/rod_fluid.geo in tetrahedra (OpenCASCADE,
// Gmsh >= 4.6): the reader's tetrahedral path and its binary parser are tested on it.
// Half domain y >= 0 around the paper's profiled rod (x from the small end x = 0 to
// the large end x = L).
// Physical groups: surfaces "rod" (cone + both end faces), "farfield" (outer
// cylinder + caps), "symmetry" (y = 0); volume "fluid". Tetrahedra, sized by the
// distance to the rod (size field). scripts/mesh.sh regenerates the .msh:
//
//   gmsh -3 -bin -setnumber hw 1.5e-3 -setnumber hf 1e-2 tests/data/rod_fluid_tet.geo \
//     -o tests/data/rod_fluid_tet.msh
SetFactory("OpenCASCADE");

DefineConstant[
  L   = {0.098, Name "Rod/Length (m)"},
  D0  = {0.003, Name "Rod/Small-end diameter (m)"},
  D1  = {0.005, Name "Rod/Large-end diameter (m)"},
  Rff = {12,    Name "Domain/Far-field radius (mean diameters)"},
  Ext = {5,     Name "Domain/Axial extent beyond each end (mean diameters)"},
  hw  = {5e-4,  Name "Mesh/Size at the rod (m)"},
  hf  = {8e-3,  Name "Mesh/Size at the far field (m)"}
];

Dm = 0.5 * (D0 + D1);
R  = Rff * Dm;
X0 = -Ext * Dm;
X1 = L + Ext * Dm;
eps = 1e-6;

Cylinder(1) = {X0, 0, 0, X1 - X0, 0, 0, R};
Cone(2) = {0, 0, 0, L, 0, 0, 0.5 * D0, 0.5 * D1};
Box(3) = {X0 - 1, 0, -2 * R, X1 - X0 + 2, 2 * R, 4 * R};
BooleanDifference(4) = { Volume{1}; Delete; }{ Volume{2}; Delete; };
BooleanIntersection(5) = { Volume{4}; Delete; }{ Volume{3}; Delete; };

rod() = Surface In BoundingBox{-eps, -eps, -0.5 * D1 - eps, L + eps, 0.5 * D1 + eps, 0.5 * D1 + eps};
sym() = Surface In BoundingBox{X0 - eps, -eps, -R - eps, X1 + eps, eps, R + eps};
all() = Boundary{ Volume{5}; };
far() = all();
far() -= rod();
far() -= sym();

Physical Surface("rod") = rod();
Physical Surface("farfield") = far();
Physical Surface("symmetry") = sym();
Physical Volume("fluid") = {5};

// Size: hw at the rod, growing linearly to hf at half the far-field radius.
Field[1] = Distance;
Field[1].SurfacesList = {rod()};
Field[1].Sampling = 100;
Field[2] = Threshold;
Field[2].InField = 1;
Field[2].SizeMin = hw;
Field[2].SizeMax = hf;
Field[2].DistMin = 0;
Field[2].DistMax = 0.5 * R;
Background Field = 2;

Mesh.MeshSizeExtendFromBoundary = 0;
Mesh.MeshSizeFromPoints = 0;
Mesh.MeshSizeFromCurvature = 0;
Mesh.Algorithm3D = 1;        // Delaunay
Mesh.Optimize = 1;
Mesh.MshFileVersion = 4.1;
