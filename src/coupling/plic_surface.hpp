#pragma once
// The surface as reconstructed interface planes (PLIC), MODEL.md §2 ("a more accurate
// estimate ... welcome as an option"): h_c is the signed distance of the particle centre to
// the plane of the interface cell that holds the centre's foot point on that plane, and n is
// that plane's normal (into the liquid).
//
// Interface cells: 0 < alpha < 1, and full or empty cells with a pure face neighbour of the
// other phase (an interface lying exactly on a cell face leaves no cut cell). Their planes are
// built once per alpha field (update), with the normal of interface_normal.hpp and the fluid's
// exact planeForFraction, together with a map from each cell to its nearest interface cell: a
// particle starts there and walks to the cell of its foot point (a hop or two), no search.
// Choosing the plane by the foot point keeps one plane for a particle moving along the normal
// of a flat interface, so h_c is exactly the distance and the passage work exact; between
// cells of a curved interface h_c can jump by the mismatch of neighbouring planes
// (O(kappa dx^2)). Units: m.
#include "core/grid.hpp"
#include "coupling/surface_sample.hpp"
#include "fluid/plic.hpp"

#include <vector>

namespace granula {

class PlicSurface {
  public:
    void update(const Grid& g, const std::vector<double>& alpha,
                const std::vector<double>* curvature = nullptr);

    SurfaceSample sample(const Vec3& x, double r, bool wantLiquidFraction = true) const;
    // The same answers for count (<= SampleBlock::capacity) particles at x, bit for bit: each
    // step of the walk taken for the whole block before the next (a chain of dependent loads
    // per particle, which one particle at a time leaves the processor waiting on).
    void sampleBlock(const Vec3* x, const double* r, std::size_t count, bool wantLiquidFraction,
                     SampleBlock& out) const;
    const Grid& grid() const { return grid_; }
    std::size_t interfaceCells() const { return planes_.size(); }
    // Cells whose normal came from height functions (the rest used Youngs' normal).
    std::size_t heightFunctionCells() const { return heightFunctionCells_; }
    // The plane of cell c, or nullptr if c is not an interface cell.
    const InterfacePlane* plane(std::size_t c) const {
        return planeOf_[c] < 0 ? nullptr : &planes_[std::size_t(planeOf_[c])];
    }

  private:
    SurfaceSample searchBlock(const Vec3& x, double r, SurfaceSample out) const;
    std::size_t cellOf(const Vec3& p) const;
    // The rest of the walk from plane p at distance h: the plane whose cell holds the foot
    // point (hop counts the hops already taken), or -1 where the foot misses that cell.
    int walk(const Vec3& x, int p, double& h, int hop) const;
    bool footInCell(const Vec3& x, double h, int p) const;

    Grid grid_;
    const std::vector<double>* alpha_ = nullptr;
    const std::vector<double>* curvature_ = nullptr;
    std::vector<int> planeOf_; // per cell: index into planes_, -1 if none
    std::vector<InterfacePlane> planes_;
    std::vector<Vec3> planeCellOrigin_;
    struct PlaneCell {
        double i, j, k; // grid coordinates of the plane's cell
    };
    std::vector<PlaneCell> planeCell_;
    // Per cell: the plane of the nearest interface cell within kNearReach cells, -1 if none;
    // where the walk from it to the foot point's cell starts.
    std::vector<int> nearest_;
    std::size_t heightFunctionCells_ = 0;
};

} // namespace granula
