#include "particles/liquid_blocks.hpp"

#include <cmath>
#include <limits>

namespace granula {

namespace {
// Along axis d: the min and max of `low`/`high` over cells b-1 .. b+2 (clamped to the grid).
void window(const Grid& g, int d, const std::vector<double>& lowIn,
            const std::vector<double>& highIn, std::vector<double>& lowOut,
            std::vector<double>& highOut) {
    const int n[3] = {g.nx, g.ny, g.nz};
    const std::size_t stride[3] = {1, std::size_t(g.nx), std::size_t(g.nx) * g.ny};
#pragma omp parallel for collapse(2) schedule(static)
    for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i) {
                const int at[3] = {i, j, k};
                const std::size_t c = g.index(i, j, k);
                const int lo = std::max(at[d] - 1, 0), hi = std::min(at[d] + 2, n[d] - 1);
                const std::size_t row = c - std::size_t(at[d]) * stride[d]; // cell 0 on d
                double mn = lowIn[c], mx = highIn[c];
                for (int m = lo; m <= hi; ++m) {
                    const std::size_t o = row + std::size_t(m) * stride[d];
                    mn = std::min(mn, lowIn[o]), mx = std::max(mx, highIn[o]);
                }
                lowOut[c] = mn, highOut[c] = mx;
            }
}
} // namespace

void LiquidBlocks::classify(const LiquidFractionView& view) {
    if (!view.present()) return clear();
    const Grid& g = *view.grid;
    const std::vector<double>& alpha = *view.alpha;
    const int n[3] = {g.nx, g.ny, g.nz};
    origin_ = g.origin, dx_ = g.dx;
    for (int c = 0; c < 3; ++c) {
        lastCentre_[c] = double(n[c] - 1);
        lastBase_[c] = std::max(n[c] - 2, 0);
        stride_[c] = c == 0 ? 1 : c == 1 ? std::size_t(g.nx) : std::size_t(g.nx) * g.ny;
    }
    const std::size_t cells = g.cells();
    low_.resize(cells), high_.resize(cells), scratchLow_.resize(cells), scratchHigh_.resize(cells);
    state_.resize(cells);
    // A non-finite α decides nothing: the interpolation would not give a number either.
    constexpr double inf = std::numeric_limits<double>::infinity();
#pragma omp parallel for schedule(static)
    for (std::size_t c = 0; c < cells; ++c) {
        const bool finite = std::isfinite(alpha[c]);
        low_[c] = finite ? alpha[c] : -inf, high_[c] = finite ? alpha[c] : inf;
    }
    window(g, 0, low_, high_, scratchLow_, scratchHigh_);
    window(g, 1, scratchLow_, scratchHigh_, low_, high_);
    window(g, 2, low_, high_, scratchLow_, scratchHigh_);
    constexpr double margin = 1e-9;
#pragma omp parallel for schedule(static)
    for (std::size_t c = 0; c < cells; ++c)
        state_[c] = scratchLow_[c] >= 0.5 + margin ? 1 : scratchHigh_[c] <= 0.5 - margin ? -1 : 0;
}

} // namespace granula
