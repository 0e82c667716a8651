#pragma once
// Conjugate gradients preconditioned by one V-cycle of aggregation multigrid, on a symmetric
// positive definite 7-point StencilSystem: the pressure Poisson equation of MODEL.md §3, whose
// face coefficients Δt/ρ jump by the density ratio (~1200) across the interface.
//
// Why not hypre's PFMG: PFMG coarsens one axis at a time (about three times as many levels as
// full coarsening at 30³), and Debian's hypre runs it on one thread. Here each level merges
// 2×2×2 cells; the coarse operator is the Galerkin product PᵀAP with piecewise-constant P,
// which keeps seven points and follows the coefficient jumps exactly (no averaging of 1/ρ
// across the interface). Constant interpolation leaves the smooth error's coarse correction
// too small, so it is scaled by kCorrection (a fixed factor keeps the preconditioner
// symmetric). Smoothing is red-black Gauss-Seidel, red then black before the coarse
// correction and black then red after it, so that the V-cycle is symmetric, as CG needs.
// The coarsest level (≤ 64 cells) is solved exactly by a dense Cholesky factorisation.
//
// The V-cycle runs in single precision (Real): a preconditioner need only be a fixed
// approximation of A⁻¹, one cycle leaves ~30 % of the error, and float rounds at 6·10⁻⁸.
// Its half-sweeps are bound by the bytes they stream from cache, and float halves them (the
// pressure solve at 30³: ~15 % faster, the same iterations). CG itself (its vectors, its product
// with A, its dot products) stays double, so the solve reaches the same tolerance. The operators
// are formed in double (the Galerkin sums cancel much of each coarse diagonal) and rounded once per
// solve; the residual is scaled by a power of two before it is rounded.
//
// The result does not depend on the thread count: a colour's cells never read each other
// (where an odd periodic axis breaks the colouring, that level smooths serially, forwards
// before the coarse correction and backwards after it), and dot products are summed plane by
// plane in plane order.
#include "fluid/struct_solver.hpp"

#include <array>
#include <vector>

namespace granula {

class MultigridCg {
  public:
    MultigridCg(int n0, int n1, int n2, std::array<bool, 3> periodic);
    MultigridCg(const MultigridCg&) = delete; // its rows point into its own arrays
    MultigridCg& operator=(const MultigridCg&) = delete;
    // Solve A x = b until the residual that CG carries (b − A x, updated each iteration)
    // has ||r|| <= tol ||b||; x holds the initial guess. A must be
    // symmetric positive definite: only its diagonal and its couplings towards +x, +y, +z
    // (off[1], off[3], off[5]) are read.
    SolveStats solve(const StencilSystem& A, const std::vector<double>& b, std::vector<double>& x,
                     double tol, int maxIterations = 200);
    // z = M r, one V-cycle of the preconditioner for A (for tests: M is symmetric positive
    // definite, as CG needs).
    void precondition(const StencilSystem& A, const std::vector<double>& r, std::vector<double>& z);
    std::size_t size() const { return levels_.front().cells(); }

    // The coarse-grid correction's factor (see above); 1 is plain Galerkin multigrid.
    static constexpr double kCorrection = 1.6;

  private:
    using Real = float;
    // The neighbour rows of row (j, k): offsets of their values, and the couplings to them
    // (the zero row beyond a wall, where the row's own values are read in place of theirs).
    template <class T> struct Row {
        std::size_t row, s, n, b, t; // this row, and its −y, +y, −z, +z neighbours
        const T *cS, *cN, *cB, *cT;
        std::size_t coarse; // the first cell of the coarse row it merges into
    };
    struct Level {
        int n[3];
        std::array<bool, 3> periodic;
        bool oddPeriodic = false; // neighbours of one colour across the wrap: smoothed serially
        // The operator in double (diagonal, coupling to the +x, +y, +z neighbour), and rounded
        // for the V-cycle.
        std::vector<double> diagD;
        std::array<std::vector<double>, 3> upD;
        std::vector<Real> diag, invDiag;
        std::array<std::vector<Real>, 3> up;
        std::vector<Real> x, b;      // the V-cycle's unknowns and sources
        std::vector<Row<Real>> rows; // j + n1 k
        std::size_t cells() const { return std::size_t(n[0]) * n[1] * n[2]; }
        std::size_t plane() const { return std::size_t(n[0]) * n[1]; }
    };
    template <class T>
    void fillRows(std::size_t l, const T* up1, const T* up2, const T* zero,
                  std::vector<Row<T>>& rows) const;
    void setUp(const StencilSystem& A);
    void buildCoarse(const Level& fine, Level& coarse);
    void factorCoarsest();
    void vcycle(std::size_t l); // levels_[l].x ≈ A⁻¹ levels_[l].b
    void smooth(Level& L, int colour, bool fromZero = false, bool reverse = false);
    void restrictResidual(const Level& fine, Level& coarse);
    // out = A v with the fine operator in double; returns v · out.
    double applyDot(const std::vector<double>& v, std::vector<double>& out);
    double sumPlanes() const;

    std::vector<Level> levels_;
    std::vector<Row<double>> fineRows_; // the fine level's rows into its double operator
    std::vector<double> dense_;         // the coarsest operator's Cholesky factor, row-major
    std::vector<double> r_, p_, q_, z_, partial_;
    std::vector<double> zeroRowD_;
    std::vector<Real> zeroRow_;
};

} // namespace granula
