#include "coupling/particle_surface_coupling.hpp"

#include "coupling/drag.hpp"
#include "coupling/grid_transfer.hpp"
#include "coupling/pressure_force.hpp"

#include <stdexcept>

namespace granula {

const std::vector<std::string>& surfaceModeNames() {
    static const std::vector<std::string> names = {"analytic", "alpha_gradient", "plic"};
    return names;
}

const std::string& surfaceModeName(SurfaceMode m) {
    return surfaceModeNames()[std::size_t(m)];
}

SurfaceMode surfaceModeFromName(const std::string& name) {
    const auto& n = surfaceModeNames();
    for (std::size_t i = 0; i < n.size(); ++i)
        if (n[i] == name) return SurfaceMode(i);
    std::string valid;
    for (const auto& s : n) valid += (valid.empty() ? "\"" : ", \"") + s + "\"";
    throw std::invalid_argument("unknown surface mode \"" + name + "\": valid are " + valid);
}

SurfaceMode modeOf(const Surface& s) {
    if (std::holds_alternative<AlphaGradientSurface>(s)) return SurfaceMode::AlphaGradient;
    if (std::holds_alternative<PlicSurface>(s)) return SurfaceMode::Plic;
    return SurfaceMode::Analytic;
}

template <class S>
void ParticleSurfaceCoupling::applyWith(const S& surface, Particles& p, DragSplit* split) const {
    const std::size_t n = p.size();
    if (split) {
        split->coefficient.resize(n);
        split->explicitPart.resize(n);
    }
    double* gamma = split ? split->coefficient.data() : nullptr;
    Vec3* rest = split ? split->explicitPart.data() : nullptr;
    const Vec3* x = p.position.data();
    const Vec3* v = p.velocity.data();
    const double* rad = p.radius.data();
    Vec3* f = p.external.data();
    const CouplingParams c = params_;
    const std::vector<Vec3>* u = velocity_;
    // A parallel region costs microseconds: not worth it for a handful of particles.
#pragma omp parallel for schedule(static) if (n > 64)
    for (std::size_t i = 0; i < n; ++i) {
        const double r = rad[i];
        const SurfaceSample s = surface.sample(x[i], r, c.drag);
        if (!s.surface && !c.drag) { // most particles of a drop: nothing acts on them
            f[i] = Vec3{};
            if (gamma) gamma[i] = 0.0, rest[i] = Vec3{};
            continue;
        }
        double along = 0.0; // force along the normal
        if (s.surface) {
            if (c.capillary) along += capillaryForce(c.law, s.h, r);
            if (c.pressure) along += pressureForce(s.h, r, c.law.surfaceTension, s.curvature);
        }
        Vec3 fi = along * s.normal;
        if (gamma) gamma[i] = 0.0, rest[i] = fi;
        if (c.drag) {
            const double eta =
                blendedViscosity(c.liquidViscosity, c.gasViscosity, s.liquidFraction);
            const Vec3 uf = u ? interpolateVector(velocityGrid_, *u, x[i]) : c.fluidVelocity;
            fi += stokesDrag(eta, r, uf, v[i]);
            if (gamma) gamma[i] = stokesDragCoefficient(eta, r);
        }
        f[i] = fi;
    }
}

void ParticleSurfaceCoupling::apply(Particles& p, DragSplit* split) const {
    std::visit([&](const auto& s) { applyWith(s, p, split); }, surface_);
}

SurfaceSample ParticleSurfaceCoupling::sample(const Vec3& x, double r) const {
    return std::visit([&](const auto& s) { return s.sample(x, r); }, surface_);
}

} // namespace granula
