// Ghost filling of the staggered velocity (see face_field.hpp).
#include "fluid/face_field.hpp"

namespace granula {

namespace {

// Visit every padded index of the two axes other than d, the rows q shared among the threads
// of an enclosing parallel region (a work-sharing loop, with its barrier at the end).
template <class F> void forPlane(const FaceComponent& f, int d, F&& fn) {
    const int a = (d + 1) % 3, b = (d + 2) % 3;
#pragma omp for schedule(static)
    for (int q = -1; q <= f.n[b]; ++q)
        for (int p = -1; p <= f.n[a]; ++p) fn(a, p, b, q);
}

} // namespace

// Within one axis d the ghost layers written and the interior layers read are apart, so its
// rows may run in any order; the axes run one after the other (a later axis's ghosts read the
// earlier one's at the edges), as the barrier after each loop keeps them.
void FaceVelocity::fillGhosts(const BoxBoundaries& bc) {
    const bool big = c[0].data.size() > kParallelCells;
#pragma omp parallel if (big)
    for (int comp = 0; comp < 3; ++comp) {
        FaceComponent& f = c[comp];
        for (int d = 0; d < 3; ++d) {
            const int nd = f.n[d];
            const BoundaryKind lo = bc[2 * d], hi = bc[2 * d + 1];
            auto at = [&](int a, int p, int b, int q, int r) -> double& {
                int idx[3];
                idx[a] = p, idx[b] = q, idx[d] = r;
                return f(idx[0], idx[1], idx[2]);
            };
            forPlane(f, d, [&](int a, int p, int b, int q) {
                if (d == comp) {
                    // Faces 0..nd-1 along their own axis; face nd - 1 is the last.
                    const int last = nd - 1;
                    if (lo == BoundaryKind::Periodic) {
                        at(a, p, b, q, last) = at(a, p, b, q, 0);
                        at(a, p, b, q, -1) = at(a, p, b, q, last - 1);
                        at(a, p, b, q, last + 1) = at(a, p, b, q, 1);
                    } else {
                        at(a, p, b, q, 0) = 0.0;
                        at(a, p, b, q, last) = 0.0;
                        at(a, p, b, q, -1) = -at(a, p, b, q, 1);
                        at(a, p, b, q, last + 1) = -at(a, p, b, q, last - 1);
                    }
                } else {
                    if (lo == BoundaryKind::Periodic) {
                        at(a, p, b, q, -1) = at(a, p, b, q, nd - 1);
                        at(a, p, b, q, nd) = at(a, p, b, q, 0);
                    } else {
                        const double sl = lo == BoundaryKind::NoSlip ? -1.0 : 1.0;
                        const double sh = hi == BoundaryKind::NoSlip ? -1.0 : 1.0;
                        at(a, p, b, q, -1) = sl * at(a, p, b, q, 0);
                        at(a, p, b, q, nd) = sh * at(a, p, b, q, nd - 1);
                    }
                }
            });
        }
    }
}

} // namespace granula
