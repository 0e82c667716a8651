#include "analysis/convex_hull.hpp"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace granula {

HullMeasures convexHull(const std::vector<Vec3>& points) {
    if (points.size() < 4) throw std::runtime_error("convex hull: fewer than 4 points");
    std::vector<coordT> coords(points.size() * 3);
    for (std::size_t i = 0; i < points.size(); ++i)
        for (int c = 0; c < 3; ++c) coords[3 * i + c] = points[i][c];
    qhT qh_qh;
    qhT* qh = &qh_qh;
    QHULL_LIB_CHECK
    qh_zero(qh, stderr);
    char options[] = "qhull Qt FA";
    FILE* devnull = std::fopen("/dev/null", "w");
    const int err =
        qh_new_qhull(qh, 3, int(points.size()), coords.data(), False, options, nullptr, devnull);
    HullMeasures h;
    if (!err) {
        h.volume = qh->totvol;
        h.area = qh->totarea;
        // Each edge of the triangulated hull is shared by two facets; its exterior angle is the
        // angle between their outward normals (zero for the diagonals of a flat face).
        facetT* facet;
        FORALLfacets {
            ++h.facets;
            facetT* neighbor;
            facetT** neighborp;
            FOREACHneighbor_(facet) {
                if (neighbor->id < facet->id) continue;
                // The shared edge: the vertices the two triangles have in common.
                vertexT* shared[2];
                int ns = 0;
                vertexT* vertex;
                vertexT** vertexp;
                FOREACHvertex_(facet->vertices) {
                    if (qh_setin(neighbor->vertices, vertex) && ns < 2) shared[ns++] = vertex;
                }
                if (ns != 2) continue;
                double len2 = 0, cosang = 0;
                for (int c = 0; c < 3; ++c) {
                    const double d = shared[0]->point[c] - shared[1]->point[c];
                    len2 += d * d;
                    cosang += facet->normal[c] * neighbor->normal[c];
                }
                const double angle = std::acos(std::max(-1.0, std::min(1.0, cosang)));
                h.meanBreadthTerm += 0.5 * std::sqrt(len2) * angle;
            }
        }
    }
    qh_freeqhull(qh, !qh_ALL);
    int curlong, totlong;
    qh_memfreeshort(qh, &curlong, &totlong);
    if (devnull) std::fclose(devnull);
    if (err) throw std::runtime_error("convex hull: qhull failed (degenerate point set?)");
    return h;
}

double sphereHullVolume(const std::vector<Vec3>& centres, double r) {
    const HullMeasures h = convexHull(centres);
    return h.volume + h.area * r + h.meanBreadthTerm * r * r +
           4.0 / 3.0 * std::numbers::pi * r * r * r;
}

} // namespace granula
