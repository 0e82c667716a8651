#include "coupling/grid_transfer.hpp"

namespace granula {

namespace {} // namespace

namespace {
// What the liquid weighting renormalises by: α interpolated at x.
double liquidSum(const TrilinearStencil& s, const std::vector<double>& liquid) {
    double sum = 0.0;
    for (int m = 0; m < 8; ++m) sum += s.weight[m] * liquid[s.cell[m]];
    return sum;
}
constexpr double kNoLiquid = 1e-12;
} // namespace

bool hasLiquidAbout(const Grid& g, const Vec3& x, const std::vector<double>& liquid) {
    return liquidSum(trilinearStencil(g, x), liquid) > kNoLiquid;
}

TrilinearStencil transferStencil(const Grid& g, const Vec3& x, const std::vector<double>* liquid) {
    TrilinearStencil s = trilinearStencil(g, x);
    if (liquid) {
        const double sum = liquidSum(s, *liquid);
        if (sum > kNoLiquid)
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
