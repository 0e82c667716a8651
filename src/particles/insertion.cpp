#include "particles/insertion.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>

namespace granula {

std::size_t particleCountFor(double R, double r, double solidFraction) {
    return std::size_t(std::llround(solidFraction * (R * R * R) / (r * r * r)));
}

static std::uint64_t spreadBits(std::uint64_t v) {
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffULL;
    v = (v | v << 16) & 0x1f0000ff0000ffULL;
    v = (v | v << 8) & 0x100f00f00f00f00fULL;
    v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
    v = (v | v << 2) & 0x1249249249249249ULL;
    return v;
}

std::vector<std::size_t> spaceFillingOrder(const std::vector<Vec3>& x, const Vec3& lo,
                                           double extent) {
    const std::size_t count = x.size();
    std::vector<std::uint64_t> key(count);
    for (std::size_t i = 0; i < count; ++i) {
        Vec3 u = (x[i] - lo) / extent;
        auto q = [](double s) { return std::uint64_t(std::clamp(s, 0.0, 1.0) * 2097151.0); };
        key[i] = spreadBits(q(u.x)) | spreadBits(q(u.y)) << 1 | spreadBits(q(u.z)) << 2;
    }
    std::vector<std::size_t> order(count);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return key[a] < key[b]; });
    return order;
}

InsertionResult insertInSphere(const Vec3& centre, double R, double r, std::size_t count,
                               std::uint64_t seed, bool centresOnly) {
    const double Rc = centresOnly ? R : R - r; // R - r keeps every sphere inside the container
    if (!(Rc > 0.0)) throw std::invalid_argument("insertion: particles larger than the container");
    // A background grid of cells of edge d/sqrt(3) holds at most one centre each, so an
    // overlap test looks at a fixed 5^3 neighbourhood and a free cell list drives sampling.
    const double d = 2.0 * r, h = d / std::sqrt(3.0);
    const int n = int(std::ceil(2.0 * Rc / h)) + 1;
    const Vec3 lo = centre - Vec3(Rc, Rc, Rc);
    std::vector<std::int32_t> owner(std::size_t(n) * n * n, -1);
    auto cellIndex = [&](int i, int j, int k) {
        return std::size_t(i) + std::size_t(n) * (j + std::size_t(n) * k);
    };

    std::mt19937_64 rng(seed);
    auto uniform = [&]() { return double(rng() >> 11) * 0x1.0p-53; };

    // Candidate cells: those that intersect the centre sphere. Sampling a point uniformly
    // inside a random free candidate cell is uniform over the free region (all cells are
    // equal in volume; points outside the sphere are rejected), and full cells drop out,
    // so the cost per placed sphere stays bounded as the packing fills.
    std::vector<std::uint32_t> free;
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                Vec3 c = lo + Vec3((i + 0.5) * h, (j + 0.5) * h, (k + 0.5) * h) - centre;
                if (norm(c) < Rc + h) free.push_back(std::uint32_t(cellIndex(i, j, k)));
            }
    std::vector<std::uint32_t> failures(owner.size(), 0);

    InsertionResult out;
    out.centres.reserve(count);
    const long maxAttempts = 200L * long(count) + 1000000L;
    while (out.centres.size() < count) {
        if (free.empty() || out.attempts > maxAttempts)
            throw std::runtime_error("insertion: could not place " + std::to_string(count) +
                                     " particles (placed " + std::to_string(out.centres.size()) +
                                     "); lower the solid fraction");
        ++out.attempts;
        const std::size_t slot = std::size_t(uniform() * free.size()) % free.size();
        const std::uint32_t cell = free[slot];
        const int ci = cell % n, cj = (cell / n) % n, ck = cell / (std::size_t(n) * n);
        const Vec3 p = lo + Vec3((ci + uniform()) * h, (cj + uniform()) * h, (ck + uniform()) * h);
        bool ok = norm2(p - centre) <= Rc * Rc;
        for (int dk = -2; ok && dk <= 2; ++dk)
            for (int dj = -2; ok && dj <= 2; ++dj)
                for (int di = -2; ok && di <= 2; ++di) {
                    const int i = ci + di, j = cj + dj, k = ck + dk;
                    if (i < 0 || j < 0 || k < 0 || i >= n || j >= n || k >= n) continue;
                    const std::int32_t o = owner[cellIndex(i, j, k)];
                    if (o >= 0 && norm2(out.centres[o] - p) < d * d) ok = false;
                }
        if (!ok) {
            // A cell that keeps rejecting is almost surely covered: retire it.
            if (++failures[cell] > 64) free[slot] = free.back(), free.pop_back();
            continue;
        }
        owner[cell] = std::int32_t(out.centres.size());
        out.centres.push_back(p);
        free[slot] = free.back();
        free.pop_back();
    }
    out.solidFraction = double(count) * r * r * r / (R * R * R);

    // Order along a Morton curve: contacts then mostly touch nearby memory.
    const auto order = spaceFillingOrder(out.centres, lo, 2.0 * Rc);
    std::vector<Vec3> sorted(count);
    for (std::size_t i = 0; i < count; ++i) sorted[i] = out.centres[order[i]];
    out.centres.swap(sorted);
    return out;
}

} // namespace granula
