#pragma once
// Conjugate gradients preconditioned by the diagonal, on a symmetric 7-point StencilSystem.
// For the viscous Helmholtz systems of the fluid step: their mass term ρΔx²/Δt keeps them well
// conditioned (κ ~ 1 + 8ηΔt/(ρΔx²)), where multigrid's set-up would cost more than it saves.
// The iterations run on the symmetrically scaled system D^-½ A D^-½ (unit diagonal; the same
// iterates as Jacobi-preconditioned CG), which stores only the couplings towards +x, +y, +z
// and needs no preconditioned residual: an iteration streams about a third fewer bytes,
// and at 30³ the solve runs from cache, where bytes are the cost. The kernels are fused
// (the product with its dot product, the update with both norms).
#include "fluid/struct_solver.hpp"

#include <array>
#include <vector>

namespace granula {

class JacobiCg {
  public:
    JacobiCg(int n0, int n1, int n2, std::array<bool, 3> periodic);
    // Solve A x = b to ||b − A x|| <= tol ||b||; x holds the initial guess. A must be
    // symmetric: only its diagonal and its couplings towards +x, +y, +z (off[1], off[3],
    // off[5]) are read.
    SolveStats solve(const StencilSystem& A, const std::vector<double>& b, std::vector<double>& x,
                     double tol, int maxIterations = 500);
    std::size_t size() const { return std::size_t(n_[0]) * n_[1] * n_[2]; }

  private:
    void scalePlane(const StencilSystem& A, int k); // the scaled couplings of plane k
    // out = Â v on plane k (Â the scaled system), returns the plane's share of v·out.
    double applyPlane(const std::vector<double>& v, std::vector<double>& out, int k) const;
    int n_[3];
    std::array<bool, 3> periodic_;
    std::vector<double> r_, p_, q_;
    std::array<std::vector<double>, 3> coupling_; // towards +x, +y, +z, scaled
    std::vector<double> zeroRow_;                 // the missing neighbours of a walled side
    std::vector<double> partial_;                 // per-thread partial dot products
};

} // namespace granula
