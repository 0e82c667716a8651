#include "fluid/blow_up_place.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace granula {

std::string describeFastestFace(const FluidSolver& fluid) {
    const FluidSolver::FacePeak f = fluid.fastestFace();
    const Grid& g = fluid.grid();
    const int n[3] = {g.nx, g.ny, g.nz};
    // The cells on the face's two sides; a face on a side of the box has one.
    int lo[3] = {f.i, f.j, f.k}, hi[3] = {f.i, f.j, f.k};
    --lo[f.axis];
    const bool hasLo = lo[f.axis] >= 0, hasHi = hi[f.axis] < n[f.axis];
    auto cell = [&](const int* c) { return fmt::format("({}, {}, {})", c[0], c[1], c[2]); };
    auto alphaOf = [&](const int* c) { return fluid.alpha()[g.index(c[0], c[1], c[2])]; };
    const std::string at =
        fmt::format("at ({:.4g}, {:.4g}, {:.4g}) m", f.position.x, f.position.y, f.position.z);
    const char axis = "xyz"[f.axis];
    // On a periodic axis the face on the box's side is the seam between the last cell and the
    // first: name both, as for an inner face.
    if (fluid.options().boundaries[2 * std::size_t(f.axis)] == BoundaryKind::Periodic &&
        !(hasLo && hasHi)) {
        lo[f.axis] = n[f.axis] - 1, hi[f.axis] = 0;
        return fmt::format(
            "on the {}-face between cells {} and {} across the periodic {} seam {}, alpha = "
            "{:.3g} | {:.3g}",
            axis, cell(lo), cell(hi), axis, at, alphaOf(lo), alphaOf(hi));
    }
    if (hasLo && hasHi)
        return fmt::format("on the {}-face between cells {} and {} {}, alpha = {:.3g} | {:.3g}",
                           axis, cell(lo), cell(hi), at, alphaOf(lo), alphaOf(hi));
    const int* inside = hasHi ? hi : lo;
    return fmt::format("on the {}-face of cell {} on the box's {} {} side {}, alpha = {:.3g}", axis,
                       cell(inside), hasHi ? "low" : "high", axis, at, alphaOf(inside));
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
