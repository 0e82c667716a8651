#pragma once
// Incompressible two-phase Navier–Stokes with a VoF liquid fraction, MODEL.md §3:
//     ∇·u = 0,
//     ρ (∂u/∂t + u·∇u) = −∇p + ∇·(η(∇u + ∇uᵀ)) + σκ∇α + ρg + f_c,
//     ρ = ρ_l α + ρ_g (1 − α),   η = η_l α + η_g (1 − α),
// on a uniform staggered (MAC) grid in a box with no-slip, free-slip or periodic sides.
// One step (first order in time, Chorin projection):
//   1. α advected geometrically (VofAdvection) with uⁿ; ρ, η and κ (height functions) updated;
//   2. u* = uⁿ + Δt [−uⁿ·∇uⁿ + g + f_c/ρ + (explicit cross viscous terms)/ρ], upwind advection,
//      and a linear drag b − K u* implicit where one is set. With conservativeMomentum (the
//      default) ρu is advected instead: ρ̃ u = ρⁿ_f uⁿ − Σ m u_upwind over the six faces of
//      the face's control volume, with the masses m that cross them averaged from the VoF's
//      liquid fluxes of the two cells, so that ρ̃ = ρⁿ_f − Σ m equals the new face density:
//      the momentum the interface carries across a face goes with it (first order, upwind,
//      mass-consistent);
//   3. implicit viscosity (2η ∂_c u_c along its own axis at cell centres, η_e ∂_d u_c across at
//      edges, η_e the mean of the 4 cells, which the explicit cross terms η_e ∂_c u_d share), one
//      SPD Helmholtz solve per component (diagonally preconditioned CG): unconditionally stable
//      (amplification (1+λ)/(1+2λ) for the explicit remainder), so viscosity does not limit Δt.
//      Option coupledViscosity: all of ∇·(η(∇u + ∇uᵀ)) implicit, the three components in one
//      SPD system (same stencil, Jacobi-preconditioned CG);
//   4. projection: ∇·(Δt/ρ_f ∇p) = ∇·u** + ∇·(Δt/ρ_f σκ_f ∇_f α), then
//      u = u** + Δt/ρ_f (σκ_f ∇_f α − ∇_f p): surface tension enters every face exactly like
//      the pressure gradient (balanced force), so a drop with constant κ stays at rest with
//      p = σκα.
// Stable step: min(CFL Δx/|u|max, √(ρ̄ Δx³/(2πσ)) with ρ̄ = (ρ_l + ρ_g)/2). SI units.
#include "core/grid.hpp"
#include "fluid/curvature.hpp"
#include "fluid/face_field.hpp"
#include "fluid/jacobi_cg.hpp"
#include "fluid/multigrid_cg.hpp"
#include "fluid/plic.hpp"
#include "fluid/red_black_cg.hpp"
#include "fluid/struct_solver.hpp"
#include "fluid/vof_advection.hpp"

#include <exception>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace granula {

struct FluidProperties {
    double liquidDensity = 1000.0;  // kg/m³
    double gasDensity = 0.83;       // kg/m³
    double liquidViscosity = 0.1;   // Pa·s
    double gasViscosity = 2.4e-5;   // Pa·s
    double surfaceTension = 0.0707; // N/m
    Vec3 gravity;                   // m/s²
};

// Explicit surface tension's step bound (MODEL.md §3, Brackbill): √(ρ̄Δx³/(2πσ)) with
// ρ̄ = (ρ_l + ρ_g)/2; none (infinity) without surface tension.
double capillaryTimeStep(const FluidProperties& p, double dx);

enum class PressureSolver { Pfmg, Aggregation };
// The viscous solves: CG on the black cells' Schur complement (RedBlackCg), or diagonally
// preconditioned CG on the whole system (JacobiCg, also where an odd periodic axis leaves
// no red-black colouring).
enum class ViscousSolver { RedBlack, Jacobi };

