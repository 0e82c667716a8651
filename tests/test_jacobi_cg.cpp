// The viscous solvers' CGs (fluid/jacobi_cg, fluid/red_black_cg) against a manufactured
// solution: b = A x_true by a plain matrix-vector product written here, for periodic and walled
// axes, one-cell and two-cell axes (the boundary branches of its rows), and a grid above the
// threading threshold on every available thread.
#include "fluid/face_field.hpp"
#include "fluid/jacobi_cg.hpp"
#include "fluid/red_black_cg.hpp"
#include "stencil_product.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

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

template <class Cg> double solveError(const Problem& p) {
    Cg cg(p.n[0], p.n[1], p.n[2], p.periodic);
    std::vector<double> x(p.b.size(), 0.0);
    const SolveStats st = cg.solve(p.A, p.b, x, 1e-12, 2000);
    EXPECT_LT(st.relativeResidual, 1e-12);
    double err = 0;
    for (std::size_t c = 0; c < x.size(); ++c) err = std::max(err, std::abs(x[c] - p.xTrue[c]));
    return err;
}
double solveError(const Problem& p) {
    return solveError<JacobiCg>(p);
}

double norm(const std::vector<double>& v) {
    double s = 0;
    for (double a : v) s += a * a;
    return std::sqrt(s);
}

// ||b − A x|| / ||b||, by the plain product.
double trueResidual(const Problem& p, const std::vector<double>& x) {
    std::vector<double> r = stencilProduct(p.A, p.n, x);
    for (std::size_t c = 0; c < r.size(); ++c) r[c] = p.b[c] - r[c];
    return norm(r) / norm(p.b);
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

TEST(RedBlackCg, SolvesAManufacturedSystemOnWalledAndEvenPeriodicAxes) {
    // Odd lengths on walled axes (rows of alternating lengths), even ones where periodic.
    const struct {
        int n[3];
        std::array<bool, 3> periodic;
    } grids[] = {{{7, 5, 4}, {false, false, false}},
                 {{8, 5, 4}, {true, false, true}},
                 {{6, 4, 8}, {true, true, true}},
                 {{5, 6, 3}, {false, true, false}}};
    for (const auto& g : grids) {
        ASSERT_TRUE(RedBlackCg::applies(g.n, g.periodic));
        EXPECT_LT(solveError<RedBlackCg>(makeProblem(g.n[0], g.n[1], g.n[2], g.periodic, 3)), 1e-9)
            << g.n[0] << g.n[1] << g.n[2];
    }
}

TEST(RedBlackCg, OneAndTwoCellAxesTakeTheBoundaryBranches) {
    EXPECT_LT(solveError<RedBlackCg>(makeProblem(1, 6, 5, {false, true, false}, 4)), 1e-9);
    EXPECT_LT(solveError<RedBlackCg>(makeProblem(2, 6, 5, {true, false, false}, 5)), 1e-9);
    EXPECT_LT(solveError<RedBlackCg>(makeProblem(2, 3, 4, {false, false, true}, 6)), 1e-9);
    EXPECT_LT(solveError<RedBlackCg>(makeProblem(3, 1, 1, {false, false, false}, 8)), 1e-9);
}

TEST(RedBlackCg, AnOddPeriodicAxisHasNoColouring) {
    const int n[3] = {7, 6, 4};
    EXPECT_FALSE(RedBlackCg::applies(n, {true, false, false}));
    EXPECT_TRUE(RedBlackCg::applies(n, {false, true, true}));
    EXPECT_THROW(RedBlackCg(7, 6, 4, {true, false, false}), std::invalid_argument);
}

// The reason for it: the Schur complement's condition number is the scaled system's over
// (1 + ρ)², so CG needs about half the iterations to the same residual of the whole system,
// and the residual it reports is the true one (the red rows are solved exactly).
TEST(RedBlackCg, HalvesJacobiCgsIterationsToTheSameTrueResidual) {
    const Problem p = makeProblem(16, 12, 10, {false, true, false}, 9);
    const double tol = 1e-8;
    std::vector<double> xJ(p.b.size(), 0.0), xR(p.b.size(), 0.0);
    JacobiCg jacobi(16, 12, 10, p.periodic);
    RedBlackCg redBlack(16, 12, 10, p.periodic);
    const SolveStats j = jacobi.solve(p.A, p.b, xJ, tol, 2000);
    const SolveStats r = redBlack.solve(p.A, p.b, xR, tol, 2000);
    EXPECT_GT(j.iterations, 40);
    EXPECT_LT(r.iterations, 0.6 * j.iterations) << r.iterations << " against " << j.iterations;
    EXPECT_LE(r.relativeResidual, tol);
    EXPECT_NEAR(trueResidual(p, xR), r.relativeResidual, 0.05 * tol);
    EXPECT_LE(trueResidual(p, xJ), 1.05 * tol);
}

TEST(RedBlackCg, StartsFromTheGuessAndStopsAtOnceOnTheSolution) {
    const Problem p = makeProblem(9, 6, 5, {false, false, false}, 10);
    RedBlackCg cg(9, 6, 5, p.periodic);
    std::vector<double> x = p.xTrue;
    const SolveStats st = cg.solve(p.A, p.b, x, 1e-10, 2000);
    EXPECT_EQ(st.iterations, 0);
    for (std::size_t c = 0; c < x.size(); ++c) EXPECT_NEAR(x[c], p.xTrue[c], 1e-12);
    std::vector<double> zero(p.b.size(), 0.0), x0(p.b.size(), 1.0);
    cg.solve(p.A, zero, x0, 1e-10); // b = 0 from x = 1: the red cells too go to 0
    for (double v : x0) EXPECT_NEAR(v, 0.0, 1e-12);
}

TEST(RedBlackCg, ThreadedSolveGivesTheSameBitsAsOneThread) {
    const Problem p = makeProblem(24, 20, 20, {true, false, false}, 7);
    ASSERT_GT(p.b.size(), kParallelCells);
    auto solve = [&] {
        RedBlackCg cg(24, 20, 20, p.periodic);
        std::vector<double> x(p.b.size(), 0.0);
        cg.solve(p.A, p.b, x, 1e-12, 2000);
        return x;
    };
    const std::vector<double> threaded = solve();
    const int threads = omp_get_max_threads();
    omp_set_num_threads(1);
    const std::vector<double> serial = solve();
    omp_set_num_threads(threads);
    double err = 0;
    for (std::size_t c = 0; c < serial.size(); ++c)
        err = std::max(err, std::abs(serial[c] - p.xTrue[c]));
    EXPECT_LT(err, 1e-9);
    EXPECT_EQ(threaded, serial);
}
