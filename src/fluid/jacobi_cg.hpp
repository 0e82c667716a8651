#pragma once
// Conjugate gradients preconditioned by the diagonal, on a 7-point StencilSystem, with the
// kernels fused (matrix-vector product with its dot product, update with the preconditioner
// and both norms) so that one iteration reads each array once or twice. For the viscous
// Helmholtz systems of the fluid step: their mass term ρΔx²/Δt keeps them well conditioned
// (κ ~ 1 + 8ηΔt/(ρΔx²)), where multigrid's set-up would cost more than it saves.
#include "fluid/struct_solver.hpp"

#include <array>
#include <vector>

namespace granula {

class JacobiCg {
  public:
    JacobiCg(int n0, int n1, int n2, std::array<bool, 3> periodic);
    // Solve A x = b to ||b − A x|| <= tol ||b||; x holds the initial guess.
    SolveStats solve(const StencilSystem& A, const std::vector<double>& b, std::vector<double>& x,
                     double tol, int maxIterations = 500);
    std::size_t size() const { return std::size_t(n_[0]) * n_[1] * n_[2]; }

  private:
    double applyPlane(const StencilSystem& A, const std::vector<double>& v,
                      std::vector<double>& out, int k) const; // out = A v on plane k
    int n_[3];
    std::array<bool, 3> periodic_;
    std::vector<double> r_, z_, p_, q_, invDiag_;
    std::vector<double> partial_; // per-thread partial dot products
};

} // namespace granula
