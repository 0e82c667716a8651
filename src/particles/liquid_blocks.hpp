#pragma once
// Where the wet/dry rule (MODEL.md §1: a contact is wet while α ≥ 1/2 at its contact point)
// can be decided without interpolating α. In a drop most contacts lie deep in the liquid
// (α = 1) and, later, many in dried pores (α = 0): there every cell the interpolation could
// read is on the same side of 1/2, and the trilinear blend of those cells is too.
//
// For each base cell b of the trilinear stencil (core/grid.hpp) the blocks record +1 where
// every cell that the stencil of a point whose base is within one cell of b (along each
// axis) reads holds α ≥ 1/2 + 1e-9, −1 where every one holds α ≤ 1/2 − 1e-9, 0 otherwise.
// A point within 0.99 Δx of x has its base within one cell of x's, so where at(x) is ±1 the
// rule's answer for every contact point within reach() of x is known, and it is the answer the
// interpolation gives: the margin is far above the interpolation's rounding (a few 1e-16).
#include "core/grid.hpp"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace granula {

class LiquidBlocks {
  public:
    // Classifies the cells of view's α; call it again whenever α changes.
    void classify(const LiquidFractionView& view);
    void clear() { state_.clear(); }
    bool empty() const { return state_.empty(); }

    // The block of x's base cell: +1 wet, -1 dry, 0 either (or no blocks, or x not finite).
    std::int8_t at(const Vec3& x) const {
        if (state_.empty()) return 0;
        std::size_t index = 0;
        for (int c = 0; c < 3; ++c) {
            const double u = std::clamp((x[c] - origin_[c]) / dx_ - 0.5, 0.0, lastCentre_[c]);
            if (!(u >= 0.0)) return 0; // NaN
            index += std::size_t(std::min(int(u), lastBase_[c])) * stride_[c];
        }
        return state_[index];
    }
    // How far from x a contact point may lie for at(x) to decide it.
    double reach() const { return 0.99 * dx_; }

  private:
    std::vector<std::int8_t> state_;
    std::vector<double> low_, high_, scratchLow_, scratchHigh_;
    Vec3 origin_;
    double dx_ = 0;
    double lastCentre_[3] = {0, 0, 0};
    int lastBase_[3] = {0, 0, 0};
    std::size_t stride_[3] = {0, 0, 0};
};

} // namespace granula
