#pragma once
// Conjugate gradients on the black cells' Schur complement of a symmetric 7-point system, for
// the viscous Helmholtz systems of the fluid step.
//
// Why: a 7-point stencil couples a red cell (i + j + k even) only to black ones. With
// Â = I − C the diagonally scaled system (JacobiCg), the red rows give x̂_r = b̂_r + C_rb x̂_b
// exactly, and the black ones then satisfy S x̂_b = b̂_b + C_br b̂_r, S = I − C_br C_rb. C's
// eigenvalues come in pairs ±σ (the colouring), so Â spans [1 − ρ, 1 + ρ] and S [1 − ρ², 1]:
// S's condition number is Â's divided by (1 + ρ)², and with the viscous systems' ρ ≈ 0.9 CG
// needs about half the iterations. An iteration applies C twice, once per colour, which is
// one product with Â in arithmetic, and its vector updates run on half the cells.
//
// Each colour is stored compactly (its cells in x-fastest order, row by row) with its six
// scaled couplings, so that a pass over one colour streams only that colour's bytes. The
// residual the tolerance is measured on is the full system's: the red rows are solved
// exactly, so it is the black rows' ||D^½ r̂_b||, as in JacobiCg.
//
// It needs a grid that two colours can cover: a periodic axis of odd length would couple a
// cell to one of its own colour (applies() says so; JacobiCg serves there). The dot products
// are summed plane by plane in plane order: the same bits on any thread count.
#include "fluid/struct_solver.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace granula {

class RedBlackCg {
  public:
    RedBlackCg(int n0, int n1, int n2, std::array<bool, 3> periodic);
    static bool applies(const int n[3], std::array<bool, 3> periodic);
    // Solve A x = b to ||b − A x|| <= tol ||b||; x holds the initial guess (its black cells
    // are the start). A must be symmetric: only its diagonal and its couplings towards +x,
    // +y, +z (off[1], off[3], off[5]) are read.
    SolveStats solve(const StencilSystem& A, const std::vector<double>& b, std::vector<double>& x,
                     double tol, int maxIterations = 500);
    std::size_t size() const { return std::size_t(n_[0]) * n_[1] * n_[2]; }

  private:
    // One colour's compact storage.
    struct Colour {
        std::vector<std::uint32_t> rowStart; // per row j + n1 k, its first compact index (+ end)
        std::vector<std::uint32_t> full;     // compact -> full index
        std::vector<std::uint32_t> planeStart;
        std::array<std::vector<double>, 6> c; // towards −x, +x, −y, +y, −z, +z (scaled)
        std::vector<double> sqrtD;            // √d of each cell
        int offset(int j, int k) const { return (j + k + colour) & 1; } // first i of a row
        int colour = 0;
    };
    void scale(const StencilSystem& A, int k); // both colours' couplings of plane k
    // out[h] = Σ_f c_f[h] v[neighbour_f(h)] over plane k of `to` (the other colour's v).
    // With w: of v + βw instead of v (CG's next direction, formed where it is read).
    void couple(const Colour& to, const Colour& from, const double* v, double* out, int k,
                const double* w = nullptr, double beta = 0) const;
    int n_[3];
    std::array<bool, 3> periodic_;
    Colour red_, black_;
    std::vector<double> bRed_, t_, y_, r_, p_, q_; // red: b̂_r and C_rb p; black: the CG vectors
    std::vector<double> isd_;                      // 1/√d of every cell (full order)
    std::vector<double> zeroRow_;
    std::vector<double> planeSum_; // per plane: p·q, r·r, Σ d r², Σ b²
};

} // namespace granula
