// PLIC volume/plane relations in a cube (see plic.hpp for the equations and the reference).
#include "fluid/plic.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace granula {

namespace {

void sort3(double& a, double& b, double& c) {
    if (a > b) std::swap(a, b);
    if (b > c) std::swap(b, c);
    if (a > b) std::swap(a, b);
}

// V(a) for sorted m1 <= m2 <= m3, Σ = 1, 0 <= a <= 1/2. Each branch is the inclusion–exclusion
// sum with the vanishing terms dropped and the 1/m1 factors cancelled where m1 may be 0.
double lowerHalfVolume(double m1, double m2, double m3, double a) {
    if (a < m1) return a * a * a / (6.0 * m1 * m2 * m3);
    if (a < m2) return (3.0 * a * a - 3.0 * a * m1 + m1 * m1) / (6.0 * m2 * m3);
    const double m12 = m1 + m2;
    const double base = (3.0 * a * a - 3.0 * a * m1 + m1 * m1) / (6.0 * m2 * m3);
    if (a < std::min(m12, m3)) {
        const double t = a - m2; // < m1, so t³/m1 stays bounded as m1 -> 0
        return base - t * t * (t / m1) / (6.0 * m2 * m3);
    }
    if (m12 <= m3) return (a - 0.5 * m12) / m3; // the plane crosses every x-y column
    const double t2 = a - m2, t3 = a - m3;      // both <= m1 here
    const double cut = m1 > 0 ? (t2 * t2 * (t2 / m1) + t3 * t3 * (t3 / m1)) : 0.0;
    return base - cut / (6.0 * m2 * m3);
}

// Real root of the monic cubic a³ + p2 a² + p1 a + p0 nearest to [lo, hi], polished by Newton
// steps kept inside the interval.
double cubicRootIn(double p2, double p1, double p0, double lo, double hi) {
    const double P = p1 - p2 * p2 / 3.0;
    const double Q = 2.0 * p2 * p2 * p2 / 27.0 - p2 * p1 / 3.0 + p0;
    const double shift = -p2 / 3.0;
    double roots[3];
    int n = 0;
    const double D = Q * Q / 4.0 + P * P * P / 27.0;
    if (D > 0) {
        const double s = std::sqrt(D);
        roots[n++] = std::cbrt(-Q / 2.0 + s) + std::cbrt(-Q / 2.0 - s) + shift;
    } else if (P < 0) {
        const double r = 2.0 * std::sqrt(-P / 3.0);
        const double arg = std::clamp(3.0 * Q / (P * r), -1.0, 1.0);
        const double phi = std::acos(arg) / 3.0;
        for (int k = 0; k < 3; ++k)
            roots[n++] = r * std::cos(phi - 2.0 * std::numbers::pi * k / 3.0) + shift;
    } else {
        roots[n++] = shift;
    }
    double best = 0.5 * (lo + hi), bestGap = INFINITY;
    for (int k = 0; k < n; ++k) {
        const double gap = std::max({lo - roots[k], roots[k] - hi, 0.0});
        if (gap < bestGap) bestGap = gap, best = roots[k];
    }
    double a = std::clamp(best, lo, hi);
    for (int it = 0; it < 4; ++it) {
        const double f = ((a + p2) * a + p1) * a + p0;
        const double df = (3.0 * a + 2.0 * p2) * a + p1;
        if (df == 0) break;
        const double next = std::clamp(a - f / df, lo, hi);
        if (next == a) break;
        a = next;
    }
    return a;
}

// a(V) for sorted m, 0 <= V <= 1/2.
double lowerHalfPlaneConstant(double m1, double m2, double m3, double V) {
    if (m1 > 0) {
        const double v1 = m1 * m1 / (6.0 * m2 * m3);
        if (V < v1) return std::cbrt(6.0 * m1 * m2 * m3 * V);
    }
    if (m2 > 0) {
        const double v2 = (3.0 * m2 * m2 - 3.0 * m2 * m1 + m1 * m1) / (6.0 * m2 * m3);
        if (V < v2) return 0.5 * m1 + std::sqrt(std::max(0.0, 2.0 * m2 * m3 * V - m1 * m1 / 12.0));
    }
    const double m12 = m1 + m2;
    const double k = 6.0 * m1 * m2 * m3 * V;
    if (m12 <= m3) {
        if (V < 0.5 * m12 / m3 && m1 > 0)
            return cubicRootIn(-3.0 * m12, 3.0 * (m1 * m1 + m2 * m2),
                               -(m1 * m1 * m1 + m2 * m2 * m2) + k, m2, m12);
        return m3 * V + 0.5 * m12;
    }
    if (V < lowerHalfVolume(m1, m2, m3, m3))
        return cubicRootIn(-3.0 * m12, 3.0 * (m1 * m1 + m2 * m2),
                           -(m1 * m1 * m1 + m2 * m2 * m2) + k, m2, m3);
    const double s2 = m1 * m1 + m2 * m2 + m3 * m3, s3 = m1 * m1 * m1 + m2 * m2 * m2 + m3 * m3 * m3;
    return cubicRootIn(-1.5, 1.5 * s2, -0.5 * s3 + 0.5 * k, m3, 0.5);
}

// Reduce "fraction of the box lo + L∘ξ where n·x > offset" to the unit-cube problem.
struct UnitCubeCut {
    double m[3];
    double scale;    // Σ |n_i L_i|
    double positive; // Σ over n_i L_i > 0
};

UnitCubeCut unitCut(const Vec3& n, const Vec3& L) {
    UnitCubeCut u{};
    for (int c = 0; c < 3; ++c) {
        const double b = n[c] * L[c];
        u.m[c] = std::abs(b);
        u.scale += std::abs(b);
        if (b > 0) u.positive += b;
    }
    if (u.scale > 0)
        for (double& mi : u.m) mi /= u.scale;
    return u;
}

} // namespace

