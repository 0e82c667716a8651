// CG on the black cells' Schur complement (see red_black_cg.hpp).
#include "fluid/red_black_cg.hpp"

#include "fluid/face_field.hpp"

#include <omp.h>

#include <cmath>
#include <stdexcept>

namespace granula {

bool RedBlackCg::applies(const int n[3], std::array<bool, 3> periodic) {
    for (int a = 0; a < 3; ++a)
        if (periodic[a] && n[a] % 2 != 0) return false;
    return true;
}

RedBlackCg::RedBlackCg(int n0, int n1, int n2, std::array<bool, 3> periodic)
    : n_{n0, n1, n2}, periodic_(periodic) {
    if (!applies(n_, periodic_))
        throw std::invalid_argument("RedBlackCg: a periodic axis of odd length has no red-black "
                                    "colouring (use JacobiCg there)");
    red_.colour = 0, black_.colour = 1;
    for (Colour* col : {&red_, &black_}) {
        Colour& C = *col;
        C.rowStart.reserve(std::size_t(n1) * n2 + 1);
        C.planeStart.reserve(std::size_t(n2) + 1);
        for (int k = 0; k < n2; ++k) {
            C.planeStart.push_back(std::uint32_t(C.full.size()));
            for (int j = 0; j < n1; ++j) {
                C.rowStart.push_back(std::uint32_t(C.full.size()));
                for (int i = C.offset(j, k); i < n0; i += 2)
                    C.full.push_back(
                        std::uint32_t(i + std::size_t(n0) * (j + std::size_t(n1) * k)));
            }
        }
        C.planeStart.push_back(std::uint32_t(C.full.size()));
        C.rowStart.push_back(std::uint32_t(C.full.size()));
        for (auto& c : C.c) c.assign(C.full.size(), 0.0);
        C.sqrtD.assign(C.full.size(), 0.0);
    }
    zeroRow_.assign(std::size_t(n0 + 1) / 2 + 1, 0.0);
    planeSum_.assign(std::size_t(n2) * 4, 0.0);
}

// The couplings of both colours' cells in plane k: a/√(d_c d_m) towards each neighbour m, the
// coupling towards −a being the one its neighbour stores towards +a (A is read only there, as
// JacobiCg reads it). A side with no neighbour keeps a zero coupling.
void RedBlackCg::scale(const StencilSystem& A, int k) {
    const int n[3] = {n_[0], n_[1], n_[2]};
    const std::size_t stride[3] = {1, std::size_t(n[0]), std::size_t(n[0]) * n[1]};
    const double* isd = isd_.data();
    for (Colour* col : {&red_, &black_}) {
        Colour& C = *col;
        for (std::uint32_t h = C.planeStart[k]; h < C.planeStart[k + 1]; ++h) {
            const std::size_t c = C.full[h];
            const int I[3] = {int(c % stride[1]), int(c / stride[1] % std::size_t(n[1])), k};
            for (int a = 0; a < 3; ++a) {
                double up = 0, down = 0;
                if (I[a] + 1 < n[a] || periodic_[a]) {
                    const std::size_t m =
                        I[a] + 1 < n[a] ? c + stride[a] : c - stride[a] * (n[a] - 1);
                    up = A.off[2 * a + 1][c] * isd[c] * isd[m];
                }
                if (I[a] > 0 || periodic_[a]) {
                    const std::size_t m = I[a] > 0 ? c - stride[a] : c + stride[a] * (n[a] - 1);
                    down = A.off[2 * a + 1][m] * isd[m] * isd[c];
                }
                C.c[2 * a][h] = down;
                C.c[2 * a + 1][h] = up;
            }
            C.sqrtD[h] = A.diag[c] * isd[c]; // √d = d/√d: no second square root
        }
    }
}

// out = C_{to,from} v on plane k of colour `to`: each cell's six neighbours are of the other
// colour. In compact order a cell of a row whose first cell is at i = o has its ±x neighbours
// at h + o and h + o − 1 of the other colour's same row, and its ±y, ±z neighbours at h of
// theirs (those rows start at the same i). The first and last cell of a row test their ±x
// sides; a missing row is read as zeros (its couplings are zero too).
void RedBlackCg::couple(const Colour& to, const Colour& from, const double* v, double* out, int k,
                        const double* w, double beta) const {
    const int n0 = n_[0], n1 = n_[1], n2 = n_[2];
    const double* zero = zeroRow_.data();
    const bool hasB = k > 0 || periodic_[2], hasT = k + 1 < n2 || periodic_[2];
    const int km = k > 0 ? k - 1 : n2 - 1, kp = k + 1 < n2 ? k + 1 : 0;
    const std::uint32_t* fromRow = from.rowStart.data();
    // Without w, βw reads the zero row with β = 0 (one kernel for both).
    const bool combined = w != nullptr;
    if (!combined) beta = 0;
    for (int j = 0; j < n1; ++j) {
        const std::size_t row = j + std::size_t(n1) * k;
        const std::uint32_t s = to.rowStart[row], len = to.rowStart[row + 1] - s;
        if (len == 0) continue;
        const int o = to.offset(j, k);
        const bool hasS = j > 0 || periodic_[1], hasN = j + 1 < n1 || periodic_[1];
        const int jm = j > 0 ? j - 1 : n1 - 1, jp = j + 1 < n1 ? j + 1 : 0;
        const std::uint32_t rX = fromRow[row], lenX = fromRow[row + 1] - rX;
        const std::uint32_t rS = fromRow[jm + std::size_t(n1) * k],
                            rN = fromRow[jp + std::size_t(n1) * k],
                            rB = fromRow[j + std::size_t(n1) * km],
                            rT = fromRow[j + std::size_t(n1) * kp];
        auto at = [&](const double* base, bool has, std::uint32_t start) {
            return has && base != nullptr ? base + start : zero;
        };
        const double *vx = v + rX, *vS = at(v, hasS, rS), *vN = at(v, hasN, rN),
                     *vB = at(v, hasB, rB), *vT = at(v, hasT, rT);
        const double *wx = combined ? w + rX : zero, *wS = at(w, hasS, rS), *wN = at(w, hasN, rN),
                     *wB = at(w, hasB, rB), *wT = at(w, hasT, rT);
        const double *c0 = to.c[0].data() + s, *c1 = to.c[1].data() + s, *c2 = to.c[2].data() + s,
                     *c3 = to.c[3].data() + s, *c4 = to.c[4].data() + s, *c5 = to.c[5].data() + s;
        double* y = out + s;
        // The ±x reads of a row's ends: a wall (zero coupling) or the periodic wrap.
        auto cellAt = [&](std::uint32_t h) {
            const int i = o + 2 * int(h);
            double west = 0, east = 0;
            const std::uint32_t none = ~0u;
            const std::uint32_t wi = i > 0 ? h + o - 1 : periodic_[0] && lenX > 0 ? lenX - 1 : none;
            const std::uint32_t ei = i + 1 < n0 ? h + o : periodic_[0] && lenX > 0 ? 0 : none;
            if (wi != none) west = vx[wi] + (combined ? beta * wx[wi] : 0.0);
            if (ei != none) east = vx[ei] + (combined ? beta * wx[ei] : 0.0);
            y[h] = c0[h] * west + c1[h] * east + c2[h] * (vS[h] + beta * wS[h]) +
                   c3[h] * (vN[h] + beta * wN[h]) + c4[h] * (vB[h] + beta * wB[h]) +
                   c5[h] * (vT[h] + beta * wT[h]);
        };
        cellAt(0);
        if (len == 1) continue;
        if (combined) {
#pragma omp simd
            for (std::uint32_t h = 1; h < len - 1; ++h)
                y[h] = c0[h] * (vx[h + o - 1] + beta * wx[h + o - 1]) +
                       c1[h] * (vx[h + o] + beta * wx[h + o]) + c2[h] * (vS[h] + beta * wS[h]) +
                       c3[h] * (vN[h] + beta * wN[h]) + c4[h] * (vB[h] + beta * wB[h]) +
                       c5[h] * (vT[h] + beta * wT[h]);
        } else {
#pragma omp simd
            for (std::uint32_t h = 1; h < len - 1; ++h)
                y[h] = c0[h] * vx[h + o - 1] + c1[h] * vx[h + o] + c2[h] * vS[h] + c3[h] * vN[h] +
                       c4[h] * vB[h] + c5[h] * vT[h];
        }
        cellAt(len - 1);
    }
}

// p = r + βp and q = p − q (q held C_br C_rb p) over h0..h1; returns p·q. (A size_t count
// from 0: with the 32-bit index running from h0, GCC left the loop scalar.)
static double directionAndProduct(const double* r, double* p, double* q, double beta,
                                  std::uint32_t h0, std::uint32_t h1) {
    double pq = 0;
    const std::size_t n = h1 - h0;
    r += h0, p += h0, q += h0;
#pragma omp simd reduction(+ : pq)
    for (std::size_t h = 0; h < n; ++h) {
        const double ph = r[h] + beta * p[h], qh = ph - q[h];
        p[h] = ph, q[h] = qh;
        pq += ph * qh;
    }
    return pq;
}

// One parallel region; every loop splits the planes the same way (static schedule over nz).
// A pass over one colour reads the other colour's values of the planes beside it, so a
// barrier separates the passes. Dot products: per plane, then summed in plane order by every
// thread.
SolveStats RedBlackCg::solve(const StencilSystem& A, const std::vector<double>& b,
                             std::vector<double>& x, double tol, int maxIterations) {
    const std::size_t n = size();
    const int nz = n_[2];
    const std::size_t plane = std::size_t(n_[0]) * n_[1];
    const std::size_t nr = red_.full.size(), nb = black_.full.size();
    isd_.resize(n);
    bRed_.resize(nr), t_.resize(nr);
    y_.resize(nb), r_.resize(nb), p_.resize(nb), q_.resize(nb);
    const bool parallel = n > kParallelCells;
    const int threads = parallel ? omp_get_max_threads() : 1;
    double* sums = planeSum_.data();
    SolveStats st;
#pragma omp parallel num_threads(threads) if (parallel)
    {
        auto total = [&](int slot) {
            double sum = 0;
            for (int k = 0; k < nz; ++k) sum += sums[4 * k + slot];
            return sum;
        };
        const double* d = A.diag.data();
#pragma omp for schedule(static)
        for (int k = 0; k < nz; ++k) {
            double bb = 0;
            for (std::size_t c = plane * k; c < plane * (k + 1); ++c) {
                isd_[c] = 1.0 / std::sqrt(d[c]);
                bb += b[c] * b[c];
            }
            sums[4 * k + 3] = bb;
        }
#pragma omp for schedule(static)
        for (int k = 0; k < nz; ++k) {
            scale(A, k);
            for (std::uint32_t h = red_.planeStart[k]; h < red_.planeStart[k + 1]; ++h)
                bRed_[h] = b[red_.full[h]] * isd_[red_.full[h]];
            for (std::uint32_t h = black_.planeStart[k]; h < black_.planeStart[k + 1]; ++h)
                y_[h] = x[black_.full[h]] * black_.sqrtD[h];
        }
        // t = C_rb y (the start's red part would be b̂_r + t).
#pragma omp for schedule(static)
        for (int k = 0; k < nz; ++k) couple(red_, black_, y_.data(), t_.data(), k);
            // r = b̂_b + C_br b̂_r − S y with S y = y − C_br t, so r = b̂_b − y + C_br (t + b̂_r)
            // (one pass, in couple()'s v + βw form); p = r.
#pragma omp for schedule(static)
        for (int k = 0; k < nz; ++k) {
            couple(black_, red_, t_.data(), q_.data(), k, bRed_.data(), 1.0);
            double rz = 0, rr = 0;
            for (std::uint32_t h = black_.planeStart[k]; h < black_.planeStart[k + 1]; ++h) {
                const double bh = b[black_.full[h]] * isd_[black_.full[h]];
                r_[h] = bh - y_[h] + q_[h];
                p_[h] = r_[h];
                rz += r_[h] * r_[h];
                const double sr = black_.sqrtD[h] * r_[h];
                rr += sr * sr;
            }
            sums[4 * k + 1] = rz, sums[4 * k + 2] = rr;
        }
        const double target = tol * tol * total(3);
        double rz = total(1), rr = total(2);
        int iterations = 0;
        // Each iteration forms the direction p = r + βp where it is read: the red pass reads
        // r + βp of the black cells beside it, and the black pass, after the barrier, stores
        // its own cells' p. (The first iteration has β = 0 and p = r.)
        double beta = 0;
        while (rr > target && iterations < maxIterations) {
#pragma omp for schedule(static)
            for (int k = 0; k < nz; ++k)
                couple(red_, black_, r_.data(), t_.data(), k, p_.data(), beta);
#pragma omp for schedule(static)
            for (int k = 0; k < nz; ++k) {
                couple(black_, red_, t_.data(), q_.data(), k);
                sums[4 * k] = directionAndProduct(r_.data(), p_.data(), q_.data(), beta,
                                                  black_.planeStart[k], black_.planeStart[k + 1]);
            }
            const double pq = total(0);
            if (pq <= 0) break;
            const double a = rz / pq;
#pragma omp for schedule(static)
            for (int k = 0; k < nz; ++k) {
                double rzK = 0, rrK = 0;
                const std::uint32_t h0 = black_.planeStart[k];
                const std::size_t count = black_.planeStart[k + 1] - h0;
                double *yk = y_.data() + h0, *rk = r_.data() + h0;
                const double *pk = p_.data() + h0, *qk = q_.data() + h0,
                             *sd = black_.sqrtD.data() + h0;
#pragma omp simd reduction(+ : rzK, rrK)
                for (std::size_t h = 0; h < count; ++h) {
                    yk[h] += a * pk[h];
                    rk[h] -= a * qk[h];
                    rzK += rk[h] * rk[h];
                    const double sr = sd[h] * rk[h];
                    rrK += sr * sr;
                }
                sums[4 * k + 1] = rzK, sums[4 * k + 2] = rrK;
            }
            const double rzNew = total(1);
            rr = total(2);
            beta = rzNew / rz;
            rz = rzNew;
            ++iterations;
        }
        // The red cells from the black ones: x̂_r = b̂_r + C_rb y.
#pragma omp for schedule(static)
        for (int k = 0; k < nz; ++k) {
            couple(red_, black_, y_.data(), t_.data(), k);
            for (std::uint32_t h = red_.planeStart[k]; h < red_.planeStart[k + 1]; ++h)
                x[red_.full[h]] = (bRed_[h] + t_[h]) * isd_[red_.full[h]];
            for (std::uint32_t h = black_.planeStart[k]; h < black_.planeStart[k + 1]; ++h)
                x[black_.full[h]] = y_[h] * isd_[black_.full[h]];
        }
#pragma omp master
        {
            st.iterations = iterations;
            const double bb = total(3);
            st.relativeResidual = bb > 0 ? std::sqrt(rr / bb) : 0.0;
        }
    }
    return st;
}

} // namespace granula