struct FluidOptions {
    BoxBoundaries boundaries{BoundaryKind::NoSlip, BoundaryKind::NoSlip, BoundaryKind::NoSlip,
                             BoundaryKind::NoSlip, BoundaryKind::NoSlip, BoundaryKind::NoSlip};
    double cfl = 0.3;             // advective Courant number (≤ 0.5 keeps the VoF bounded)
    double capillaryFactor = 1.0; // fraction of √(ρ̄Δx³/(2πσ)) used
    double pressureTolerance = 1e-10;
    // The pressure solve: granula's aggregation-multigrid CG (MultigridCg, threaded), or hypre's
    // PFMG-CG (serial); the case key solver.pressure_solver. docs/BENCHMARKS.md.
    PressureSolver pressureSolver = PressureSolver::Aggregation;
    double viscousTolerance = 1e-6;
    ViscousSolver viscousSolver = ViscousSolver::RedBlack; // solver.viscous_solver
    // Remove the net force of the discrete surface tension (see project()).
    bool conserveSurfaceMomentum = true;
    bool advectMomentum = true;
    // Momentum advected in conservative form, ρu with the mass fluxes of the VoF advection
    // (see step 2 above); false: u·∇u per unit mass, which does not conserve momentum where
    // the interface crosses a face, and lets a drying drop drift (docs/VALIDATION.md).
    bool conservativeMomentum = true;
    // Viscosity fully implicit (all of ∇·(η(∇u + ∇uᵀ)), the three components coupled, one CG
    // solve); false (the validated default): the cross terms ∂_d(η ∂_c u_d) explicit and one
    // solve per component.
    bool coupledViscosity = false;
    bool advectInterface = true;
    // Keep the momentum budget below (a diagnostic: six extra sums over the faces per step).
    bool momentumBudget = false;
};

// Where the fluid's momentum Σ ρ_f u_f ΔV changed, summed over the steps (kg m/s). The terms
// add up to the change exactly. In a closed box only the walls should change the total of
// fluid and particles: the force term is the particles' reaction (minus their coupling
// impulse, one step late), surface tension's is zero with its net force removed, and the
// pressure term is the walls' push; the rest are the discretisation's own errors.
struct MomentumBudget {
    Vec3 outside;   // α changed between steps (evaporation): ρ_f changed under a fixed u
    Vec3 interface; // the VoF moved the interface: ρ_f changed under a fixed u
    Vec3 advection; // the predictor without its forces (and the explicit viscous cross terms)
    Vec3 force;     // the volume force (the particles' reaction), the drag's implicit
                    // reaction, and gravity
    Vec3 viscous;   // the implicit viscous solve (the walls' shear)
    Vec3 surface;   // surface tension
    Vec3 pressure;  // the projection (the walls' pressure)
};

// momentum_budget.csv's fluid part, the same in a fluid run and a drying run: the fluid's
// change since the start ("fluid"), then the terms above in their order, each as _x, _y and
// _z columns.
std::vector<std::string> fluidBudgetColumns();
void appendFluidBudget(std::vector<double>& row, const Vec3& fluidChange, const MomentumBudget& b);
// The three columns of a budget term.
void appendBudgetColumns(std::vector<std::string>& cols, const char* term);

// The same ledger for the kinetic energy Σ ½ ρ_f u_f² ΔV (ρ_f the face mean of the cell
// densities), J: which part of a step adds or removes it. The volume force's work is in
// advection. With the surface energy σA beside it, this is where a scheme that should only
// dissipate puts energy in (docs/VALIDATION.md, oscillating-drop).
struct EnergyBudget {
    double outside = 0, interface = 0, advection = 0, viscous = 0, surface = 0, pressure = 0;
};

// What the time step was limited by, for the progress line.
struct TimeStepLimits {
    double advective = 0, capillary = 0;
    double stable() const { return std::min(advective, capillary); }
    const char* limitedBy() const { return advective < capillary ? "CFL" : "capillary"; }
};

struct StepReport {
    int pressureIterations = 0;
    double pressureResidual = 0;
    int viscousIterations = 0;
    double pressureSeconds = 0, viscousSeconds = 0; // wall time inside the two solves
    VofAdvectionStats vof;
    CurvatureStats curvature;
};

class FluidSolver {
  public:
    FluidSolver(const Grid& grid, const FluidProperties& props, const FluidOptions& options);
    ~FluidSolver();

