// The viscous solver's CG (fluid/jacobi_cg) against a manufactured solution: b = A x_true by a
// plain matrix-vector product written here, for periodic and walled axes, one-cell and
// two-cell axes (the boundary branches of its rows), and a grid above the threading threshold
// on every available thread.
#include "fluid/face_field.hpp"
#include "fluid/jacobi_cg.hpp"
#include "stencil_product.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <random>

using namespace granula;

namespace {

struct Problem {
    int n[3];
    std::array<bool, 3> periodic;
    StencilSystem A;
    std::vector<double> xTrue, b;
};

// A symmetric, diagonally dominant 7-point system with random face couplings (zero across a
// walled side) and a mass term, like the viscous Helmholtz systems.
Problem makeProblem(int n0, int n1, int n2, std::array<bool, 3> periodic, unsigned seed) {
    Problem p{{n0, n1, n2}, periodic, {}, {}, {}};
    const std::size_t N = std::size_t(n0) * n1 * n2;
    p.A.resize(N);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> coupling(0.1, 3.0), value(-1.0, 1.0);
    auto idx = [&](int i, int j, int k) { return i + std::size_t(n0) * (j + std::size_t(n1) * k); };
    for (int k = 0; k < n2; ++k)
        for (int j = 0; j < n1; ++j)
            for (int i = 0; i < n0; ++i) {
                const int I[3] = {i, j, k};
                for (int d = 0; d < 3; ++d) {
                    // The face towards +d, shared with the neighbour's face towards -d.
                    int J[3] = {i, j, k};
                    if (I[d] + 1 < p.n[d])
                        J[d] = I[d] + 1;
                    else if (periodic[d] && p.n[d] > 1)
                        J[d] = 0;
                    else
                        continue;
                    const double a = coupling(rng);
                    const std::size_t c = idx(i, j, k), nb = idx(J[0], J[1], J[2]);
                    p.A.off[2 * d + 1][c] += a;
                    p.A.off[2 * d][nb] += a;
                }
            }
    for (std::size_t c = 0; c < N; ++c) {
        double sum = 0.5; // the mass term
        for (int f = 0; f < 6; ++f) sum += p.A.off[f][c];
        p.A.diag[c] = sum;
    }
    p.xTrue.resize(N);
    for (double& v : p.xTrue) v = value(rng);
    p.b = stencilProduct(p.A, p.n, p.xTrue);
    return p;
}

double solveError(const Problem& p) {
    JacobiCg cg(p.n[0], p.n[1], p.n[2], p.periodic);
    std::vector<double> x(p.b.size(), 0.0);
    const SolveStats st = cg.solve(p.A, p.b, x, 1e-12, 2000);
    EXPECT_LT(st.relativeResidual, 1e-12);
    double err = 0;
    for (std::size_t c = 0; c < x.size(); ++c) err = std::max(err, std::abs(x[c] - p.xTrue[c]));
    return err;
}

} // namespace

TEST(JacobiCg, SolvesAManufacturedSystemOnWalledAndPeriodicAxes) {
    for (std::array<bool, 3> per :
         {std::array<bool, 3>{false, false, false}, std::array<bool, 3>{true, false, true},
          std::array<bool, 3>{true, true, true}})
        EXPECT_LT(solveError(makeProblem(7, 5, 4, per, 3)), 1e-9) << per[0] << per[1] << per[2];
}

TEST(JacobiCg, OneAndTwoCellAxesTakeTheBoundaryBranches) {
    EXPECT_LT(solveError(makeProblem(1, 6, 5, {false, true, false}, 4)), 1e-9);
    EXPECT_LT(solveError(makeProblem(2, 6, 5, {true, false, false}, 5)), 1e-9);
    EXPECT_LT(solveError(makeProblem(2, 3, 4, {false, false, true}, 6)), 1e-9);
}

TEST(JacobiCg, ThreadedSolveAboveTheThresholdMatchesOneThread) {
    // 24 x 20 x 20 = 9600 cells > kParallelCells: the parallel region runs on every thread.
    const Problem p = makeProblem(24, 20, 20, {true, false, false}, 7);
    ASSERT_GT(p.b.size(), kParallelCells);
    EXPECT_LT(solveError(p), 1e-9);
    const int threads = omp_get_max_threads();
    omp_set_num_threads(1);
    const double serial = solveError(p);
    omp_set_num_threads(threads);
    EXPECT_LT(serial, 1e-9);
}
