#include "validation/capillary_scenarios.hpp"

#include "fluid/plic.hpp"
#include "particles/dem.hpp"
#include "validation/dem_scenarios.hpp"

#include <omp.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace granula {

std::vector<FlatInterface> capillaryInterfaces(bool reduced) {
    if (reduced) return {{"aligned+0.00", 0.0, 0.0}, {"tilted30", 30.0, 0.37}};
    return {{"aligned+0.00", 0.0, 0.0},
            {"aligned+0.25", 0.0, 0.25},
            {"aligned+0.50", 0.0, 0.5},
            {"aligned+0.75", 0.0, 0.75},
            {"tilted30", 30.0, 0.37}};
}

SurfaceCase makeSurfaceCase(SurfaceMode mode, const FlatInterface& f, bool rawAlpha) {
    SurfaceCase s;
    s.mode = mode;
    s.rawAlpha = rawAlpha && mode == SurfaceMode::AlphaGradient;
    s.tilted = f.tiltDeg != 0.0;
    const double dx = kCapillaryGridSpacing, t = f.tiltDeg * std::numbers::pi / 180.0;
    s.normal = Vec3(std::sin(t), 0.0, std::cos(t));
    // A generic lateral position, so that the particle's column is no symmetry line.
    s.point = Vec3(5.3 * dx, 5.6 * dx, (5.0 + f.offsetCells) * dx);
    if (mode == SurfaceMode::Analytic) {
        s.label = "analytic";
        s.surface = PlaneSurface{s.point, s.normal};
        return s;
    }
    s.label = surfaceModeName(mode) + (s.rawAlpha ? "_raw/" : "/") + f.label;
    s.grid.nx = s.grid.ny = s.grid.nz = 10;
    s.grid.dx = dx;
    auto alpha = std::make_shared<std::vector<double>>(s.grid.cells());
    const InterfacePlane plane{s.normal, dot(s.normal, s.point)};
    for (int k = 0; k < s.grid.nz; ++k)
        for (int j = 0; j < s.grid.ny; ++j)
            for (int i = 0; i < s.grid.nx; ++i)
                (*alpha)[s.grid.index(i, j, k)] =
                    cutVolumeFraction(plane, s.grid.origin + Vec3(i * dx, j * dx, k * dx), dx);
    s.alpha = alpha;
    if (mode == SurfaceMode::AlphaGradient) {
        AlphaGradientSurface a;
        a.smoothAlpha = !s.rawAlpha;
        a.update(s.grid, *alpha);
        s.surface = std::move(a);
    } else {
        PlicSurface p;
        p.update(s.grid, *alpha);
        s.surface = std::move(p);
    }
    return s;
}

std::vector<SurfaceCase> capillarySurfaceCases(bool reduced) {
    std::vector<SurfaceCase> out;
    out.push_back(makeSurfaceCase(SurfaceMode::Analytic, {}));
    for (SurfaceMode m : {SurfaceMode::AlphaGradient, SurfaceMode::Plic})
        for (const auto& f : capillaryInterfaces(reduced)) out.push_back(makeSurfaceCase(m, f));
    if (!reduced)
        for (const auto& f : capillaryInterfaces(reduced))
            out.push_back(makeSurfaceCase(SurfaceMode::AlphaGradient, f, true));
    return out;
}

double estimatorTolerance(const SurfaceCase& s, double aligned, double tilted) {
    if (s.rawAlpha) return std::numeric_limits<double>::infinity();
    return s.tilted ? tilted : aligned;
}

