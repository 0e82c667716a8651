#include "evaporation/evaporation.hpp"

#include "fluid/curvature.hpp"
#include "fluid/plic.hpp"

#include <algorithm>

namespace granula {

EvaporationStats applyEvaporation(const Grid& g, std::vector<double>& alpha,
                                  const std::vector<double>& kappa,
                                  const std::vector<std::uint8_t>& hasKappa,
                                  const EvaporationParams& p, double dt, double fallbackCurvature) {
    EvaporationStats st;
    const double dc = p.surfaceVapour - p.ambientVapour;
    if (dc <= 0 || p.diffusion <= 0) return st;
    const double rate = 0.5 * p.diffusion * dc / p.liquidDensity; // × κ |∇α|
    const double dx = g.dx, V = g.cellVolume();
    // The planes are reconstructed from α before any cell changes, so the sink of a cell does
    // not depend on the order of the loop.
    std::vector<std::pair<std::size_t, double>> sink;
    for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i) {
                const std::size_t c = g.index(i, j, k);
                if (!isInterfaceCell(alpha[c])) continue;
                const double kc = hasKappa[c] ? kappa[c] : fallbackCurvature;
                if (kc <= 0) continue;
                const InterfacePlane pl = reconstructPlane(g, alpha, i, j, k);
                const double area =
                    cutPolygon(pl, g.origin + Vec3(i * dx, j * dx, k * dx), dx).area;
                if (area <= 0) continue;
                sink.push_back({c, rate * kc * area / V * dt});
            }
    for (const auto& [c, d] : sink) {
        const double take = std::min(d, alpha[c]);
        if (take < d) ++st.limited;
        alpha[c] -= take;
        st.volumeRemoved += take * V;
        ++st.cells;
    }
    return st;
}

} // namespace granula