    // Initial liquid fraction of a sphere (see shapes.hpp), or set alphaMutable() directly and
    // call interfaceChanged().
    void setSphere(const Vec3& centre, double radius, int subSamples = 8);
    std::vector<double>& alphaMutable() { return alpha_; }
    void interfaceChanged(); // recompute ρ, η, κ after an outside change of α
    // The same where step() follows at once (the evaporation sink): step() recomputes ρ, η
    // and κ after advecting α, so the update here would be thrown away.
    void alphaChangedBeforeStep() {
        if (!opt_.advectInterface) interfaceChanged();
    }

    // besidePressure: work that reads none of what the projection writes (u, p), run beside
    // the pressure solve, on a second thread where there is one (hypre's solve is serial, so
    // the second thread would wait; with one thread it runs after the solve). A drying step
    // runs its DEM sub-steps there when they do not need the new velocity (no drag) and the
    // solve is serial (serialPressureSolve()); the threaded aggregation solve wants them all.
    StepReport step(double dt, const std::function<void()>& besidePressure = {});
    // Whether the pressure solve keeps to one thread (PFMG) and so leaves the others free
    // for work beside it; the aggregation solver uses them all.
    bool serialPressureSolve() const { return !aggregation_; }
    TimeStepLimits timeStepLimits() const { return timeStepLimits(maxSpeed()); }
    // The same with the fastest face's speed given (maxSpeed() of this very state).
    TimeStepLimits timeStepLimits(double umax) const;
    double stableTimeStep() const { return timeStepLimits().stable(); }

    // Read access (cell-centred, x-fastest on grid()).
    const Grid& grid() const { return grid_; }
    const std::vector<double>& alpha() const { return alpha_; }
    const std::vector<double>& pressure() const { return p_; }
    const std::vector<double>& curvature() const { return kappa_; } // 1/m, interface cells
    const std::vector<std::uint8_t>& hasCurvature() const { return hasKappa_; }
    const std::vector<double>& viscosity() const { return eta_; }
    const std::vector<double>& density() const { return rho_; }
    Vec3 gradAlpha(int i, int j, int k) const; // 1/m, Youngs-weighted central differences
    std::vector<Vec3> gradAlphaField() const;
    std::vector<Vec3> cellVelocity() const; // face velocities averaged to centres
    void cellVelocity(std::vector<Vec3>& out) const { cellVelocityOf(u_, out); } // no allocation
    // With the drag on: the last step's velocity the implicit drag acted on (the predictor's),
    // averaged to the cell centres like cellVelocity().
    const std::vector<Vec3>& dragCellVelocity() const { return dragCellVelocity_; }
    InterfacePlane plane(int i, int j, int k) const {
        return reconstructPlane(grid_, alpha_, i, j, k, periodic_);
    }
    const FaceVelocity& faceVelocity() const { return u_; }
    FaceVelocity& faceVelocityMutable() { return u_; }
    // Volume force density f_c (N/m³) added to the momentum equation at every step until
    // changed: the coupling spreads particle reactions with it. Cell-centred, averaged to faces.
    std::vector<Vec3>& volumeForce() { return force_; }
    // The length of step the force was meant for (0: any). The particles' reaction is handed
    // over one step late; a step of another length applies it scaled by duration/Δt, so that
    // the fluid receives the impulse the particles did (momentum conserved when Δt changes).
    void setVolumeForceDuration(double seconds) { forceDuration_ = seconds; }
    double volumeForceDuration() const { return forceDuration_; }
    // A linear drag f = b − K u (the particles' drag reaction: K = Σ w 6πηr/V, b = K v̄),
    // cell-centred and averaged to faces, taken implicitly in the momentum predictor,
    // u* = (uⁿ + Δt(a + b/ρ))/(1 + Δt K/ρ): at 0.1 Pa·s a particle's drag would relax the
    // liquid of its cell in ~1e-7 s, explicit it would need Δt below that. K in kg/(m³ s),
    // b in N/m³; empty (the default): none. Like the volume force, applied over the duration
    // set with setVolumeForceDuration (K and b scaled by duration/Δt).
    std::vector<double>& dragCoefficient() { return dragK_; }
    std::vector<Vec3>& dragSource() { return dragB_; }

