// Weymouth–Yue split geometric VoF advection (see vof_advection.hpp).
#include "fluid/vof_advection.hpp"

#include "fluid/plic.hpp"

#include <algorithm>
#include <cmath>

namespace granula {

namespace {

// Liquid volume (in cell volumes) leaving the donor cell through its face on side `side`
// (+1: the face at the donor's upper edge along d), for a slab of width cfl*dx.
double slabFlux(const Grid& g, const std::vector<double>& alpha,
                const std::array<bool, 3>& periodic, int i, int j, int k, int d, int side,
                double cfl) {
    const double a = alpha[g.index(i, j, k)];
    if (a <= 0.0) return 0.0;
    if (a >= 1.0) return cfl;
    const InterfacePlane plane = reconstructPlane(g, alpha, i, j, k, periodic);
    Vec3 lo = g.origin + Vec3(i * g.dx, j * g.dx, k * g.dx);
    Vec3 hi = lo + Vec3(g.dx, g.dx, g.dx);
    if (side > 0)
        lo[d] = hi[d] - cfl * g.dx;
    else
        hi[d] = lo[d] + cfl * g.dx;
    return cfl * boxLiquidFraction(plane, lo, hi);
}

} // namespace

VofAdvectionStats VofAdvection::advance(const Grid& g, const BoxBoundaries& bc,
                                        const FaceVelocity& u, double dt, long stepIndex,
                                        std::vector<double>& alpha, FaceVelocity* liquidFlux) {
    VofAdvectionStats st;
    const int n[3] = {g.nx, g.ny, g.nz};
    centre_.resize(g.cells());
    for (std::size_t c = 0; c < g.cells(); ++c) centre_[c] = alpha[c] > 0.5;
    const double rdx = dt / g.dx;
    const bool big = g.cells() > kParallelCells;
    const std::array<bool, 3> periodicAxes = {bc[0] == BoundaryKind::Periodic,
                                              bc[2] == BoundaryKind::Periodic,
                                              bc[4] == BoundaryKind::Periodic};
    for (int sweep = 0; sweep < 3; ++sweep) {
        const int d = int((stepIndex + sweep) % 3);
        const FaceComponent& ud = u.c[d];
        const bool periodic = bc[2 * d] == BoundaryKind::Periodic;
        // Signed flux through every face along d (faces 0..n[d]); wall faces carry none.
        const int nf[3] = {n[0] + (d == 0), n[1] + (d == 1), n[2] + (d == 2)};
        flux_.assign(std::size_t(nf[0]) * nf[1] * nf[2], 0.0);
        auto fidx = [&](int i, int j, int k) {
            return std::size_t(i) + std::size_t(nf[0]) * (j + std::size_t(nf[1]) * k);
        };
        double maxCfl = 0;
#pragma omp parallel for collapse(2) reduction(max : maxCfl) schedule(static) if (big)
        for (int k = 0; k < nf[2]; ++k)
            for (int j = 0; j < nf[1]; ++j)
                for (int i = 0; i < nf[0]; ++i) {
                    int I[3] = {i, j, k};
                    if (!periodic && (I[d] == 0 || I[d] == n[d])) continue;
                    const double vel = ud(i, j, k);
                    if (vel == 0.0) continue;
                    const double cfl = std::abs(vel) * rdx;
                    maxCfl = std::max(maxCfl, cfl);
                    int D[3] = {i, j, k}; // donor cell
                    if (vel > 0) D[d] -= 1;
                    if (D[d] < 0) D[d] += n[d]; // periodic: face 0's donor below is cell n − 1
                    if (D[d] >= n[d]) D[d] -= n[d];
                    const double f = slabFlux(g, alpha, periodicAxes, D[0], D[1], D[2], d,
                                              vel > 0 ? 1 : -1, std::min(cfl, 1.0));
                    flux_[fidx(i, j, k)] = vel > 0 ? f : -f;
                }
        st.maxCfl = std::max(st.maxCfl, maxCfl);
        if (periodic) {
            // Face n[d] is face 0 seen from the other side.
            for (int k = 0; k < nf[2]; ++k)
                for (int j = 0; j < nf[1]; ++j)
                    for (int i = 0; i < nf[0]; ++i) {
                        int I[3] = {i, j, k};
                        if (I[d] != n[d]) continue;
                        I[d] = 0;
                        flux_[fidx(i, j, k)] = flux_[fidx(I[0], I[1], I[2])];
                    }
        }
        if (liquidFlux) {
            FaceComponent& lf = liquidFlux->c[d];
            for (int k = 0; k < nf[2]; ++k)
                for (int j = 0; j < nf[1]; ++j)
                    for (int i = 0; i < nf[0]; ++i) lf(i, j, k) = flux_[fidx(i, j, k)];
        }
        double clipped = 0;
#pragma omp parallel for collapse(2) reduction(+ : clipped) schedule(static) if (big)
        for (int k = 0; k < n[2]; ++k)
            for (int j = 0; j < n[1]; ++j)
                for (int i = 0; i < n[0]; ++i) {
                    int U[3] = {i, j, k};
                    U[d] += 1;
                    const std::size_t c = g.index(i, j, k);
                    double a = alpha[c] + flux_[fidx(i, j, k)] - flux_[fidx(U[0], U[1], U[2])] +
                               centre_[c] * (ud(U[0], U[1], U[2]) - ud(i, j, k)) * rdx;
                    if (a < 0.0) clipped -= a, a = 0.0;
                    if (a > 1.0) clipped += a - 1.0, a = 1.0;
                    alpha[c] = a;
                }
        st.clipped += clipped;
    }
    return st;
}

} // namespace granula
