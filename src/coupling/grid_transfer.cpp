#include "coupling/grid_transfer.hpp"

namespace granula {

namespace {
bool isZero(const Vec3& f) {
    return f.x == 0.0 && f.y == 0.0 && f.z == 0.0;
}
} // namespace

void spreadReaction(const Grid& g, const std::vector<Vec3>& position,
                    const std::vector<Vec3>& force, std::vector<Vec3>& forceDensity,
                    const std::vector<double>* liquid) {
    if (forceDensity.size() != g.cells()) forceDensity.assign(g.cells(), Vec3{});
    const double invV = 1.0 / g.cellVolume();
    for (std::size_t i = 0; i < position.size(); ++i) {
        // Most particles of a drop sit inside the liquid, where no coupling force acts.
        if (isZero(force[i])) continue;
        TrilinearStencil s = trilinearStencil(g, position[i]);
        if (liquid) {
            double sum = 0.0;
            for (int m = 0; m < 8; ++m) sum += s.weight[m] * (*liquid)[s.cell[m]];
            if (sum > 1e-12)
                for (int m = 0; m < 8; ++m) s.weight[m] *= (*liquid)[s.cell[m]] / sum;
        }
        const Vec3 f = -invV * force[i];
        for (int m = 0; m < 8; ++m) forceDensity[s.cell[m]] += s.weight[m] * f;
    }
}

} // namespace granula
