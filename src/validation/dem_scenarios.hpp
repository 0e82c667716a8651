#pragma once
// The DEM validation scenarios (MODEL.md §1), as functions of their resolution so that
// `granula validate dem` and the test suite run the same code at different sizes.
#include "particles/material.hpp"

namespace granula {

// The table-2 particle material (E = 1.7 MPa, nu = 0.35, rho = 2000, gamma = 0.2, mu = 2,
// omega = 150 kN/m^2) and radius 10 um.
Material tableTwoMaterial();
constexpr double kTableTwoRadius = 10e-6;

struct CollisionResult {
    double contactTime = 0; // s, from the first to the last step with overlap (interpolated)
    double restitution = 0; // |v_rel after| / |v_rel before|
    double energyRatio = 0; // kinetic energy after / before
    double dt = 0;
};
// Two equal spheres meeting head-on at relative speed v; dt = contact time / stepsPerContact.
CollisionResult headOnCollision(const Material& m, double radius, double v, int stepsPerContact);

// Hertz's analytic contact time for F = (4/3) E* sqrt(R*) delta^{3/2}, exact coefficient
// (2.8682...; MODEL.md prints 2.868).
double hertzContactTime(const Material& m, double radius, double v);

struct PairRestResult {
    double overlap = 0;  // final overlap, m
    double distance = 0; // final centre distance, m
    double kinetic = 0;  // final kinetic energy, J
    double separatingSpeed = 0;
};
// Two spheres at rest, just overlapping by initialOverlap, left to settle for `duration`.
PairRestResult cohesivePairAtRest(const Material& m, double radius, double initialOverlap,
                                  double duration, double dtFraction);

struct FrictionResult {
    double tangentialForce = 0; // |tangential wall force| at the end, N
    double normalForce = 0;     // |normal wall force|, N
    double tangentialSpeed = 0; // m/s at the end
    double slip = 0;            // tangential displacement, m
};
// A sphere pressed on the plane z = 0 with normalForce and pulled along x with pull.
FrictionResult slidingOnWall(const Material& m, double radius, double normalForce, double pull,
                             double duration, double dtFraction);

} // namespace granula
