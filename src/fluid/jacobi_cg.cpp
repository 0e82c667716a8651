// Diagonally preconditioned CG (see jacobi_cg.hpp).
#include "fluid/jacobi_cg.hpp"

#include "fluid/face_field.hpp"

#include <omp.h>

#include <cmath>

namespace granula {

JacobiCg::JacobiCg(int n0, int n1, int n2, std::array<bool, 3> periodic)
    : n_{n0, n1, n2}, periodic_(periodic) {}

// out = A v on plane k, returns the plane's share of v·out. The first and last cell of a row
// take the boundary branches; the cells between need none, so that loop vectorises.
double JacobiCg::applyPlane(const StencilSystem& A, const std::vector<double>& v,
                            std::vector<double>& out, int k) const {
    const int nx = n_[0], ny = n_[1], nz = n_[2];
    const std::size_t sy = std::size_t(nx), sz = std::size_t(nx) * ny;
    // Off-grid neighbours have zero coefficients (non-periodic) or wrap (periodic); a clamped
    // index keeps the access valid in the first case.
    const std::size_t km = k > 0 ? k - 1 : (periodic_[2] ? nz - 1 : 0);
    const std::size_t kp = k + 1 < nz ? k + 1 : (periodic_[2] ? 0 : nz - 1);
    const double *d = A.diag.data(), *w = A.off[0].data(), *e = A.off[1].data(),
                 *s = A.off[2].data(), *nn = A.off[3].data(), *bt = A.off[4].data(),
                 *tp = A.off[5].data();
    const double* x = v.data();
    double* y = out.data();
    double dot = 0;
    for (int j = 0; j < ny; ++j) {
        const std::size_t jm = j > 0 ? j - 1 : (periodic_[1] ? ny - 1 : 0);
        const std::size_t jp = j + 1 < ny ? j + 1 : (periodic_[1] ? 0 : ny - 1);
        const std::size_t row = sy * j + sz * k;
        // Offsets from a cell of this row to its neighbours in the other rows.
        const std::ptrdiff_t dS = std::ptrdiff_t(sy * jm + sz * k) - std::ptrdiff_t(row),
                             dN = std::ptrdiff_t(sy * jp + sz * k) - std::ptrdiff_t(row),
                             dB = std::ptrdiff_t(sy * j + sz * km) - std::ptrdiff_t(row),
                             dT = std::ptrdiff_t(sy * j + sz * kp) - std::ptrdiff_t(row);
        auto cellAt = [&](std::size_t c, std::size_t cw, std::size_t ce) {
            const double av = d[c] * x[c] - w[c] * x[cw] - e[c] * x[ce] - s[c] * x[c + dS] -
                              nn[c] * x[c + dN] - bt[c] * x[c + dB] - tp[c] * x[c + dT];
            y[c] = av;
            return x[c] * av;
        };
        if (nx == 1) {
            dot += cellAt(row, row, row);
            continue;
        }
        dot += cellAt(row, periodic_[0] ? row + nx - 1 : row, row + 1);
        double inner = 0;
        for (std::size_t c = row + 1; c < row + nx - 1; ++c) {
            const double av = d[c] * x[c] - w[c] * x[c - 1] - e[c] * x[c + 1] - s[c] * x[c + dS] -
                              nn[c] * x[c + dN] - bt[c] * x[c + dB] - tp[c] * x[c + dT];
            y[c] = av;
            inner += x[c] * av;
        }
        dot += inner;
        const std::size_t last = row + nx - 1;
        dot += cellAt(last, last - 1, periodic_[0] ? row : last);
    }
    return dot;
}

// One parallel region for the whole solve: a fork and join per call, three barriers per
// iteration. The loops all split the planes k the same way (static schedule over nz), so each
// thread updates the cells whose product it computed; only the matrix-vector product reads
// other threads' planes, after a barrier. The dot products are summed from per-thread
// partials in thread order: every thread gets the same value, the same in every run.
SolveStats JacobiCg::solve(const StencilSystem& A, const std::vector<double>& b,
                           std::vector<double>& x, double tol, int maxIterations) {
    const std::size_t n = size();
    r_.resize(n), z_.resize(n), p_.resize(n), q_.resize(n), invDiag_.resize(n);
    const int nz = n_[2];
    const std::size_t plane = std::size_t(n_[0]) * n_[1];
    const bool parallel = n > kParallelCells;
    const int threads = parallel ? omp_get_max_threads() : 1;
    constexpr std::size_t kStride = 8; // 64 bytes per thread, against sharing a cache line
    partial_.assign(std::size_t(threads) * kStride, 0.0);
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
        {
            double bb = 0, rz = 0, rr = 0;
#pragma omp for schedule(static) nowait
            for (int k = 0; k < nz; ++k) {
                applyPlane(A, x, q_, k);
                for (std::size_t c = plane * k; c < plane * (k + 1); ++c) {
                    invDiag_[c] = 1.0 / A.diag[c];
                    r_[c] = b[c] - q_[c];
                    z_[c] = r_[c] * invDiag_[c];
                    p_[c] = z_[c];
                    bb += b[c] * b[c];
                    rz += r_[c] * z_[c];
                    rr += r_[c] * r_[c];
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
            for (int k = 0; k < nz; ++k) pq += applyPlane(A, p_, q_, k);
            mine[3] = pq;
#pragma omp barrier
            pq = total(3);
            if (pq <= 0) break;
            const double a = rz / pq;
            double rzNew = 0, rrNew = 0;
#pragma omp for schedule(static) nowait
            for (int k = 0; k < nz; ++k)
                for (std::size_t c = plane * k; c < plane * (k + 1); ++c) {
                    x[c] += a * p_[c];
                    r_[c] -= a * q_[c];
                    z_[c] = r_[c] * invDiag_[c];
                    rzNew += r_[c] * z_[c];
                    rrNew += r_[c] * r_[c];
                }
            mine[1] = rzNew, mine[2] = rrNew;
#pragma omp barrier
            rzNew = total(1), rr = total(2);
            const double beta = rzNew / rz;
            rz = rzNew;
#pragma omp for schedule(static) // its barrier: the next product reads the whole of p
            for (int k = 0; k < nz; ++k)
                for (std::size_t c = plane * k; c < plane * (k + 1); ++c)
                    p_[c] = z_[c] + beta * p_[c];
            ++iterations;
        }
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
