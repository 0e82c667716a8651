#include "particles/overlap_peak.hpp"

#include "particles/neighbor_list.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace granula {

OverlapPeak largestOverlap(const Particles& p, const std::vector<Wall>& walls) {
    OverlapPeak peak;
    // The pairs of a list built afresh from the positions now (no skin): the run's own list
    // may be stale after the step that blew up. Non-finite positions have no pairs.
    NeighborList list;
    try {
        list.build(p);
    } catch (const std::runtime_error&) {
        list.offset.assign(p.size() + 1, 0);
    }
    for (std::size_t i = 0; i < p.size(); ++i) {
        const Vec3& xi = p.position[i];
        const double ri = p.radius[i];
        for (std::uint32_t m = list.offset[i]; m < list.offset[i + 1]; ++m) {
            const std::size_t j = list.neighbor[m];
            const Vec3 d = p.position[j] - xi;
            const double dist = norm(d), overlap = ri + p.radius[j] - dist;
            const double measure = overlap / std::min(ri, p.radius[j]);
            if (overlap > 0 && measure > peak.overRadius) // contact point: mid-overlap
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

std::string describeOverlapBlowUp(double reported, const OverlapPeak& peak, const Particles& p,
                                  const std::vector<Wall>& walls) {
    const std::string head = fmt::format("an overlap reached {:.3g} radii", reported);
    if (peak.overRadius <= 0)
        return head +
               " at the last force evaluation; in the current positions no particles overlap";
    if (std::abs(peak.overRadius - reported) <= 1e-6 * reported)
        return head + ", " + describeOverlap(peak, p, walls);
    return fmt::format("{} at the last force evaluation; in the current positions the largest is "
                       "{:.3g} radii, {}",
                       head, peak.overRadius, describeOverlap(peak, p, walls));
}

std::string describeNonFiniteParticle(const Particles& p) {
    for (std::size_t i = 0; i < p.size(); ++i) {
        const Vec3 &x = p.position[i], &v = p.velocity[i];
        if (std::isfinite(dot(x, x)) && std::isfinite(dot(v, v))) continue;
        return fmt::format("particle {} (position ({:.4g}, {:.4g}, {:.4g}) m, velocity ({:.4g}, "
                           "{:.4g}, {:.4g}) m/s)",
                           p.id[i], x.x, x.y, x.z, v.x, v.y, v.z);
    }
    return "";
}

} // namespace granula
