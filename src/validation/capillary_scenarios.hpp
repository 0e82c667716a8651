#pragma once
// The fixed-surface scenarios of the capillary model (MODEL.md §2, table 1 of §4): one
// particle at a flat liquid surface, moved by the DEM engine with the coupling hook, for
// every surface representation. `granula validate capillary-energy|capillary-pinning` and the
// test suite run the same code at different sizes.
#include "core/grid.hpp"
#include "coupling/particle_surface_coupling.hpp"

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace granula {

// Table 1 of MODEL.md §4.
constexpr double kCapillaryRadius = 10e-6;      // m
constexpr double kCapillaryDensity = 2000.0;    // kg/m^3
constexpr double kCapillarySigma = 70.7e-3;     // N/m
constexpr double kCapillaryGridSpacing = 20e-6; // m, = 2 r

// A flat interface placed on the grid: its normal tilted from +z about the y axis by tiltDeg,
// crossing the grid column of the particle `offsetCells` cells above a cell face.
struct FlatInterface {
    std::string label; // "aligned+0.25", "tilted30"
    double tiltDeg = 0.0;
    double offsetCells = 0.0;
};
// Aligned at sub-cell offsets 0, 0.25, 0.5, 0.75 and tilted by 30 deg; reduced: fewer.
std::vector<FlatInterface> capillaryInterfaces(bool reduced);

// One surface representation of one flat interface, ready to build couplings from.
struct SurfaceCase {
    std::string label; // "analytic" or "<mode>/<interface label>", "alpha_gradient_raw/..."
    SurfaceMode mode = SurfaceMode::Analytic;
    bool rawAlpha = false; // alpha_gradient without the three-cell average: measured only
    bool tilted = false;   // the plane tilted to the grid's axes
    Vec3 point, normal;    // the true plane (normal into the liquid)
    Grid grid;
    std::shared_ptr<const std::vector<double>> alpha; // exact cut fractions, for field modes
    Surface surface;                                  // built (gradient or planes precomputed)
    double trueDistance(const Vec3& x) const { return dot(x - point, normal); }
};
SurfaceCase makeSurfaceCase(SurfaceMode mode, const FlatInterface& f, bool rawAlpha = false);
// The tolerance of the paper's estimator (alpha_gradient, the three-cell average) on a surface:
// on a grid-aligned plane it is exact (h_c = h to the single precision of its fields), so it is
// held to the exact modes' `aligned`; on the tilted one to `tilted`, set above its measured error.
// The raw field's errors are only measured (infinite).
double estimatorTolerance(const SurfaceCase& s, double aligned, double tilted);
// analytic once, then alpha_gradient and plic for every interface; the full size also the
// raw-field alpha_gradient (the estimator as printed), for comparison.
std::vector<SurfaceCase> capillarySurfaceCases(bool reduced);

double capillaryParticleMass(double r = kCapillaryRadius, double rho = kCapillaryDensity);
// 1/omega_0 with omega_0^2 = 2 pi sigma / m: the time scale of the capillary spring.
double capillaryTime(double sigma = kCapillarySigma);

// §3.1: the particle starts 2 r on the gas side, moving along the normal at v0, no drag.
struct PassageResult {
    double finalSpeed = 0.0;
    bool passed = false; // ended on the liquid side
    double dt = 0.0;
    long steps = 0;
};
// dt = 0: the default step, min(2 r / v0, capillaryTime) / stepsPerScale. startShift (a
// fraction of v0 dt) moves the start further out, which changes only where the steps fall.
PassageResult runPassage(const SurfaceCase& s, const CapillaryLawParams& law, double v0,
                         double dt = 0.0, double stepsPerScale = 200.0, double startShift = 0.0);

// §3.2: released at rest with the centre on the surface, drag on both sides at eta.
struct PinningResult {
    double finalHeight = 0.0;                          // true h_c at the end, m
    bool ejected = false;                              // left the surface region
    double time = 0.0;                                 // s, when pinned (at rest) or ejected
    std::vector<std::pair<double, double>> trajectory; // (t, true h_c)
};
PinningResult runPinning(const SurfaceCase& s, const CapillaryLawParams& law, double eta,
                         double trajectoryInterval, double stepsPerScale = 200.0);

// Independent reference for §3.2: m h'' = F_cap(h) - 6 pi eta r h' by RK4 on a fine step,
// with the same rest and ejection criteria.
PinningResult pinningReference(const CapillaryLawParams& law, double eta);
// The viscosity at which the outcome of pinningReference changes (bisection in log eta on
// [1e-4, 1] Pa s); 0 if it is the same over the whole range.
double pinningThresholdViscosity(const CapillaryLawParams& law);

// "At rest": speed and net force below these fractions of r omega_0 and 2 pi r sigma.
constexpr double kRestSpeed = 1e-4, kRestForce = 1e-4;

} // namespace granula
