// Height-function curvature with fallbacks (see curvature.hpp for the equations).
#include "fluid/curvature.hpp"

#include "fluid/face_field.hpp"
#include "fluid/plic.hpp"

#include <algorithm>
#include <cmath>

namespace granula {

namespace {

struct CellAccess {
    const Grid& g;
    const std::vector<double>& alpha;
    std::array<bool, 3> periodic;
    int n[3];
    CellAccess(const Grid& g_, const std::vector<double>& a, const std::array<bool, 3>& p)
        : g(g_), alpha(a), periodic(p), n{g_.nx, g_.ny, g_.nz} {}
    int fix(int d, int v) const {
        if (v >= 0 && v < n[d]) return v; // most reads: no division
        if (periodic[d]) return ((v % n[d]) + n[d]) % n[d];
        return std::clamp(v, 0, n[d] - 1);
    }
    std::size_t index(const int idx[3]) const {
        return g.index(fix(0, idx[0]), fix(1, idx[1]), fix(2, idx[2]));
    }
    double at(const int idx[3]) const { return alpha[index(idx)]; }
};

// Weighted (Youngs) gradient of α at a cell, in units of 1/cell.
Vec3 gradient(const CellAccess& A, int i, int j, int k) {
    static constexpr double w[3] = {1.0, 2.0, 1.0};
    Vec3 grad;
    for (int p = -1; p <= 1; ++p)
        for (int q = -1; q <= 1; ++q) {
            const double wt = w[p + 1] * w[q + 1] / 32.0;
            const int xp[3] = {i + 1, j + p, k + q}, xm[3] = {i - 1, j + p, k + q};
            const int yp[3] = {i + p, j + 1, k + q}, ym[3] = {i + p, j - 1, k + q};
            const int zp[3] = {i + p, j + q, k + 1}, zm[3] = {i + p, j + q, k - 1};
            grad.x += wt * (A.at(xp) - A.at(xm));
            grad.y += wt * (A.at(yp) - A.at(ym));
            grad.z += wt * (A.at(zp) - A.at(zm));
        }
    return grad;
}

// Surface position along axis d (cells, relative to the centre of cell c + offsets) of the
// column through c shifted by (p, q) on the transverse axes; false where the column does not
// run from a full to an empty cell within reach.
bool columnHeight(const CellAccess& A, const int c[3], int d, int s, int p, int q, double& h) {
    constexpr int reach = 4;
    const int a = (d + 1) % 3, b = (d + 2) % 3;
    int idx[3];
    idx[a] = c[a] + p, idx[b] = c[b] + q;
    auto alphaAt = [&](int r) {
        idx[d] = c[d] + r;
        return A.at(idx);
    };
    // Liquid lies towards s*d: walk that way to a full cell, the other way to an empty one.
    int rl = 0, rg = 0;
    while (alphaAt(rl) < 1.0 - kAlphaEps) {
        rl += s;
        if (std::abs(rl) > reach) return false;
    }
    while (alphaAt(rg) > kAlphaEps) {
        rg -= s;
        if (std::abs(rg) > reach) return false;
    }
    if (!A.periodic[d]) {
        // A column clipped by the box edge would count repeated edge cells.
        const int nd = A.n[d];
        if (c[d] + rl < 0 || c[d] + rl >= nd || c[d] + rg < 0 || c[d] + rg >= nd) return false;
    }
    double sum = 0;
    for (int r = std::min(rl, rg); r <= std::max(rl, rg); ++r) sum += alphaAt(r);
    h = s < 0 ? (rl - 0.5) + sum : (rl + 0.5) - sum;
    return true;
}

bool heightCurvature(const CellAccess& A, int i, int j, int k, int d, int s, double& kappa) {
    const int c[3] = {i, j, k};
    double h[3][3];
    for (int p = -1; p <= 1; ++p)
        for (int q = -1; q <= 1; ++q)
            if (!columnHeight(A, c, d, s, p, q, h[p + 1][q + 1])) return false;
    const double hx = 0.5 * (h[2][1] - h[0][1]), hy = 0.5 * (h[1][2] - h[1][0]);
    const double hxx = h[2][1] - 2.0 * h[1][1] + h[0][1];
    const double hyy = h[1][2] - 2.0 * h[1][1] + h[1][0];
    const double hxy = 0.25 * (h[2][2] - h[2][0] - h[0][2] + h[0][0]);
    const double K = ((1 + hy * hy) * hxx + (1 + hx * hx) * hyy - 2 * hx * hy * hxy) /
                     std::pow(1 + hx * hx + hy * hy, 1.5) / A.g.dx;
    kappa = s < 0 ? -K : K;
    return true;
}

// Solve the n x n system M a = b (row-major, n <= 6) by Gaussian elimination with partial
// pivoting; false if it is numerically singular.
bool solveSmall(double M[6][6], double b[6], int n) {
    for (int c = 0; c < n; ++c) {
        int piv = c;
        for (int r = c + 1; r < n; ++r)
            if (std::abs(M[r][c]) > std::abs(M[piv][c])) piv = r;
        if (std::abs(M[piv][c]) < 1e-12) return false;
        if (piv != c) {
            for (int k = 0; k < n; ++k) std::swap(M[c][k], M[piv][k]);
            std::swap(b[c], b[piv]);
        }
        for (int r = c + 1; r < n; ++r) {
            const double f = M[r][c] / M[c][c];
            for (int k = c; k < n; ++k) M[r][k] -= f * M[c][k];
            b[r] -= f * b[c];
        }
    }
    for (int c = n - 1; c >= 0; --c) {
        for (int k = c + 1; k < n; ++k) b[c] -= M[c][k] * b[k];
        b[c] /= M[c][c];
    }
    return true;
}

// Fallback where heights fail (coarse or diagonal interfaces): least-squares paraboloid
// z = a0 + a1 x + a2 y + a3 x² + a4 xy + a5 y² through the centroids of the PLIC fragments of
// the interface cells in the 5x5x5 block, weighted by fragment area, in the frame of the
// cell's normal (z into the liquid, so κ = +K of the fitted graph). The 3x3x3 block first: a
// paraboloid fitted to a sphere over a wider block overestimates κ by ~(reach/2R)².
// The fragments come from `fragments`, filled beforehand for every cell a fit may read.
bool paraboloidCurvature(const CellAccess& A, const std::vector<CurvatureFragment>& fragments,
                         int i, int j, int k, int reach, double& kappa) {
    const Grid& g = A.g;
    auto footOf = [&](int a, int b, int c, Vec3& foot, Vec3& normal, double& area) {
        const int fa = A.fix(0, a), fb = A.fix(1, b), fc = A.fix(2, c);
        const CurvatureFragment& f = fragments[g.index(fa, fb, fc)];
        if (!f.valid) return false;
        // A neighbour across a periodic side is shifted back next to the centre cell; beyond a
        // closed side the edge cell's fragment is repeated, shifted out the same way.
        const Vec3 shift((a - fa) * g.dx, (b - fb) * g.dx, (c - fc) * g.dx);
        foot = f.centroid + shift;
        normal = f.normal;
        area = f.area;
        return true;
    };
    Vec3 p0, n0;
    double a0;
    if (!footOf(i, j, k, p0, n0, a0)) return false;
    // Tangent frame (t1, t2, n0).
    const Vec3 helper = std::abs(n0.x) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
    Vec3 t1 = cross(n0, helper);
    t1 = t1 / norm(t1);
    const Vec3 t2 = cross(n0, t1);
    double M[6][6] = {}, b[6] = {};
    int count = 0;
    for (int c = k - reach; c <= k + reach; ++c)
        for (int bb = j - reach; bb <= j + reach; ++bb)
            for (int a = i - reach; a <= i + reach; ++a) {
                Vec3 f, n;
                double area;
                if (!footOf(a, bb, c, f, n, area)) continue;
                if (dot(n, n0) <= 0) continue; // another sheet of interface
                const Vec3 d = (f - p0) / g.dx;
                const double x = dot(d, t1), y = dot(d, t2), z = dot(d, n0);
                const double w = area * dot(n, n0); // fragment area, agreement of normals
                const double phi[6] = {1, x, y, x * x, x * y, y * y};
                for (int r = 0; r < 6; ++r) {
                    for (int q = 0; q < 6; ++q) M[r][q] += w * phi[r] * phi[q];
                    b[r] += w * phi[r] * z;
                }
                ++count;
            }
    if (count < 6 || !solveSmall(M, b, 6)) return false;
    const double a1 = b[1], a2 = b[2], a3 = b[3], a4 = b[4], a5 = b[5];
    kappa = 2.0 * ((1 + a2 * a2) * a3 + (1 + a1 * a1) * a5 - a1 * a2 * a4) /
            std::pow(1 + a1 * a1 + a2 * a2, 1.5) / g.dx;
    return std::isfinite(kappa);
}

CurvatureStats capCurvature(const Grid& g, std::vector<double>& kappa,
                            const std::vector<std::uint8_t>& hasKappa, CurvatureStats st) {
    // An interface curved on less than two cells is not resolved, and what any estimator
    // returns there is noise: a drying drop's surface wrapped around its particles gave
    // |κ| ≈ 4/Δx, whose pressure jump σκ drove the gas to m/s. Cap it at a sphere of radius
    // 2Δx (total curvature 2/R = 1/Δx); a resolved drop (R ≥ 2 cells) is not touched.
    const double kMax = 1.0 / g.dx;
    for (std::size_t c = 0; c < g.cells(); ++c)
        if (hasKappa[c] && std::abs(kappa[c]) > kMax) {
            kappa[c] = std::clamp(kappa[c], -kMax, kMax);
            ++st.capped;
        }
    return st;
}

// The fallback for a cell without heights or neighbours with heights: the paraboloid over
// the 3x3x3 block, then the 5x5x5 one, then κ = −∇·n̂ with n̂ the unit Youngs normals of the
// six neighbours. Returns 1 for a paraboloid, 2 for the divergence.
int fallbackCurvature(const CellAccess& A, const std::vector<CurvatureFragment>& fragments, int i,
                      int j, int k, double& kappa) {
    if (paraboloidCurvature(A, fragments, i, j, k, 1, kappa) ||
        paraboloidCurvature(A, fragments, i, j, k, 2, kappa))
        return 1;
    double div = 0;
    for (int d = 0; d < 3; ++d) {
        int up[3] = {i, j, k}, dn[3] = {i, j, k};
        up[d] += 1, dn[d] -= 1;
        auto unit = [&](const int x[3]) {
            const Vec3 gr = gradient(A, A.fix(0, x[0]), A.fix(1, x[1]), A.fix(2, x[2]));
            const double l = norm(gr);
            return l > 0 ? gr[d] / l : 0.0;
        };
        div += 0.5 * (unit(up) - unit(dn)) / A.g.dx;
    }
    kappa = -div;
    return 2;
}

} // namespace

CurvatureStats computeCurvature(const Grid& g, const std::vector<double>& alpha,
                                const std::array<bool, 3>& periodic, std::vector<double>& kappa,
                                std::vector<std::uint8_t>& hasKappa) {
    CurvatureWorkspace ws;
    return computeCurvature(g, alpha, periodic, kappa, hasKappa, ws);
}

CurvatureStats computeCurvature(const Grid& g, const std::vector<double>& alpha,
                                const std::array<bool, 3>& periodic, std::vector<double>& kappa,
                                std::vector<std::uint8_t>& hasKappa, CurvatureWorkspace& ws) {
    CurvatureStats st;
    const CellAccess A(g, alpha, periodic);
    kappa.assign(g.cells(), 0.0);
    hasKappa.assign(g.cells(), 0);
    // Every cell's estimate reads only α and, for the fallbacks, the height-function cells'
    // κ and the PLIC fragments, each computed in a pass before: the passes are threaded and
    // the result does not depend on the thread count. The work lies on the interface: rows
    // are handed out dynamically.
    const bool parallel = g.cells() > kParallelCells;
    // 0: not an interface cell, 1: heights, 2: no heights. The neighbour-mean pass reads the
    // state of the neighbours, so it marks the cells left for a fit in an array of their own.
    std::vector<std::uint8_t>& state = ws.state;
    std::vector<std::uint8_t>& needsFit = ws.needsFit;
    state.assign(g.cells(), 0);
    needsFit.assign(g.cells(), 0);
    int interfaceCells = 0, heightFunction = 0, neighbourMean = 0;
#pragma omp parallel for collapse(2) schedule(dynamic, 4) if (parallel) \
    reduction(+ : interfaceCells, heightFunction)
    for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i) {
                const std::size_t c = g.index(i, j, k);
                if (!isInterfaceCell(alpha[c])) continue;
                ++interfaceCells;
                const Vec3 n = gradient(A, i, j, k);
                int order[3] = {0, 1, 2};
                std::sort(order, order + 3,
                          [&](int x, int y) { return std::abs(n[x]) > std::abs(n[y]); });
                bool ok = false;
                for (int t = 0; t < 2 && !ok; ++t) {
                    const int d = order[t];
                    if (n[d] == 0) break;
                    ok = heightCurvature(A, i, j, k, d, n[d] > 0 ? 1 : -1, kappa[c]);
                }
                state[c] = ok ? 1 : 2;
                if (ok) ++heightFunction;
            }
            // A cell without heights of its own takes the mean of its neighbours' where there are
            // any: consistent with them, which is what lets a drop reach an exact balance.
#pragma omp parallel for collapse(2) schedule(dynamic, 4) if (parallel) reduction(+ : neighbourMean)
    for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i) {
                const std::size_t c = g.index(i, j, k);
                if (state[c] == 0) continue;
                hasKappa[c] = 1;
                if (state[c] == 1) continue;
                double sum = 0;
                int cnt = 0;
                for (int r = -1; r <= 1; ++r)
                    for (int q = -1; q <= 1; ++q)
                        for (int p = -1; p <= 1; ++p) {
                            const int idx[3] = {i + p, j + q, k + r};
                            const std::size_t nb = A.index(idx);
                            if (state[nb] == 1) sum += kappa[nb], ++cnt;
                        }
                if (cnt > 0) {
                    kappa[c] = sum / cnt;
                    ++neighbourMean;
                } else {
                    needsFit[c] = 1;
                }
            }
    st.interfaceCells = interfaceCells;
    st.heightFunction = heightFunction;
    st.neighbourMean = neighbourMean;
    // The rest fit a paraboloid through the fragments of their 5x5x5 blocks. A fragment is
    // computed once, for the cells some fit reads: each fit reads up to 125 of them.
    auto cellOf = [&](std::size_t c) {
        return std::array<int, 3>{int(c % g.nx), int((c / g.nx) % g.ny),
                                  int(c / (std::size_t(g.nx) * g.ny))};
    };
    std::vector<std::size_t>& fits = ws.fits;
    fits.clear();
    for (std::size_t c = 0; c < g.cells(); ++c)
        if (needsFit[c]) fits.push_back(c);
    if (fits.empty()) return capCurvature(g, kappa, hasKappa, st);
    std::vector<std::uint8_t>& wanted = ws.wanted;
    wanted.assign(g.cells(), 0);
    for (const std::size_t c : fits) {
        const auto [i, j, k] = cellOf(c);
        for (int r = -2; r <= 2; ++r)
            for (int q = -2; q <= 2; ++q)
                for (int p = -2; p <= 2; ++p) {
                    const int idx[3] = {i + p, j + q, k + r};
                    wanted[A.index(idx)] = 1;
                }
    }
    ws.fragments.resize(g.cells());
    std::vector<CurvatureFragment>& fragments = ws.fragments;
