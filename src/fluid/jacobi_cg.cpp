// Diagonally preconditioned CG (see jacobi_cg.hpp).
#include "fluid/jacobi_cg.hpp"

#include "fluid/face_field.hpp"

#include <cmath>

namespace granula {

JacobiCg::JacobiCg(int n0, int n1, int n2, std::array<bool, 3> periodic)
    : n_{n0, n1, n2}, periodic_(periodic) {}

double JacobiCg::applyAndDot(const StencilSystem& A, const std::vector<double>& v,
                             std::vector<double>& out) const {
    const int nx = n_[0], ny = n_[1], nz = n_[2];
    const std::size_t sx = 1, sy = std::size_t(nx), sz = std::size_t(nx) * ny;
    double dotv = 0;
#pragma omp parallel for schedule(static) reduction(+ : dotv) if (size() > kParallelCells)
    for (int k = 0; k < nz; ++k) {
        // Off-grid neighbours have zero coefficients (non-periodic) or wrap (periodic); a
        // clamped index keeps the access valid in the first case.
        const std::size_t km = k > 0 ? k - 1 : (periodic_[2] ? nz - 1 : 0);
        const std::size_t kp = k + 1 < nz ? k + 1 : (periodic_[2] ? 0 : nz - 1);
        for (int j = 0; j < ny; ++j) {
            const std::size_t jm = j > 0 ? j - 1 : (periodic_[1] ? ny - 1 : 0);
            const std::size_t jp = j + 1 < ny ? j + 1 : (periodic_[1] ? 0 : ny - 1);
            const std::size_t row = sy * j + sz * k;
            const std::size_t rowS = sy * jm + sz * k, rowN = sy * jp + sz * k;
            const std::size_t rowB = sy * j + sz * km, rowT = sy * j + sz * kp;
            for (int i = 0; i < nx; ++i) {
                const std::size_t c = row + i;
                const std::size_t im = i > 0 ? i - 1 : (periodic_[0] ? nx - 1 : 0);
                const std::size_t ip = i + 1 < nx ? i + 1 : (periodic_[0] ? 0 : nx - 1);
                const double av = A.diag[c] * v[c] - A.off[0][c] * v[row + im * sx] -
                                  A.off[1][c] * v[row + ip * sx] - A.off[2][c] * v[rowS + i] -
                                  A.off[3][c] * v[rowN + i] - A.off[4][c] * v[rowB + i] -
                                  A.off[5][c] * v[rowT + i];
                out[c] = av;
                dotv += v[c] * av;
            }
        }
    }
    return dotv;
}

SolveStats JacobiCg::solve(const StencilSystem& A, const std::vector<double>& b,
                           std::vector<double>& x, double tol, int maxIterations) {
    const std::size_t n = size();
    r_.resize(n), z_.resize(n), p_.resize(n), q_.resize(n);
    applyAndDot(A, x, q_);
    double bb = 0, rz = 0, rr = 0;
    const bool parallel = n > kParallelCells;
#pragma omp parallel for schedule(static) reduction(+ : bb, rz, rr) if (parallel)
    for (std::size_t c = 0; c < n; ++c) {
        bb += b[c] * b[c];
        r_[c] = b[c] - q_[c];
        z_[c] = r_[c] / A.diag[c];
        p_[c] = z_[c];
        rz += r_[c] * z_[c];
        rr += r_[c] * r_[c];
    }
    SolveStats st;
    const double target = tol * tol * bb;
    while (rr > target && st.iterations < maxIterations) {
        const double pq = applyAndDot(A, p_, q_);
        if (pq <= 0) break;
        const double a = rz / pq;
        double rzNew = 0, rrNew = 0;
#pragma omp parallel for schedule(static) reduction(+ : rzNew, rrNew) if (parallel)
        for (std::size_t c = 0; c < n; ++c) {
            x[c] += a * p_[c];
            r_[c] -= a * q_[c];
            z_[c] = r_[c] / A.diag[c];
            rzNew += r_[c] * z_[c];
            rrNew += r_[c] * r_[c];
        }
        rr = rrNew;
        const double beta = rzNew / rz;
        rz = rzNew;
#pragma omp parallel for schedule(static) if (parallel)
        for (std::size_t c = 0; c < n; ++c) p_[c] = z_[c] + beta * p_[c];
        ++st.iterations;
    }
    st.relativeResidual = bb > 0 ? std::sqrt(rr / bb) : 0.0;
    return st;
}

} // namespace granula
