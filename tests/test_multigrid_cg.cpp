// The pressure solve's own multigrid CG (fluid/multigrid_cg) against manufactured solutions of
// the pressure Poisson equation: face coefficients Δt/ρ that jump by the density ratio across a
// drop's surface, walled (one cell pinned) and periodic axes, odd sizes, one- and two-cell axes,
// a grid that is its own coarsest level; against hypre's PFMG-CG (StructSolver) on the same
// system, and on one and two threads to the bit.
#include "fluid/face_field.hpp"
#include "fluid/multigrid_cg.hpp"
#include "fluid/struct_solver.hpp"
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

// ∇·(β∇p) with β = 1/ρ on the faces: a sphere of density 1000 (radius 0.3 of the smallest
// edge) in gas of 0.83, as a drop in the pressure equation, the face density the mean of its
// two cells'. A mass term `mass` (0: none, the cell 0 pinned as in FluidSolver) and jitter
// (random factors on the couplings) are optional.
Problem makeProblem(int n0, int n1, int n2, std::array<bool, 3> periodic, unsigned seed,
                    double mass = 0.0, double jitter = 0.0) {
    Problem p{{n0, n1, n2}, periodic, {}, {}, {}};
    const std::size_t N = std::size_t(n0) * n1 * n2;
    p.A.resize(N);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> value(-1.0, 1.0), factor(1.0 - jitter, 1.0 + jitter);
    auto idx = [&](int i, int j, int k) { return i + std::size_t(n0) * (j + std::size_t(n1) * k); };
    const double R = 0.3 * std::min({n0, n1, n2});
    auto density = [&](int i, int j, int k) {
        const double x = i + 0.5 - 0.5 * n0, y = j + 0.5 - 0.5 * n1, z = k + 0.5 - 0.5 * n2;
        return x * x + y * y + z * z < R * R ? 1000.0 : 0.83;
    };
    double betaMax = 0;
    for (int k = 0; k < n2; ++k)
        for (int j = 0; j < n1; ++j)
            for (int i = 0; i < n0; ++i) {
                const int I[3] = {i, j, k};
                for (int d = 0; d < 3; ++d) {
                    int J[3] = {i, j, k};
                    if (I[d] + 1 < p.n[d])
                        J[d] = I[d] + 1;
                    else if (periodic[d])
                        J[d] = 0; // on a one-cell axis: the cell itself, from both sides
                    else
                        continue;
                    const double rho = 0.5 * (density(i, j, k) + density(J[0], J[1], J[2]));
                    const double a = factor(rng) / rho;
                    const std::size_t c = idx(i, j, k), nb = idx(J[0], J[1], J[2]);
                    p.A.off[2 * d + 1][c] += a;
                    p.A.off[2 * d][nb] += a;
                    betaMax = std::max(betaMax, a);
                }
            }
    for (std::size_t c = 0; c < N; ++c) {
        double sum = mass * betaMax;
        for (int f = 0; f < 6; ++f) sum += p.A.off[f][c];
        p.A.diag[c] = sum;
    }
    if (mass == 0.0) p.A.diag[0] += betaMax;
    p.xTrue.resize(N);
    for (double& v : p.xTrue) v = value(rng);
    p.b = stencilProduct(p.A, p.n, p.xTrue);
    return p;
}

struct Solved {
    SolveStats stats;
    std::vector<double> x;
    double error = 0; // max |x − x_true|
};

Solved solveWithMultigrid(const Problem& p, double tol = 1e-12) {
    MultigridCg mg(p.n[0], p.n[1], p.n[2], p.periodic);
    Solved s;
    s.x.assign(p.b.size(), 0.0);
    s.stats = mg.solve(p.A, p.b, s.x, tol, 500);
    for (std::size_t c = 0; c < s.x.size(); ++c)
        s.error = std::max(s.error, std::abs(s.x[c] - p.xTrue[c]));
    return s;
}

} // namespace

