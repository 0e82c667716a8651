#include "particles/neighbor_list.hpp"

#include "particles/particles.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granula {

// Fewer particles than this are not worth a parallel region.
constexpr std::size_t kParallelMin = 64;

bool NeighborList::needsRebuild(const Particles& p) const {
    const std::size_t n = p.size();
    if (positionAtBuild_.size() != n || builds_ == 0) return true;
    const double limit2 = 0.25 * skin_ * skin_;
    int beyondHalf = 0;
    const Vec3* x = p.position.data();
    const Vec3* x0 = positionAtBuild_.data();
#pragma omp parallel for schedule(static) reduction(| : beyondHalf) if (n >= kParallelMin)
    for (std::size_t i = 0; i < n; ++i)
        if (norm2(x[i] - x0[i]) > limit2) beyondHalf = 1;
    return beyondHalf != 0 && mustRebuild(p);
}

bool NeighborList::listed(std::uint32_t i, std::uint32_t j) const {
    return std::binary_search(neighbor.begin() + offset[i], neighbor.begin() + offset[i + 1], j);
}

bool NeighborList::mustRebuild(const Particles& p) const {
    const std::size_t n = p.size();
    if (positionAtBuild_.size() != n || builds_ == 0) return true;
    const Vec3* x = p.position.data();
    const Vec3* x0 = positionAtBuild_.data();
    const double* r = p.radius.data();
    const double half2 = 0.25 * skin_ * skin_;
    double most2 = 0;
    movers_.clear();
    for (std::size_t i = 0; i < n; ++i) {
        const double d2 = norm2(x[i] - x0[i]);
        if (!std::isfinite(d2)) return true; // rebuild: the build then reports it
        most2 = std::max(most2, d2);
        if (d2 > half2) movers_.push_back(std::uint32_t(i));
    }
    // Beyond this many movers the search would cost more than a rebuild saves.
    constexpr std::size_t kMostMovers = 128;
    if (movers_.size() > kMostMovers) return true;
    // An unlisted pair that touches now has d_i + d_j >= skin, so one of the two is a mover;
    // the other's position at the build lies within r_i + r_j + d_j <= 2 r_max + max d of the
    // mover's position now: m cells of the build around it (one while max d < skin).
    const double cellsOut = std::ceil((twoMaxRadius_ + std::sqrt(most2)) * cellInverse_);
    if (!(cellsOut <= 2.0)) return true;
    const int m = int(cellsOut);
    auto moved = [&](std::size_t j) { return std::sqrt(norm2(x[j] - x0[j])); };
    const int* nc = cellCount_;
    for (const std::uint32_t i : movers_) {
        const double di = moved(i);
        int c[3];
        for (int a = 0; a < 3; ++a)
            c[a] = std::min(nc[a] - 1, std::max(0, int((x[i][a] - cellOrigin_[a]) * cellInverse_)));
        for (int k = std::max(0, c[2] - m); k <= std::min(nc[2] - 1, c[2] + m); ++k)
            for (int jy = std::max(0, c[1] - m); jy <= std::min(nc[1] - 1, c[1] + m); ++jy)
                for (int ix = std::max(0, c[0] - m); ix <= std::min(nc[0] - 1, c[0] + m); ++ix) {
                    const std::size_t cell =
                        ix + std::size_t(nc[0]) * (jy + std::size_t(nc[1]) * k);
                    for (std::uint32_t s = cellStart_[cell]; s < cellStart_[cell + 1]; ++s) {
                        const std::uint32_t j = sorted_[s];
                        if (j == i) continue;
                        const double rs = r[i] + r[j];
                        if (norm2(x[i] - x[j]) >= rs * rs) continue; // not touching
                        if (di + moved(j) < skin_) continue;         // listed, by the skin
                        if (!listed(std::min(i, j), std::max(i, j))) return true;
                    }
                }
    }
    return false;
}

