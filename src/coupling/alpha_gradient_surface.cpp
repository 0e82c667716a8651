#include "coupling/alpha_gradient_surface.hpp"

#include <cmath>

namespace granula {

void AlphaGradientSurface::update(const Grid& g, const std::vector<double>& alpha,
                                  const std::vector<double>* curvature) {
    grid_ = g;
    curvature_ = curvature;
    cells_.resize(g.cells());
    const int dims[3] = {g.nx, g.ny, g.nz};
#pragma omp parallel for collapse(2) schedule(static)
    for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i) {
                const int c[3] = {i, j, k};
                double grad[3];
                for (int d = 0; d < 3; ++d) {
                    int lo[3] = {i, j, k}, hi[3] = {i, j, k};
                    // Central differences inside, one-sided at the boundary.
                    lo[d] = c[d] > 0 ? c[d] - 1 : c[d];
                    hi[d] = c[d] < dims[d] - 1 ? c[d] + 1 : c[d];
                    const int span = hi[d] - lo[d];
                    grad[d] = span ? (alpha[g.index(hi[0], hi[1], hi[2])] -
                                      alpha[g.index(lo[0], lo[1], lo[2])]) /
                                         (span * g.dx)
                                   : 0.0;
                }
                cells_[g.index(i, j, k)] = {alpha[g.index(i, j, k)], grad[0], grad[1], grad[2]};
            }
}

SurfaceSample AlphaGradientSurface::sample(const Vec3& x, double) const {
    const TrilinearStencil s = trilinearStencil(grid_, x);
    double alpha = 0.0, kappa = 0.0;
    Vec3 grad;
    for (int m = 0; m < 8; ++m) {
        const CellValues& c = cells_[s.cell[m]];
        const double w = s.weight[m];
        alpha += w * c.alpha;
        grad += w * Vec3(c.gx, c.gy, c.gz);
    }
    if (curvature_)
        for (int m = 0; m < 8; ++m) kappa += s.weight[m] * (*curvature_)[s.cell[m]];
    SurfaceSample out;
    out.liquidFraction = alpha;
    const double g = norm(grad);
    if (!(g * grid_.dx > minGradientDx)) return out;
    out.surface = true;
    out.h = (alpha - 0.5) / g;
    out.normal = grad / g;
    out.curvature = kappa;
    return out;
}

} // namespace granula
