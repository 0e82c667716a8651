#pragma once
// Interface normal of one cell for the capillary distance (MODEL.md §2, "signed distance to
// the reconstructed interface plane(s)"): from height functions where the 7-cell columns
// around the cell are complete, Youngs' normal (src/fluid/plic.hpp) elsewhere.
//
// Heights: along the axis c closest to the Youngs normal, H(a, b) = sum_{l=-3..3} alpha of the
// column shifted by (a, b) cells across c, in cell units. The liquid side of c being s = +-1,
// the normal into the liquid is
//
//     n ~ dH/dt1 e_t1 + dH/dt2 e_t2 + s e_c,   dH/dt = (H(+1) - H(-1)) / 2,
//
// exact for any plane whose columns are complete (|slope| <= 1 guarantees it within 3 cells
// of a cut cell), where Youngs' normal is off by degrees at a 30 deg tilt: that would move a
// pinned particle by several per cent of its radius. Dimensionless; alpha in [0, 1].
#include "core/grid.hpp"
#include "core/vec3.hpp"

#include <vector>

namespace granula {

// Unit normal into the liquid; heightFunction (optional) tells whether the columns were used.
Vec3 interfaceNormal(const Grid& g, const std::vector<double>& alpha, int i, int j, int k,
                     bool* heightFunction = nullptr);

} // namespace granula