    const FluidProperties& properties() const { return props_; }
    const FluidOptions& options() const { return opt_; }
    double time() const { return time_; }
    // Restart: the clock and pressure (the solver's first guess) of a saved state; set alpha
    // and the face velocity through their mutable accessors, then call interfaceChanged().
    void restoreState(double time, long steps, std::vector<double> pressure) {
        time_ = time, steps_ = steps, p_ = std::move(pressure);
    }
    long steps() const { return steps_; }

    // Diagnostics.
    double liquidVolume() const;  // m³
    double kineticEnergy() const; // J, Σ ½ ρ_f u_f² over faces
    Vec3 momentum() const;        // kg m/s, Σ ρ_f u_f ΔV over the active faces
    Vec3 liquidCentre() const;    // m, the centroid of α
    // m³, Σ α ΔV over the cells that touch a wall (a side that is not periodic): where a drop
    // that met the box leaves a film, which the curvature-driven evaporation does not dry where
    // it is concave.
    double liquidVolumeOnWalls() const;
    // m³, Σ α ΔV over the cells within r_i + Δx of one of the spheres (sumNearSpheres).
    double liquidVolumeNear(const std::vector<Vec3>& x, const std::vector<double>& r) const;
    double maxSpeed() const; // m/s, max over faces of |u_c|; non-finite if a face is (fastestFace)
    // Where maxSpeed is: the face of the largest |u_c|, or the first non-finite one. For the
    // blow-up message, which names the place.
    struct FacePeak {
        double speed = 0;
        int axis = 0, i = 0, j = 0, k = 0; // face (i, j, k) normal to axis: cells I - e_axis, I
        Vec3 position;                     // the face centre, m
    };
    FacePeak fastestFace() const;
    double interfaceArea() const;  // m², Σ of the PLIC polygon areas
    double divergenceNorm() const; // max |∇·u| Δt-free, 1/s
    // Kept only with FluidOptions::momentumBudget.
    const MomentumBudget& momentumBudget() const { return budget_; }
    // Restart: the budget summed before the checkpoint.
    void restoreMomentumBudget(const MomentumBudget& b) { budget_ = b; }
    const EnergyBudget& energyBudget() const { return energyBudget_; }

  private:
    double densityOf(double alpha) const; // ρ_l α + ρ_g (1 − α), α clamped to [0, 1]
    void updateMaterial();
    void momentumPredictor(double dt);
    // ρ̃u/ρ̃ of face (c, i, j, k) after the conservative advection (step 2).
    double conservativeAdvection(int c, int i, int j, int k) const;
    void implicitViscosity(double dt, StepReport& r);
    void coupledImplicitViscosity(double dt, StepReport& r);
    // [∇·(η(∇v + ∇vᵀ))]_c at face (c, i, j, k) of a ghost-filled v, N/m³ per m/s.
    double viscousForce(const FaceVelocity& v, int c, int i, int j, int k) const;
    // (A v)_f = ρ_f v_f/Δt − [∇·(η(∇v + ∇vᵀ))]_f on the active faces (fills v's ghosts).
    void applyViscous(double dt, FaceVelocity& v, FaceVelocity& out);
    double dotActive(const FaceVelocity& a, const FaceVelocity& b) const;
    // Returns the work beside the pressure solve's failure, if any, for step() to rethrow once
    // the fluid step is complete (the last good state is then a projected one).
    std::exception_ptr project(double dt, StepReport& r,
                               const std::function<void()>& besidePressure);
    double faceDensity(int c, int i, int j, int k) const;
    // The same for the face between cells cL and cR given by their indices.
    double faceDensity(std::size_t cR, std::size_t cL) const { return 0.5 * (rho_[cR] + rho_[cL]); }
    // Σ ρ_f v_f ΔV with ρ_f the face mean of the cell densities rho.
    Vec3 momentumOf(const FaceVelocity& v, const std::vector<double>& rho) const;
    void cellVelocityOf(const FaceVelocity& v, std::vector<Vec3>& out) const; // resizes out
    double kineticEnergyOf(const FaceVelocity& v, const std::vector<double>& rho) const;
    // Books the change since the last mark to the budgets' parts m and e, and marks v, rho.
    void book(Vec3 MomentumBudget::*m, double EnergyBudget::*e, const FaceVelocity& v,
              const std::vector<double>& rho);
    Vec3 forceImpulse(double dt) const; // Δt Σ (f_f + ρ_f g) ΔV over the active faces
    // Cell index that wraps periodic axes and clamps at walls (one cell out at most).
    std::size_t cell(int i, int j, int k) const {
        return grid_.index(wrap(0, i, grid_.nx), wrap(1, j, grid_.ny), wrap(2, k, grid_.nz));
    }
    // Offsets from cell index v along axis d to its neighbour above or below, as cell()
    // finds it: across a periodic side the cell at the other end, at a wall the cell itself.
    std::ptrdiff_t cellUp(int d, int v) const {
        const int n = d == 0 ? grid_.nx : (d == 1 ? grid_.ny : grid_.nz);
        const std::ptrdiff_t s =
            d == 0 ? 1 : (d == 1 ? grid_.nx : std::ptrdiff_t(grid_.nx) * grid_.ny);
        return v + 1 < n ? s : (periodic_[d] ? -(n - 1) * s : 0);
    }
    std::ptrdiff_t cellDown(int d, int v) const {
        const int n = d == 0 ? grid_.nx : (d == 1 ? grid_.ny : grid_.nz);
        const std::ptrdiff_t s =
            d == 0 ? 1 : (d == 1 ? grid_.nx : std::ptrdiff_t(grid_.nx) * grid_.ny);
        return v > 0 ? -s : (periodic_[d] ? (n - 1) * s : 0);
    }
    int wrap(int d, int v, int n) const {
        if (v >= 0 && v < n) return v;
        if (periodic_[d]) return v < 0 ? v + n : v - n;
        return v < 0 ? 0 : n - 1;
    }

