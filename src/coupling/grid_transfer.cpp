#include "coupling/grid_transfer.hpp"

#include <algorithm>
#include <array>

namespace granula {

namespace {
bool isZero(const Vec3& f) {
    return f.x == 0.0 && f.y == 0.0 && f.z == 0.0;
}

} // namespace

TrilinearStencil transferStencil(const Grid& g, const Vec3& x, const std::vector<double>* liquid) {
    TrilinearStencil s = trilinearStencil(g, x);
    if (liquid) {
        double sum = 0.0;
        for (int m = 0; m < 8; ++m) sum += s.weight[m] * (*liquid)[s.cell[m]];
        if (sum > 1e-12)
            for (int m = 0; m < 8; ++m) s.weight[m] *= (*liquid)[s.cell[m]] / sum;
    }
    return s;
}

void spreadReaction(const Grid& g, const std::vector<Vec3>& position,
                    const std::vector<Vec3>& force, std::vector<Vec3>& forceDensity,
                    const std::vector<double>* liquid) {
    if (forceDensity.size() != g.cells()) forceDensity.assign(g.cells(), Vec3{});
    const double invV = 1.0 / g.cellVolume();
    for (std::size_t i = 0; i < position.size(); ++i) {
        // Most particles of a drop sit inside the liquid, where no coupling force acts.
        if (isZero(force[i])) continue;
        const TrilinearStencil s = transferStencil(g, position[i], liquid);
        const Vec3 f = -invV * force[i];
        for (int m = 0; m < 8; ++m) forceDensity[s.cell[m]] += s.weight[m] * f;
    }
}

void spreadReactionSmoothed(const Grid& g, const std::vector<Vec3>& position,
                            const std::vector<Vec3>& force, std::vector<Vec3>& forceDensity,
                            const std::vector<double>& liquid) {
    if (forceDensity.size() != g.cells()) forceDensity.assign(g.cells(), Vec3{});
    const double invV = 1.0 / g.cellVolume();
    const std::size_t plane = std::size_t(g.nx) * g.ny;
    std::array<std::size_t, 8 * 27> cell;
    std::array<double, 8 * 27> weight;
    for (std::size_t i = 0; i < position.size(); ++i) {
        if (isZero(force[i])) continue;
        const TrilinearStencil s = trilinearStencil(g, position[i]);
        int n = 0;
        double sum = 0.0;
        for (int m = 0; m < 8; ++m) {
            const int ci = int(s.cell[m] % g.nx), cj = int(s.cell[m] / g.nx % g.ny),
                      ck = int(s.cell[m] / plane);
            const double share = s.weight[m] / 27.0;
            for (int dk = -1; dk <= 1; ++dk)
                for (int dj = -1; dj <= 1; ++dj)
                    for (int di = -1; di <= 1; ++di, ++n) {
                        cell[n] = g.index(std::clamp(ci + di, 0, g.nx - 1),
                                          std::clamp(cj + dj, 0, g.ny - 1),
                                          std::clamp(ck + dk, 0, g.nz - 1));
                        weight[n] = share * liquid[cell[n]];
                        sum += weight[n];
                    }
        }
        const Vec3 f = -invV * force[i];
        if (sum > 1e-12) {
            const double scale = 1.0 / sum;
            for (int q = 0; q < n; ++q) forceDensity[cell[q]] += (weight[q] * scale) * f;
        } else {
            for (int m = 0; m < 8; ++m) forceDensity[s.cell[m]] += s.weight[m] * f;
        }
    }
}

void spreadDrag(const Grid& g, const std::vector<Vec3>& position,
                const std::vector<double>& coefficient, const std::vector<Vec3>& velocity,
                std::vector<double>& dragCoefficient, std::vector<Vec3>& dragSource,
                const std::vector<double>* liquid) {
    if (dragCoefficient.size() != g.cells()) dragCoefficient.assign(g.cells(), 0.0);
    if (dragSource.size() != g.cells()) dragSource.assign(g.cells(), Vec3{});
    const double invV = 1.0 / g.cellVolume();
    for (std::size_t i = 0; i < position.size(); ++i) {
        if (coefficient[i] == 0.0) continue;
        const TrilinearStencil s = transferStencil(g, position[i], liquid);
        const double k = invV * coefficient[i];
        for (int m = 0; m < 8; ++m) {
            dragCoefficient[s.cell[m]] += s.weight[m] * k;
            dragSource[s.cell[m]] += (s.weight[m] * k) * velocity[i];
        }
    }
}

} // namespace granula