double capillaryParticleMass(double r, double rho) {
    return rho * 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

double capillaryTime(double sigma) {
    return std::sqrt(capillaryParticleMass() / (2.0 * std::numbers::pi * sigma));
}

namespace {

// One particle is far too little work to share: a parallel region costs microseconds, more
// than the step. The engine's regions then run on the calling thread alone (the setting is
// the calling thread's own, so runs can still go side by side on several threads).
struct SingleThreaded {
    int previous = omp_get_max_threads();
    SingleThreaded() { omp_set_num_threads(1); }
    ~SingleThreaded() { omp_set_num_threads(previous); }
};

// A DEM engine holding the one particle, its forces from the coupling hook.
struct OneParticle {
    SingleThreaded single;
    ParticleSurfaceCoupling coupling;
    std::unique_ptr<Dem> dem;

    OneParticle(const SurfaceCase& s, const CouplingParams& c, const Vec3& x, const Vec3& v,
                double dt)
        : coupling(c, s.surface) {
        Particles p;
        p.add(x, v, kCapillaryRadius, kCapillaryDensity);
        Material m = tableTwoMaterial();
        m.density = kCapillaryDensity;
        dem = std::make_unique<Dem>(std::move(p), m, std::vector<Wall>{}, dt, kCapillaryRadius);
        dem->couplingForces = [this](double, Particles& q) { coupling.apply(q); };
        dem->computeForces(); // the constructor evaluated forces before the hook was set
    }
    Vec3 x() const { return dem->particles().position[0]; }
    Vec3 v() const { return dem->particles().velocity[0]; }
    // Whether the particle is inside the region where the surface acts on it.
    bool inSurface() const {
        const SurfaceSample s = coupling.sample(x(), kCapillaryRadius);
        return s.surface && std::abs(s.h) < kCapillaryRadius;
    }
};

} // namespace

PassageResult runPassage(const SurfaceCase& s, const CapillaryLawParams& law, double v0, double dt,
                         double stepsPerScale, double startShift) {
    const double r = kCapillaryRadius;
    CouplingParams c;
    c.law = law;
    PassageResult out;
    out.dt =
        dt > 0 ? dt : std::min(2.0 * r / v0, capillaryTime(law.surfaceTension)) / stepsPerScale;
    OneParticle one(s, c, s.point - (2.0 * r + startShift * v0 * out.dt) * s.normal, v0 * s.normal,
                    out.dt);
    const long maxSteps = long(2e7);
    for (; out.steps < maxSteps; ++out.steps) {
        one.dem->step();
        const double h = s.trueDistance(one.x()), vn = dot(one.v(), s.normal);
        // Left the surface region for good: beyond the start distance, moving away, no force.
        if (((h > 2.0 * r && vn > 0) || (h < -2.0 * r && vn < 0)) && !one.inSurface()) break;
    }
    out.finalSpeed = norm(one.v());
    out.passed = s.trueDistance(one.x()) > 0.0;
    return out;
}

PinningResult runPinning(const SurfaceCase& s, const CapillaryLawParams& law, double eta,
                         double trajectoryInterval, double stepsPerScale) {
    const double r = kCapillaryRadius, t0 = capillaryTime(law.surfaceTension);
    CouplingParams c;
    c.law = law;
    c.drag = true;
    c.liquidViscosity = c.gasViscosity = eta;
    OneParticle one(s, c, s.point, {}, t0 / stepsPerScale);
    PinningResult out;
    const double vRest = kRestSpeed * r / t0;
    const double fRest = kRestForce * 2.0 * std::numbers::pi * r * law.surfaceTension;
    const double maxTime = 2000.0 * t0;
    double nextRecord = 0.0;
    auto record = [&] {
        if (one.dem->time() >= nextRecord) {
            out.trajectory.emplace_back(one.dem->time(), s.trueDistance(one.x()));
            nextRecord += trajectoryInterval;
        }
    };
    record();
    while (one.dem->time() < maxTime) {
        one.dem->step();
        record();
        if (!one.inSurface()) {
            out.ejected = true;
            break;
        }
        if (norm(one.v()) < vRest && norm(one.dem->particles().force[0]) < fRest) break;
    }
    out.time = one.dem->time();
    out.finalHeight = s.trueDistance(one.x());
    if (out.trajectory.back().first < out.time)
        out.trajectory.emplace_back(out.time, out.finalHeight);
    return out;
}

PinningResult pinningReference(const CapillaryLawParams& law, double eta) {
    const double r = kCapillaryRadius, m = capillaryParticleMass(), t0 = capillaryTime();
    const double sigma = law.surfaceTension, theta = std::atan2(law.sinTheta, law.cosTheta);
    const double c = 6.0 * std::numbers::pi * eta * r;
    // Eq. 18 written out in omega, independently of the algebraic form in capillary_force.hpp.
    auto force = [&](double h) {
        if (std::abs(h) >= r) return 0.0;
        const double omega = std::acos(-h / r);
        return 2.0 * std::numbers::pi * r * sigma * std::sin(omega) * std::sin(omega + theta);
    };
    auto acc = [&](double h, double v) { return (force(h) - c * v) / m; };
    const double dt = t0 / 1000.0, vRest = kRestSpeed * r / t0;
    const double fRest = kRestForce * 2.0 * std::numbers::pi * r * sigma;
    double h = 0.0, v = 0.0, t = 0.0;
    PinningResult out;
    while (t < 2000.0 * t0) {
        const double k1 = v, l1 = acc(h, v);
        const double k2 = v + 0.5 * dt * l1, l2 = acc(h + 0.5 * dt * k1, k2);
        const double k3 = v + 0.5 * dt * l2, l3 = acc(h + 0.5 * dt * k2, k3);
        const double k4 = v + dt * l3, l4 = acc(h + dt * k3, k4);
        h += dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
        v += dt / 6.0 * (l1 + 2 * l2 + 2 * l3 + l4);
        t += dt;
        if (std::abs(h) >= r) {
            out.ejected = true;
            break;
        }
        if (std::abs(v) < vRest && std::abs(force(h) - c * v) < fRest) break;
    }
    out.finalHeight = h;
    out.time = t;
    return out;
}

double pinningThresholdViscosity(const CapillaryLawParams& law) {
    double lo = std::log(1e-4), hi = std::log(1.0);
    const bool ejectedLo = pinningReference(law, std::exp(lo)).ejected;
    if (ejectedLo == pinningReference(law, std::exp(hi)).ejected) return 0.0;
    for (int i = 0; i < 20; ++i) {
        const double mid = 0.5 * (lo + hi);
        (pinningReference(law, std::exp(mid)).ejected == ejectedLo ? lo : hi) = mid;
    }
    return std::exp(0.5 * (lo + hi));
}

} // namespace granula
