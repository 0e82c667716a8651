#include "coupling/interface_normal.hpp"

#include "fluid/plic.hpp"

#include <cmath>

namespace granula {

namespace {

constexpr int kHalfColumn = 3;
constexpr double kFull = 1e-6; // an end cell within this of 0 or 1 closes a column

// Sum of alpha over the column through cell c (shifted by `shift`) along axis `axis`; false if
// the column leaves the grid or its ends are not liquid on side s and gas on the other.
bool columnHeight(const Grid& g, const std::vector<double>& alpha, const int c[3],
                  const int shift[3], int axis, int s, double& height) {
    const int dims[3] = {g.nx, g.ny, g.nz};
    int p[3] = {c[0] + shift[0], c[1] + shift[1], c[2] + shift[2]};
    for (int d = 0; d < 3; ++d)
        if (d != axis && (p[d] < 0 || p[d] >= dims[d])) return false;
    if (c[axis] - kHalfColumn < 0 || c[axis] + kHalfColumn >= dims[axis]) return false;
    height = 0.0;
    for (int l = -kHalfColumn; l <= kHalfColumn; ++l) {
        p[axis] = c[axis] + l;
        height += alpha[g.index(p[0], p[1], p[2])];
    }
    p[axis] = c[axis] + s * kHalfColumn;
    const double liquidEnd = alpha[g.index(p[0], p[1], p[2])];
    p[axis] = c[axis] - s * kHalfColumn;
    const double gasEnd = alpha[g.index(p[0], p[1], p[2])];
    return liquidEnd >= 1.0 - kFull && gasEnd <= kFull;
}

} // namespace

Vec3 interfaceNormal(const Grid& g, const std::vector<double>& alpha, int i, int j, int k,
                     bool* heightFunction) {
    const Vec3 youngs = youngsNormal(g, alpha, i, j, k);
    if (heightFunction) *heightFunction = false;
    int axis = 0;
    for (int d = 1; d < 3; ++d)
        if (std::abs(youngs[d]) > std::abs(youngs[axis])) axis = d;
    const int s = youngs[axis] >= 0.0 ? 1 : -1;
    const int c[3] = {i, j, k};
    Vec3 n;
    n[axis] = s;
    for (int t = 0; t < 3; ++t) {
        if (t == axis) continue;
        double h[2];
        for (int side = 0; side < 2; ++side) {
            int shift[3] = {0, 0, 0};
            shift[t] = side ? 1 : -1;
            if (!columnHeight(g, alpha, c, shift, axis, s, h[side])) return youngs;
        }
        n[t] = 0.5 * (h[1] - h[0]);
    }
    if (heightFunction) *heightFunction = true;
    return n / norm(n);
}

} // namespace granula
