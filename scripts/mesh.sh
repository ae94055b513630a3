#!/usr/bin/env bash
# Regenerates the Gmsh meshes in meshes/ from their .geo sources.
#
#   scripts/mesh.sh [coarse|medium|fine]
#
# coarse (default) writes the files committed for the cases and tests:
#   meshes/rod_fluid.msh (binary MSH 4.1, block-structured hexahedra) and
#   meshes/rod_solid.msh (ASCII, TET10);
# medium/fine (every cell count ×2, ×4) write meshes/rod_fluid_LEVEL.msh and
# meshes/rod_solid_LEVEL.msh.
# Needs Gmsh >= 4.6 with OpenCASCADE: `apt-get install gmsh` or `pip install gmsh`.
# coarse also regenerates the test fixtures tests/data/hybrid.msh (hex/prism/pyramid/tet)
# and tests/data/rod_fluid_tet.msh (the same domain in tetrahedra; its cell counts,
# asserted in tests/mesh_gmsh.rs, are those of Gmsh 4.15: another version may differ).
set -euo pipefail
cd "$(dirname "$0")/.."
level=${1:-coarse}
gmsh=${GMSH:-gmsh}
command -v "$gmsh" >/dev/null || { echo "gmsh not found (apt-get install gmsh, or pip install gmsh)" >&2; exit 1; }

case "$level" in
  coarse) f=1; h1=1e-4;   hs=1.5e-3; suffix="" ;;
  medium) f=2; h1=5e-5;   hs=1e-3;   suffix="_medium" ;;
  fine)   f=4; h1=2.5e-5; hs=5e-4;   suffix="_fine" ;;
  *) echo "usage: $0 [coarse|medium|fine]" >&2; exit 2 ;;
esac

"$gmsh" -3 -v 2 -bin -setnumber nc $((8 * f)) -setnumber nr $((20 * f)) \
  -setnumber nq $((3 * f)) -setnumber nx $((20 * f)) -setnumber ne $((8 * f)) \
  -setnumber h1 "$h1" meshes/rod_fluid.geo -o "meshes/rod_fluid${suffix}.msh"
"$gmsh" -3 -v 2 -setnumber h "$hs" meshes/rod_solid.geo -o "meshes/rod_solid${suffix}.msh"
if [ "$level" = coarse ]; then
  "$gmsh" -3 -v 2 tests/data/hybrid.geo -o tests/data/hybrid.msh
  "$gmsh" -3 -v 2 -bin -setnumber hw 1.5e-3 -setnumber hf 1e-2 \
    tests/data/rod_fluid_tet.geo -o tests/data/rod_fluid_tet.msh
fi
ls -l meshes/*.msh
