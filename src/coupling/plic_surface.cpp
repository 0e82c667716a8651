#include "coupling/plic_surface.hpp"

#include "coupling/interface_normal.hpp"

#include <algorithm>
#include <cmath>

namespace granula {

namespace {

constexpr double kPure = 1e-9; // alpha within this of 0 or 1 counts as a pure cell

bool interfaceCell(const Grid& g, const std::vector<double>& a, int i, int j, int k) {
    const double v = a[g.index(i, j, k)];
    if (v > kPure && v < 1.0 - kPure) return true;
    const bool full = v >= 1.0 - kPure;
    const int c[3] = {i, j, k}, dims[3] = {g.nx, g.ny, g.nz};
    for (int d = 0; d < 3; ++d)
        for (int s = -1; s <= 1; s += 2) {
            int p[3] = {c[0], c[1], c[2]};
            p[d] += s;
            if (p[d] < 0 || p[d] >= dims[d]) continue;
            const double w = a[g.index(p[0], p[1], p[2])];
            // Only a pure neighbour of the other phase: next to a cut cell the cut cell's plane
            // is the interface, and a full cell's own plane would lie on its face.
            if (full ? w <= kPure : w >= 1.0 - kPure) return true;
        }
    return false;
}

// Distance from p to the cell box [lo, lo + dx]^3 (0 inside).
double boxDistance(const Vec3& p, const Vec3& lo, double dx) {
    double d2 = 0.0;
    for (int c = 0; c < 3; ++c) {
        const double e = std::max({lo[c] - p[c], 0.0, p[c] - (lo[c] + dx)});
        d2 += e * e;
    }
    return std::sqrt(d2);
}

} // namespace

void PlicSurface::update(const Grid& g, const std::vector<double>& alpha,
                         const std::vector<double>* curvature) {
    grid_ = g;
    alpha_ = &alpha;
    curvature_ = curvature;
    planeOf_.assign(g.cells(), -1);
    planes_.clear();
    heightFunctionCells_ = 0;
    for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i) {
                if (!interfaceCell(g, alpha, i, j, k)) continue;
                bool hf = false;
                const Vec3 n = interfaceNormal(g, alpha, i, j, k, &hf);
                const Vec3 o = g.origin + Vec3(i * g.dx, j * g.dx, k * g.dx);
                planeOf_[g.index(i, j, k)] = int(planes_.size());
                planes_.push_back(planeForFraction(n, alpha[g.index(i, j, k)], o, g.dx));
                heightFunctionCells_ += hf;
            }
}

SurfaceSample PlicSurface::sample(const Vec3& x, double r) const {
    const Grid& g = grid_;
    SurfaceSample out;
    out.liquidFraction = interpolate(g, *alpha_, x);
    if (planes_.empty()) return out;
    const int dims[3] = {g.nx, g.ny, g.nz};
    int c[3];
    for (int d = 0; d < 3; ++d)
        c[d] = std::clamp(int(std::floor((x[d] - g.origin[d]) / g.dx)), 0, dims[d] - 1);
    // The foot point lies within r of x, so its cell is within `reach` cells of x's cell.
    const int reach = std::max(1, int(std::ceil(r / g.dx)));
    const double tie = 1e-12 * g.dx;
    double bestMiss = 0.5 * g.dx, bestH = 0.0; // a foot further than this from its cell: none
    const InterfacePlane* best = nullptr;
    for (int k = std::max(c[2] - reach, 0); k <= std::min(c[2] + reach, g.nz - 1); ++k)
        for (int j = std::max(c[1] - reach, 0); j <= std::min(c[1] + reach, g.ny - 1); ++j)
            for (int i = std::max(c[0] - reach, 0); i <= std::min(c[0] + reach, g.nx - 1); ++i) {
                const int p = planeOf_[g.index(i, j, k)];
                if (p < 0) continue;
                const InterfacePlane& pl = planes_[std::size_t(p)];
                const double h = signedDistance(pl, x);
                const Vec3 lo = g.origin + Vec3(i * g.dx, j * g.dx, k * g.dx);
                const double miss = boxDistance(x - h * pl.normal, lo, g.dx);
                if (miss < bestMiss - tie ||
                    (best && miss <= bestMiss + tie && std::abs(h) < std::abs(bestH))) {
                    best = &pl, bestMiss = miss, bestH = h;
                }
            }
    if (!best) return out;
    out.surface = true;
    out.h = bestH;
    out.normal = best->normal;
    if (curvature_) out.curvature = interpolate(g, *curvature_, x);
    return out;
}

} // namespace granula
