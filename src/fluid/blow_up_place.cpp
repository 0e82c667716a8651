#include "fluid/blow_up_place.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace granula {

std::string describeFastestFace(const FluidSolver& fluid) {
    const FluidSolver::FacePeak f = fluid.fastestFace();
    const Grid& g = fluid.grid();
    const int n[3] = {g.nx, g.ny, g.nz};
    // The liquid fraction on the face's two sides (a side of the box has only one).
    int lo[3] = {f.i, f.j, f.k}, hi[3] = {f.i, f.j, f.k};
    lo[f.axis] = std::max(lo[f.axis] - 1, 0);
    hi[f.axis] = std::min(hi[f.axis], n[f.axis] - 1);
    const double aLo = fluid.alpha()[g.index(lo[0], lo[1], lo[2])];
    const double aHi = fluid.alpha()[g.index(hi[0], hi[1], hi[2])];
    return fmt::format("on the {}-face of cell ({}, {}, {}) at ({:.4g}, {:.4g}, {:.4g}) m, "
                       "alpha = {:.3g} | {:.3g} on its two sides",
                       "xyz"[f.axis], f.i, f.j, f.k, f.position.x, f.position.y, f.position.z, aLo,
                       aHi);
}

std::string describeNonFiniteAlpha(const FluidSolver& fluid) {
    const Grid& g = fluid.grid();
    const auto& a = fluid.alpha();
    for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i)
                if (!std::isfinite(a[g.index(i, j, k)])) {
                    const Vec3 x = g.cellCentre(i, j, k);
                    return fmt::format("first in cell ({}, {}, {}) at ({:.4g}, {:.4g}, {:.4g}) m",
                                       i, j, k, x.x, x.y, x.z);
                }
    return "";
}

} // namespace granula
