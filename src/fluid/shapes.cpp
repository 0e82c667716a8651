// Initial liquid fractions (see shapes.hpp).
#include "fluid/shapes.hpp"

#include "fluid/plic.hpp"

#include <cmath>

namespace granula {

void fillSphere(const Grid& g, const Vec3& centre, double radius, std::vector<double>& alpha,
                int subSamples) {
    alpha.assign(g.cells(), 0.0);
    const double dx = g.dx;
    const double halfDiag = 0.5 * std::sqrt(3.0) * dx;
    for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i) {
                const Vec3 xc = g.cellCentre(i, j, k);
                const double r = norm(xc - centre);
                double a;
                if (r + halfDiag <= radius)
                    a = 1.0;
                else if (r - halfDiag >= radius)
                    a = 0.0;
                else {
                    // Sub-cells, each cut exactly by the tangent plane at its centre.
                    const double h = dx / subSamples;
                    double sum = 0;
                    for (int c = 0; c < subSamples; ++c)
                        for (int b = 0; b < subSamples; ++b)
                            for (int q = 0; q < subSamples; ++q) {
                                const Vec3 o =
                                    g.origin + Vec3(i * dx + q * h, j * dx + b * h, k * dx + c * h);
                                const Vec3 mid = o + Vec3(0.5 * h, 0.5 * h, 0.5 * h) - centre;
                                const double l = norm(mid);
                                if (l == 0) {
                                    sum += 1;
                                    continue;
                                }
                                const Vec3 nIn = -mid / l; // into the liquid
                                const InterfacePlane pl{nIn, dot(nIn, centre + (mid / l) * radius)};
                                sum += cutVolumeFraction(pl, o, h);
                            }
                    a = sum / (double(subSamples) * subSamples * subSamples);
                }
                alpha[g.index(i, j, k)] = a;
            }
}

} // namespace granula

namespace granula {

void fillLevelSet(const Grid& g, const std::function<double(const Vec3&)>& phi,
                  std::vector<double>& alpha, int subSamples) {
    alpha.assign(g.cells(), 0.0);
    const double dx = g.dx, h = dx / subSamples, eps = 1e-4 * h;
    const double reach = 0.5 * std::sqrt(3.0) * dx;
    for (int k = 0; k < g.nz; ++k)
        for (int j = 0; j < g.ny; ++j)
            for (int i = 0; i < g.nx; ++i) {
                const double pc = phi(g.cellCentre(i, j, k));
                // Far from the surface (phi is close to a distance): whole cells.
                if (pc <= -1.5 * reach || pc >= 1.5 * reach) {
                    alpha[g.index(i, j, k)] = pc < 0 ? 1.0 : 0.0;
                    continue;
                }
                double sum = 0;
                for (int c = 0; c < subSamples; ++c)
                    for (int b = 0; b < subSamples; ++b)
                        for (int a = 0; a < subSamples; ++a) {
                            const Vec3 o =
                                g.origin + Vec3(i * dx + a * h, j * dx + b * h, k * dx + c * h);
                            const Vec3 m = o + Vec3(0.5 * h, 0.5 * h, 0.5 * h);
                            const double f = phi(m);
                            Vec3 grad((phi(m + Vec3(eps, 0, 0)) - phi(m - Vec3(eps, 0, 0))),
                                      (phi(m + Vec3(0, eps, 0)) - phi(m - Vec3(0, eps, 0))),
                                      (phi(m + Vec3(0, 0, eps)) - phi(m - Vec3(0, 0, eps))));
                            grad = grad / (2 * eps);
                            const double l = norm(grad);
                            if (l == 0) {
                                sum += f < 0 ? 1.0 : 0.0;
                                continue;
                            }
                            // Liquid where phi < 0: normal into the liquid is −∇phi.
                            const Vec3 nIn = -grad / l;
                            sum += cutVolumeFraction({nIn, dot(nIn, m) + f / l}, o, h);
                        }
                alpha[g.index(i, j, k)] = sum / (double(subSamples) * subSamples * subSamples);
            }
}

} // namespace granula
