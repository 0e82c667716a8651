#include "coupling/particle_surface_coupling.hpp"

#include "coupling/drag.hpp"
#include "coupling/grid_transfer.hpp"
#include "coupling/pressure_force.hpp"

#include <algorithm>
#include <optional>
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

namespace {

template <class S>
void sampleBlockOf(const S& surface, const Vec3* x, const double* r, std::size_t count,
                   bool wantLiquidFraction, SampleBlock& out) {
    if constexpr (requires { surface.sampleBlock(x, r, count, wantLiquidFraction, out); })
        surface.sampleBlock(x, r, count, wantLiquidFraction, out);
    else
        sampleEach(surface, x, r, count, wantLiquidFraction, out);
}

} // namespace

// Block by block (SampleBlock): the samples, then the force along the normal as one loop
// without branches, then the vectors.
template <class S>
void ParticleSurfaceCoupling::applyWith(const S& surface, Particles& p, DragSplit* split) const {
    const std::size_t n = p.size();
    if (split) {
        split->coefficient.resize(n);
        split->explicitPart.resize(n);
        split->fluidVelocity.resize(n);
    }
    Vec3* seen = split ? split->fluidVelocity.data() : nullptr;
    const std::vector<double>* weights = velocityWeights_;
    double* gamma = split ? split->coefficient.data() : nullptr;
    Vec3* rest = split ? split->explicitPart.data() : nullptr;
    const Vec3* x = p.position.data();
    const Vec3* v = p.velocity.data();
    const double* rad = p.radius.data();
    Vec3* f = p.external.data();
    const CouplingParams c = params_;
    const std::vector<Vec3>* u = velocity_;
    const std::optional<TransferInterpolator> fluidVelocityAt =
        u && c.drag ? std::optional<TransferInterpolator>(std::in_place, velocityGrid_, *u, weights)
                    : std::nullopt;
    constexpr std::size_t block = SampleBlock::capacity;
    const std::size_t blocks = (n + block - 1) / block;
    // A parallel region costs microseconds: not worth it for a handful of particles.
#pragma omp parallel for schedule(static) if (n > 2 * block)
    for (std::size_t b = 0; b < blocks; ++b) {
        const std::size_t first = b * block, count = std::min(block, n - first);
        SampleBlock s;
        sampleBlockOf(surface, x + first, rad + first, count, c.drag, s);
        const double* r = rad + first;
        double along[block]; // force along the normal
        if (c.pressure)      // the loops are kept apart: each runs as vector instructions
            for (std::size_t i = 0; i < count; ++i) {
                const double capillary = c.capillary ? capillaryForce(c.law, s.h[i], r[i]) : 0.0;
                const double a =
                    capillary + pressureForce(s.h[i], r[i], c.law.surfaceTension, s.curvature[i]);
                along[i] = s.surface[i] != 0.0 ? a : 0.0;
            }
        else if (c.capillary)
            for (std::size_t i = 0; i < count; ++i) {
                const double a = capillaryForce(c.law, s.h[i], r[i]);
                along[i] = s.surface[i] != 0.0 ? a : 0.0;
            }
        else
            std::fill(along, along + count, 0.0);
        if (!c.drag && !gamma) { // the drying runs' default: capillary force only
            for (std::size_t i = 0; i < count; ++i)
                f[first + i] = Vec3(along[i] * s.nx[i], along[i] * s.ny[i], along[i] * s.nz[i]);
            continue;
        }
        for (std::size_t i = 0; i < count; ++i) {
            Vec3 fi(along[i] * s.nx[i], along[i] * s.ny[i], along[i] * s.nz[i]);
            if (gamma) gamma[first + i] = 0.0, rest[first + i] = fi, seen[first + i] = Vec3{};
            if (c.drag) {
                const std::size_t k = first + i;
                const double eta =
                    blendedViscosity(c.liquidViscosity, c.gasViscosity, s.liquidFraction[i]);
                const Vec3 uf = fluidVelocityAt ? (*fluidVelocityAt)(x[k]) : c.fluidVelocity;
                fi += stokesDrag(eta, r[i], uf, v[k]);
                if (gamma) gamma[k] = stokesDragCoefficient(eta, r[i]), seen[k] = uf;
            }
            f[first + i] = fi;
        }
    }
}

void ParticleSurfaceCoupling::apply(Particles& p, DragSplit* split) const {
    std::visit([&](const auto& s) { applyWith(s, p, split); }, surface_);
}

SurfaceSample ParticleSurfaceCoupling::sample(const Vec3& x, double r) const {
    return std::visit([&](const auto& s) { return s.sample(x, r); }, surface_);
}

} // namespace granula
