#pragma once
// Evaporation source, MODEL.md §3 eq. 12, applied at the interface:
//     α̇_ev = −½ D κ (c_f − c_∞)/ρ_l |∇α|,
// κ the total curvature (2/R for a sphere). For a sphere ∫|∇α| dV = 4πR², so
//     dV/dt = −4π R D (c_f − c_∞)/ρ_l  and  R² = R0² − 2 D (c_f − c_∞) t / ρ_l (d²-law).
// Discretely, |∇α| dV is split over the faces where α jumps: a face normal to d carries
// |Δα| Δx², which summed over a surface gives ∫(|n_x| + |n_y| + |n_z|) dA, so each face's share
// is divided by the local |n|₁ (Youngs normal) to recover the area. The face's sink is taken
// from the emptier of its two cells that still holds liquid (the outermost liquid, where the
// surface is), the excess from the other; so a surface lying on cell faces (a full cell beside
// an empty one) evaporates like any other, where a cell-based PLIC area would stall. The
// source never adds liquid (κ < 0 or c_f < c_∞ give zero) and never takes a cell below α = 0.
// Units: D m²/s, c kg/m³, ρ_l kg/m³, α̇ 1/s.
#include "core/grid.hpp"

#include <cstdint>
#include <vector>

namespace granula {

struct EvaporationParams {
    double diffusion = 20.7e-6;    // D, m²/s (table 2)
    double surfaceVapour = 2.42;   // c_f, kg/m³
    double ambientVapour = 0.0;    // c_∞, kg/m³
    double liquidDensity = 1000.0; // ρ_l, kg/m³
    // The d²-law slope dR²/dt = −2 D (c_f − c_∞)/ρ_l (m²/s).
    double d2Slope() const {
        return -2.0 * diffusion * (surfaceVapour - ambientVapour) / liquidDensity;
    }
};

struct EvaporationStats {
    double volumeRemoved = 0; // m³ this step
    int cells = 0;            // interface cells that lost liquid
    int limited = 0;          // cells emptied before the full sink (α would go negative)
};

// Scratch of applyEvaporation, kept by a caller that applies it every step (no allocation then).
struct EvaporationWorkspace {
    std::vector<double> amount[3];         // the sink of the face towards +x, +y, +z of a cell
    std::vector<std::uint8_t> fromThis[3]; // whether that face takes it from this cell first
    std::vector<double> demand, extra;
};

// Apply the sink over dt to alpha in place; kappa/hasKappa from the fluid solver.
// fallbackCurvature (1/m) stands in where neither a cell nor its neighbours have a curvature
// estimate: the last cells of
// a vanishing drop are too small for height functions, and without it they never dry. A
// caller passes the curvature of the sphere of the remaining volume, 2/R_eq (0: no fallback).
EvaporationStats applyEvaporation(const Grid& g, std::vector<double>& alpha,
                                  const std::vector<double>& kappa,
                                  const std::vector<std::uint8_t>& hasKappa,
                                  const EvaporationParams& p, double dt,
                                  double fallbackCurvature = 0.0);
EvaporationStats applyEvaporation(const Grid& g, std::vector<double>& alpha,
                                  const std::vector<double>& kappa,
                                  const std::vector<std::uint8_t>& hasKappa,
                                  const EvaporationParams& p, double dt, double fallbackCurvature,
                                  EvaporationWorkspace& work);

} // namespace granula
