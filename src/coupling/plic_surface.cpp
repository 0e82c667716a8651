#include "coupling/plic_surface.hpp"

#include "coupling/interface_normal.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

namespace granula {

namespace {

constexpr double kPure = 1e-9; // alpha within this of 0 or 1 counts as a pure cell
constexpr int kNearReach = 2;  // cells: the walk serves particles with r <= 1.5 dx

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
    // sampleBlock indexes cells in 32 bits (vector loops).
    if (g.cells() >= std::size_t(std::numeric_limits<std::int32_t>::max()))
        throw std::invalid_argument("plic surface: the grid must have fewer than 2^31 cells");
    grid_ = g;
    alpha_ = &alpha;
    curvature_ = curvature;
    planeOf_.assign(g.cells(), -1);
    planes_.clear();
    planeCellOrigin_.clear();
    planeCell_.clear();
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
                planeCellOrigin_.push_back(o);
                planeCell_.push_back({double(i), double(j), double(k)});
                heightFunctionCells_ += hf;
            }
    nearest_.assign(g.cells(), -1);
#pragma omp parallel for collapse(2) schedule(static)
    for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i) {
                int best = -1, bestD2 = 1 << 30;
                for (int c = std::max(k - kNearReach, 0); c <= std::min(k + kNearReach, g.nz - 1);
                     ++c)
                    for (int b = std::max(j - kNearReach, 0);
                         b <= std::min(j + kNearReach, g.ny - 1); ++b)
                        for (int a = std::max(i - kNearReach, 0);
                             a <= std::min(i + kNearReach, g.nx - 1); ++a) {
                            const int p = planeOf_[g.index(a, b, c)];
                            const int d2 =
                                (a - i) * (a - i) + (b - j) * (b - j) + (c - k) * (c - k);
                            if (p >= 0 && d2 < bestD2) best = p, bestD2 = d2;
                        }
                nearest_[g.index(i, j, k)] = best;
            }
}

// The cell holding p, clamped to the box (clamped before the truncation, which then floors).
// Inlined, as footInCell: as calls they cost a tenth of the raft benchmark's step.
[[gnu::always_inline]] inline std::size_t PlicSurface::cellOf(const Vec3& p) const {
    const Grid& g = grid_;
    const double inv = 1.0 / g.dx;
    const int i = int(std::clamp((p.x - g.origin.x) * inv, 0.0, double(g.nx - 1)));
    const int j = int(std::clamp((p.y - g.origin.y) * inv, 0.0, double(g.ny - 1)));
    const int k = int(std::clamp((p.z - g.origin.z) * inv, 0.0, double(g.nz - 1)));
    return g.index(i, j, k);
}

int PlicSurface::walk(const Vec3& x, int p, double& h, int hop) const {
    // One or two hops on a smooth surface; bounded, since neighbouring planes can hand the
    // foot back and forth.
    for (; hop < 4; ++hop) {
        const int q = planeOf_[cellOf(x - h * planes_[std::size_t(p)].normal)];
        if (q < 0 || q == p) break;
        p = q;
        h = signedDistance(planes_[std::size_t(p)], x);
    }
    return footInCell(x, h, p) ? p : -1;
}

// Whether the foot point of x on plane p lies within dx/2 of p's cell (squared distances).
[[gnu::always_inline]] inline bool PlicSurface::footInCell(const Vec3& x, double h, int p) const {
    const Vec3 foot = x - h * planes_[std::size_t(p)].normal;
    const Vec3& lo = planeCellOrigin_[std::size_t(p)];
    const double dx = grid_.dx;
    double d2 = 0.0;
    for (int c = 0; c < 3; ++c) {
        const double e = std::max(std::max(lo[c] - foot[c], 0.0), foot[c] - (lo[c] + dx));
        d2 += e * e;
    }
    return d2 <= 0.25 * dx * dx;
}

SurfaceSample PlicSurface::sample(const Vec3& x, double r, bool wantLiquidFraction) const {
    const Grid& g = grid_;
    SurfaceSample out;
    if (wantLiquidFraction) out.liquidFraction = interpolate(g, *alpha_, x);
    if (planes_.empty()) return out;
    if (r > (kNearReach - 0.5) * g.dx) return searchBlock(x, r, out);
    int p = nearest_[cellOf(x)];
    if (p < 0) return out;
    double h = signedDistance(planes_[std::size_t(p)], x);
    // Far beyond the nearest plane: no force, whichever plane the walk would end on.
    if (!wantLiquidFraction && std::abs(h) > r + g.dx) return out;
    p = walk(x, p, h, 0);
    if (p < 0) return out;
    out.surface = true;
    out.h = h;
    out.normal = planes_[std::size_t(p)].normal;
    if (curvature_) out.curvature = interpolate(g, *curvature_, x);
    return out;
}