TEST(MultigridCg, SolvesTheDropsPressureEquationOnWalledAndPeriodicAxes) {
    // Odd periodic sizes (7, 9) break the red-black colouring across the wrap.
    for (std::array<bool, 3> per :
         {std::array<bool, 3>{false, false, false}, std::array<bool, 3>{true, false, true},
          std::array<bool, 3>{true, true, true}}) {
        const Solved s = solveWithMultigrid(makeProblem(14, 9, 7, per, 3, 0.0, 0.3));
        EXPECT_LT(s.stats.relativeResidual, 1e-12) << per[0] << per[1] << per[2];
        EXPECT_LT(s.error, 1e-7) << per[0] << per[1] << per[2];
    }
}

TEST(MultigridCg, OneAndTwoCellAxesAndAGridThatIsItsOwnCoarsestLevel) {
    for (const Problem& p : {makeProblem(1, 16, 10, {false, true, false}, 4),
                             makeProblem(1, 16, 12, {true, false, false}, 14),
                             makeProblem(16, 1, 16, {false, true, false}, 15),
                             makeProblem(2, 12, 9, {true, false, false}, 5),
                             makeProblem(2, 3, 20, {false, false, true}, 6),
                             makeProblem(4, 4, 4, {false, false, false}, 7)}) {
        const Solved s = solveWithMultigrid(p);
        EXPECT_LT(s.stats.relativeResidual, 1e-12) << p.n[0] << p.n[1] << p.n[2];
        EXPECT_LT(s.error, 1e-7) << p.n[0] << p.n[1] << p.n[2];
    }
    // 4 x 4 x 4 is solved by the dense factorisation alone, exact but for the single
    // precision its source and solution pass through: two iterations to 10⁻¹².
    EXPECT_EQ(solveWithMultigrid(makeProblem(4, 4, 4, {false, false, false}, 7)).stats.iterations,
              2);
}

TEST(MultigridCg, HelmholtzSystemsToo) {
    const Solved s = solveWithMultigrid(makeProblem(12, 10, 8, {false, true, false}, 8, 0.5, 0.5));
    EXPECT_LT(s.stats.relativeResidual, 1e-12);
    EXPECT_LT(s.error, 1e-9);
}

// CG needs M symmetric and positive: u·Mv = v·Mu and v·Mv > 0 for random u, v. A V-cycle whose
// post-smoothing runs the colours in the pre-smoothing's order breaks the first (by 3 %); the
// V-cycle's single precision by ~4·10⁻⁸ of |u||v|-sized products, within the 10⁻⁶ allowed.
TEST(MultigridCg, ThePreconditionerIsSymmetricAndPositive) {
    for (std::array<bool, 3> per :
         {std::array<bool, 3>{false, false, false}, std::array<bool, 3>{true, false, true}}) {
        const Problem p = makeProblem(16, 12, 10, per, 12, 0.0, 0.3);
        MultigridCg mg(16, 12, 10, per);
        std::mt19937 rng(13);
        std::uniform_real_distribution<double> value(-1.0, 1.0);
        std::vector<double> u(p.b.size()), v(p.b.size()), Mu, Mv;
        for (std::size_t c = 0; c < u.size(); ++c) u[c] = value(rng), v[c] = value(rng);
        mg.precondition(p.A, u, Mu);
        mg.precondition(p.A, v, Mv);
        double uMv = 0, vMu = 0, vMv = 0, uMu = 0;
        for (std::size_t c = 0; c < u.size(); ++c)
            uMv += u[c] * Mv[c], vMu += v[c] * Mu[c], vMv += v[c] * Mv[c], uMu += u[c] * Mu[c];
        EXPECT_NEAR(uMv, vMu, 1e-6 * std::sqrt(uMu * vMv)) << per[0] << per[1] << per[2];
        EXPECT_GT(vMv, 0.0);
        EXPECT_GT(uMu, 0.0);
    }
}

