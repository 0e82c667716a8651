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
