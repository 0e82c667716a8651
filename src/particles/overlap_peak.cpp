#include "particles/overlap_peak.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace granula {

OverlapPeak largestOverlap(const Particles& p, const std::vector<Wall>& walls) {
    OverlapPeak peak;
    const std::size_t n = p.size();
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3& xi = p.position[i];
        const double ri = p.radius[i];
        for (std::size_t j = i + 1; j < n; ++j) {
            const Vec3 d = p.position[j] - xi;
            const double reach = ri + p.radius[j];
            if (dot(d, d) >= reach * reach) continue;
            const double dist = norm(d), overlap = reach - dist;
            const double measure = overlap / std::min(ri, p.radius[j]);
            if (measure > peak.overRadius) // the contact point: mid-overlap on the line
                peak = {measure, i, j, -1,
                        xi + ((ri - 0.5 * overlap) / std::max(dist, 1e-300)) * d};
        }
        for (std::size_t w = 0; w < walls.size(); ++w) {
            const double dist = dot(xi - walls[w].point, walls[w].normal);
            const double overlap = ri - dist;
            if (overlap > 0 && overlap / ri > peak.overRadius)
                peak = {overlap / ri, i, 0, int(w), xi - dist * walls[w].normal};
        }
    }
    return peak;
}

std::string describeOverlap(const OverlapPeak& peak, const Particles& p,
                            const std::vector<Wall>& walls) {
    const Vec3& x = peak.position;
    const std::string at = fmt::format("at ({:.4g}, {:.4g}, {:.4g}) m", x.x, x.y, x.z);
    if (peak.overRadius <= 0) return "no overlap found";
    if (peak.wall < 0)
        return fmt::format("between particles {} and {} {}", p.id[peak.i], p.id[peak.j], at);
    const Wall& w = walls[std::size_t(peak.wall)];
    return fmt::format("of particle {} with the wall through ({:.4g}, {:.4g}, {:.4g}) m, normal "
                       "({:g}, {:g}, {:g}), {}",
                       p.id[peak.i], w.point.x, w.point.y, w.point.z, w.normal.x, w.normal.y,
                       w.normal.z, at);
}

} // namespace granula
