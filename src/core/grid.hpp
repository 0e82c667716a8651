#pragma once
// The uniform Cartesian grid shared by the fluid, the coupling and the wet/dry cohesion:
// cubic cells of edge dx, cell (i,j,k) spanning origin + dx*[i,i+1) x ... . Cell-centred
// scalars are stored x-fastest.
#include "core/vec3.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace granula {

struct Grid {
    int nx = 0, ny = 0, nz = 0;
    Vec3 origin;
    double dx = 0.0;

    std::size_t cells() const { return std::size_t(nx) * ny * nz; }
    std::size_t index(int i, int j, int k) const {
        return std::size_t(i) + std::size_t(nx) * (std::size_t(j) + std::size_t(ny) * k);
    }
    Vec3 cellCentre(int i, int j, int k) const {
        return origin + Vec3((i + 0.5) * dx, (j + 0.5) * dx, (k + 0.5) * dx);
    }
    Vec3 extent() const { return Vec3(nx * dx, ny * dx, nz * dx); }
    double cellVolume() const { return dx * dx * dx; }
};

// Σ v over the cells that touch a wall (a side whose axis is not periodic), each cell once:
// where a drop that met the box leaves its film.
inline double sumOverWallCells(const Grid& g, const std::array<bool, 3>& periodic,
                               const std::vector<double>& v) {
    const int n[3] = {g.nx, g.ny, g.nz};
    auto onWall = [&](int d, int i) { return !periodic[d] && (i == 0 || i == n[d] - 1); };
    double s = 0;
    for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i)
                if (onWall(0, i) || onWall(1, j) || onWall(2, k)) s += v[g.index(i, j, k)];
    return s;
}

// Σ v over the cells whose centre lies within r_i + Δx of one of the spheres (x_i, r_i), each
// cell once; periodic axes wrap. With α for v and a granule's particles: the liquid that still
// wets the granule, in its pores and in a cell-wide shell about it (the pores are smaller than
// a cell, so every cell inside the granule is within reach), and not the films a drop left on
// the box's walls away from it.
inline double sumNearSpheres(const Grid& g, const std::array<bool, 3>& periodic,
                             const std::vector<double>& v, const std::vector<Vec3>& x,
                             const std::vector<double>& r) {
    const int n[3] = {g.nx, g.ny, g.nz};
    std::vector<char> near(g.cells(), 0);
    for (std::size_t p = 0; p < x.size(); ++p) {
        const double reach = r[p] + g.dx;
        int lo[3], hi[3];
        for (int d = 0; d < 3; ++d) {
            const double u = (x[p][d] - g.origin[d]) / g.dx - 0.5; // in cell-centre units
            lo[d] = int(std::ceil(u - reach / g.dx));
            hi[d] = int(std::floor(u + reach / g.dx));
            if (!periodic[d]) lo[d] = std::max(lo[d], 0), hi[d] = std::min(hi[d], n[d] - 1);
        }
        for (int k = lo[2]; k <= hi[2]; ++k)
            for (int j = lo[1]; j <= hi[1]; ++j)
                for (int i = lo[0]; i <= hi[0]; ++i) {
                    // The distance to the sphere's own image of the cell, then the wrap.
                    const Vec3 c = g.cellCentre(i, j, k);
                    if (norm2(c - x[p]) > reach * reach) continue;
                    const int w[3] = {i, j, k};
                    int q[3];
                    for (int d = 0; d < 3; ++d) q[d] = ((w[d] % n[d]) + n[d]) % n[d];
                    near[g.index(q[0], q[1], q[2])] = 1;
                }
    }
    double s = 0;
    for (std::size_t c = 0; c < g.cells(); ++c)
        if (near[c]) s += v[c];
    return s;
}

// Trilinear interpolation weights from the eight cell centres around p (clamped at the
// boundary so the field is continuous everywhere: a cell-constant value would make the
// capillary distance h_c jump, MODEL.md §2). The same weights spread forces back (eq. 13).
struct TrilinearStencil {
    std::size_t cell[8];
    double weight[8];
};

inline TrilinearStencil trilinearStencil(const Grid& g, const Vec3& p) {
    TrilinearStencil s;
    int lo[3];
    double f[3];
    const int n[3] = {g.nx, g.ny, g.nz};
    for (int c = 0; c < 3; ++c) {
        double u = (p[c] - g.origin[c]) / g.dx - 0.5;
        u = std::clamp(u, 0.0, double(n[c] - 1));
        int i = std::min(int(std::floor(u)), std::max(n[c] - 2, 0));
        lo[c] = i;
        f[c] = n[c] > 1 ? u - i : 0.0;
    }
    int m = 0;
    for (int dk = 0; dk < 2; ++dk)
        for (int dj = 0; dj < 2; ++dj)
            for (int di = 0; di < 2; ++di, ++m) {
                int i = std::min(lo[0] + di, g.nx - 1), j = std::min(lo[1] + dj, g.ny - 1),
                    k = std::min(lo[2] + dk, g.nz - 1);
                s.cell[m] = g.index(i, j, k);
                s.weight[m] =
                    (di ? f[0] : 1 - f[0]) * (dj ? f[1] : 1 - f[1]) * (dk ? f[2] : 1 - f[2]);
            }
    return s;
}

inline double interpolate(const Grid& g, const std::vector<double>& field, const Vec3& p) {
    auto s = trilinearStencil(g, p);
    double v = 0.0;
    for (int m = 0; m < 8; ++m) v += s.weight[m] * field[s.cell[m]];
    return v;
}

// Read access to a cell-centred liquid fraction alpha, as the DEM's wet/dry cohesion sees it.
struct LiquidFractionView {
    const Grid* grid = nullptr;
    const std::vector<double>* alpha = nullptr;
    bool present() const { return grid && alpha; }
    double at(const Vec3& p) const { return interpolate(*grid, *alpha, p); }
};

} // namespace granula