void PlicSurface::sampleBlock(const Vec3* x, const double* r, std::size_t count,
                              bool wantLiquidFraction, SampleBlock& out) const {
    const Grid& g = grid_;
    for (std::size_t i = 0; i < count; ++i)
        out.liquidFraction[i] = wantLiquidFraction ? interpolate(g, *alpha_, x[i]) : 0.0;
    auto none = [&](std::size_t i) {
        out.surface[i] = out.h[i] = out.curvature[i] = 0.0;
        out.nx[i] = out.ny[i] = out.nz[i] = 0.0;
    };
    if (planes_.empty()) {
        for (std::size_t i = 0; i < count; ++i) none(i);
        return;
    }
    constexpr std::size_t capacity = SampleBlock::capacity;
    // The steps of sample(), each for the whole block: the nearest plane, the distance to it,
    // whether the foot point lies in that plane's own cell; the rest (a hop to another plane,
    // large particles) one at a time. The own-cell test compares the foot's grid coordinates
    // with the cell's, the same truncation cellOf() makes, so it is cellOf(foot) == that cell
    // without forming a cell index or loading planeOf_.
    double px[capacity], py[capacity], pz[capacity];
    std::int32_t cell[capacity]; // update() keeps the cell count below 2^31
    const double inv = 1.0 / g.dx;
    const std::int32_t stride[3] = {1, g.nx, g.nx * g.ny};
    // The particles' own cells, straight from their positions (the operations of cellOf()).
    constexpr double Vec3::*component[3] = {&Vec3::x, &Vec3::y, &Vec3::z};
    const int dims[3] = {g.nx, g.ny, g.nz};
    std::fill(cell, cell + count, 0);
    for (int c = 0; c < 3; ++c) {
        const double o = g.origin[c], last = double(dims[c] - 1);
        const double Vec3::*m = component[c];
        for (std::size_t i = 0; i < count; ++i)
            cell[i] += std::int32_t(std::clamp((x[i].*m - o) * inv, 0.0, last)) * stride[c];
    }
    int plane[capacity];
    for (std::size_t i = 0; i < count; ++i) plane[i] = nearest_[cell[i]];
    const double reach = (kNearReach - 0.5) * g.dx;
    const Vec3 o = g.origin;
    // Per particle: settled (the nearest plane's answer stands, or there is no plane) or not
    // (a hop to another plane, or a particle too large for the walk). Bitwise & and |, not &&
    // and ||: branches would keep these loops from running as vector instructions.
    double settled[capacity];
    // The nearest planes gathered into local arrays first: the compiler cannot tell a gather
    // from planes_ apart from the stores into out, and would leave the loop scalar.
    double nx[capacity], ny[capacity], nz[capacity], offset[capacity];
    double ci[capacity], cj[capacity], ck[capacity];
    for (std::size_t i = 0; i < count; ++i) {
        const std::size_t q = std::size_t(std::max(plane[i], 0)); // plane 0 where there is none
        const InterfacePlane& pl = planes_[q];
        const PlaneCell& pc = planeCell_[q];
        nx[i] = pl.normal.x, ny[i] = pl.normal.y, nz[i] = pl.normal.z, offset[i] = pl.offset;
        ci[i] = pc.i, cj[i] = pc.j, ck[i] = pc.k;
    }
    for (std::size_t i = 0; i < count; ++i) {
        const bool has = plane[i] >= 0;
        // The foot point on the nearest plane (x itself where there is none); signedDistance()
        // written out.
        const double d = nx[i] * x[i].x + ny[i] * x[i].y + nz[i] * x[i].z - offset[i];
        const double hp = has ? d : 0.0;
        px[i] = x[i].x - hp * nx[i];
        py[i] = x[i].y - hp * ny[i];
        pz[i] = x[i].z - hp * nz[i];
        const double ux = (px[i] - o.x) * inv, uy = (py[i] - o.y) * inv, uz = (pz[i] - o.z) * inv;
        const bool own = (ux >= ci[i]) & (ux < ci[i] + 1.0) & (uy >= cj[i]) & (uy < cj[i] + 1.0) &
                         (uz >= ck[i]) & (uz < ck[i] + 1.0);
        const bool small = r[i] <= reach;
        // Far beyond the nearest plane: no force, whichever plane the walk would end on.
        const bool far = !wantLiquidFraction & (std::abs(hp) > r[i] + g.dx);
        const bool hit = has & own & !far;
        const bool kept = small & hit;
        settled[i] = (small & (!has | far | own)) ? 1.0 : 0.0;
        out.surface[i] = kept ? 1.0 : 0.0;
        out.h[i] = kept ? hp : 0.0;
        out.nx[i] = kept ? nx[i] : 0.0;
        out.ny[i] = kept ? ny[i] : 0.0;
        out.nz[i] = kept ? nz[i] : 0.0;
        out.curvature[i] = 0.0;
    }
    for (std::size_t i = 0; i < count; ++i) {
        if (settled[i] != 0.0) continue;
        if (r[i] > reach) { // sample() searches for these
            out.set(i, sample(x[i], r[i], wantLiquidFraction));
            continue;
        }
        // The foot lies in another cell, or outside the box (its clamped cell may be p's own).
        int p = plane[i];
        double hi = signedDistance(planes_[std::size_t(p)], x[i]);
        const int foot = planeOf_[cellOf(Vec3(px[i], py[i], pz[i]))];
        if (foot >= 0 && foot != p) { // the walk goes on from the foot's plane
            p = foot;
            hi = signedDistance(planes_[std::size_t(p)], x[i]);
            p = walk(x[i], p, hi, 1);
        } else if (!footInCell(x[i], hi, p)) {
            p = -1;
        }
        if (p < 0) continue; // none: as set above
        const Vec3& n = planes_[std::size_t(p)].normal;
        out.surface[i] = 1.0;
        out.h[i] = hi;
        out.nx[i] = n.x, out.ny[i] = n.y, out.nz[i] = n.z;
    }
    if (curvature_)
        for (std::size_t i = 0; i < count; ++i)
            if (out.surface[i] != 0.0 && r[i] <= reach)
                out.curvature[i] = interpolate(g, *curvature_, x[i]);
}

// Particles larger than the walk serves: every interface cell within reach is tried.
SurfaceSample PlicSurface::searchBlock(const Vec3& x, double r, SurfaceSample out) const {
    const Grid& g = grid_;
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
