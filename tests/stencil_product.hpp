#pragma once
// b = A x for a 7-point StencilSystem, neighbour by neighbour and wrapping every axis: the
// plain product the solver tests build their manufactured right-hand sides with. A coupling
// across a walled side is zero in A, so the wrap adds nothing there; on a one-cell periodic
// axis it couples the cell to itself.
#include "fluid/struct_solver.hpp"

#include <vector>

inline std::vector<double> stencilProduct(const granula::StencilSystem& A, const int n[3],
                                          const std::vector<double>& x) {
    auto idx = [&](int i, int j, int k) {
        return i + std::size_t(n[0]) * (j + std::size_t(n[1]) * k);
    };
    std::vector<double> b(x.size(), 0.0);
    for (int k = 0; k < n[2]; ++k)
        for (int j = 0; j < n[1]; ++j)
            for (int i = 0; i < n[0]; ++i) {
                const std::size_t c = idx(i, j, k);
                double s = A.diag[c] * x[c];
                const int I[3] = {i, j, k};
                for (int d = 0; d < 3; ++d)
                    for (int side = 0; side < 2; ++side) {
                        const double a = A.off[2 * d + side][c];
                        if (a == 0) continue;
                        int J[3] = {i, j, k};
                        J[d] = (I[d] + (side ? 1 : -1) + n[d]) % n[d];
                        s -= a * x[idx(J[0], J[1], J[2])];
                    }
                b[c] = s;
            }
    return b;
}
