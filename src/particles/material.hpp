#pragma once
// Material parameters of the particles (MODEL.md §1, table 2) and the quantities derived from
// them. Parameters live here; per-contact state (friction history, wet/dry) lives with the
// contact in the neighbour list.
#include <cmath>
#include <numbers>
#include <optional>

namespace granula {

struct Material {
    double density = 0;                        // kg/m^3
    double youngsModulus = 0;                  // E, Pa
    double poissonRatio = 0;                   // nu
    double damping = 0;                        // gamma, Pa s (eq. 5)
    double friction = 0;                       // mu (eq. 7)
    double cohesionDry = 0;                    // omega_dry, N/m^2 (eq. 6)
    double cohesionWet = 0;                    // omega_wet, N/m^2
    std::optional<double> tangentialStiffness; // k of eq. 7, N/m; unset: Mindlin 8 G* rbar

    // Ebar = E/(1 - nu^2), so that F_e = (2/3) Ebar sqrt(rbar) delta^{3/2}.
    double effectiveModulus() const { return youngsModulus / (1.0 - poissonRatio * poissonRatio); }
    double shearModulus() const { return youngsModulus / (2.0 * (1.0 + poissonRatio)); }
    // G* for two equal materials: 1/G* = 2 (2 - nu) 2 (1 + nu) / E.
    double effectiveShearModulus() const {
        return youngsModulus / (2.0 * (2.0 - poissonRatio) * 2.0 * (1.0 + poissonRatio));
    }
    // Rayleigh time t_R = pi r sqrt(rho/G) / (0.1631 nu + 0.8766): the DEM step bound.
    double rayleighTime(double radius) const {
        return std::numbers::pi * radius * std::sqrt(density / shearModulus()) /
               (0.1631 * poissonRatio + 0.8766);
    }
};

} // namespace granula