// The preconditioner's work: at 30³ with the density ratio of 1200, as many iterations as
// hypre's PFMG-CG within a few (17 there). Without the coarse correction it takes hundreds.
TEST(MultigridCg, ConvergesInAsFewIterationsAsPfmgAndToTheSameSolution) {
    const Problem p = makeProblem(30, 30, 30, {false, false, false}, 9, 0.0, 0.2);
    const Solved s = solveWithMultigrid(p, 1e-10);
    StructSolver pfmg(30, 30, 30, {false, false, false});
    std::vector<double> x(p.b.size(), 0.0);
    const SolveStats ref = pfmg.solve(p.A, p.b, x, 1e-10);
    EXPECT_LT(s.stats.relativeResidual, 1e-10);
    EXPECT_LE(s.stats.iterations, ref.iterations + 5)
        << "multigrid " << s.stats.iterations << ", PFMG " << ref.iterations;
    double diff = 0;
    for (std::size_t c = 0; c < x.size(); ++c) diff = std::max(diff, std::abs(s.x[c] - x[c]));
    EXPECT_LT(diff, 1e-6);
    EXPECT_LT(s.error, 1e-6);
}

TEST(MultigridCg, TheSameBitsOnOneAndTwoThreads) {
    // 32 x 32 x 28 cells > kParallelCells: the fine level's loops are threaded, and so are
    // those of the first coarse level, 16 x 16 x 14 = 3584 cells (above the levels' 2048).
    for (std::array<bool, 3> per :
         {std::array<bool, 3>{false, false, false}, std::array<bool, 3>{true, true, true}}) {
        const Problem p = makeProblem(32, 32, 28, per, 10, 0.0, 0.3);
        ASSERT_GT(p.b.size(), kParallelCells);
        ASSERT_GT(p.b.size() / 8, 2048u);
        const int threads = omp_get_max_threads();
        omp_set_num_threads(1);
        const Solved one = solveWithMultigrid(p);
        omp_set_num_threads(2);
        const Solved two = solveWithMultigrid(p);
        omp_set_num_threads(threads);
        EXPECT_EQ(one.stats.iterations, two.stats.iterations);
        EXPECT_EQ(one.x, two.x);
        EXPECT_LT(one.error, 1e-7);
    }
}

// The V-cycle runs in single precision, whose range ends near 10⁻⁴⁵ and 10³⁸: a source of those
// magnitudes (the system in other units) is solved as well, with the same iterations, because
// the residual is scaled by a power of two before it is rounded.
TEST(MultigridCg, SolvesSourcesBeyondTheRangeOfSinglePrecision) {
    const Problem p = makeProblem(12, 10, 8, {false, false, false}, 16, 0.0, 0.3);
    const Solved ref = solveWithMultigrid(p, 1e-10);
    for (const double scale : {1e-50, 1e50}) {
        Problem q = p;
        for (double& v : q.b) v *= scale;
        for (double& v : q.xTrue) v *= scale;
        const Solved s = solveWithMultigrid(q, 1e-10);
        EXPECT_LT(s.stats.relativeResidual, 1e-10) << scale;
        EXPECT_EQ(s.stats.iterations, ref.stats.iterations) << scale;
        EXPECT_LT(s.error, 1e-7 * scale) << scale;
    }
}

TEST(MultigridCg, AZeroRightHandSideGivesZero) {
    const Problem p = makeProblem(10, 10, 10, {false, false, false}, 11);
    MultigridCg mg(10, 10, 10, {false, false, false});
    std::vector<double> b(p.b.size(), 0.0), x(p.b.size(), 1.0);
    const SolveStats st = mg.solve(p.A, b, x, 1e-10);
    EXPECT_EQ(st.iterations, 0);
    EXPECT_EQ(*std::max_element(x.begin(), x.end()), 0.0);
}
