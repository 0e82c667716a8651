#include "validation/dem_scenarios.hpp"

#include "particles/dem.hpp"

#include <cmath>
#include <numbers>

namespace granula {

Material tableTwoMaterial() {
    Material m;
    m.density = 2000;
    m.youngsModulus = 1.7e6;
    m.poissonRatio = 0.35;
    m.damping = 0.2;
    m.friction = 2.0;
    m.cohesionDry = 150e3;
    m.cohesionWet = 75e3;
    return m;
}

double hertzContactTime(const Material& m, double r, double v) {
    const double mass = m.density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    const double mstar = 0.5 * mass, rstar = 0.5 * r, estar = 0.5 * m.effectiveModulus();
    // t_c = 2 (delta_max / v) * integral_0^1 (1 - x^{5/2})^{-1/2} dx.
    const double dmax = std::pow(15.0 * mstar * v * v / (16.0 * estar * std::sqrt(rstar)), 0.4);
    const double integral = 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
    return 2.0 * dmax / v * integral;
}

CollisionResult headOnCollision(const Material& m, double r, double v, int stepsPerContact) {
    CollisionResult out;
    Particles p;
    const double gap = 0.05 * r;
    p.add({-r - gap, 0, 0}, {0.5 * v, 0, 0}, r, m.density);
    p.add({r + gap, 0, 0}, {-0.5 * v, 0, 0}, r, m.density);
    out.dt = hertzContactTime(m, r, v) / stepsPerContact;
    Dem dem(std::move(p), m, {}, out.dt, 0.2 * r);
    const double ke0 = dem.kineticEnergy();
    auto overlap = [&] {
        return 2.0 * r - norm(dem.particles().position[0] - dem.particles().position[1]);
    };
    double prev = overlap(), tIn = -1, tOut = -1;
    for (long s = 0; s < 100L * stepsPerContact && tOut < 0; ++s) {
        const double t0 = dem.time();
        dem.step();
        const double cur = overlap();
        // Linear interpolation of the crossing: the overlap changes at speed ~v there.
        if (prev <= 0 && cur > 0) tIn = t0 + out.dt * (-prev) / (cur - prev);
        if (prev > 0 && cur <= 0 && tIn >= 0) tOut = t0 + out.dt * prev / (prev - cur);
        prev = cur;
    }
    out.contactTime = tOut - tIn;
    const Vec3 vrel = dem.particles().velocity[0] - dem.particles().velocity[1];
    out.restitution = norm(vrel) / v;
    out.energyRatio = dem.kineticEnergy() / ke0;
    return out;
}

PairRestResult cohesivePairAtRest(const Material& m, double r, double initialOverlap,
                                  double duration, double dtFraction) {
    Particles p;
    p.add({-r + 0.5 * initialOverlap, 0, 0}, {}, r, m.density);
    p.add({r - 0.5 * initialOverlap, 0, 0}, {}, r, m.density);
    const double dt = dtFraction * m.rayleighTime(r);
    Dem dem(std::move(p), m, {}, dt, 0.5 * r);
    while (dem.time() < duration) dem.step();
    PairRestResult out;
    out.distance = norm(dem.particles().position[0] - dem.particles().position[1]);
    out.overlap = 2.0 * r - out.distance;
    out.kinetic = dem.kineticEnergy();
    out.separatingSpeed = dem.particles().velocity[1].x - dem.particles().velocity[0].x;
    return out;
}

FrictionResult slidingOnWall(const Material& m, double r, double normalForce, double pull,
                             double duration, double dtFraction) {
    Particles p;
    p.add({0, 0, r}, {}, r, m.density);
    Wall floor{{0, 0, 0}, {0, 0, 1}, false, true, {}, {}};
    const double dt = dtFraction * m.rayleighTime(r);
    Dem dem(std::move(p), m, {floor}, dt, 0.2 * r);
    const Vec3 applied{pull, 0, -normalForce};
    dem.particles().external[0] = applied;
    dem.computeForces();
    while (dem.time() < duration) dem.step();
    const Vec3 wallForce = dem.particles().force[0] - applied;
    FrictionResult out;
    out.tangentialForce = std::hypot(wallForce.x, wallForce.y);
    out.normalForce = std::abs(wallForce.z);
    out.tangentialSpeed = std::hypot(dem.particles().velocity[0].x, dem.particles().velocity[0].y);
    out.slip = dem.particles().position[0].x;
    return out;
}

} // namespace granula
