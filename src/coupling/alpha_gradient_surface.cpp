#include "coupling/alpha_gradient_surface.hpp"

#include <algorithm>
#include <cmath>

namespace granula {

namespace {

// Along axis d, the cells below and above (clamped at the box's sides).
struct Neighbours {
    std::size_t lo, hi;
    int span; // cells between lo and hi: 2 inside, 1 at a side, 0 on a one-cell axis
};
Neighbours neighbours(const Grid& g, int i, int j, int k, int d) {
    const int dims[3] = {g.nx, g.ny, g.nz};
    int lo[3] = {i, j, k}, hi[3] = {i, j, k};
    const int c = lo[d];
    lo[d] = c > 0 ? c - 1 : c;
    hi[d] = c < dims[d] - 1 ? c + 1 : c;
    return {g.index(lo[0], lo[1], lo[2]), g.index(hi[0], hi[1], hi[2]), hi[d] - lo[d]};
}

} // namespace

void AlphaGradientSurface::update(const Grid& g, const std::vector<double>& alpha,
                                  const std::vector<double>* curvature) {
    grid_ = g;
    curvature_ = curvature;
    cells_.resize(g.cells());
    const std::vector<double>* seen = &alpha;
    if (smoothAlpha) {
        // Three passes of a three-cell average, one per axis (a 27-cell box): alpha -> scratch
        // -> smoothed -> scratch. At a side of the box the outermost cell counts twice, which
        // keeps a uniform field uniform.
        smoothed_.resize(g.cells());
        scratch_.resize(g.cells());
        auto average = [&](const std::vector<double>& from, std::vector<double>& to, int d) {
#pragma omp parallel for collapse(2) schedule(static)
            for (int k = 0; k < g.nz; ++k)
                for (int j = 0; j < g.ny; ++j)
                    for (int i = 0; i < g.nx; ++i) {
                        const Neighbours n = neighbours(g, i, j, k, d);
                        const std::size_t c = g.index(i, j, k);
                        to[c] = (from[n.lo] + from[c] + from[n.hi]) / 3.0;
                    }
        };
        average(alpha, scratch_, 0);
        average(scratch_, smoothed_, 1);
        average(smoothed_, scratch_, 2);
        seen = &scratch_;
    }
    const std::vector<double>& a = *seen;
#pragma omp parallel for collapse(2) schedule(static)
    for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i) {
                const std::size_t c = g.index(i, j, k);
                double grad[3];
                for (int d = 0; d < 3; ++d) {
                    const Neighbours n = neighbours(g, i, j, k, d);
                    const double below = a[c] - a[n.lo], above = a[n.hi] - a[c];
                    if (smoothAlpha) // the side that stays inside the ramp (header)
                        grad[d] = (std::abs(below) > std::abs(above) ? below : above) / g.dx;
                    else // central inside, one-sided at a side of the box
                        grad[d] = n.span ? (below + above) / (n.span * g.dx) : 0.0;
                }
                cells_[c] = {a[c], grad[0], grad[1], grad[2], alpha[c]};
            }
    // A corner contributes where its |grad alpha| dx could reach the threshold: the
    // interpolated gradient is a convex blend of the corners'.
    near_.assign(g.cells(), 0);
    const int sx = g.nx > 1, sy = g.ny > 1, sz = g.nz > 1;
#pragma omp parallel for collapse(2) schedule(static)
    for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i) {
                bool any = false;
                for (int c = 0; c < 8; ++c) {
                    const int a = std::min(i + (c & 1) * sx, g.nx - 1);
                    const int b = std::min(j + ((c >> 1) & 1) * sy, g.ny - 1);
                    const int d = std::min(k + ((c >> 2) & 1) * sz, g.nz - 1);
                    const CellValues& v = cells_[g.index(a, b, d)];
                    any = any ||
                          (std::abs(v.gx) + std::abs(v.gy) + std::abs(v.gz)) * g.dx > minGradientDx;
                }
                near_[g.index(i, j, k)] = any;
            }
}

// The trilinear interpolation of core/grid.hpp (same clamping at the boundary), written out
// for the interleaved cells: the corner offsets are fixed strides and the eight corners are
// blended by successive linear interpolation, five fields at once.
SurfaceSample AlphaGradientSurface::sample(const Vec3& x, double, bool wantLiquidFraction) const {
    const Grid& g = grid_;
    const int n[3] = {g.nx, g.ny, g.nz};
    const std::size_t stride[3] = {1, std::size_t(g.nx), std::size_t(g.nx) * g.ny};
    std::size_t base = 0, step[3];
    double f[3];
    const double inv = 1.0 / g.dx; // hoisted by the compiler out of the particle loop
    for (int c = 0; c < 3; ++c) {
        const double u = std::clamp((x[c] - g.origin[c]) * inv - 0.5, 0.0, double(n[c] - 1));
        const int i = std::min(int(u), std::max(n[c] - 2, 0));
        f[c] = n[c] > 1 ? u - i : 0.0;
        base += std::size_t(i) * stride[c];
        step[c] = n[c] > 1 ? stride[c] : 0;
    }
    auto lerp = [](const CellValues& a, const CellValues& b, double t) {
        return CellValues{a.seen + t * (b.seen - a.seen), a.gx + t * (b.gx - a.gx),
                          a.gy + t * (b.gy - a.gy), a.gz + t * (b.gz - a.gz),
                          a.alpha + t * (b.alpha - a.alpha)};
    };
    const CellValues* c = cells_.data() + base;
    const std::size_t sx = step[0], sy = step[1], sz = step[2];
    if (!near_[base]) { // no surface here: only the liquid fraction, if wanted
        SurfaceSample out;
        if (wantLiquidFraction) {
            auto mix = [](double a, double b, double t) { return a + t * (b - a); };
            out.liquidFraction = mix(mix(mix(c[0].alpha, c[sx].alpha, f[0]),
                                         mix(c[sy].alpha, c[sy + sx].alpha, f[0]), f[1]),
                                     mix(mix(c[sz].alpha, c[sz + sx].alpha, f[0]),
                                         mix(c[sz + sy].alpha, c[sz + sy + sx].alpha, f[0]), f[1]),
                                     f[2]);
        }
        return out;
    }
    const CellValues y0 = lerp(lerp(c[0], c[sx], f[0]), lerp(c[sy], c[sy + sx], f[0]), f[1]);
    const CellValues y1 =
        lerp(lerp(c[sz], c[sz + sx], f[0]), lerp(c[sz + sy], c[sz + sy + sx], f[0]), f[1]);
    const CellValues v = lerp(y0, y1, f[2]);
    const Vec3 grad(v.gx, v.gy, v.gz);
    const double kappa = curvature_ ? interpolate(g, *curvature_, x) : 0.0;
    SurfaceSample out;
    out.liquidFraction = v.alpha;
    const double gn = norm(grad);
    if (!(gn * g.dx > minGradientDx)) return out;
    out.surface = true;
    const double toUnit = 1.0 / gn; // one division instead of four
    out.h = (v.seen - 0.5) * toUnit;
    out.normal = grad * toUnit;
    out.curvature = kappa;
    return out;
}

} // namespace granula
