#pragma once
// The place of a fluid blow-up, for the message that stops a run: which face carries the
// largest speed, which cell first holds a non-finite α.
#include "fluid/fluid_solver.hpp"

#include <string>

namespace granula {

// "on the x-face between cells (i-1, j, k) and (i, j, k) at (x, y, z) m, alpha = a | b", or
// "on the x-face of cell (0, j, k) on the box's low x side at (…) m, alpha = a"
std::string describeFastestFace(const FluidSolver& fluid);
// "first in cell (i, j, k) at (x, y, z) m"; "" where α is finite everywhere
std::string describeNonFiniteAlpha(const FluidSolver& fluid);

} // namespace granula
