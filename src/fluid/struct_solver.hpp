#pragma once
// Adapter to hypre's structured-grid interface: a symmetric positive (semi-)definite 7-point
// system A x = b on an n0 x n1 x n2 box of unknowns, periodic or not per axis, solved by
// conjugate gradients preconditioned with one V-cycle of PFMG multigrid. Used for the
// variable-coefficient pressure Poisson equation and the implicit viscous (Helmholtz) solves
// of MODEL.md §3. Single MPI rank; MPI is initialised on first use if nobody has done it.
#include <array>
#include <cstddef>
#include <vector>

namespace granula {

// Coefficients of A in x-fastest order: A x at point c is
//   diag[c] x_c - Σ_faces off[face][c] x_nb   (off >= 0 for an M-matrix);
// faces 0..5 = -x, +x, -y, +y, -z, +z. Couplings across a non-periodic edge must be zero:
// the caller folds boundary conditions into diag and b.
struct StencilSystem {
    std::vector<double> diag;
    std::array<std::vector<double>, 6> off;
    void resize(std::size_t n) {
        diag.assign(n, 0.0);
        for (auto& o : off) o.assign(n, 0.0);
    }
    // n rows, the old coefficients left as they were: for an assembly that writes every one of
    // them each step (the fluid step's, where zeroing 7 arrays four times a step was 0.8 % of
    // the base-case window's profile).
    void resizeForOverwrite(std::size_t n) {
        diag.resize(n);
        for (auto& o : off) o.resize(n);
    }
};

struct SolveStats {
    int iterations = 0;
    double relativeResidual = 0;
};

// PFMG for elliptic problems (the pressure); Jacobi (diagonal scaling) for the viscous
// Helmholtz systems, whose mass term keeps them well conditioned so that multigrid's set-up
// would cost more than it saves.
enum class Preconditioner { Multigrid, Jacobi };

class StructSolver {
  public:
    StructSolver(int n0, int n1, int n2, std::array<bool, 3> periodic,
                 Preconditioner pc = Preconditioner::Multigrid);
    ~StructSolver();
    StructSolver(const StructSolver&) = delete;
    StructSolver& operator=(const StructSolver&) = delete;

    // Solve A x = b to the relative residual tol; x holds the initial guess on entry.
    SolveStats solve(const StencilSystem& A, const std::vector<double>& b, std::vector<double>& x,
                     double tol, int maxIterations = 200);
    std::size_t size() const { return std::size_t(n_[0]) * n_[1] * n_[2]; }

  private:
    int n_[3];
    Preconditioner pc_;
    struct Impl;
    Impl* impl_;
};

} // namespace granula
