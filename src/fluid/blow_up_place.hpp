#pragma once
// The place of a fluid blow-up, for the message that stops a run: which face carries the
// largest speed, which cell first holds a non-finite α.
#include "fluid/fluid_solver.hpp"

#include <string>

namespace granula {

// "on the x-face of cell (i, j, k) at (x, y, z) m, α = a | b on its two sides"
std::string describeFastestFace(const FluidSolver& fluid);
// "first in cell (i, j, k) at (x, y, z) m"; "" where α is finite everywhere
std::string describeNonFiniteAlpha(const FluidSolver& fluid);

} // namespace granula
