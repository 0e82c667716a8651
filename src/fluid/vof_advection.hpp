#pragma once
// Geometric, mass-conserving VoF advection, MODEL.md §3: ∂α/∂t + ∇·(uα) = 0 by direction
// splitting (Weymouth & Yue, J. Comput. Phys. 229, 2010). In each 1-D sweep along d,
//     α ← α + F(I) − F(I + e_d) + α_c (u(I + e_d) − u(I)) Δt/Δx,
// F the liquid volume (in cell volumes) crossing a face, cut geometrically from the donor cell's
// PLIC plane, and α_c = 1 where α > 1/2 at the start of the step, held over all sweeps. The
// fluxes telescope, and the correction terms sum to α_c (∇·u) Δt = 0 over the three sweeps, so
// the liquid volume is conserved to round-off and the projection's residual; with the sweep
// CFL |u|Δt/Δx <= 1/2, 0 <= α <= 1 holds up to round-off (the residue clipped is reported).
#include "core/grid.hpp"
#include "fluid/face_field.hpp"

#include <cstdint>
#include <vector>

namespace granula {

struct VofAdvectionStats {
    double clipped = 0; // Σ |α clipped back into [0, 1]| over the step, in cell volumes
    double maxCfl = 0;
};

class VofAdvection {
  public:
    // stepIndex rotates the order of the sweeps (x y z, y z x, z x y). With liquidFlux (shaped
    // like u), the signed liquid volume through every face over the step, in cell volumes
    // (the momentum transport takes its mass fluxes from it).
    VofAdvectionStats advance(const Grid& g, const BoxBoundaries& bc, const FaceVelocity& u,
                              double dt, long stepIndex, std::vector<double>& alpha,
                              FaceVelocity* liquidFlux = nullptr);

  private:
    std::vector<double> flux_;
    std::vector<std::uint8_t> centre_;
};

} // namespace granula
