// The two-phase flow step (see fluid_solver.hpp for the equations and the order of stages).
#include "fluid/fluid_solver.hpp"

#include "core/error.hpp"
#include "fluid/shapes.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <numbers>

namespace granula {

namespace {

constexpr int unitOffset[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};

} // namespace

FluidSolver::FluidSolver(const Grid& grid, const FluidProperties& props,
                         const FluidOptions& options)
    : grid_(grid), props_(props), opt_(options) {
    const int n[3] = {grid.nx, grid.ny, grid.nz};
    for (int d = 0; d < 3; ++d) {
        const bool lo = opt_.boundaries[2 * d] == BoundaryKind::Periodic;
        const bool hi = opt_.boundaries[2 * d + 1] == BoundaryKind::Periodic;
        if (lo != hi) throw SimulationError("a periodic side needs its opposite side periodic too");
        periodic_[d] = lo;
        if (n[d] < 3) throw SimulationError("the fluid grid needs at least 3 cells per axis");
    }
    u_.resize(n[0], n[1], n[2]);
    work_.resize(n[0], n[1], n[2]);
    for (FaceVelocity* v : {&cgR_, &cgZ_, &cgP_, &cgQ_, &cgDiag_}) v->resize(n[0], n[1], n[2]);
    for (int c = 0; c < 3; ++c) {
        const FaceComponent& f = u_.c[c];
        const int lo = periodic_[c] ? 0 : 1;
        for (int k = 0; k < f.n[2]; ++k)
            for (int j = 0; j < f.n[1]; ++j)
                for (int i = 0; i < f.n[0]; ++i) {
                    const int I[3] = {i, j, k};
                    if (I[c] >= lo && I[c] < f.n[c] - 1)
                        activeFaces_[c].push_back(f.index(i, j, k));
                }
    }
    const std::size_t N = grid.cells();
    alpha_.assign(N, 0.0);
    rho_.assign(N, props.gasDensity);
    eta_.assign(N, props.gasViscosity);
    p_.assign(N, 0.0);
    kappa_.assign(N, 0.0);
    hasKappa_.assign(N, 0);
    force_.assign(N, Vec3());
    if (opt_.pressureSolver == PressureSolver::Aggregation)
        aggregation_ = std::make_unique<MultigridCg>(n[0], n[1], n[2], periodic_);
    else
        pfmg_ = std::make_unique<StructSolver>(n[0], n[1], n[2], periodic_);
    if (props.liquidViscosity > 0 || props.gasViscosity > 0)
        for (int c = 0; c < 3; ++c) {
            int m[3] = {n[0], n[1], n[2]};
            if (!periodic_[c]) m[c] -= 1;
            if (opt_.viscousSolver == ViscousSolver::RedBlack && RedBlackCg::applies(m, periodic_))
                redBlack_[c] = std::make_unique<RedBlackCg>(m[0], m[1], m[2], periodic_);
            else
                viscousSolver_[c] = std::make_unique<JacobiCg>(m[0], m[1], m[2], periodic_);
        }
    interfaceChanged();
}

FluidSolver::~FluidSolver() = default;

void FluidSolver::setSphere(const Vec3& centre, double radius, int subSamples) {
    fillSphere(grid_, centre, radius, alpha_, subSamples);
    interfaceChanged();
}

void FluidSolver::interfaceChanged() {
    updateMaterial();
}

double FluidSolver::densityOf(double alpha) const {
    const double a = std::clamp(alpha, 0.0, 1.0);
    return props_.liquidDensity * a + props_.gasDensity * (1 - a);
}

void FluidSolver::updateMaterial() {
    const FluidProperties& m = props_;
    for (std::size_t c = 0; c < alpha_.size(); ++c) {
        const double a = std::clamp(alpha_[c], 0.0, 1.0);
        rho_[c] = densityOf(a);
        eta_[c] = m.liquidViscosity * a + m.gasViscosity * (1 - a);
    }
    curvatureStats_ = computeCurvature(grid_, alpha_, periodic_, kappa_, hasKappa_, curvatureWork_);
}

double FluidSolver::faceDensity(int c, int i, int j, int k) const {
    const int* e = unitOffset[c];
    return faceDensity(cell(i, j, k), cell(i - e[0], j - e[1], k - e[2]));
}

TimeStepLimits FluidSolver::timeStepLimits(double umax) const {
    TimeStepLimits l;
    const double inf = std::numeric_limits<double>::infinity();
    // The volume force (the particles' reaction) is explicit: the velocity it adds within
    // the step counts against the CFL number too, (u + a Δt) Δt ≤ C Δx, with a the largest
    // acceleration |f|/ρ of a cell. Without a force this is C Δx/u. With a duration τ the
    // force adds the fixed kick a τ whatever the step, so (u + a τ) Δt ≤ C Δx as well. The
    // first bound stays: without it a step after a short one may grow to the capillary limit
    // while the thin liquid is still being pushed that hard, and the base case on two
    // threads blew up that way near dryness (docs/VALIDATION.md).
    double amax = 0;
    for (std::size_t c = 0; c < force_.size(); ++c)
        if (const double f2 = dot(force_[c], force_[c]); f2 > 0)
            amax = std::max(amax, std::sqrt(f2) / rho_[c]);
    const double cdx = opt_.cfl * grid_.dx;
    if (amax > 0) {
        l.advective = 2 * cdx / (umax + std::sqrt(umax * umax + 4 * amax * cdx));
        if (forceDuration_ > 0)
            l.advective = std::min(l.advective, cdx / (umax + amax * forceDuration_));
    } else {
        l.advective = umax > 0 ? cdx / umax : inf;
    }
    l.capillary = opt_.capillaryFactor * capillaryTimeStep(props_, grid_.dx); // inf without σ
    return l;
}

double capillaryTimeStep(const FluidProperties& p, double dx) {
    if (!(p.surfaceTension > 0)) return std::numeric_limits<double>::infinity();
    const double rhoBar = 0.5 * (p.liquidDensity + p.gasDensity);
    return std::sqrt(rhoBar * dx * dx * dx / (2 * std::numbers::pi * p.surfaceTension));
}

StepReport FluidSolver::step(double dt, const std::function<void()>& besidePressure) {
    StepReport r;
    if (!(dt > 0) || !std::isfinite(dt)) throw SimulationError("fluid time step must be positive");
    u_.fillGhosts(opt_.boundaries);
    massFluxes_ = opt_.advectInterface && opt_.advectMomentum && opt_.conservativeMomentum;
    const bool budget = opt_.momentumBudget;
    if (massFluxes_ || budget) {
        // Densities of the α the advection starts from (after any outside change, e.g. the
        // evaporation sink: the liquid it took leaves with its momentum).
        rhoOld_.resize(alpha_.size());
        for (std::size_t c = 0; c < alpha_.size(); ++c) rhoOld_[c] = densityOf(alpha_[c]);
    }
    if (budget) { // rho_ is still that of the α before the outside change
        budgetMark_ = momentumOf(u_, rho_);
        energyMark_ = kineticEnergyOf(u_, rho_);
        book(&MomentumBudget::outside, &EnergyBudget::outside, u_, rhoOld_);
    }
    if (massFluxes_ && liquidFlux_.c[0].data.size() != u_.c[0].data.size()) liquidFlux_ = u_;
    if (opt_.advectInterface) {
        r.vof = vof_.advance(grid_, opt_.boundaries, u_, dt, steps_, alpha_,
                             massFluxes_ ? &liquidFlux_ : nullptr);
        updateMaterial();
    }
    r.curvature = curvatureStats_;
    if (budget) book(&MomentumBudget::interface, &EnergyBudget::interface, u_, rho_);
    momentumPredictor(dt);
    if (budget) {
        work_.fillGhosts(opt_.boundaries);
        const Vec3 f = forceImpulse(dt) + dragImpulse_;
        budget_.force += f;
        budgetMark_ += f;
        book(&MomentumBudget::advection, &EnergyBudget::advection, work_, rho_);
    }
    auto t0 = std::chrono::steady_clock::now();
    if (opt_.coupledViscosity && hasViscosity())
        coupledImplicitViscosity(dt, r);
    else
        implicitViscosity(dt, r);
    r.viscousSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (budget) book(&MomentumBudget::viscous, &EnergyBudget::viscous, u_, rho_);
    const std::exception_ptr besideFailed = project(dt, r, besidePressure);
    time_ += dt;
    ++steps_;
    if (besideFailed) std::rethrow_exception(besideFailed);
    return r;
}

// Loops over the active faces of component c (those not on a wall).
// The index range [b, e) of those faces on each axis.
struct FaceRange {
    int b[3], e[3];
};
static FaceRange activeFaces(const FaceComponent& f, int c, bool periodic) {
    FaceRange r{{0, 0, 0}, {f.n[0], f.n[1], f.n[2]}};
    r.b[c] = periodic ? 0 : 1, r.e[c] = f.n[c] - 1; // face n-1 (last) is a wall or a copy
    return r;
}
template <bool Parallel = true, class F>
static void forFaces(const FaceComponent& f, int c, bool periodic, F&& fn) {
    const FaceRange r = activeFaces(f, c, periodic);
    const bool big = Parallel && std::size_t(f.n[0]) * f.n[1] * f.n[2] > kParallelCells;
#pragma omp parallel for collapse(2) schedule(static) if (big)
    for (int k = r.b[2]; k < r.e[2]; ++k)
        for (int j = r.b[1]; j < r.e[1]; ++j)
            for (int i = r.b[0]; i < r.e[0]; ++i) fn(i, j, k);
}

void FluidSolver::momentumPredictor(double dt) {
    const double dx = grid_.dx, rdx = 1.0 / dx, rdx2 = rdx * rdx;
    const bool viscous = props_.liquidViscosity > 0 || props_.gasViscosity > 0;
    const bool drag = dragK_.size() == alpha_.size() && dragB_.size() == alpha_.size();
    const double fScale = forceScale(dt);
    double dragImpulse[3] = {0, 0, 0};
    if (massFluxes_) {
        // Every face's mass is read by the control volumes of up to twelve faces: computed once.
        const double rhoL = props_.liquidDensity, rhoG = props_.gasDensity, cfl = dt / dx;
        if (massFlux_.c[0].data.size() != u_.c[0].data.size()) massFlux_ = u_;
        for (int d = 0; d < 3; ++d) {
            const double* liquid = liquidFlux_.c[d].data.data();
            const double* u = u_.c[d].data.data();
            double* mass = massFlux_.c[d].data.data();
            const long m = long(massFlux_.c[d].data.size());
#pragma omp parallel for schedule(static) if (std::size_t(m) > kParallelCells)
            for (long q = 0; q < m; ++q)
                mass[q] = rhoL * liquid[q] + rhoG * (u[q] * cfl - liquid[q]);
        }
    }
    for (int c = 0; c < 3; ++c) {
        const FaceComponent& uc = u_.c[c];
        FaceComponent& out = work_.c[c];
        out.data = uc.data;
        forFaces(uc, c, periodic_[c], [&](int i, int j, int k) {
            const int I[3] = {i, j, k};
            // Neighbours by offsets from the face's own index (the same cells and faces as
            // cell() and the accessors give, the wrap and the clamp at the sides included):
            // the index arithmetic took as long as the arithmetic.
            const std::size_t cR = grid_.index(i, j, k), cL = cR + cellDown(c, I[c]);
            const double* u = &uc.data[uc.index(i, j, k)];
            // One division per face: a division takes as long as a dozen products here.
            const double invRho = 1.0 / faceDensity(cR, cL);
            double acc = props_.gravity[c];
            acc += fScale * 0.5 * (force_[cR][c] + force_[cL][c]) * invRho;
            const double u0 = u[0];
            const double uAdvected = massFluxes_ ? conservativeAdvection(c, i, j, k) : u0;
            for (int d = 0; d < 3; ++d) {
                const FaceComponent& ud = u_.c[d];
                const double* v = &ud.data[ud.index(i, j, k)];
                const std::ptrdiff_t sc = ud.stride[c], sd = ud.stride[d];
                if (opt_.advectMomentum && !massFluxes_) {
                    const double a = d == c ? u0 : 0.25 * (v[0] + v[-sc] + v[sd] + v[sd - sc]);
                    const double up = u[uc.stride[d]], dn = u[-uc.stride[d]];
                    acc -= a > 0 ? a * (u0 - dn) * rdx : a * (up - u0) * rdx;
                }
                if (viscous && !opt_.coupledViscosity && d != c) {
                    // Cross terms ∂_d(η ∂_c u_d), the part of ∇·(η∇uᵀ) kept explicit.
                    const std::ptrdiff_t up = cellUp(d, I[d]), dn = cellDown(d, I[d]);
                    const double etaP =
                        0.25 * (eta_[cR] + eta_[cL] + eta_[cR + up] + eta_[cL + up]);
                    const double etaM =
                        0.25 * (eta_[cR] + eta_[cL] + eta_[cR + dn] + eta_[cL + dn]);
                    const double gP = v[sd] - v[sd - sc];
                    const double gM = v[0] - v[-sc];
                    acc += (etaP * gP - etaM * gM) * rdx2 * invRho;
                }
            }
            if (drag) {
                // Scaled like the force: the particles felt their drag for τ, not this Δt.
                const double K = fScale * 0.5 * (dragK_[cR] + dragK_[cL]);
                const double b = fScale * 0.5 * (dragB_[cR][c] + dragB_[cL][c]);
                const double v = (uAdvected + dt * (acc + b * invRho)) / (1 + dt * K * invRho);
                out(i, j, k) = v;
                dragImpulse[c] += dt * (b - K * v);
            } else {
                out(i, j, k) = uAdvected + dt * acc;
            }
        });
    }
    dragImpulse_ = Vec3(dragImpulse[0], dragImpulse[1], dragImpulse[2]) * grid_.cellVolume();
    // The velocity the implicit drag pulled on, at the cell centres (DryingRun hands the
    // particles the difference to the velocity they felt: the exchange then conserves momentum).
    if (drag) cellVelocityOf(work_, dragCellVelocity_);
}

double FluidSolver::conservativeAdvection(int c, int i, int j, int k) const {
    const int I[3] = {i, j, k};
    const FaceComponent& uc = u_.c[c];
    // The control volume of face (i, j, k) spans cells L = (i, j, k) − e_c and R = (i, j, k);
    // through each of its six sides passes the mean of the masses (density × cell volumes)
    // through the two cells' faces there, carried with the upwind face velocity. Faces are
    // reached by offsets from this face's index; on a periodic axis the face or cell before
    // index 0 is the one at n − 1.
    const int nc = c == 0 ? grid_.nx : (c == 1 ? grid_.ny : grid_.nz);
    const double* u = &uc.data[uc.index(i, j, k)];
    const double u0 = u[0];
    double flux = 0, massOut = 0;
    for (int d = 0; d < 3; ++d) {
        const FaceComponent& md = massFlux_.c[d];
        const double* m = &md.data[md.index(i, j, k)];
        const std::ptrdiff_t sc = md.stride[c], sd = md.stride[d];
        const std::ptrdiff_t back = I[c] > 0 ? -sc : (nc - 1) * sc; // to L's face
        double mM, mP;
        if (d == c) { // sides at the centres of L and R
            mM = 0.5 * (m[back] + m[0]);
            mP = 0.5 * (m[0] + m[sc]);
        } else { // sides on the d-faces of L and R
            mM = 0.5 * (m[back] + m[0]);
            mP = 0.5 * (m[back + sd] + m[sd]);
        }
        const std::ptrdiff_t ud = uc.stride[d];
        const double upP = mP > 0 ? u0 : u[ud];
        const double upM = mM > 0 ? u[-ud] : u0;
        flux += mP * upP - mM * upM;
        massOut += mP - mM;
    }
    const std::size_t cR = grid_.index(i, j, k), cL = cR + cellDown(c, I[c]);
    const double rhoBefore = 0.5 * (rhoOld_[cR] + rhoOld_[cL]);
    // rhoBefore − massOut is the new face density (to round-off, the projection's residual
    // and what the VoF clips).
    return (rhoBefore * u0 - flux) / (rhoBefore - massOut);
}

void FluidSolver::implicitViscosity(double dt, StepReport& r) {
    const int n[3] = {grid_.nx, grid_.ny, grid_.nz};
    if (!hasViscosity()) {
        for (int c = 0; c < 3; ++c) u_.c[c].data = work_.c[c].data;
        u_.fillGhosts(opt_.boundaries);
        return;
    }
    work_.fillGhosts(opt_.boundaries);
    const double dx2 = grid_.dx * grid_.dx;
    for (int c = 0; c < 3; ++c) {
        int m[3] = {n[0], n[1], n[2]};
        const int shift = periodic_[c] ? 0 : 1;
        m[c] -= shift;
        const std::size_t N = std::size_t(m[0]) * m[1] * m[2];
        system_.resizeForOverwrite(N); // every coefficient is written below
        rhs_.resize(N);
        x_.resize(N);
        const FaceComponent& w = work_.c[c];
#pragma omp parallel for collapse(2) schedule(static) if (N > kParallelCells)
        for (int a2 = 0; a2 < m[2]; ++a2)
            for (int a1 = 0; a1 < m[1]; ++a1)
                for (int a0 = 0; a0 < m[0]; ++a0) {
                    const std::size_t row = a0 + std::size_t(m[0]) * (a1 + std::size_t(m[1]) * a2);
                    int I[3] = {a0, a1, a2};
                    I[c] += shift;
                    const int i = I[0], j = I[1], k = I[2];
                    // Cells by offsets, as in the momentum predictor.
                    const std::size_t cR = grid_.index(i, j, k), cL = cR + cellDown(c, I[c]);
                    const double rho = faceDensity(cR, cL);
                    double diag = rho * dx2 / dt;
                    for (int d = 0; d < 3; ++d) {
                        double cP, cM;
                        if (d == c) {
                            cP = 2 * eta_[cR], cM = 2 * eta_[cL];
                        } else {
                            const std::ptrdiff_t up = cellUp(d, I[d]), dn = cellDown(d, I[d]);
                            cP = 0.25 * (eta_[cR] + eta_[cL] + eta_[cR + up] + eta_[cL + up]);
                            cM = 0.25 * (eta_[cR] + eta_[cL] + eta_[cR + dn] + eta_[cL + dn]);
                        }
                        diag += cP + cM;
                        double offP = cP, offM = cM;
                        if (!periodic_[d]) {
                            if (d == c) {
                                // The neighbour face on the wall has u = 0 (Dirichlet).
                                if (I[d] + 1 == n[d]) offP = 0;
                                if (I[d] - 1 == 0) offM = 0;
                            } else {
                                // Mirror ghost: −u (no-slip) or +u (free-slip).
                                if (I[d] + 1 == n[d]) {
                                    diag += opt_.boundaries[2 * d + 1] == BoundaryKind::NoSlip
                                                ? cP
                                                : -cP;
                                    offP = 0;
                                }
                                if (I[d] == 0) {
                                    diag +=
                                        opt_.boundaries[2 * d] == BoundaryKind::NoSlip ? cM : -cM;
                                    offM = 0;
                                }
                            }
                        }
                        system_.off[2 * d][row] = offM;
                        system_.off[2 * d + 1][row] = offP;
                    }
                    system_.diag[row] = diag;
                    rhs_[row] = rho * dx2 / dt * w(i, j, k);
                    x_[row] = w(i, j, k);
                }
        const SolveStats st =
            redBlack_[c] ? redBlack_[c]->solve(system_, rhs_, x_, opt_.viscousTolerance)
                         : viscousSolver_[c]->solve(system_, rhs_, x_, opt_.viscousTolerance);
        r.viscousIterations += st.iterations;
        FaceComponent& uc = u_.c[c];
#pragma omp parallel for collapse(2) schedule(static) if (N > kParallelCells)
        for (int a2 = 0; a2 < m[2]; ++a2)
            for (int a1 = 0; a1 < m[1]; ++a1)
                for (int a0 = 0; a0 < m[0]; ++a0) {
                    int I[3] = {a0, a1, a2};
                    I[c] += shift;
                    uc(I[0], I[1], I[2]) =
                        x_[a0 + std::size_t(m[0]) * (a1 + std::size_t(m[1]) * a2)];
                }
    }
    u_.fillGhosts(opt_.boundaries);
}

double FluidSolver::viscousForce(const FaceVelocity& v, int c, int i, int j, int k) const {
    const double rdx2 = 1.0 / (grid_.dx * grid_.dx);
    const int* ec = unitOffset[c];
    const FaceComponent& vc = v.c[c];
    const std::size_t cR = cell(i, j, k), cL = cell(i - ec[0], j - ec[1], k - ec[2]);
    const double u0 = vc(i, j, k);
    double s = 0;
    for (int d = 0; d < 3; ++d) {
        const int* ed = unitOffset[d];
        if (d == c) {
            // Normal stress 2η ∂_c u_c at the two cell centres.
            s += 2 * eta_[cR] * (vc(i + ec[0], j + ec[1], k + ec[2]) - u0) -
                 2 * eta_[cL] * (u0 - vc(i - ec[0], j - ec[1], k - ec[2]));
            continue;
        }
        // Shear stress η_e (∂_d u_c + ∂_c u_d) at the two edges, η_e the mean of 4 cells.
        const FaceComponent& vd = v.c[d];
        const double etaP =
            0.25 * (eta_[cR] + eta_[cL] + eta_[cell(i + ed[0], j + ed[1], k + ed[2])] +
                    eta_[cell(i - ec[0] + ed[0], j - ec[1] + ed[1], k - ec[2] + ed[2])]);
        const double etaM =
            0.25 * (eta_[cR] + eta_[cL] + eta_[cell(i - ed[0], j - ed[1], k - ed[2])] +
                    eta_[cell(i - ec[0] - ed[0], j - ec[1] - ed[1], k - ec[2] - ed[2])]);
        const double tP = vc(i + ed[0], j + ed[1], k + ed[2]) - u0 +
                          vd(i + ed[0], j + ed[1], k + ed[2]) -
                          vd(i + ed[0] - ec[0], j + ed[1] - ec[1], k + ed[2] - ec[2]);
        const double tM = u0 - vc(i - ed[0], j - ed[1], k - ed[2]) + vd(i, j, k) -
                          vd(i - ec[0], j - ec[1], k - ec[2]);
        s += etaP * tP - etaM * tM;
    }
    return s * rdx2;
}

void FluidSolver::applyViscous(double dt, FaceVelocity& v, FaceVelocity& out) {
    v.fillGhosts(opt_.boundaries);
    for (int c = 0; c < 3; ++c) {
        FaceComponent& o = out.c[c];
        const FaceComponent& vc = v.c[c];
        forFaces(vc, c, periodic_[c], [&](int i, int j, int k) {
            o(i, j, k) = faceDensity(c, i, j, k) / dt * vc(i, j, k) - viscousForce(v, c, i, j, k);
        });
    }
}

double FluidSolver::dotActive(const FaceVelocity& a, const FaceVelocity& b) const {
    double s = 0;
    for (int c = 0; c < 3; ++c) {
        const std::vector<double>&x = a.c[c].data, &y = b.c[c].data;
        for (std::size_t f : activeFaces_[c]) s += x[f] * y[f];
    }
    return s;
}

void FluidSolver::coupledImplicitViscosity(double dt, StepReport& r) {
    // ρ_f u/Δt − ∇·(η(∇u + ∇uᵀ)) = ρ_f u*/Δt: the operator is symmetric and positive definite
    // (the viscous part is the gradient of the discrete dissipation Σ η_e τ² + Σ 2η (∂_c u_c)²),
    // so Jacobi-preconditioned CG over all active faces, started from u*.
    const double rdx2 = 1.0 / (grid_.dx * grid_.dx);
    work_.fillGhosts(opt_.boundaries);
    FaceVelocity& x = work_;
    for (int c = 0; c < 3; ++c) {
        const int* ec = unitOffset[c];
        FaceComponent& dg = cgDiag_.c[c];
        forFaces(dg, c, periodic_[c], [&](int i, int j, int k) {
            const std::size_t cR = cell(i, j, k), cL = cell(i - ec[0], j - ec[1], k - ec[2]);
            double v = faceDensity(c, i, j, k) / dt + 2 * (eta_[cR] + eta_[cL]) * rdx2;
            for (int d = 0; d < 3; ++d) {
                if (d == c) continue;
                const int* ed = unitOffset[d];
                v += 0.25 * rdx2 *
                     (2 * eta_[cR] + 2 * eta_[cL] + eta_[cell(i + ed[0], j + ed[1], k + ed[2])] +
                      eta_[cell(i - ec[0] + ed[0], j - ec[1] + ed[1], k - ec[2] + ed[2])] +
                      eta_[cell(i - ed[0], j - ed[1], k - ed[2])] +
                      eta_[cell(i - ec[0] - ed[0], j - ec[1] - ed[1], k - ec[2] - ed[2])]);
            }
            dg(i, j, k) = v;
        });
    }
    applyViscous(dt, x, cgQ_);
    double bb = 0, rz = 0, rr = 0;
    // r = b − A u*, b_f = ρ_f u*_f/Δt.
    for (int c = 0; c < 3; ++c) {
        FaceComponent& R = cgR_.c[c];
        const FaceComponent& w = x.c[c];
        forFaces(R, c, periodic_[c], [&](int i, int j, int k) {
            R(i, j, k) = faceDensity(c, i, j, k) / dt * w(i, j, k);
        });
        for (std::size_t f : activeFaces_[c]) {
            const double b = R.data[f];
            bb += b * b;
            R.data[f] = b - cgQ_.c[c].data[f];
            cgZ_.c[c].data[f] = R.data[f] / cgDiag_.c[c].data[f];
            cgP_.c[c].data[f] = cgZ_.c[c].data[f];
            rz += R.data[f] * cgZ_.c[c].data[f];
            rr += R.data[f] * R.data[f];
        }
    }
    const double target = opt_.viscousTolerance * opt_.viscousTolerance * bb;
    int it = 0;
    while (rr > target && it < 1000) {
        applyViscous(dt, cgP_, cgQ_);
        const double pq = dotActive(cgP_, cgQ_);
        if (pq <= 0) break;
        const double a = rz / pq;
        double rzNew = 0;
        rr = 0;
        for (int c = 0; c < 3; ++c) {
            std::vector<double>&X = x.c[c].data, &R = cgR_.c[c].data, &Z = cgZ_.c[c].data;
            const std::vector<double>&P = cgP_.c[c].data, &Q = cgQ_.c[c].data,
                  &D = cgDiag_.c[c].data;
            for (std::size_t f : activeFaces_[c]) {
                X[f] += a * P[f];
                R[f] -= a * Q[f];
                Z[f] = R[f] / D[f];
                rzNew += R[f] * Z[f];
                rr += R[f] * R[f];
            }
        }
        const double beta = rzNew / rz;
        rz = rzNew;
        for (int c = 0; c < 3; ++c) {
            std::vector<double>& P = cgP_.c[c].data;
            const std::vector<double>& Z = cgZ_.c[c].data;
            for (std::size_t f : activeFaces_[c]) P[f] = Z[f] + beta * P[f];
        }
        ++it;
    }
    r.viscousIterations += it;
    for (int c = 0; c < 3; ++c) u_.c[c].data = x.c[c].data;
    u_.fillGhosts(opt_.boundaries);
}

std::exception_ptr FluidSolver::project(double dt, StepReport& r,
                                        const std::function<void()>& besidePressure) {
    const int n[3] = {grid_.nx, grid_.ny, grid_.nz};
    const double dx = grid_.dx, sigma = props_.surfaceTension;
    // Surface tension on faces, σ κ_f (α_R − α_L)/Δx, scaled like the pressure gradient.
    auto surfaceForce = [&](int c, int i, int j, int k, double& weight) {
        const int* ec = unitOffset[c];
        const std::size_t cR = cell(i, j, k), cL = cell(i - ec[0], j - ec[1], k - ec[2]);
        const double da = alpha_[cR] - alpha_[cL];
        weight = 0.0;
        if (da == 0.0 || sigma == 0.0) return 0.0;
        const int w = hasKappa_[cR] + hasKappa_[cL];
        if (w == 0) return 0.0;
        weight = std::abs(da);
        const double kf = (hasKappa_[cR] * kappa_[cR] + hasKappa_[cL] * kappa_[cL]) / w;
        return sigma * kf * da / dx;
    };
    // A closed interface exerts no net force, but the discrete curvature's errors do: a drop
    // deformed by the particles' reaction forces would propel itself through the gas (cm/s in
    // the quick drying case). Their sum is removed, spread over the interface faces in
    // proportion to |Δα|, so that surface tension conserves momentum. On a symmetric drop
    // the sum is round-off and nothing changes. (Sums plane by plane, then in plane order: the
    // same on any thread count.)
    double netPerWeight[3] = {0, 0, 0};
    if (opt_.conserveSurfaceMomentum && sigma != 0.0)
        for (int c = 0; c < 3; ++c) {
            const FaceComponent& uc = u_.c[c];
            const FaceRange f = activeFaces(uc, c, periodic_[c]);
            planeSums_.assign(2 * std::size_t(f.e[2]), 0.0);
            const bool big = std::size_t(uc.n[0]) * uc.n[1] * uc.n[2] > kParallelCells;
#pragma omp parallel for schedule(static) if (big)
            for (int k = f.b[2]; k < f.e[2]; ++k) {
                double sumF = 0, sumW = 0;
                for (int j = f.b[1]; j < f.e[1]; ++j)
                    for (int i = f.b[0]; i < f.e[0]; ++i) {
                        double w;
                        sumF += surfaceForce(c, i, j, k, w);
                        sumW += w;
                    }
                planeSums_[2 * k] = sumF, planeSums_[2 * k + 1] = sumW;
            }
            double sumF = 0, sumW = 0;
            for (int k = f.b[2]; k < f.e[2]; ++k)
                sumF += planeSums_[2 * k], sumW += planeSums_[2 * k + 1];
            netPerWeight[c] = sumW > 0 ? sumF / sumW : 0.0;
        }
    for (int c = 0; c < 3; ++c) {
        FaceComponent& uc = u_.c[c];
        forFaces(uc, c, periodic_[c], [&](int i, int j, int k) {
            double w;
            const double f = surfaceForce(c, i, j, k, w);
            if (w == 0.0) return;
            uc(i, j, k) += dt / faceDensity(c, i, j, k) * (f - netPerWeight[c] * w);
        });
    }
    u_.fillGhosts(opt_.boundaries);
    if (opt_.momentumBudget) book(&MomentumBudget::surface, &EnergyBudget::surface, u_, rho_);

    const std::size_t N = grid_.cells();
    system_.resizeForOverwrite(N); // every coefficient is written below
    rhs_.resize(N);
    double betaMax = 0;
#pragma omp parallel for collapse(2) schedule(static) reduction(max                                \
                                                                : betaMax) if (N > kParallelCells)
    for (int k = 0; k < n[2]; ++k)
        for (int j = 0; j < n[1]; ++j)
            for (int i = 0; i < n[0]; ++i) {
                const std::size_t row = grid_.index(i, j, k);
                const int I[3] = {i, j, k};
                double diag = 0, div = 0;
                for (int c = 0; c < 3; ++c) {
                    const int* ec = unitOffset[c];
                    const FaceComponent& uc = u_.c[c];
                    div += uc(i + ec[0], j + ec[1], k + ec[2]) - uc(i, j, k);
                    double bM = 0, bP = 0;
                    if (periodic_[c] || I[c] > 0) bM = dt / faceDensity(c, i, j, k);
                    if (periodic_[c] || I[c] < n[c] - 1)
                        bP = dt / faceDensity(c, i + ec[0], j + ec[1], k + ec[2]);
                    system_.off[2 * c][row] = bM;
                    system_.off[2 * c + 1][row] = bP;
                    diag += bM + bP;
                    betaMax = std::max({betaMax, bM, bP});
                }
                system_.diag[row] = diag;
                rhs_[row] = -dx * div;
            }
    // Walls and periodic sides leave p defined up to a constant: pin cell 0 (the right-hand
    // side sums to zero, so this changes nothing else).
    system_.diag[0] += betaMax;
    SolveStats st;
    std::exception_ptr besideFailed;
    auto solvePressure = [&] {
        const auto t0 = std::chrono::steady_clock::now();
        st = aggregation_ ? aggregation_->solve(system_, rhs_, p_, opt_.pressureTolerance)
                          : pfmg_->solve(system_, rhs_, p_, opt_.pressureTolerance);
        r.pressureSeconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    if (besidePressure) {
        // hypre makes MPI calls: the solve stays on the calling thread (thread 0 of the team).
        // The other work runs on the team's last thread, with the remaining threads in a
        // nested team for its own parallel loops (none on two threads); with one thread it
        // runs after the solve.
        std::exception_ptr pressureFailed;
        const int threads = omp_get_max_threads(), levels = omp_get_max_active_levels();
        if (threads > 2) omp_set_max_active_levels(std::max(levels, 2));
#pragma omp parallel num_threads(std::min(threads, 2))
        {
            const int t = omp_get_thread_num();
            if (t == 0) {
                try {
                    solvePressure();
                } catch (...) {
                    pressureFailed = std::current_exception();
                }
            }
            // Alone on one thread, after a failed solve: nothing more is run.
            if (t == omp_get_num_threads() - 1 && !(t == 0 && pressureFailed)) {
                try {
                    if (t > 0) omp_set_num_threads(threads - 1);
                    besidePressure();
                } catch (...) {
                    besideFailed = std::current_exception();
                }
            }
        }
        omp_set_max_active_levels(levels);
        if (pressureFailed) std::rethrow_exception(pressureFailed);
    } else {
        solvePressure();
    }
    r.pressureIterations = st.iterations;
    r.pressureResidual = st.relativeResidual;
    for (int c = 0; c < 3; ++c) {
        FaceComponent& uc = u_.c[c];
        const double* beta = system_.off[2 * c].data(); // Δt/ρ_f of the face below each cell
        forFaces(uc, c, periodic_[c], [&](int i, int j, int k) {
            const int I[3] = {i, j, k};
            const std::size_t cR = grid_.index(i, j, k), cL = cR + cellDown(c, I[c]);
            uc(i, j, k) -= beta[cR] * (p_[cR] - p_[cL]) / dx;
        });
    }
    u_.fillGhosts(opt_.boundaries);
    if (opt_.momentumBudget) book(&MomentumBudget::pressure, &EnergyBudget::pressure, u_, rho_);
    return besideFailed;
}

Vec3 FluidSolver::gradAlpha(int i, int j, int k) const {
    static constexpr double w[3] = {1.0, 2.0, 1.0};
    Vec3 g;
    for (int p = -1; p <= 1; ++p)
        for (int q = -1; q <= 1; ++q) {
            const double wt = w[p + 1] * w[q + 1];
            g.x += wt * (alpha_[cell(i + 1, j + p, k + q)] - alpha_[cell(i - 1, j + p, k + q)]);
            g.y += wt * (alpha_[cell(i + p, j + 1, k + q)] - alpha_[cell(i + p, j - 1, k + q)]);
            g.z += wt * (alpha_[cell(i + p, j + q, k + 1)] - alpha_[cell(i + p, j + q, k - 1)]);
        }
    return g / (32.0 * grid_.dx);
}

std::vector<Vec3> FluidSolver::gradAlphaField() const {
    std::vector<Vec3> out(grid_.cells());
    for (int k = 0; k < grid_.nz; ++k)
        for (int j = 0; j < grid_.ny; ++j)
            for (int i = 0; i < grid_.nx; ++i) out[grid_.index(i, j, k)] = gradAlpha(i, j, k);
    return out;
}

std::vector<Vec3> FluidSolver::cellVelocity() const {
    std::vector<Vec3> out;
    cellVelocityOf(u_, out);
    return out;
}

void FluidSolver::cellVelocityOf(const FaceVelocity& v, std::vector<Vec3>& out) const {
    out.resize(grid_.cells());
    for (int k = 0; k < grid_.nz; ++k)
        for (int j = 0; j < grid_.ny; ++j)
            for (int i = 0; i < grid_.nx; ++i)
                out[grid_.index(i, j, k)] = {0.5 * (v.c[0](i, j, k) + v.c[0](i + 1, j, k)),
                                             0.5 * (v.c[1](i, j, k) + v.c[1](i, j + 1, k)),
                                             0.5 * (v.c[2](i, j, k) + v.c[2](i, j, k + 1))};
}

double FluidSolver::liquidVolume() const {
    // Vector lanes rather than one chain of additions (a fixed order: the same on any thread
    // count); it runs on one thread while the others wait.
    double s = 0;
    const double* a = alpha_.data();
    const std::size_t n = alpha_.size();
#pragma omp simd reduction(+ : s)
    for (std::size_t c = 0; c < n; ++c) s += a[c];
    return s * grid_.cellVolume();
}

double FluidSolver::liquidVolumeOnWalls() const {
    return sumOverWallCells(grid_, periodic_, alpha_) * grid_.cellVolume();
}

double FluidSolver::liquidVolumeNear(const std::vector<Vec3>& x,
                                     const std::vector<double>& r) const {
    return sumNearSpheres(grid_, periodic_, alpha_, x, r) * grid_.cellVolume();
}

void appendBudgetColumns(std::vector<std::string>& cols, const char* term) {
    for (const char* axis : {"_x", "_y", "_z"}) cols.push_back(std::string(term) + axis);
}

std::vector<std::string> fluidBudgetColumns() {
    std::vector<std::string> cols;
    for (const char* term :
         {"fluid", "outside", "interface", "advection", "force", "viscous", "surface", "pressure"})
        appendBudgetColumns(cols, term);
    return cols;
}

void appendFluidBudget(std::vector<double>& row, const Vec3& fluidChange, const MomentumBudget& b) {
    for (const Vec3& v : {fluidChange, b.outside, b.interface, b.advection, b.force, b.viscous,
                          b.surface, b.pressure})
        row.insert(row.end(), {v.x, v.y, v.z});
}

Vec3 FluidSolver::momentum() const {
    return momentumOf(u_, rho_);
}

Vec3 FluidSolver::momentumOf(const FaceVelocity& v, const std::vector<double>& rho) const {
    Vec3 m;
    for (int c = 0; c < 3; ++c) {
        const int* e = unitOffset[c];
        forFaces<false>(v.c[c], c, periodic_[c], [&](int i, int j, int k) {
            const double rhoF =
                0.5 * (rho[cell(i, j, k)] + rho[cell(i - e[0], j - e[1], k - e[2])]);
            m[c] += rhoF * v.c[c](i, j, k);
        });
    }
    return m * grid_.cellVolume();
}

double FluidSolver::kineticEnergyOf(const FaceVelocity& v, const std::vector<double>& rho) const {
    double e = 0;
    for (int c = 0; c < 3; ++c) {
        const int* o = unitOffset[c];
        forFaces<false>(v.c[c], c, periodic_[c], [&](int i, int j, int k) {
            const double rhoF =
                0.5 * (rho[cell(i, j, k)] + rho[cell(i - o[0], j - o[1], k - o[2])]);
            const double w = v.c[c](i, j, k);
            e += 0.5 * rhoF * w * w;
        });
    }
    return e * grid_.cellVolume();
}

void FluidSolver::book(Vec3 MomentumBudget::*m, double EnergyBudget::*e, const FaceVelocity& v,
                       const std::vector<double>& rho) {
    const Vec3 now = momentumOf(v, rho);
    const double energy = kineticEnergyOf(v, rho);
    budget_.*m += now - budgetMark_;
    energyBudget_.*e += energy - energyMark_;
    budgetMark_ = now;
    energyMark_ = energy;
}

Vec3 FluidSolver::forceImpulse(double dt) const {
    Vec3 f;
    for (int c = 0; c < 3; ++c) {
        const int* e = unitOffset[c];
        forFaces<false>(u_.c[c], c, periodic_[c], [&](int i, int j, int k) {
            const std::size_t cR = cell(i, j, k), cL = cell(i - e[0], j - e[1], k - e[2]);
            f[c] += forceScale(dt) * 0.5 * (force_[cR][c] + force_[cL][c]) +
                    faceDensity(c, i, j, k) * props_.gravity[c];
        });
    }
    return f * (dt * grid_.cellVolume());
}

Vec3 FluidSolver::liquidCentre() const {
    Vec3 s;
    double v = 0;
    for (int k = 0; k < grid_.nz; ++k)
        for (int j = 0; j < grid_.ny; ++j)
            for (int i = 0; i < grid_.nx; ++i) {
                const double a = alpha_[grid_.index(i, j, k)];
                s += a * grid_.cellCentre(i, j, k);
                v += a;
            }
    return v > 0 ? s * (1.0 / v) : s;
}

double FluidSolver::kineticEnergy() const {
    double e = 0;
    for (int c = 0; c < 3; ++c) {
        const FaceComponent& uc = u_.c[c];
        const int lo = periodic_[c] ? 0 : 1;
        for (int k = 0; k < uc.n[2]; ++k)
            for (int j = 0; j < uc.n[1]; ++j)
                for (int i = 0; i < uc.n[0]; ++i) {
                    const int I[3] = {i, j, k};
                    if (I[c] < lo || I[c] >= uc.n[c] - 1) continue;
                    const double v = uc(i, j, k);
                    e += 0.5 * faceDensity(c, i, j, k) * v * v;
                }
    }
    return e * grid_.cellVolume();
}

double FluidSolver::maxSpeed() const {
    return fastestFace().speed;
}

// The first face, in storage order, of the largest |u|, or the first that is not finite. Each
// plane's own peak is found first (threaded); taking them in order by the same rule gives the
// serial sweep's face.
FluidSolver::FacePeak FluidSolver::fastestFace() const {
    auto consider = [](FacePeak& peak, double v, int c, int i, int j, int k) {
        if (!(v <= peak.speed)) { // also the first NaN, which then stays
            if (!std::isfinite(peak.speed)) return;
            peak.speed = v, peak.axis = c, peak.i = i, peak.j = j, peak.k = k;
        }
    };
    FacePeak peak;
    // Local, so that the const method stays safe to call from two threads at once; one
    // allocation a call, sized for the component with the most planes.
    std::vector<FacePeak> planePeaks;
    planePeaks.reserve(std::size_t(std::max({u_.c[0].n[2], u_.c[1].n[2], u_.c[2].n[2]})));
    for (int c = 0; c < 3; ++c) {
        const FaceComponent& uc = u_.c[c];
        const int planes = uc.n[2];
        planePeaks.assign(std::size_t(planes), FacePeak{});
        const bool big = std::size_t(uc.n[0]) * uc.n[1] * uc.n[2] > kParallelCells;
#pragma omp parallel for schedule(static) if (big)
        for (int k = 0; k < planes; ++k) {
            FacePeak p;
            for (int j = 0; j < uc.n[1]; ++j)
                for (int i = 0; i < uc.n[0]; ++i) consider(p, std::abs(uc(i, j, k)), c, i, j, k);
            planePeaks[std::size_t(k)] = p;
        }
        for (const FacePeak& p : planePeaks) consider(peak, p.speed, p.axis, p.i, p.j, p.k);
    }
    Vec3 x = grid_.cellCentre(peak.i, peak.j, peak.k);
    x[peak.axis] -= 0.5 * grid_.dx;
    peak.position = x;
    return peak;
}

double FluidSolver::interfaceArea() const {
    // −d(liquid volume)/d(offset) of a cut is the area of its polygon; the cut volume is a
    // piecewise cubic in the offset, so a central difference is accurate to ~h².
    double area = 0;
    const double dx = grid_.dx, h = 1e-5 * dx;
    for (int k = 0; k < grid_.nz; ++k)
        for (int j = 0; j < grid_.ny; ++j)
            for (int i = 0; i < grid_.nx; ++i) {
                if (!isInterfaceCell(alpha_[grid_.index(i, j, k)])) continue;
                const InterfacePlane p = plane(i, j, k);
                const Vec3 o = grid_.origin + Vec3(i * dx, j * dx, k * dx);
                const double fm = cutVolumeFraction({p.normal, p.offset - h}, o, dx);
                const double fp = cutVolumeFraction({p.normal, p.offset + h}, o, dx);
                area += (fm - fp) / (2 * h) * dx * dx * dx;
            }
    return area;
}

double FluidSolver::divergenceNorm() const {
    double m = 0;
    for (int k = 0; k < grid_.nz; ++k)
        for (int j = 0; j < grid_.ny; ++j)
            for (int i = 0; i < grid_.nx; ++i) {
                const double d = u_.c[0](i + 1, j, k) - u_.c[0](i, j, k) + u_.c[1](i, j + 1, k) -
                                 u_.c[1](i, j, k) + u_.c[2](i, j, k + 1) - u_.c[2](i, j, k);
                m = std::max(m, std::abs(d) / grid_.dx);
            }
    return m;
}

} // namespace granula
