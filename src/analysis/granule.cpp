#include "analysis/granule.hpp"

#include "analysis/convex_hull.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <unordered_map>

namespace granula {

namespace {

constexpr double kTouch = 1.0 + 1e-9; // touching spheres (lattices) count as in contact

// Centre of the lens of two overlapping spheres at distance d: on the plane of their
// intersection circle, where each lens is taken out of the profiles.
Vec3 lensCentre(const Vec3& xi, const Vec3& xj, double ri, double rj, double d) {
    return xi + ((d * d + ri * ri - rj * rj) / (2.0 * d * d)) * (xj - xi);
}

// Calls f(i, j, d) for every pair within r_i + r_j (times kTouch), using a hash of cells.
template <class F>
void forEachContact(const std::vector<Vec3>& x, const std::vector<double>& r, F&& f) {
    if (x.empty()) return;
    const double h = 2.0 * *std::max_element(r.begin(), r.end()) * kTouch;
    auto key = [&](long i, long j, long k) {
        return (i * 73856093) ^ (j * 19349663) ^ (k * 83492791);
    };
    std::unordered_multimap<long, std::uint32_t> cells;
    cells.reserve(x.size());
    auto cell = [&](const Vec3& p, int c) { return long(std::floor(p[c] / h)); };
    for (std::uint32_t i = 0; i < x.size(); ++i)
        cells.emplace(key(cell(x[i], 0), cell(x[i], 1), cell(x[i], 2)), i);
    for (std::uint32_t i = 0; i < x.size(); ++i) {
        const long ci = cell(x[i], 0), cj = cell(x[i], 1), ck = cell(x[i], 2);
        // Two of the 27 neighbour cells can share a hash key: visit each key once, or their
        // particles would be counted twice.
        long keys[27];
        int nk = 0;
        for (long a = -1; a <= 1; ++a)
            for (long b = -1; b <= 1; ++b)
                for (long c = -1; c <= 1; ++c) keys[nk++] = key(ci + a, cj + b, ck + c);
        std::sort(keys, keys + nk);
        nk = int(std::unique(keys, keys + nk) - keys);
        for (int q = 0; q < nk; ++q) {
            auto range = cells.equal_range(keys[q]);
            for (auto it = range.first; it != range.second; ++it) {
                const std::uint32_t j = it->second;
                if (j <= i) continue;
                // Hash collisions can bring far cells: the distance test filters them.
                const double d = norm(x[i] - x[j]);
                if (d <= (r[i] + r[j]) * kTouch) f(i, j, d);
            }
        }
    }
}

// Of spheres of one density: weighted by r³.
Vec3 centreOfMass(const std::vector<Vec3>& x, const std::vector<double>& r) {
    Vec3 c;
    double mass = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        const double w = r[i] * r[i] * r[i];
        c += w * x[i];
        mass += w;
    }
    return c / mass;
}

// Of the centres, each counted once.
double radiusOfGyration(const std::vector<Vec3>& x, const Vec3& centre) {
    double rg2 = 0;
    for (const auto& p : x) {
        const double s = norm(p - centre);
        rg2 += s * s;
    }
    return std::sqrt(rg2 / double(x.size()));
}

} // namespace

double lensVolume(double a, double b, double d) {
    if (d >= a + b) return 0.0;
    const double small = std::min(a, b);
    if (d <= std::abs(a - b)) return 4.0 / 3.0 * std::numbers::pi * small * small * small;
    const double t = a + b - d;
    return std::numbers::pi * t * t *
           (d * d + 2 * d * b - 3 * b * b + 2 * d * a + 6 * a * b - 3 * a * a) / (12.0 * d);
}

double sphereInBallVolume(double r, double s, double R) {
    const double v = 4.0 / 3.0 * std::numbers::pi * r * r * r;
    if (s + r <= R) return v;
    if (s >= R + r) return 0.0;
    return lensVolume(r, R, s);
}

std::vector<std::uint32_t> largestCluster(const std::vector<Vec3>& x,
                                          const std::vector<double>& r) {
    std::vector<std::uint32_t> parent(x.size());
    std::iota(parent.begin(), parent.end(), 0u);
    auto find = [&](std::uint32_t i) {
        while (parent[i] != i) i = parent[i] = parent[parent[i]];
        return i;
    };
    forEachContact(x, r, [&](std::uint32_t i, std::uint32_t j, double) {
        const auto a = find(i), b = find(j);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
    });
    std::vector<std::uint32_t> size(x.size(), 0);
    for (std::uint32_t i = 0; i < x.size(); ++i) ++size[find(i)];
    const auto root = std::uint32_t(std::max_element(size.begin(), size.end()) - size.begin());
    std::vector<std::uint32_t> out;
    for (std::uint32_t i = 0; i < x.size(); ++i)
        if (find(i) == root) out.push_back(i);
    return out;
}

double granuleRadiusOfGyration(const std::vector<Vec3>& xAll, const std::vector<double>& rAll) {
    if (xAll.empty()) return 0.0;
    std::vector<Vec3> x;
    std::vector<double> r;
    for (auto i : largestCluster(xAll, rAll)) x.push_back(xAll[i]), r.push_back(rAll[i]);
    return clusterRadiusOfGyration(x, r);
}

double clusterRadiusOfGyration(const std::vector<Vec3>& x, const std::vector<double>& r) {
    return x.empty() ? 0.0 : radiusOfGyration(x, centreOfMass(x, r));
}

