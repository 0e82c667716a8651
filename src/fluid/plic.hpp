#pragma once
// Piecewise-linear interface calculation (PLIC), MODEL.md §3: the interface inside one cubic
// cell is the plane {x : n·x = offset}; the liquid is the side n points into.
//
// Volume of a unit cube below the plane m·ξ = a (m_i >= 0, Σ m_i = 1), by inclusion–exclusion
// of the corner tetrahedra (Scardovelli & Zaleski, J. Comput. Phys. 164, 2000):
//     V(a) = [a³ − Σ_i (a − m_i)³₊ + Σ_{i<j} (a − m_i − m_j)³₊ − (a − 1)³₊] / (6 m1 m2 m3),
// rewritten per interval of a so that zero components of m never divide by zero. The inverse
// a(V) is closed-form in the linear and quadratic intervals and a cubic (polished by Newton on
// V itself) in the others. Units: lengths in m, fractions dimensionless, valid for any normal.
#include "core/grid.hpp"
#include "core/vec3.hpp"

#include <array>
#include <vector>

namespace granula {

// The interface in one cell: the plane {x : dot(normal, x) = offset} in world coordinates,
// normal a unit vector pointing INTO the liquid; the liquid is where dot(normal, x) > offset.
// Signed distance of a point p to it, positive in the liquid: dot(normal, p) - offset.
struct InterfacePlane {
    Vec3 normal;
    double offset;
};

inline double signedDistance(const InterfacePlane& plane, const Vec3& p) {
    return dot(plane.normal, p) - plane.offset;
}

// Liquid volume fraction of the cubic cell [cellOrigin, cellOrigin + dx]^3 cut by the plane.
double cutVolumeFraction(const InterfacePlane& plane, const Vec3& cellOrigin, double dx);
// The plane with the given normal that leaves fraction alpha of that cell liquid (inverse).
InterfacePlane planeForFraction(const Vec3& normal, double alpha, const Vec3& cellOrigin,
                                double dx);
// Reconstruct the plane of cell (i,j,k) of a cell-centred alpha field (normal from the
// alpha gradient over the 3x3x3 block, Youngs' weighted differences; indices outside the grid
// are clamped, i.e. zero gradient across the boundary).
InterfacePlane reconstructPlane(const Grid& g, const std::vector<double>& alpha, int i, int j,
                                int k);
// The same where some axes are periodic (neighbours across them wrap instead of clamping).
InterfacePlane reconstructPlane(const Grid& g, const std::vector<double>& alpha, int i, int j,
                                int k, const std::array<bool, 3>& periodic);
Vec3 youngsNormal(const Grid& g, const std::vector<double>& alpha, int i, int j, int k,
                  const std::array<bool, 3>& periodic);
// Youngs' normal of cell (i,j,k): −(weighted) ∇α direction reversed so it points into the
// liquid, unit length; (0,0,1) where the block is uniform.
Vec3 youngsNormal(const Grid& g, const std::vector<double>& alpha, int i, int j, int k);

// The polygon where the plane cuts the cell [cellOrigin, cellOrigin + dx]^3: its area (m²)
// and centroid; area 0 where the plane misses the cell.
struct InterfacePolygon {
    double area = 0;
    Vec3 centroid;
};
InterfacePolygon cutPolygon(const InterfacePlane& plane, const Vec3& cellOrigin, double dx);

// Unit-cube primitives in reference coordinates ξ ∈ [0,1]³ (exposed for the advection scheme
// and for tests): fraction of the cube where m·ξ < a, for m_i >= 0 with Σ m_i = 1, and its
// inverse.
double unitCubeVolume(double m1, double m2, double m3, double a);
double unitCubePlaneConstant(double m1, double m2, double m3, double volume);

// Liquid fraction of an axis-aligned box [lo, hi] (any aspect ratio) on the liquid side of the
// plane: what the advection scheme fluxes through a face.
double boxLiquidFraction(const InterfacePlane& plane, const Vec3& lo, const Vec3& hi);

} // namespace granula
