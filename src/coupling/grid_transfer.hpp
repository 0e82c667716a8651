#pragma once
// Particle <-> grid transfer for the two-way coupling, MODEL.md §2 (paper eq. 13):
// fluid quantities are interpolated to a particle with the trilinear weights of
// core/grid.hpp, and the reaction of the coupling force is spread back with the same weights,
//
//     f_c(cell) = - sum_p w_p(cell) F_p / V_cell,
//
// so that sum_cells f_c V_cell = - sum_p F_p exactly (momentum is conserved between the
// phases). Units: F in N, f_c in N/m^3.
#include "core/grid.hpp"
#include "particles/particles.hpp"

#include <algorithm>
#include <cstddef>
#include <vector>

namespace granula {

inline Vec3 interpolateVector(const std::vector<Vec3>& field, const TrilinearStencil& s) {
    Vec3 v;
    for (int m = 0; m < 8; ++m) v += s.weight[m] * field[s.cell[m]];
    return v;
}

inline Vec3 interpolateVector(const Grid& g, const std::vector<Vec3>& field, const Vec3& p) {
    return interpolateVector(field, trilinearStencil(g, p));
}

// The weights a reaction is spread with (below): the trilinear ones, times α and
// renormalised where `liquid` is given and the eight cells hold any. The drag's fluid
// velocity is interpolated with the same weights, so that the drag's reaction on the grid
// sums to minus the particles' drag exactly (the interpolation is the spreading's adjoint).
TrilinearStencil transferStencil(const Grid& g, const Vec3& x, const std::vector<double>* liquid);
// Whether the eight cells about x hold any liquid by that weighting (else transferStencil
// falls back to the plain trilinear weights, onto the gas).
bool hasLiquidAbout(const Grid& g, const Vec3& x, const std::vector<double>& liquid);

// A cell-centred vector field read with transferStencil's weights, for the many reads of one
// sub-step (the drag's fluid velocity at every particle). The same operations in the same
// order as interpolateVector(field, transferStencil(g, x, liquid)), so the same value to the
// bit (tested), with what depends only on the grid worked out once: the corners as fixed
// offsets from the lowest one, and no per-corner clamping. That cell is found with int(u):
// u is clamped to [0, n - 1] first, where it is floor(u).
class TransferInterpolator {
  public:
    TransferInterpolator(const Grid& g, const std::vector<Vec3>& field,
                         const std::vector<double>* liquid)
        : dx_(g.dx), field_(field.data()), liquid_(liquid ? liquid->data() : nullptr) {
        const int n[3] = {g.nx, g.ny, g.nz};
        const std::size_t stride[3] = {1, std::size_t(g.nx), std::size_t(g.nx) * g.ny};
        for (int c = 0; c < 3; ++c)
            axis_[c] = {g.origin[c], double(n[c] - 1), std::max(n[c] - 2, 0), n[c] > 1, stride[c]};
        for (int m = 0; m < 8; ++m)
            corner_[m] = (m & 1 ? axis_[0].step() : 0) + (m & 2 ? axis_[1].step() : 0) +
                         (m & 4 ? axis_[2].step() : 0);
    }

    Vec3 operator()(const Vec3& x) const {
        std::size_t base = 0;
        double f[3];
        for (int c = 0; c < 3; ++c) {
            const Axis& a = axis_[c];
            const double u = std::clamp((x[c] - a.origin) / dx_ - 0.5, 0.0, a.lastCentre);
            const int i = std::min(int(u), a.lastBase);
            f[c] = a.several ? u - i : 0.0;
            base += std::size_t(i) * a.stride;
        }
        double w[8];
        for (int m = 0; m < 8; ++m)
            w[m] =
                (m & 1 ? f[0] : 1 - f[0]) * (m & 2 ? f[1] : 1 - f[1]) * (m & 4 ? f[2] : 1 - f[2]);
        if (liquid_) {
            double sum = 0.0;
            for (int m = 0; m < 8; ++m) sum += w[m] * liquid_[base + corner_[m]];
            if (sum > 1e-12)
                for (int m = 0; m < 8; ++m) w[m] *= liquid_[base + corner_[m]] / sum;
        }
        Vec3 v;
        for (int m = 0; m < 8; ++m) v += w[m] * field_[base + corner_[m]];
        return v;
    }

  private:
    struct Axis {
        double origin, lastCentre;
        int lastBase;
        bool several; // more than one cell along the axis
        std::size_t stride;
        std::size_t step() const { return several ? stride : 0; }
    };
    Axis axis_[3];
    std::size_t corner_[8];
    double dx_;
    const Vec3* field_;
    const double* liquid_;
};

// Adds the reaction of the forces `force` on particles at `position` to forceDensity (one
// Vec3 per cell, resized if needed). Serial, O(particles).
// With `liquid` (the cells' liquid fraction α) the weights are multiplied by α and
// renormalised (w_c α_c / Σ w α): the reaction goes to the liquid the particle pulls on, not
// to the gas beside it, and still sums to minus the particle's force; where none of the eight
// cells holds liquid, the plain weights. The drying run's default (docs/VALIDATION.md,
// "Coupled drying"); without it, MODEL.md eq. 13 literally.
void spreadReaction(const Grid& g, const std::vector<Vec3>& position,
                    const std::vector<Vec3>& force, std::vector<Vec3>& forceDensity,
                    const std::vector<double>* liquid = nullptr);
// The drag's reaction on the fluid as a linear drag f = b − K u (FluidSolver::dragCoefficient),
// spread with the same weights: K += w γ/V, b += w γ v/V for particles at `position` with drag
// coefficients γ = 6πηr and velocities v. For the fluid at the particles' velocities f = 0;
// otherwise f sums to minus the particles' drag at the fluid velocity the fluid solves for.
void spreadDrag(const Grid& g, const std::vector<Vec3>& position,
                const std::vector<double>& coefficient, const std::vector<Vec3>& velocity,
                std::vector<double>& dragCoefficient, std::vector<Vec3>& dragSource,
                const std::vector<double>* liquid = nullptr);
// The same for every particle's coupling force (particles.external).
inline void spreadReaction(const Grid& g, const Particles& p, std::vector<Vec3>& forceDensity,
                           const std::vector<double>* liquid = nullptr) {
    spreadReaction(g, p.position, p.external, forceDensity, liquid);
}

} // namespace granula
