// Aggregation-multigrid-preconditioned CG (see multigrid_cg.hpp).
#include "fluid/multigrid_cg.hpp"

#include "core/error.hpp"
#include "fluid/face_field.hpp"

#include <algorithm>
#include <cmath>

namespace granula {

// Levels above this many cells are smoothed and restricted on all threads. Below the fluid's
// threshold: a 15³ level's half-sweep is short, but it runs eight times in a V-cycle and
// the threads are already waiting at the barrier.
constexpr std::size_t kParallelLevel = 2048;

namespace {

constexpr std::size_t kCoarsestCells = 64;

} // namespace

MultigridCg::MultigridCg(int n0, int n1, int n2, std::array<bool, 3> periodic) {
    if (n0 < 1 || n1 < 1 || n2 < 1) throw SimulationError("MultigridCg: empty grid");
    Level fine;
    fine.n[0] = n0, fine.n[1] = n1, fine.n[2] = n2;
    fine.periodic = periodic;
    levels_.push_back(fine);
    while (levels_.back().cells() > kCoarsestCells) {
        Level coarse;
        const Level& f = levels_.back();
        for (int a = 0; a < 3; ++a) coarse.n[a] = (f.n[a] + 1) / 2;
        coarse.periodic = f.periodic;
        levels_.push_back(coarse);
    }
    zeroRow_.assign(std::size_t(n0), 0.0f);
    zeroRowD_.assign(std::size_t(n0), 0.0);
    for (std::size_t l = 0; l < levels_.size(); ++l) {
        Level& L = levels_[l];
        const std::size_t m = L.cells();
        for (int a = 0; a < 3; ++a)
            if (L.periodic[a] && L.n[a] > 1 && L.n[a] % 2 == 1) L.oddPeriodic = true;
        L.diagD.assign(m, 0.0);
        for (auto& u : L.upD) u.assign(m, 0.0);
        L.diag.assign(m, 0.0f), L.invDiag.assign(m, 0.0f);
        for (auto& u : L.up) u.assign(m, 0.0f);
        L.x.assign(m, 0.0f), L.b.assign(m, 0.0f);
        fillRows(l, L.up[1].data(), L.up[2].data(), zeroRow_.data(), L.rows);
    }
    Level& F = levels_.front();
    fillRows(0, F.upD[1].data(), F.upD[2].data(), zeroRowD_.data(), fineRows_);
    const std::size_t n = size();
    r_.assign(n, 0.0), p_.assign(n, 0.0), q_.assign(n, 0.0), z_.assign(n, 0.0);
    partial_.assign(std::size_t(n2), 0.0);
    const std::size_t mc = levels_.back().cells();
    dense_.assign(mc * mc, 0.0);
}

template <class T>
void MultigridCg::fillRows(std::size_t l, const T* N, const T* Tp, const T* zero,
                           std::vector<Row<T>>& rows) const {
    const Level& L = levels_[l];
    const int* n = L.n;
    const std::size_t sy = std::size_t(n[0]), sz = sy * n[1];
    const int cn0 = l + 1 < levels_.size() ? levels_[l + 1].n[0] : 0;
    const int cn1 = l + 1 < levels_.size() ? levels_[l + 1].n[1] : 0;
    rows.resize(std::size_t(n[1]) * n[2]);
    for (int k = 0; k < n[2]; ++k)
        for (int j = 0; j < n[1]; ++j) {
            Row<T>& r = rows[std::size_t(j) + std::size_t(n[1]) * k];
            r.row = sy * j + sz * k;
            const bool hasS = j > 0 || L.periodic[1], hasN = j + 1 < n[1] || L.periodic[1];
            const bool hasB = k > 0 || L.periodic[2], hasT = k + 1 < n[2] || L.periodic[2];
            r.s = hasS ? sy * (j > 0 ? j - 1 : n[1] - 1) + sz * k : r.row;
            r.n = hasN ? sy * (j + 1 < n[1] ? j + 1 : 0) + sz * k : r.row;
            r.b = hasB ? sy * j + sz * (k > 0 ? k - 1 : n[2] - 1) : r.row;
            r.t = hasT ? sy * j + sz * (k + 1 < n[2] ? k + 1 : 0) : r.row;
            r.cS = hasS ? N + r.s : zero;
            r.cN = hasN ? N + r.row : zero;
            r.cB = hasB ? Tp + r.b : zero;
            r.cT = hasT ? Tp + r.row : zero;
            r.coarse = std::size_t(cn0) * (j / 2 + std::size_t(cn1) * (k / 2));
        }
}

// PᵀAP for P the piecewise-constant interpolation from the 2×2×2 aggregates: a coupling
// between two cells of one aggregate moves into its diagonal (counted from both sides), one
// between two aggregates adds to theirs.
void MultigridCg::buildCoarse(const Level& F, Level& C) {
    std::fill(C.diagD.begin(), C.diagD.end(), 0.0);
    for (auto& u : C.upD) std::fill(u.begin(), u.end(), 0.0);
    for (int k = 0; k < F.n[2]; ++k)
        for (int j = 0; j < F.n[1]; ++j)
            for (int i = 0; i < F.n[0]; ++i) {
                const int I[3] = {i, j, k};
                const std::size_t c = i + std::size_t(F.n[0]) * (j + std::size_t(F.n[1]) * k);
                const std::size_t P =
                    i / 2 + std::size_t(C.n[0]) * (j / 2 + std::size_t(C.n[1]) * (k / 2));
                C.diagD[P] += F.diagD[c];
                for (int a = 0; a < 3; ++a) {
                    const double u = F.upD[a][c];
                    if (u == 0.0) continue;
                    const int next = I[a] + 1 < F.n[a] ? I[a] + 1 : 0; // periodic wrap
                    if (next / 2 == I[a] / 2)
                        C.diagD[P] -= 2.0 * u;
                    else
                        C.upD[a][P] += u;
                }
            }
}

// The coarsest operator as a dense matrix, factored A = L Lᵀ in place. A pivot that vanishes
// (a singular operator: no cell pinned) drops its direction from the solution.
void MultigridCg::factorCoarsest() {
    const Level& L = levels_.back();
    const std::size_t m = L.cells();
    std::fill(dense_.begin(), dense_.end(), 0.0);
    for (int k = 0; k < L.n[2]; ++k)
        for (int j = 0; j < L.n[1]; ++j)
            for (int i = 0; i < L.n[0]; ++i) {
                const int I[3] = {i, j, k};
                const std::size_t c = i + std::size_t(L.n[0]) * (j + std::size_t(L.n[1]) * k);
                dense_[c * m + c] += L.diagD[c];
                const std::size_t stride[3] = {1, std::size_t(L.n[0]),
                                               std::size_t(L.n[0]) * L.n[1]};
                for (int a = 0; a < 3; ++a) {
                    const double u = L.upD[a][c];
                    if (u == 0.0) continue;
                    const std::size_t nb =
                        I[a] + 1 < L.n[a] ? c + stride[a] : c - stride[a] * (L.n[a] - 1);
                    dense_[c * m + nb] -= u;
                    dense_[nb * m + c] -= u;
                }
            }
    double scale = 0;
    for (std::size_t c = 0; c < m; ++c) scale = std::max(scale, dense_[c * m + c]);
    for (std::size_t c = 0; c < m; ++c) {
        double d = dense_[c * m + c];
        for (std::size_t q = 0; q < c; ++q) d -= dense_[c * m + q] * dense_[c * m + q];
        if (!(d > 1e-13 * scale)) {
            for (std::size_t r = c; r < m; ++r) dense_[r * m + c] = 0.0;
            continue;
        }
        const double lcc = std::sqrt(d);
        dense_[c * m + c] = lcc;
        for (std::size_t r = c + 1; r < m; ++r) {
            double s = dense_[r * m + c];
            for (std::size_t q = 0; q < c; ++q) s -= dense_[r * m + q] * dense_[c * m + q];
            dense_[r * m + c] = s / lcc;
        }
    }
}

// Σ coupling · v over the six neighbours of cell i of a row; east, west and the west
// coupling cW given for the ends of the row (a wall or the periodic wrap).
template <class T>
static inline T neighbourSum(const T* v, const T* cE, const T* cS, const T* cN, const T* cB,
                             const T* cT, std::size_t row, std::size_t s, std::size_t n,
                             std::size_t b, std::size_t t, int i, int east, int west, T cW) {
    return cE[i] * v[row + east] + cW * v[row + west] + cS[i] * v[s + i] + cN[i] * v[n + i] +
           cB[i] * v[b + i] + cT[i] * v[t + i];
}

// One colour's half-sweep of Gauss-Seidel: x_c = (b_c + Σ coupling x_nb) / diag_c for the
// cells with (i + j + k) % 2 == colour. From zero (the first half-sweep of a V-cycle), the
// neighbours are all zero: x = b / diag on the colour, 0 on the other.
void MultigridCg::smooth(Level& L, int colour, bool fromZero, bool reverse) {
    const int nx = L.n[0], ny = L.n[1];
    const Real *E = L.up[0].data(), *b = L.b.data(), *inv = L.invDiag.data();
    Real* x = L.x.data();
    if (L.oddPeriodic) {
        // Cells of one colour meet across the wrap, so the order within a colour matters: one
        // thread, and the post-smoothing in the reverse order (the adjoint of the forward
        // sweep), for a symmetric V-cycle.
        auto update = [&](int i, int j, int k) {
            if (((i + j + k) & 1) != colour) return;
            const Row<Real>& w = L.rows[std::size_t(j) + std::size_t(ny) * k];
            const Real* cE = E + w.row;
            const int east = i + 1 < nx ? i + 1 : 0, west = i > 0 ? i - 1 : nx - 1;
            const Real cW = i > 0 ? cE[i - 1] : (L.periodic[0] ? cE[nx - 1] : Real(0));
            x[w.row + i] = (b[w.row + i] + neighbourSum(x, cE, w.cS, w.cN, w.cB, w.cT, w.row, w.s,
                                                        w.n, w.b, w.t, i, east, west, cW)) *
                           inv[w.row + i];
        };
        if (fromZero) std::fill(L.x.begin(), L.x.end(), Real(0));
        if (reverse) {
            for (int k = L.n[2] - 1; k >= 0; --k)
                for (int j = ny - 1; j >= 0; --j)
                    for (int i = nx - 1; i >= 0; --i) update(i, j, k);
        } else {
            for (int k = 0; k < L.n[2]; ++k)
                for (int j = 0; j < ny; ++j)
                    for (int i = 0; i < nx; ++i) update(i, j, k);
        }
        return;
    }
#pragma omp parallel for schedule(static) if (L.cells() > kParallelLevel)
    for (int k = 0; k < L.n[2]; ++k)
        for (int j = 0; j < ny; ++j) {
            const Row<Real>& w = L.rows[std::size_t(j) + std::size_t(ny) * k];
            const Real *cE = E + w.row, *br = b + w.row, *ir = inv + w.row;
            Real* xr = x + w.row;
            const int first = (colour + j + k) & 1;
            if (fromZero) {
                for (int i = 0; i < nx; ++i) xr[i] = 0;
                for (int i = first; i < nx; i += 2) xr[i] = br[i] * ir[i];
                continue;
            }
            auto cellAt = [&](int i) {
                const int east = i + 1 < nx ? i + 1 : 0, west = i > 0 ? i - 1 : nx - 1;
                const Real cW = i > 0 ? cE[i - 1] : (L.periodic[0] ? cE[nx - 1] : Real(0));
                xr[i] = (br[i] + neighbourSum(x, cE, w.cS, w.cN, w.cB, w.cT, w.row, w.s, w.n, w.b,
                                              w.t, i, east, west, cW)) *
                        ir[i];
            };
            if (first == 0) cellAt(0);
            const Real *xS = x + w.s, *xN = x + w.n, *xB = x + w.b, *xT = x + w.t;
            const Real *cS = w.cS, *cN = w.cN, *cB = w.cB, *cT = w.cT;
            // A cell reads only the other colour in its row and its own column elsewhere (its
            // own x where a wall's zero row stands in for a neighbour row): no iteration reads
            // what another writes.
#pragma GCC ivdep
            for (int i = first == 0 ? 2 : 1; i < nx - 1; i += 2)
                xr[i] = (br[i] + cE[i] * xr[i + 1] + cE[i - 1] * xr[i - 1] + cS[i] * xS[i] +
                         cN[i] * xN[i] + cB[i] * xB[i] + cT[i] * xT[i]) *
                        ir[i];
            if (nx > 1 && ((nx - 1) & 1) == first) cellAt(nx - 1);
        }
}

// out = A v on the fine level; returns v · out (summed plane by plane, in plane order).
double MultigridCg::applyDot(const std::vector<double>& v, std::vector<double>& out) {
    const Level& L = levels_.front();
    const int nx = L.n[0], ny = L.n[1];
    const double *E = L.upD[0].data(), *d = L.diagD.data(), *x = v.data();
    double* y = out.data();
#pragma omp parallel for schedule(static) if (L.cells() > kParallelLevel)
    for (int k = 0; k < L.n[2]; ++k) {
        double dotPlane = 0;
        for (int j = 0; j < ny; ++j) {
            const Row<double>& w = fineRows_[std::size_t(j) + std::size_t(ny) * k];
            const double *xr = x + w.row, *cE = E + w.row, *dr = d + w.row;
            double* yr = y + w.row;
            auto cellAt = [&](int i) {
                const int east = i + 1 < nx ? i + 1 : 0, west = i > 0 ? i - 1 : nx - 1;
                const double cW = i > 0 ? cE[i - 1] : (L.periodic[0] ? cE[nx - 1] : 0.0);
                yr[i] = dr[i] * xr[i] - neighbourSum(x, cE, w.cS, w.cN, w.cB, w.cT, w.row, w.s, w.n,
                                                     w.b, w.t, i, east, west, cW);
                return xr[i] * yr[i];
            };
            double rowDot = cellAt(0);
            const double *xS = x + w.s, *xN = x + w.n, *xB = x + w.b, *xT = x + w.t;
            const double *cS = w.cS, *cN = w.cN, *cB = w.cB, *cT = w.cT;
            // The product first and the row's dot after it, in the same order: the product
            // vectorizes, an ordered sum would not.
#pragma GCC ivdep
            for (int i = 1; i < nx - 1; ++i)
                yr[i] = dr[i] * xr[i] - cE[i] * xr[i + 1] - cE[i - 1] * xr[i - 1] - cS[i] * xS[i] -
                        cN[i] * xN[i] - cB[i] * xB[i] - cT[i] * xT[i];
            for (int i = 1; i < nx - 1; ++i) rowDot += xr[i] * yr[i];
            if (nx > 1) rowDot += cellAt(nx - 1);
            dotPlane += rowDot;
        }
        partial_[std::size_t(k)] = dotPlane;
    }
    return sumPlanes();
}

double MultigridCg::sumPlanes() const {
    double sum = 0;
    for (int k = 0; k < levels_.front().n[2]; ++k) sum += partial_[std::size_t(k)];
    return sum;
}

// The coarse right-hand side Pᵀ(b − A x): each aggregate sums the residuals of its cells, in a
// fixed order per coarse plane. The pre-smoothing ended with a half-sweep over the cells of
// colour 1, which left their equations satisfied: only the cells of colour 0 have a residual
// (unless an odd periodic axis makes cells of colour 1 neighbours).
void MultigridCg::restrictResidual(const Level& L, Level& C) {
    const int nx = L.n[0], ny = L.n[1];
    const Real *E = L.up[0].data(), *d = L.diag.data(), *x = L.x.data(), *b = L.b.data();
    const std::size_t cPlane = C.plane();
#pragma omp parallel for schedule(static) if (L.cells() > kParallelLevel)
    for (int K = 0; K < C.n[2]; ++K) {
        Real* cb = C.b.data();
        std::fill(cb + cPlane * K, cb + cPlane * (K + 1), 0.0);
        for (int k = 2 * K; k < std::min(2 * K + 2, L.n[2]); ++k)
            for (int j = 0; j < ny; ++j) {
                const Row<Real>& w = L.rows[std::size_t(j) + std::size_t(ny) * k];
                const Real *xr = x + w.row, *cE = E + w.row, *dr = d + w.row, *br = b + w.row;
                Real* cr = cb + w.coarse;
                auto cellAt = [&](int i) {
                    const int east = i + 1 < nx ? i + 1 : 0, west = i > 0 ? i - 1 : nx - 1;
                    const Real cW = i > 0 ? cE[i - 1] : (L.periodic[0] ? cE[nx - 1] : Real(0));
                    cr[i / 2] += br[i] - dr[i] * xr[i] +
                                 neighbourSum(x, cE, w.cS, w.cN, w.cB, w.cT, w.row, w.s, w.n, w.b,
                                              w.t, i, east, west, cW);
                };
                const int first = L.oddPeriodic ? 0 : (j + k) & 1; // the first cell of colour 0
                const int step = L.oddPeriodic ? 1 : 2;
                if (first == 0) cellAt(0);
                const Real *xS = x + w.s, *xN = x + w.n, *xB = x + w.b, *xT = x + w.t;
                const Real *cS = w.cS, *cN = w.cN, *cB = w.cB, *cT = w.cT;
                auto residual = [&](int i) {
                    return br[i] - dr[i] * xr[i] + cE[i] * xr[i + 1] + cE[i - 1] * xr[i - 1] +
                           cS[i] * xS[i] + cN[i] * xN[i] + cB[i] * xB[i] + cT[i] * xT[i];
                };
                if (step == 2) {
                    // One cell of colour 0 per aggregate in the row: each adds to its own.
                    const int end = (nx - first) / 2; // cell 2 A + first < nx − 1
#pragma GCC ivdep
                    for (int A = 1 - first; A < end; ++A) cr[A] += residual(2 * A + first);
                } else {
                    for (int i = 1; i < nx - 1; ++i) cr[i / 2] += residual(i);
                }
                if (nx > 1 && (L.oddPeriodic || ((nx - 1) & 1) == first)) cellAt(nx - 1);
            }
    }
}

void MultigridCg::vcycle(std::size_t l) {
    Level& L = levels_[l];
    if (l + 1 == levels_.size()) {
        const std::size_t m = L.cells();
        double y[kCoarsestCells];             // the coarsest solve in double, as its factor
        for (std::size_t c = 0; c < m; ++c) { // L y = b
            const double lcc = dense_[c * m + c];
            double s = L.b[c];
            for (std::size_t q = 0; q < c; ++q) s -= dense_[c * m + q] * y[q];
            y[c] = lcc > 0 ? s / lcc : 0.0;
        }
        for (std::size_t c = m; c-- > 0;) { // Lᵀ x = y
            const double lcc = dense_[c * m + c];
            double s = y[c];
            for (std::size_t q = c + 1; q < m; ++q) s -= dense_[q * m + c] * y[q];
            y[c] = lcc > 0 ? s / lcc : 0.0;
        }
        for (std::size_t c = 0; c < m; ++c) L.x[c] = Real(y[c]);
        return;
    }
    Level& C = levels_[l + 1];
    smooth(L, 0, true), smooth(L, 1);
    restrictResidual(L, C);
    vcycle(l + 1);
    const int nx = L.n[0], ny = L.n[1];
    const Real* cx = C.x.data();
#pragma omp parallel for schedule(static) if (L.cells() > kParallelLevel)
    for (int k = 0; k < L.n[2]; ++k)
        for (int j = 0; j < ny; ++j) {
            const Row<Real>& w = L.rows[std::size_t(j) + std::size_t(ny) * k];
            Real* xr = L.x.data() + w.row;
            const Real* cr = cx + w.coarse;
            for (int i = 0; i < nx; ++i) xr[i] += Real(kCorrection) * cr[i / 2];
        }
    smooth(L, 1, false, true), smooth(L, 0, false, true);
}

// The fine operator (couplings across a wall dropped), then the coarse ones.
void MultigridCg::setUp(const StencilSystem& A) {
    Level& F = levels_.front();
    for (int k = 0; k < F.n[2]; ++k)
        for (int j = 0; j < F.n[1]; ++j)
            for (int i = 0; i < F.n[0]; ++i) {
                const int I[3] = {i, j, k};
                const std::size_t c = i + std::size_t(F.n[0]) * (j + std::size_t(F.n[1]) * k);
                double d = A.diag[c];
                for (int a = 0; a < 3; ++a) {
                    double u = I[a] + 1 < F.n[a] || F.periodic[a] ? A.off[2 * a + 1][c] : 0.0;
                    // A periodic axis of one cell couples the cell to itself, from both sides:
                    // part of its diagonal (as buildCoarse folds couplings within an aggregate).
                    if (F.n[a] == 1 && F.periodic[a]) d -= 2.0 * u, u = 0.0;
                    F.upD[a][c] = u;
                }
                F.diagD[c] = d;
            }
    for (std::size_t l = 0; l + 1 < levels_.size(); ++l) buildCoarse(levels_[l], levels_[l + 1]);
    for (Level& L : levels_) {
        const std::size_t m = L.cells();
        for (std::size_t c = 0; c < m; ++c) {
            L.diag[c] = Real(L.diagD[c]);
            L.invDiag[c] = L.diagD[c] > 0 ? Real(1.0 / L.diagD[c]) : Real(0);
            for (int a = 0; a < 3; ++a) L.up[a][c] = Real(L.upD[a][c]);
        }
    }
    factorCoarsest();
}

void MultigridCg::precondition(const StencilSystem& A, const std::vector<double>& r,
                               std::vector<double>& z) {
    if (A.diag.size() != size() || r.size() != size())
        throw SimulationError("MultigridCg: system size does not match the grid");
    setUp(A);
    Level& F = levels_.front();
    std::transform(r.begin(), r.end(), F.b.begin(), [](double v) { return Real(v); });
    vcycle(0);
    z.assign(F.x.begin(), F.x.end());
}

SolveStats MultigridCg::solve(const StencilSystem& A, const std::vector<double>& b,
                              std::vector<double>& x, double tol, int maxIterations) {
    const std::size_t n = size();
    if (A.diag.size() != n || b.size() != n || x.size() != n)
        throw SimulationError("MultigridCg: system size does not match the grid");
    setUp(A);
    Level& F = levels_.front();
    const std::size_t plane = F.plane();
    const int nz = F.n[2];
    const bool parallel = n > kParallelCells;
    // Σ f(c) over the cells, plane by plane (the same sum on any thread count).
    auto planeSum = [&](auto&& f) {
#pragma omp parallel for schedule(static) if (parallel)
        for (int k = 0; k < nz; ++k) {
            double s = 0;
            for (std::size_t c = plane * k; c < plane * (k + 1); ++c) s += f(c);
            partial_[std::size_t(k)] = s;
        }
        return sumPlanes();
    };
    SolveStats st;
    const double bb = planeSum([&](std::size_t c) { return b[c] * b[c]; });
    if (bb == 0.0) {
        std::fill(x.begin(), x.end(), 0.0);
        return st;
    }
    applyDot(x, q_);
    double rr = planeSum([&](std::size_t c) {
        r_[c] = b[c] - q_[c];
        return r_[c] * r_[c];
    });
    const double target = tol * tol * bb;
    const std::vector<double>& z = z_; // the preconditioned residual M r
    // The residual enters the V-cycle scaled by a power of two to a norm of order one, so
    // that float neither underflows nor overflows whatever the system's units; the V-cycle is
    // linear, and scaling by a power of two is exact, so the result is otherwise the same.
    auto precondition = [&] {
        const int e = std::ilogb(std::sqrt(rr));
        const double down = std::ldexp(1.0, -e), up = std::ldexp(1.0, e);
#pragma omp parallel for schedule(static) if (parallel)
        for (std::size_t c = 0; c < n; ++c) F.b[c] = Real(r_[c] * down);
        vcycle(0);
        return planeSum([&](std::size_t c) {
            z_[c] = double(F.x[c]) * up;
            return r_[c] * z_[c];
        });
    };
    double rz = 0;
    if (rr > target) {
        rz = precondition();
        p_ = z;
    }
    while (rr > target && st.iterations < maxIterations) {
        const double pq = applyDot(p_, q_);
        if (!(pq > 0)) break;
        const double alpha = rz / pq;
        rr = planeSum([&](std::size_t c) {
            x[c] += alpha * p_[c];
            r_[c] -= alpha * q_[c];
            return r_[c] * r_[c];
        });
        ++st.iterations;
        if (rr <= target) break;
        const double rzNew = precondition();
        const double beta = rzNew / rz;
        rz = rzNew;
#pragma omp parallel for schedule(static) if (parallel)
        for (std::size_t c = 0; c < n; ++c) p_[c] = z[c] + beta * p_[c];
    }
    st.relativeResidual = std::sqrt(rr / bb);
    return st;
}

} // namespace granula