double unitCubeVolume(double m1, double m2, double m3, double a) {
    sort3(m1, m2, m3);
    if (a <= 0) return 0.0;
    if (a >= 1) return 1.0;
    return a <= 0.5 ? lowerHalfVolume(m1, m2, m3, a) : 1.0 - lowerHalfVolume(m1, m2, m3, 1.0 - a);
}

double unitCubePlaneConstant(double m1, double m2, double m3, double volume) {
    sort3(m1, m2, m3);
    if (volume <= 0) return 0.0;
    if (volume >= 1) return 1.0;
    return volume <= 0.5 ? lowerHalfPlaneConstant(m1, m2, m3, volume)
                         : 1.0 - lowerHalfPlaneConstant(m1, m2, m3, 1.0 - volume);
}

// Liquid is n·x > offset, i.e. Σ (−n_i L_i) ξ_i < n·lo − offset; mirroring the axes where
// −n_i L_i < 0 makes every coefficient non-negative and adds Σ_{n_i L_i > 0} n_i L_i.
double boxLiquidFraction(const InterfacePlane& plane, const Vec3& lo, const Vec3& hi) {
    const Vec3 L = hi - lo;
    const UnitCubeCut u = unitCut(plane.normal, L);
    const double c = plane.offset - dot(plane.normal, lo);
    if (u.scale <= 0) return c < 0 ? 1.0 : 0.0;
    return unitCubeVolume(u.m[0], u.m[1], u.m[2], (u.positive - c) / u.scale);
}

double cutVolumeFraction(const InterfacePlane& plane, const Vec3& cellOrigin, double dx) {
    return boxLiquidFraction(plane, cellOrigin, cellOrigin + Vec3(dx, dx, dx));
}

InterfacePlane planeForFraction(const Vec3& normal, double alpha, const Vec3& cellOrigin,
                                double dx) {
    const double len = norm(normal);
    const Vec3 n = len > 0 ? normal / len : Vec3(0, 0, 1);
    const UnitCubeCut u = unitCut(n, Vec3(dx, dx, dx));
    const double a = unitCubePlaneConstant(u.m[0], u.m[1], u.m[2], std::clamp(alpha, 0.0, 1.0));
    return {n, dot(n, cellOrigin) + u.positive - a * u.scale};
}

