#pragma once
// Interface curvature, MODEL.md §3: the total curvature κ = −∇·(∇α/|∇α|) (2/R for a drop,
// positive when the liquid is convex), in every interface cell (0 < α < 1), units 1/m.
//
// Height functions (Cummins, Francois & Kothe 2005; Popinet 2009): along the axis d closest to
// the interface normal, the liquid height of each of the 3x3 columns around the cell is the
// sum of α over the column, which runs from a full cell to an empty one. With h(x, y) the
// surface position along d (in cells) and central differences of h,
//     K = [(1 + h_y²) h_xx + (1 + h_x²) h_yy − 2 h_x h_y h_xy] / (1 + h_x² + h_y²)^{3/2} / Δx,
// and κ = −K when the liquid lies on the −d side of the surface, +K on the +d side. Fallbacks,
// in order: the next-best axis, the mean of the neighbouring cells' height-function values
// (consistent with them, which is what lets a drop reach an exact balance), a least-squares
// paraboloid through the PLIC fragment centroids of the block (Popinet, J. Comput. Phys. 228,
// 2009), and the divergence of Youngs normals. Second-order accurate where heights
// exist; needs the interface resolved by a few cells (radius of curvature >~ 2 Δx); beyond
// that |κ| is capped at 1/Δx.
#include "core/grid.hpp"
#include "core/vec3.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace granula {

struct CurvatureStats {
    int interfaceCells = 0;
    int heightFunction = 0; // cells whose κ came from heights
    int paraboloid = 0;     // from the paraboloid fit of interface points
    int neighbourMean = 0;
    int normalDivergence = 0;
    int capped = 0; // cells whose |κ| was capped at 1/Δx (under-resolved)
};

// An α value this close to 0 or 1 counts as empty or full.
inline constexpr double kAlphaEps = 1e-8;

inline bool isInterfaceCell(double a) {
    return a > kAlphaEps && a < 1.0 - kAlphaEps;
}

// The PLIC fragment of an interface cell that the paraboloid fallback fits through: centroid
// (m), unit normal, area in cell faces.
struct CurvatureFragment {
    Vec3 centroid;
    Vec3 normal;
    double area = 0;
    bool valid = false;
};

// Scratch space kept between calls (a solver computes κ at every step).
struct CurvatureWorkspace {
    std::vector<std::uint8_t> state, needsFit, wanted;
    std::vector<CurvatureFragment> fragments;
    std::vector<std::size_t> fits;
};

// Fills kappa (1/m) and hasKappa (1 in interface cells) for the whole grid; periodic axes wrap,
// other edges repeat the edge cell. Threaded; the result does not depend on the thread count.
CurvatureStats computeCurvature(const Grid& g, const std::vector<double>& alpha,
                                const std::array<bool, 3>& periodic, std::vector<double>& kappa,
                                std::vector<std::uint8_t>& hasKappa, CurvatureWorkspace& ws);
CurvatureStats computeCurvature(const Grid& g, const std::vector<double>& alpha,
                                const std::array<bool, 3>& periodic, std::vector<double>& kappa,
                                std::vector<std::uint8_t>& hasKappa);

} // namespace granula
