#pragma once
// The surface seen through a liquid-fraction field, the paper's estimator (MODEL.md §2, §2.4
// of the paper):
//
//     h_c = (alpha_p - 0.5) / |grad alpha_p|,   n = grad alpha_p / |grad alpha_p|,
//
// alpha_p and grad alpha_p trilinearly interpolated at the particle centre from cell-centred
// values (alpha itself, and grad alpha by central differences), so that h_c is continuous.
// Sign: alpha = 1 in the liquid, so h_c > 0 there and n points into it (the printed
// (alpha_b - alpha_p) would need sin(omega - Theta)). No surface where |grad alpha| dx is below
// minGradientDx. Units: m, 1/m. Validity: any alpha field; on an interface smeared over one
// cell the estimate of h_c is off by up to a factor 2 (docs/VALIDATION.md, "Capillary model").
#include "core/grid.hpp"
#include "coupling/surface_sample.hpp"

#include <cstdint>
#include <vector>

namespace granula {

class AlphaGradientSurface {
  public:
    double minGradientDx = 1e-3;

    // Take a new alpha field (and optionally a cell-centred total curvature for the pressure
    // force): recomputes the cell-centred gradient. The fields must outlive the surface.
    void update(const Grid& g, const std::vector<double>& alpha,
                const std::vector<double>* curvature = nullptr);

    SurfaceSample sample(const Vec3& x, double r, bool wantLiquidFraction = true) const;
    const Grid& grid() const { return grid_; }

  private:
    // alpha and its gradient side by side: the eight corners of a sample are eight loads.
    struct CellValues {
        double alpha, gx, gy, gz;
    };
    Grid grid_;
    const std::vector<double>* curvature_ = nullptr;
    std::vector<CellValues> cells_;
    // Per stencil base cell: whether any of its eight corners has a gradient above the
    // threshold; where none has, there is no surface and the sample stops early.
    std::vector<std::uint8_t> near_;
};

} // namespace granula
