#pragma once
// Staggered (MAC) velocity storage, MODEL.md §3: component c lives on the faces normal to axis
// c, face index I along c separating cells I - e_c and I. Each component is padded by one ghost
// layer in every direction, filled from the boundary conditions, so stencils never branch.
#include <array>
#include <cstddef>
#include <vector>

namespace granula {

// Below this many cells a loop runs on one thread: on small grids the fork/join costs more
// than the work, more so on a loaded machine.
inline constexpr std::size_t kParallelCells = 8192;

// Boundary of one side of the box: sides are ordered -x, +x, -y, +y, -z, +z.
enum class BoundaryKind { NoSlip, FreeSlip, Periodic };
using BoxBoundaries = std::array<BoundaryKind, 6>;

struct FaceComponent {
    int n[3] = {0, 0, 0}; // faces along each axis (cells + 1 along the normal axis)
    int stride[3] = {1, 0, 0};
    std::vector<double> data;

    void resize(int c, int nx, int ny, int nz) {
        n[0] = nx + (c == 0), n[1] = ny + (c == 1), n[2] = nz + (c == 2);
        stride[0] = 1, stride[1] = n[0] + 2, stride[2] = (n[0] + 2) * (n[1] + 2);
        data.assign(std::size_t(n[0] + 2) * (n[1] + 2) * (n[2] + 2), 0.0);
    }
    std::size_t index(int i, int j, int k) const {
        return std::size_t(i + 1) + std::size_t(stride[1]) * (j + 1) +
               std::size_t(stride[2]) * (k + 1);
    }
    double& operator()(int i, int j, int k) { return data[index(i, j, k)]; }
    double operator()(int i, int j, int k) const { return data[index(i, j, k)]; }
};

struct FaceVelocity {
    std::array<FaceComponent, 3> c;
    void resize(int nx, int ny, int nz) {
        for (int d = 0; d < 3; ++d) c[d].resize(d, nx, ny, nz);
    }
    // Impose the boundary conditions: wall-normal velocity zero, ghosts mirrored (no-slip:
    // odd, free-slip: even), periodic copies.
    void fillGhosts(const BoxBoundaries& bc);
};

} // namespace granula