    Grid grid_;
    FluidProperties props_;
    FluidOptions opt_;
    std::array<bool, 3> periodic_{};
    FaceVelocity u_, work_;
    FaceVelocity liquidFlux_;    // the VoF's liquid volume through each face in the step
    FaceVelocity massFlux_;      // the mass through each face in the step, from liquidFlux_
    std::vector<double> rhoOld_; // cell densities before the advection
    bool massFluxes_ = false;    // this step's liquidFlux_ and rhoOld_ are set
    FaceVelocity cgR_, cgZ_, cgP_, cgQ_, cgDiag_;         // coupled viscous CG vectors
    std::array<std::vector<std::size_t>, 3> activeFaces_; // data indices of the active faces
    std::vector<double> alpha_, rho_, eta_, p_, kappa_;
    std::vector<std::uint8_t> hasKappa_;
    CurvatureStats curvatureStats_;
    CurvatureWorkspace curvatureWork_;
    std::vector<Vec3> force_;
    double forceDuration_ = 0;
    Vec3 dragImpulse_;                   // the implicit drag's impulse in the last predictor
    std::vector<Vec3> dragCellVelocity_; // the velocity it acted on, at cell centres
    double forceScale(double dt) const { return forceDuration_ > 0 ? forceDuration_ / dt : 1.0; }
    std::vector<double> dragK_;
    std::vector<Vec3> dragB_;
    VofAdvection vof_;
    std::unique_ptr<StructSolver> pfmg_; // one of the two pressure solvers
    std::unique_ptr<MultigridCg> aggregation_;
    std::array<std::unique_ptr<JacobiCg>, 3> viscousSolver_; // per component, one of the two
    std::array<std::unique_ptr<RedBlackCg>, 3> redBlack_;
    bool hasViscosity() const { return viscousSolver_[0] || redBlack_[0]; }
    StencilSystem system_;
    std::vector<double> rhs_, x_;
    std::vector<double> planeSums_; // the surface force's sums, per plane
    double time_ = 0;
    long steps_ = 0;
    MomentumBudget budget_;
    Vec3 budgetMark_; // the momentum where the last budget term ended
    EnergyBudget energyBudget_;
    double energyMark_ = 0; // the kinetic energy where the last budget term ended
};

} // namespace granula
