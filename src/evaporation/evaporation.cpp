#include "evaporation/evaporation.hpp"

#include "fluid/curvature.hpp"
#include "fluid/face_field.hpp"
#include "fluid/plic.hpp"

#include <algorithm>
#include <cmath>

namespace granula {

EvaporationStats applyEvaporation(const Grid& g, std::vector<double>& alpha,
                                  const std::vector<double>& kappa,
                                  const std::vector<std::uint8_t>& hasKappa,
                                  const EvaporationParams& p, double dt, double fallbackCurvature) {
    EvaporationWorkspace work;
    return applyEvaporation(g, alpha, kappa, hasKappa, p, dt, fallbackCurvature, work);
}

EvaporationStats applyEvaporation(const Grid& g, std::vector<double>& alpha,
                                  const std::vector<double>& kappa,
                                  const std::vector<std::uint8_t>& hasKappa,
                                  const EvaporationParams& p, double dt, double fallbackCurvature,
                                  EvaporationWorkspace& work) {
    EvaporationStats st;
    const double dc = p.surfaceVapour - p.ambientVapour;
    if (dc <= 0 || p.diffusion <= 0) return st;
    const double rate = 0.5 * p.diffusion * dc / p.liquidDensity; // × κ |∇α|
    const double dx = g.dx;
    const int n[3] = {g.nx, g.ny, g.nz};
    const std::size_t N = g.cells();
    const std::ptrdiff_t stride[3] = {1, std::ptrdiff_t(g.nx), std::ptrdiff_t(g.nx) * g.ny};
    // Curvature of a cell, or the mean of its neighbours' where it has none (a full cell).
    auto kappaNear = [&](int i, int j, int k) {
        const std::size_t c = g.index(i, j, k);
        if (hasKappa[c]) return kappa[c];
        double s = 0;
        int m = 0;
        for (int r = std::max(k - 1, 0); r <= std::min(k + 1, g.nz - 1); ++r)
            for (int q = std::max(j - 1, 0); q <= std::min(j + 1, g.ny - 1); ++q)
                for (int a = std::max(i - 1, 0); a <= std::min(i + 1, g.nx - 1); ++a) {
                    const std::size_t nb = g.index(a, q, r);
                    if (hasKappa[nb]) s += kappa[nb], ++m;
                }
        return m ? s / m : fallbackCurvature;
    };
    for (int d = 0; d < 3; ++d) {
        work.amount[d].assign(N, 0.0);
        work.fromThis[d].resize(N);
    }
    work.demand.resize(N);
    work.extra.resize(N);
    // Sinks per face (in α units of a cell), computed from α before any cell changes so that
    // the loop order does not matter. Each face's liquid is taken from the emptier of its two
    // cells while that one has liquid (the outermost liquid: the surface lies there), the rest
    // from the other one. The face between c and c + e_d is stored at c.
#pragma omp parallel for collapse(2) schedule(static) if (N > kParallelCells)
    for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i) {
                const int idx[3] = {i, j, k};
                const std::size_t c = g.index(i, j, k);
                const double a = alpha[c];
                for (int d = 0; d < 3; ++d) {
                    if (idx[d] + 1 >= n[d]) continue;
                    int nb[3] = {i, j, k};
                    nb[d] += 1;
                    const std::size_t cn = c + stride[d];
                    const double b = alpha[cn];
                    const double jump = std::abs(b - a);
                    if (jump <= kAlphaEps) continue;
                    const double kf = 0.5 * (kappaNear(i, j, k) + kappaNear(nb[0], nb[1], nb[2]));
                    if (kf <= 0) continue; // never adds liquid
                    // A face normal to d carries |Δα| Δx²: summed over the three directions
                    // that is ∫|n|₁ dA, so divide by |n|₁ of the local normal for the area.
                    const bool lowIsThis = a <= b;
                    const std::size_t lo = lowIsThis ? c : cn, hi = lowIsThis ? cn : c;
                    const std::size_t primary = alpha[lo] > kAlphaEps ? lo : hi;
                    const int* P = (primary == c) ? idx : nb;
                    const Vec3 nrm = youngsNormal(g, alpha, P[0], P[1], P[2]);
                    const double l1 = std::abs(nrm.x) + std::abs(nrm.y) + std::abs(nrm.z);
                    const double area = jump * dx * dx / std::max(l1, 1.0);
                    work.amount[d][c] = rate * kf * area / g.cellVolume() * dt;
                    work.fromThis[d][c] = primary == c;
                }
            }
    // A cell's share of the faces it supplies first (demand) or second (extra), summed in the
    // order of a serial sweep over the faces (cell by cell, +x, +y, +z): the faces below it
    // along z, y, x, then its own three. So the sums do not depend on the thread count.
    // share(amount, primary): what the face, supplied first by `primary`, asks of this cell.
    auto gather = [&](std::vector<double>& out, bool first, auto&& share) {
#pragma omp parallel for collapse(2) schedule(static) if (N > kParallelCells)
        for (int k = 0; k < g.nz; ++k)
            for (int j = 0; j < g.ny; ++j)
                for (int i = 0; i < g.nx; ++i) {
                    const int idx[3] = {i, j, k};
                    const std::size_t c = g.index(i, j, k);
                    double s = 0.0;
                    for (int d = 2; d >= 0; --d) {
                        if (idx[d] == 0) continue;
                        const std::size_t m = c - stride[d]; // the face between m and c
                        const double amount = work.amount[d][m];
                        if (amount != 0.0 && bool(work.fromThis[d][m]) != first)
                            s += share(amount, first ? c : m);
                    }
                    for (int d = 0; d < 3; ++d) {
                        const double amount = work.amount[d][c]; // between c and c + e_d
                        if (amount != 0.0 && bool(work.fromThis[d][c]) == first)
                            s += share(amount, first ? c : c + stride[d]);
                    }
                    out[c] = s;
                }
    };
    gather(work.demand, true, [](double amount, std::size_t) { return amount; });
    // What a primary cell cannot supply passes to the face's other cell.
    gather(work.extra, false, [&](double amount, std::size_t primary) {
        const double demand = work.demand[primary], held = alpha[primary];
        const double served = demand > held ? held / demand : 1.0;
        return served < 1.0 ? amount * (1.0 - served) : 0.0;
    });
    for (std::size_t c = 0; c < N; ++c) {
        const double want = std::min(work.demand[c], alpha[c]) + work.extra[c];
        if (want <= 0) continue;
        const double take = std::min(want, alpha[c]);
        if (take < want) ++st.limited;
        alpha[c] -= take;
        st.volumeRemoved += take * g.cellVolume();
        ++st.cells;
    }
    return st;
}

} // namespace granula
