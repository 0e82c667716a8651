// Diagonally preconditioned CG on the scaled system (see jacobi_cg.hpp).
#include "fluid/jacobi_cg.hpp"

#include "fluid/face_field.hpp"

#include <omp.h>

#include <cmath>

namespace granula {

JacobiCg::JacobiCg(int n0, int n1, int n2, std::array<bool, 3> periodic)
    : n_{n0, n1, n2}, periodic_(periodic) {}

// Â = D^-½ A D^-½: the coupling of cell c to its +d neighbour m becomes a/√(d_c d_m). A side
// with no neighbour (a wall, or a one-cell axis that is not periodic) keeps a zero coupling.
void JacobiCg::scalePlane(const StencilSystem& A, int k) {
    const int n[3] = {n_[0], n_[1], n_[2]};
    const std::size_t stride[3] = {1, std::size_t(n[0]), std::size_t(n[0]) * n[1]};
    const double* d = A.diag.data();
    for (int j = 0; j < n[1]; ++j)
        for (int i = 0; i < n[0]; ++i) {
            const int I[3] = {i, j, k};
            const std::size_t c = i + stride[1] * j + stride[2] * k;
            for (int a = 0; a < 3; ++a) {
                double v = 0;
                if (I[a] + 1 < n[a] || periodic_[a]) {
                    const std::size_t m =
                        I[a] + 1 < n[a] ? c + stride[a] : c - stride[a] * (n[a] - 1);
                    v = A.off[2 * a + 1][c] / std::sqrt(d[c] * d[m]);
                }
                coupling_[a][c] = v;
            }
        }
}

double JacobiCg::applyPlane(const std::vector<double>& v, std::vector<double>& out, int k) const {
    const int nx = n_[0], ny = n_[1], nz = n_[2];
    const std::size_t sy = std::size_t(nx), sz = std::size_t(nx) * ny;
    const double *E = coupling_[0].data(), *N = coupling_[1].data(), *T = coupling_[2].data();
    const double* zero = zeroRow_.data();
    const double* x = v.data();
    double* y = out.data();
    // The plane's neighbours: the index of the plane below/above, and whether it exists.
    const bool hasB = k > 0 || periodic_[2], hasT = k + 1 < nz || periodic_[2];
    const std::size_t km = k > 0 ? k - 1 : nz - 1, kp = k + 1 < nz ? k + 1 : 0;
    double dot = 0;
    for (int j = 0; j < ny; ++j) {
        const bool hasS = j > 0 || periodic_[1], hasN = j + 1 < ny || periodic_[1];
        const std::size_t jm = j > 0 ? j - 1 : ny - 1, jp = j + 1 < ny ? j + 1 : 0;
        const std::size_t row = sy * j + sz * k;
        // Per row: the neighbour rows' values and the couplings to them (a missing neighbour
        // reads this row's values with a zero coupling).
        const std::size_t rS = sy * jm + sz * k, rN = sy * jp + sz * k, rB = sy * j + sz * km,
                          rT = sy * j + sz * kp;
        const double *xS = x + (hasS ? rS : row), *xN = x + (hasN ? rN : row),
                     *xB = x + (hasB ? rB : row), *xT = x + (hasT ? rT : row);
        const double *cS = hasS ? N + rS : zero, *cN = hasN ? N + row : zero,
                     *cB = hasB ? T + rB : zero, *cT = hasT ? T + row : zero;
        const double* xr = x + row;
        const double* cE = E + row;
        double* yr = y + row;
        auto cellAt = [&](int i, int west, int east, double cWest) {
            const double av = xr[i] - cE[i] * xr[east] - cWest * xr[west] - cS[i] * xS[i] -
                              cN[i] * xN[i] - cB[i] * xB[i] - cT[i] * xT[i];
            yr[i] = av;
            return xr[i] * av;
        };
        if (nx == 1) {
            dot += cellAt(0, 0, 0, periodic_[0] ? cE[0] : 0.0);
            continue;
        }
        dot += cellAt(0, periodic_[0] ? nx - 1 : 0, 1, periodic_[0] ? cE[nx - 1] : 0.0);
        double inner = 0;
#pragma omp simd reduction(+ : inner)
        for (int i = 1; i < nx - 1; ++i) {
            const double av = xr[i] - cE[i] * xr[i + 1] - cE[i - 1] * xr[i - 1] - cS[i] * xS[i] -
                              cN[i] * xN[i] - cB[i] * xB[i] - cT[i] * xT[i];
            yr[i] = av;
            inner += xr[i] * av;
        }
        dot += inner;
        dot += cellAt(nx - 1, nx - 2, periodic_[0] ? 0 : nx - 1, cE[nx - 2]);
    }
    return dot;
}

// One parallel region for the whole solve: a fork and join per call, three barriers per
// iteration. The loops all split the planes k the same way (static schedule over nz), so each
// thread updates the cells whose product it computed; only the matrix-vector product reads
// other threads' planes, after a barrier. The dot products are summed from per-thread
// partials in thread order: every thread gets the same value, the same in every run.
// In the scaled variables x̂ = D^½ x, r̂ = D^-½ r: r·z of Jacobi-CG is r̂·r̂, and the
// residual the tolerance is measured on is ||r||² = Σ d r̂².
SolveStats JacobiCg::solve(const StencilSystem& A, const std::vector<double>& b,
                           std::vector<double>& x, double tol, int maxIterations) {
    const std::size_t n = size();
    r_.resize(n), p_.resize(n), q_.resize(n);
    for (auto& c : coupling_) c.resize(n);
    zeroRow_.assign(std::size_t(n_[0]), 0.0);
    const int nz = n_[2];
    const std::size_t plane = std::size_t(n_[0]) * n_[1];
    const bool parallel = n > kParallelCells;
    const int threads = parallel ? omp_get_max_threads() : 1;
    constexpr std::size_t kStride = 8; // 64 bytes per thread, against sharing a cache line
    partial_.assign(std::size_t(threads) * kStride, 0.0);
    const double* d = A.diag.data();
    SolveStats st;
#pragma omp parallel num_threads(threads) if (parallel)
    {
        const int T = omp_get_num_threads();
        double* mine = partial_.data() + std::size_t(omp_get_thread_num()) * kStride;
        auto total = [&](int slot) {
            double sum = 0;
            for (int u = 0; u < T; ++u) sum += partial_[std::size_t(u) * kStride + slot];
            return sum;
        };
#pragma omp for schedule(static) // its barrier: the first product reads neighbour planes
        for (int k = 0; k < nz; ++k) {
            scalePlane(A, k);
            for (std::size_t c = plane * k; c < plane * (k + 1); ++c) x[c] *= std::sqrt(d[c]);
        }
        {
            double bb = 0, rz = 0, rr = 0;
#pragma omp for schedule(static) nowait
            for (int k = 0; k < nz; ++k) {
                applyPlane(x, q_, k);
                for (std::size_t c = plane * k; c < plane * (k + 1); ++c) {
                    r_[c] = b[c] / std::sqrt(d[c]) - q_[c];
                    p_[c] = r_[c];
                    bb += b[c] * b[c];
                    rz += r_[c] * r_[c];
                    rr += d[c] * r_[c] * r_[c];
                }
            }
            mine[0] = bb, mine[1] = rz, mine[2] = rr;
        }
#pragma omp barrier
        const double target = tol * tol * total(0);
        double rz = total(1), rr = total(2);
        int iterations = 0;
        while (rr > target && iterations < maxIterations) {
            double pq = 0;
#pragma omp for schedule(static) nowait
            for (int k = 0; k < nz; ++k) pq += applyPlane(p_, q_, k);
            mine[3] = pq;
#pragma omp barrier
            pq = total(3);
            if (pq <= 0) break;
            const double a = rz / pq;
            double rzNew = 0, rrNew = 0;
#pragma omp for schedule(static) nowait
            for (int k = 0; k < nz; ++k) {
                double* xk = x.data() + plane * k;
                double* rk = r_.data() + plane * k;
                const double *pk = p_.data() + plane * k, *qk = q_.data() + plane * k,
                             *dk = d + plane * k;
#pragma omp simd reduction(+ : rzNew, rrNew)
                for (std::size_t c = 0; c < plane; ++c) {
                    xk[c] += a * pk[c];
                    rk[c] -= a * qk[c];
                    rzNew += rk[c] * rk[c];
                    rrNew += dk[c] * rk[c] * rk[c];
                }
            }
            mine[1] = rzNew, mine[2] = rrNew;
#pragma omp barrier
            rzNew = total(1), rr = total(2);
            const double beta = rzNew / rz;
            rz = rzNew;
#pragma omp for schedule(static) // its barrier: the next product reads the whole of p
            for (int k = 0; k < nz; ++k) {
                double* pk = p_.data() + plane * k;
                const double* rk = r_.data() + plane * k;
#pragma omp simd
                for (std::size_t c = 0; c < plane; ++c) pk[c] = rk[c] + beta * pk[c];
            }
            ++iterations;
        }
#pragma omp for schedule(static) nowait
        for (int k = 0; k < nz; ++k)
            for (std::size_t c = plane * k; c < plane * (k + 1); ++c) x[c] /= std::sqrt(d[c]);
#pragma omp master
        {
            st.iterations = iterations;
            const double bb = total(0);
            st.relativeResidual = bb > 0 ? std::sqrt(rr / bb) : 0.0;
        }
    }
    return st;
}

} // namespace granula
