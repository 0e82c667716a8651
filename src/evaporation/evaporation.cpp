#include "evaporation/evaporation.hpp"

#include "fluid/curvature.hpp"
#include "fluid/plic.hpp"

#include <algorithm>
#include <cmath>

namespace granula {

EvaporationStats applyEvaporation(const Grid& g, std::vector<double>& alpha,
                                  const std::vector<double>& kappa,
                                  const std::vector<std::uint8_t>& hasKappa,
                                  const EvaporationParams& p, double dt, double fallbackCurvature) {
    EvaporationStats st;
    const double dc = p.surfaceVapour - p.ambientVapour;
    if (dc <= 0 || p.diffusion <= 0) return st;
    const double rate = 0.5 * p.diffusion * dc / p.liquidDensity; // × κ |∇α|
    const double dx = g.dx;
    const int n[3] = {g.nx, g.ny, g.nz};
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
    // Sinks per face (in α units of a cell), computed from α before any cell changes so that
    // the loop order does not matter. Each face's liquid is taken from the emptier of its two
    // cells while that one has liquid (the outermost liquid: the surface lies there), the rest
    // from the other one.
    struct FaceSink {
        std::size_t primary, secondary;
        double amount;
    };
    std::vector<FaceSink> faces;
    std::vector<double> demand(g.cells(), 0.0);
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
                    const std::size_t cn = g.index(nb[0], nb[1], nb[2]);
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
                    const double amount = rate * kf * area / g.cellVolume() * dt;
                    faces.push_back({primary, primary == lo ? hi : lo, amount});
                    demand[primary] += amount;
                }
            }
    // What a primary cell cannot supply passes to the face's other cell.
    std::vector<double> extra(g.cells(), 0.0);
    for (const auto& f : faces) {
        const double served =
            demand[f.primary] > alpha[f.primary] ? alpha[f.primary] / demand[f.primary] : 1.0;
        if (served < 1.0) extra[f.secondary] += f.amount * (1.0 - served);
    }
    for (std::size_t c = 0; c < g.cells(); ++c) {
        const double want = std::min(demand[c], alpha[c]) + extra[c];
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
