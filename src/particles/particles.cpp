#include "particles/particles.hpp"

#include <algorithm>
#include <numbers>

namespace granula {

void Particles::add(const Vec3& x, const Vec3& v, double r, double density) {
    const double m = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    id.push_back(std::int64_t(size()));
    position.push_back(x);
    velocity.push_back(v);
    force.push_back({});
    external.push_back({});
    radius.push_back(r);
    mass.push_back(m);
    invMass.push_back(1.0 / m);
}

void Particles::reserve(std::size_t n) {
    position.reserve(n), velocity.reserve(n), force.reserve(n), external.reserve(n);
    radius.reserve(n), mass.reserve(n), invMass.reserve(n), id.reserve(n);
}

double Particles::maxRadius() const {
    return radius.empty() ? 0.0 : *std::max_element(radius.begin(), radius.end());
}

} // namespace granula
