#pragma once
// What a dried granule is measured by (MODEL.md §5): the largest cluster of particles connected
// by contacts, its solid volume (union of the spheres), its volume (convex hull of the spheres,
// so enclosed voids count), packing densities, radii and coordination, and a radial profile.
#include "core/vec3.hpp"

#include <cstdint>
#include <filesystem>
#include <vector>

namespace granula {

// Indices of the largest set of particles connected by contacts (d <= r_i + r_j).
std::vector<std::uint32_t> largestCluster(const std::vector<Vec3>& x, const std::vector<double>& r);

// The largest cluster's radius of gyration about its own centre of mass, as measureGranule
// gives it, and nothing else: cheap enough for every row of a run's history. Neither the strays
// nor the granule's travel through the box move it.
double granuleRadiusOfGyration(const std::vector<Vec3>& x, const std::vector<double>& r);
// The same of spheres that are the cluster already (largestCluster's).
double clusterRadiusOfGyration(const std::vector<Vec3>& x, const std::vector<double>& r);

// Volume of the union of the spheres: the sum of their volumes minus the lens of every
// overlapping pair (triple overlaps are neglected: they need overlaps beyond ~r/3 around one
// particle, far beyond what the contact law produces).
double unionVolume(const std::vector<Vec3>& x, const std::vector<double>& r);

// Lens volume shared by two spheres of radii a, b at centre distance d.
double lensVolume(double a, double b, double d);
// Volume of a sphere of radius r at distance s from the centre of a ball of radius R, inside it.
double sphereInBallVolume(double r, double s, double R);

struct GranuleMeasures {
    std::size_t particles = 0; // all particles given
    std::size_t granule = 0;   // in the largest cluster
    std::size_t strays = 0;    // the rest
    double solidVolume = 0;    // m^3, union of the granule's spheres
    double hullVolume = 0;     // m^3, convex hull of the granule's spheres
    double packingDensityHull = 0;
    double equivalentRadius = 0; // radius of the sphere with the hull's volume
    double packingDensityEquivalentSphere =
        0;                       // solid inside that sphere (about the centre of mass) / its volume
    double outerRadius = 0;      // max |x - com| + r
    double radiusOfGyration = 0; // of the centres
    double meanCoordination = 0; // contacts per particle in the granule
    Vec3 centreOfMass;
    Vec3 lower, upper; // the granule's extent: min (x - r) and max (x + r) per axis
};

// How close a granule comes to the sides of its box: the smallest distance of one of its
// spheres to a side (negative: overlapping it), and which side ("x-", ..., "z+").
struct BoxClearance {
    double gap = 0;
    const char* side = "";
};
BoxClearance boxClearance(const GranuleMeasures& m, const Vec3& boxMin, const Vec3& boxMax);

// Equal spheres are assumed for the hull (Steiner); radii may differ slightly elsewhere.
GranuleMeasures measureGranule(const std::vector<Vec3>& x, const std::vector<double>& r);

struct RadialBin {
    double inner = 0, outer = 0, solidFraction = 0;
};
// Solid fraction in spherical shells of width `width` about `centre`.
std::vector<RadialBin> radialProfile(const std::vector<Vec3>& x, const std::vector<double>& r,
                                     const Vec3& centre, double width, double maxRadius);

} // namespace granula
