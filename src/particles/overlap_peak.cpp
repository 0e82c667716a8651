#include "particles/overlap_peak.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

namespace granula {

OverlapPeak largestOverlap(const Particles& p, const std::vector<Wall>& walls) {
    OverlapPeak peak;
    const std::size_t n = p.size();
    if (n == 0) return peak;
    // Pairs through a sorted cell list (cells of the largest diameter, at most ~n of them
    // along the box's widest side), so that a large DEM run does not wait O(N²) for its
    // message. Non-finite positions have no pairs.
    double rmax = 0;
    Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for (std::size_t i = 0; i < n; ++i) {
        rmax = std::max(rmax, p.radius[i]);
        for (int k = 0; k < 3; ++k)
            if (std::isfinite(p.position[i][k]))
                lo[k] = std::min(lo[k], p.position[i][k]),
                hi[k] = std::max(hi[k], p.position[i][k]);
    }
    // Cells of the largest diameter, every overlapping pair within one cell of each other.
    // Indices are clamped to what the packed key holds: a particle thrown far away shares the
    // last cell with the others out there, which only adds candidates, never hides a pair.
    const double width = 2 * rmax > 0 ? 2 * rmax : 1.0;
    constexpr double kLast = double((std::int64_t(1) << 21) - 2);
    auto cellOf = [&](const Vec3& x, int k) {
        const double u = (x[k] - lo[k]) / width;
        return std::int64_t(u >= 0 ? std::min(u, kLast) : 0.0); // NaN (inf - inf) -> 0
    };
    auto key = [](std::int64_t a, std::int64_t b, std::int64_t c) {
        return (a << 42) | (b << 21) | c;
    };
    std::vector<std::pair<std::int64_t, std::size_t>> cells;
    cells.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3& x = p.position[i];
        if (std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z))
            cells.push_back({key(cellOf(x, 0), cellOf(x, 1), cellOf(x, 2)), i});
    }
    std::sort(cells.begin(), cells.end());
    auto consider = [&](std::size_t i, std::size_t j) {
        const Vec3& xi = p.position[i];
        const double ri = p.radius[i];
        const Vec3 d = p.position[j] - xi;
        const double reach = ri + p.radius[j];
        if (dot(d, d) >= reach * reach) return;
        const double dist = norm(d), overlap = reach - dist;
        const double measure = overlap / std::min(ri, p.radius[j]);
        if (measure > peak.overRadius) // the contact point: mid-overlap on the line
            peak = {measure, std::min(i, j), std::max(i, j), -1,
                    xi + ((ri - 0.5 * overlap) / std::max(dist, 1e-300)) * d};
    };
    for (const auto& [k, i] : cells) {
        const Vec3& x = p.position[i];
        const std::int64_t a = cellOf(x, 0), b = cellOf(x, 1), c = cellOf(x, 2);
        for (std::int64_t da = -1; da <= 1; ++da)
            for (std::int64_t db = -1; db <= 1; ++db)
                for (std::int64_t dc = -1; dc <= 1; ++dc) {
                    if (a + da < 0 || b + db < 0 || c + dc < 0) continue;
                    const std::int64_t want = key(a + da, b + db, c + dc);
                    auto it = std::lower_bound(cells.begin(), cells.end(),
                                               std::pair<std::int64_t, std::size_t>{want, 0});
                    for (; it != cells.end() && it->first == want; ++it)
                        if (it->second > i) consider(i, it->second);
                }
    }
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t w = 0; w < walls.size(); ++w) {
            const Vec3& xi = p.position[i];
            const double dist = dot(xi - walls[w].point, walls[w].normal);
            const double overlap = p.radius[i] - dist;
            if (overlap > 0 && overlap / p.radius[i] > peak.overRadius)
                peak = {overlap / p.radius[i], i, 0, int(w), xi - dist * walls[w].normal};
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