void NeighborList::build(const Particles& p) {
    const std::size_t n = p.size();
    const Vec3* x = p.position.data();
    const double* r = p.radius.data();

    // Keep the old list to carry contact state over.
    oldOffset_.swap(offset);
    oldNeighbor_.swap(neighbor);
    oldShear_.swap(shear);
    oldFlags_.swap(flags);

    // Bin particles into cubic cells of edge >= the largest cut-off.
    Vec3 lo = n ? x[0] : Vec3{}, hi = lo;
    for (std::size_t i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c)
            lo[c] = std::min(lo[c], x[i][c]), hi[c] = std::max(hi[c], x[i][c]);
    const double cutoff = 2.0 * p.maxRadius() + skin_;
    if (!(cutoff > 0.0) || !std::isfinite(hi.x - lo.x + hi.y - lo.y + hi.z - lo.z))
        throw std::runtime_error("neighbour list: particle positions are not finite");
    int* nc = cellCount_;
    for (int c = 0; c < 3; ++c)
        nc[c] = std::max(1, std::min(1024, int((hi[c] - lo[c]) / cutoff) + 1));
    const double inv = 1.0 / cutoff;
    cellOrigin_ = lo, cellInverse_ = inv, twoMaxRadius_ = 2.0 * p.maxRadius();
    const std::size_t ncell = std::size_t(nc[0]) * nc[1] * nc[2];
    cellStart_.assign(ncell + 1, 0);
    cellOf_.resize(n);
    sorted_.resize(n);
    auto cellCoord = [&](double v, int c) {
        return std::min(nc[c] - 1, std::max(0, int((v - lo[c]) * inv)));
    };
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t cell =
            cellCoord(x[i].x, 0) + nc[0] * (cellCoord(x[i].y, 1) + nc[1] * cellCoord(x[i].z, 2));
        cellOf_[i] = cell;
        ++cellStart_[cell + 1];
    }
    for (std::size_t c = 0; c < ncell; ++c) cellStart_[c + 1] += cellStart_[c];
    count_.assign(cellStart_.begin(), cellStart_.end() - 1);
    for (std::size_t i = 0; i < n; ++i) sorted_[count_[cellOf_[i]]++] = std::uint32_t(i);

    // The particles' positions and radii in cell order, so that the stencil reads them in runs.
    cellX_.resize(n), cellR_.resize(n);
    for (std::size_t s = 0; s < n; ++s) cellX_[s] = x[sorted_[s]], cellR_[s] = r[sorted_[s]];

    // One pass over the stencil: each thread lists its own contiguous range of particles into
    // its own buffer, then copies it into place. The list is the same on any thread count.
    offset.assign(n + 1, 0);
    auto visit = [&](std::size_t i, std::vector<std::uint32_t>& out) {
        const int ci = cellOf_[i] % nc[0], cj = (cellOf_[i] / nc[0]) % nc[1],
                  ck = cellOf_[i] / (nc[0] * nc[1]);
        const Vec3 xi = x[i];
        const double ri = r[i];
        for (int k = std::max(0, ck - 1); k <= std::min(nc[2] - 1, ck + 1); ++k)
            for (int j = std::max(0, cj - 1); j <= std::min(nc[1] - 1, cj + 1); ++j) {
                // The three cells along x are contiguous in cell order: one run.
                const std::size_t row = std::size_t(nc[0]) * (j + std::size_t(nc[1]) * k);
                const std::uint32_t
                    sBegin = cellStart_[row + std::size_t(std::max(0, ci - 1))],
                    sEnd = cellStart_[row + std::size_t(std::min(nc[0] - 1, ci + 1)) + 1];
                for (std::uint32_t s = sBegin; s < sEnd; ++s) {
                    const std::uint32_t jj = sorted_[s];
                    if (jj <= i) continue;
                    const double cut = ri + cellR_[s] + skin_; // as bruteForcePairs rounds it
                    if (norm2(xi - cellX_[s]) < cut * cut) out.push_back(jj);
                }
            }
    };
    const int maxThreads = omp_get_max_threads();
    if (int(threadPairs_.size()) < maxThreads) threadPairs_.resize(std::size_t(maxThreads));
#pragma omp parallel if (n >= kParallelMin)
    {
        const int t = omp_get_thread_num(), nt = omp_get_num_threads();
        const std::size_t begin = n * std::size_t(t) / std::size_t(nt),
                          end = n * std::size_t(t + 1) / std::size_t(nt);
        std::vector<std::uint32_t>& out = threadPairs_[std::size_t(t)];
        out.clear();
        for (std::size_t i = begin; i < end; ++i) {
            const std::size_t first = out.size();
            visit(i, out);
            std::sort(out.begin() + std::ptrdiff_t(first), out.end());
            offset[i + 1] = std::uint32_t(out.size() - first);
        }
#pragma omp barrier
#pragma omp single
        {
            for (std::size_t i = 0; i < n; ++i) offset[i + 1] += offset[i];
            neighbor.resize(offset[n]);
        }
        std::copy(out.begin(), out.end(), neighbor.begin() + std::ptrdiff_t(offset[begin]));
    }

    // Carry contact state over: both lists hold i's neighbours sorted, so a merge finds them.
    shear.assign(neighbor.size(), Vec3{});
    flags.assign(neighbor.size(), 0);
    if (oldOffset_.size() == n + 1) {
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
        for (std::size_t i = 0; i < n; ++i) {
            std::uint32_t a = oldOffset_[i], b = offset[i];
            const std::uint32_t aEnd = oldOffset_[i + 1], bEnd = offset[i + 1];
            while (a < aEnd && b < bEnd) {
                if (oldNeighbor_[a] < neighbor[b])
                    ++a;
                else if (neighbor[b] < oldNeighbor_[a])
                    ++b;
                else {
                    shear[b] = oldShear_[a];
                    flags[b] = oldFlags_[a];
                    ++a, ++b;
                }
            }
        }
    }
    positionAtBuild_.assign(x, x + n);
    ++builds_;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> bruteForcePairs(const Particles& p,
                                                                     double skin) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t j = i + 1; j < p.size(); ++j) {
            const double cut = p.radius[i] + p.radius[j] + skin;
            if (norm2(p.position[i] - p.position[j]) < cut * cut)
                out.emplace_back(std::uint32_t(i), std::uint32_t(j));
        }
    return out;
}

} // namespace granula