#pragma omp parallel for schedule(dynamic, 256) if (parallel)
    for (std::size_t c = 0; c < g.cells(); ++c) {
        CurvatureFragment& f = fragments[c];
        f.valid = false;
        if (!wanted[c] || !isInterfaceCell(alpha[c])) continue;
        const auto [i, j, k] = cellOf(c);
        const InterfacePlane p = reconstructPlane(g, alpha, i, j, k, periodic);
        const InterfacePolygon poly =
            cutPolygon(p, g.origin + Vec3(i * g.dx, j * g.dx, k * g.dx), g.dx);
        if (poly.area <= 0) continue;
        f = {poly.centroid, p.normal, poly.area / (g.dx * g.dx), true};
    }
    int paraboloid = 0, normalDivergence = 0;
    const long m = long(fits.size());
#pragma omp parallel for schedule(dynamic, 8) if (parallel && m > 16) \
    reduction(+ : paraboloid, normalDivergence)
    for (long q = 0; q < m; ++q) {
        const std::size_t c = fits[std::size_t(q)];
        const auto [i, j, k] = cellOf(c);
        if (fallbackCurvature(A, fragments, i, j, k, kappa[c]) == 1)
            ++paraboloid;
        else
            ++normalDivergence;
    }
    st.paraboloid = paraboloid;
    st.normalDivergence = normalDivergence;
    return capCurvature(g, kappa, hasKappa, st);
}

} // namespace granula
