#include "validation/validation.hpp"

#include <fmt/format.h>

#include <cmath>

namespace granula {

const std::vector<Validation>& validations() {
    static const std::vector<Validation> v = {
        {"dem", "DEM contact law: Hertz time, restitution, cohesive equilibrium, friction",
         validateDem},
        {"capillary-energy",
         "capillary force, paper 3.1: final speed after passing a flat surface, every surface mode",
         validateCapillaryEnergy},
        {"capillary-pinning",
         "capillary force with drag, paper 3.2: pinned at r cos(Theta) or ejected, every mode",
         validateCapillaryPinning},
        {"static-drop",
         "fluid: drop at rest, parasitic currents, Laplace jump and volume (30^3 to 120^3)",
         validateStaticDrop},
        {"deformation", "fluid: VoF advection of a sphere in LeVeque's 3-D deformation field",
         validateDeformation},
        {"d2-law", "evaporation (eq. 12): a drying drop follows the d2-law and stays spherical",
         validateD2Law},
        {"oscillating-drop", "fluid: mode-2 drop oscillation against Lamb's frequency and damping",
         validateOscillatingDrop},
    };
    return v;
}

Check makeCheck(std::string name, double measured, double tolerance, std::string detail) {
    Check c;
    c.name = std::move(name);
    c.measured = measured;
    c.tolerance = tolerance;
    c.passed = std::isfinite(measured) && std::abs(measured) <= tolerance;
    c.detail = std::move(detail);
    return c;
}

bool reportChecks(const std::string& name, const std::vector<Check>& checks) {
    bool all = true;
    fmt::print("{}\n", name);
    fmt::print("  {:<52} {:>12} {:>12}  {}\n", "check", "error", "tolerance", "result");
    for (const auto& c : checks) {
        fmt::print("  {:<52} {:>12.3e} {:>12.3e}  {}{}\n", c.name, c.measured, c.tolerance,
                   c.passed ? "pass" : "FAIL", c.detail.empty() ? "" : "  (" + c.detail + ")");
        all = all && c.passed;
    }
    return all;
}

} // namespace granula