InterfacePolygon cutPolygon(const InterfacePlane& plane, const Vec3& cellOrigin, double dx) {
    // Crossings of the plane with the 12 edges, ordered by angle about the normal, then the
    // fan of triangles from their mean gives area and centroid.
    Vec3 pts[12];
    int n = 0;
    const Vec3& nn = plane.normal;
    for (int axis = 0; axis < 3; ++axis) {
        const int a = (axis + 1) % 3, b = (axis + 2) % 3;
        for (int ea = 0; ea < 2; ++ea)
            for (int eb = 0; eb < 2; ++eb) {
                Vec3 p0 = cellOrigin;
                p0[a] += ea * dx, p0[b] += eb * dx;
                const double f0 = signedDistance(plane, p0);
                const double f1 = f0 + nn[axis] * dx;
                if ((f0 > 0) == (f1 > 0) || f0 == f1) continue;
                const double t = f0 / (f0 - f1);
                Vec3 p = p0;
                p[axis] += t * dx;
                pts[n++] = p;
            }
    }
    InterfacePolygon poly;
    if (n < 3) return poly;
    Vec3 mean;
    for (int q = 0; q < n; ++q) mean += pts[q];
    mean = mean / n;
    const Vec3 helper = std::abs(nn.x) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
    Vec3 t1 = cross(nn, helper);
    t1 = t1 / norm(t1);
    const Vec3 t2 = cross(nn, t1);
    double ang[12];
    for (int q = 0; q < n; ++q) ang[q] = std::atan2(dot(pts[q] - mean, t2), dot(pts[q] - mean, t1));
    int order[12];
    for (int q = 0; q < n; ++q) order[q] = q;
    std::sort(order, order + n, [&](int x, int y) { return ang[x] < ang[y]; });
    Vec3 c;
    for (int q = 0; q < n; ++q) {
        const Vec3& a = pts[order[q]];
        const Vec3& b = pts[order[(q + 1) % n]];
        const double area = 0.5 * dot(cross(a - mean, b - mean), nn);
        poly.area += area;
        c += (mean + a + b) * (area / 3.0);
    }
    if (poly.area > 0) poly.centroid = c / poly.area;
    poly.area = std::abs(poly.area);
    return poly;
}

Vec3 youngsNormal(const Grid& g, const std::vector<double>& alpha, int i, int j, int k,
                  const std::array<bool, 3>& periodic) {
    const int n[3] = {g.nx, g.ny, g.nz};
    auto fix = [&](int d, int v) {
        if (periodic[d]) return v < 0 ? v + n[d] : (v >= n[d] ? v - n[d] : v);
        return std::clamp(v, 0, n[d] - 1);
    };
    static constexpr double w[3] = {1.0, 2.0, 1.0};
    Vec3 grad;
    if (i > 0 && j > 0 && k > 0 && i + 1 < n[0] && j + 1 < n[1] && k + 1 < n[2]) {
        // Inside the box the block needs no wrap or clamp: offsets from the cell (the same
        // values in the same order, several times faster).
        const double* a = &alpha[g.index(i, j, k)];
        const std::ptrdiff_t sy = n[0], sz = std::ptrdiff_t(n[0]) * n[1];
        for (int p = -1; p <= 1; ++p)
            for (int q = -1; q <= 1; ++q) {
                const double wt = w[p + 1] * w[q + 1];
                grad.x += wt * (a[1 + p * sy + q * sz] - a[-1 + p * sy + q * sz]);
                grad.y += wt * (a[p + sy + q * sz] - a[p - sy + q * sz]);
                grad.z += wt * (a[p + q * sy + sz] - a[p + q * sy - sz]);
            }
    } else {
        auto at = [&](int a, int b, int c) {
            return alpha[g.index(fix(0, a), fix(1, b), fix(2, c))];
        };
        for (int p = -1; p <= 1; ++p)
            for (int q = -1; q <= 1; ++q) {
                const double wt = w[p + 1] * w[q + 1];
                grad.x += wt * (at(i + 1, j + p, k + q) - at(i - 1, j + p, k + q));
                grad.y += wt * (at(i + p, j + 1, k + q) - at(i + p, j - 1, k + q));
                grad.z += wt * (at(i + p, j + q, k + 1) - at(i + p, j + q, k - 1));
            }
    }
    const double len = norm(grad);
    return len > 0 ? grad / len : Vec3(0, 0, 1);
}

Vec3 youngsNormal(const Grid& g, const std::vector<double>& alpha, int i, int j, int k) {
    return youngsNormal(g, alpha, i, j, k, {false, false, false});
}

InterfacePlane reconstructPlane(const Grid& g, const std::vector<double>& alpha, int i, int j,
                                int k, const std::array<bool, 3>& periodic) {
    const Vec3 n = youngsNormal(g, alpha, i, j, k, periodic);
    const Vec3 o = g.origin + Vec3(i * g.dx, j * g.dx, k * g.dx);
    return planeForFraction(n, alpha[g.index(i, j, k)], o, g.dx);
}

InterfacePlane reconstructPlane(const Grid& g, const std::vector<double>& alpha, int i, int j,
                                int k) {
    return reconstructPlane(g, alpha, i, j, k, {false, false, false});
}

} // namespace granula