double unionVolume(const std::vector<Vec3>& x, const std::vector<double>& r) {
    double v = 0.0;
    for (double ri : r) v += 4.0 / 3.0 * std::numbers::pi * ri * ri * ri;
    forEachContact(
        x, r, [&](std::uint32_t i, std::uint32_t j, double d) { v -= lensVolume(r[i], r[j], d); });
    return v;
}

GranuleMeasures measureGranule(const std::vector<Vec3>& xAll, const std::vector<double>& rAll) {
    GranuleMeasures m;
    m.particles = xAll.size();
    if (xAll.empty()) return m;
    const auto idx = largestCluster(xAll, rAll);
    std::vector<Vec3> x;
    std::vector<double> r;
    for (auto i : idx) x.push_back(xAll[i]), r.push_back(rAll[i]);
    m.granule = x.size();
    m.strays = m.particles - m.granule;

    m.centreOfMass = centreOfMass(x, r);
    m.radiusOfGyration = radiusOfGyration(x, m.centreOfMass);
    m.lower = m.upper = x[0];
    for (std::size_t i = 0; i < x.size(); ++i) {
        for (int d = 0; d < 3; ++d) {
            m.lower[d] = std::min(m.lower[d], x[i][d] - r[i]);
            m.upper[d] = std::max(m.upper[d], x[i][d] + r[i]);
        }
        m.outerRadius = std::max(m.outerRadius, norm(x[i] - m.centreOfMass) + r[i]);
    }

    long contacts = 0;
    double lensInside = 0;
    m.solidVolume = 0;
    for (double ri : r) m.solidVolume += 4.0 / 3.0 * std::numbers::pi * ri * ri * ri;
    std::vector<std::pair<Vec3, double>> lenses; // contact point, lens volume
    forEachContact(x, r, [&](std::uint32_t i, std::uint32_t j, double d) {
        ++contacts;
        const double lens = lensVolume(r[i], r[j], d);
        m.solidVolume -= lens;
        lenses.push_back({lensCentre(x[i], x[j], r[i], r[j], d), lens});
    });
    m.meanCoordination = 2.0 * double(contacts) / double(x.size());

    const double rMean = std::accumulate(r.begin(), r.end(), 0.0) / double(r.size());
    if (x.size() >= 4) {
        try {
            m.hullVolume = sphereHullVolume(x, rMean);
        } catch (const std::exception&) {
            m.hullVolume = 0; // a flat or tiny cluster has no hull volume
        }
    }
    if (m.hullVolume > 0) {
        m.packingDensityHull = m.solidVolume / m.hullVolume;
        m.equivalentRadius = std::cbrt(3.0 * m.hullVolume / (4.0 * std::numbers::pi));
        double inside = 0;
        for (std::size_t i = 0; i < x.size(); ++i)
            inside += sphereInBallVolume(r[i], norm(x[i] - m.centreOfMass), m.equivalentRadius);
        for (const auto& [p, lens] : lenses)
            if (norm(p - m.centreOfMass) < m.equivalentRadius) lensInside += lens;
        m.packingDensityEquivalentSphere =
            (inside - lensInside) /
            (4.0 / 3.0 * std::numbers::pi * std::pow(m.equivalentRadius, 3));
    }
    return m;
}

std::vector<RadialBin> radialProfile(const std::vector<Vec3>& x, const std::vector<double>& r,
                                     const Vec3& centre, double width, double maxRadius) {
    const int n = std::max(1, int(std::ceil(maxRadius / width)));
    std::vector<RadialBin> bins(n);
    std::vector<double> inBall(n + 1, 0.0); // solid inside radius k*width
    for (std::size_t i = 0; i < x.size(); ++i) {
        const double s = norm(x[i] - centre);
        for (int k = 1; k <= n; ++k) inBall[k] += sphereInBallVolume(r[i], s, k * width);
    }
    // Overlaps are counted once: each lens is taken out of the balls that hold its contact
    // point (with overlaps of a quarter radius they are several per cent of the solid).
    forEachContact(x, r, [&](std::uint32_t i, std::uint32_t j, double d) {
        const double s = norm(lensCentre(x[i], x[j], r[i], r[j], d) - centre);
        const double lens = lensVolume(r[i], r[j], d);
        for (int k = 1; k <= n; ++k)
            if (s < k * width) inBall[k] -= lens;
    });
    for (int k = 0; k < n; ++k) {
        bins[k].inner = k * width;
        bins[k].outer = (k + 1) * width;
        const double shell = 4.0 / 3.0 * std::numbers::pi *
                             (std::pow(bins[k].outer, 3) - std::pow(bins[k].inner, 3));
        bins[k].solidFraction = (inBall[k + 1] - inBall[k]) / shell;
    }
    return bins;
}

BoxClearance boxClearance(const GranuleMeasures& m, const Vec3& boxMin, const Vec3& boxMax) {
    static const char* names[6] = {"x-", "x+", "y-", "y+", "z-", "z+"};
    BoxClearance c{std::numeric_limits<double>::infinity(), ""};
    for (int d = 0; d < 3; ++d) {
        const double gaps[2] = {m.lower[d] - boxMin[d], boxMax[d] - m.upper[d]};
        for (int s = 0; s < 2; ++s)
            if (gaps[s] < c.gap) c = {gaps[s], names[2 * d + s]};
    }
    return c;
}

} // namespace granula
