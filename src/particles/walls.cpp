#include "particles/walls.hpp"

namespace granula {

std::vector<Wall> boxWalls(const Vec3& lo, const Vec3& hi, bool cohesion, bool friction) {
    std::vector<Wall> w;
    for (int c = 0; c < 3; ++c) {
        Vec3 n;
        n[c] = 1.0;
        w.push_back({lo, n, cohesion, friction, {}, {}});
        w.push_back({hi, -n, cohesion, friction, {}, {}});
    }
    return w;
}

} // namespace granula
