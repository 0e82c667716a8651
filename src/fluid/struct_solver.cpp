// hypre Struct adapter (see struct_solver.hpp).
#include "fluid/struct_solver.hpp"

#include "core/error.hpp"

// Only MPI's C interface is linked.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1

#include <HYPRE_struct_ls.h>
#include <fmt/format.h>
#include <mpi.h>

#include <cstdlib>

namespace granula {

namespace {

void finalizeMpi() {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (!finalized) MPI_Finalize();
}

void ensureMpi() {
    int initialized = 0;
    MPI_Initialized(&initialized);
    if (!initialized) {
        int provided = 0;
        MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
        std::atexit(finalizeMpi);
    }
}

} // namespace

struct StructSolver::Impl {
    HYPRE_StructGrid grid = nullptr;
    HYPRE_StructStencil stencil = nullptr;
    HYPRE_StructMatrix A = nullptr;
    HYPRE_StructVector b = nullptr, x = nullptr;
    std::vector<double> values; // 7 per point, scratch reused across solves
    HYPRE_Int lower[3] = {0, 0, 0}, upper[3] = {0, 0, 0};
};

StructSolver::StructSolver(int n0, int n1, int n2, std::array<bool, 3> periodic, Preconditioner pc)
    : n_{n0, n1, n2}, pc_(pc), impl_(new Impl) {
    ensureMpi();
    Impl& m = *impl_;
    for (int d = 0; d < 3; ++d) m.upper[d] = n_[d] - 1;
    HYPRE_StructGridCreate(MPI_COMM_WORLD, 3, &m.grid);
    HYPRE_StructGridSetExtents(m.grid, m.lower, m.upper);
    HYPRE_Int period[3];
    for (int d = 0; d < 3; ++d) period[d] = periodic[d] ? n_[d] : 0;
    HYPRE_StructGridSetPeriodic(m.grid, period);
    HYPRE_StructGridAssemble(m.grid);
    HYPRE_Int offsets[7][3] = {{0, 0, 0}, {-1, 0, 0}, {1, 0, 0}, {0, -1, 0},
                               {0, 1, 0}, {0, 0, -1}, {0, 0, 1}};
    HYPRE_StructStencilCreate(3, 7, &m.stencil);
    for (int e = 0; e < 7; ++e) HYPRE_StructStencilSetElement(m.stencil, e, offsets[e]);
    HYPRE_StructMatrixCreate(MPI_COMM_WORLD, m.grid, m.stencil, &m.A);
    HYPRE_StructMatrixInitialize(m.A);
    HYPRE_StructVectorCreate(MPI_COMM_WORLD, m.grid, &m.b);
    HYPRE_StructVectorInitialize(m.b);
    HYPRE_StructVectorCreate(MPI_COMM_WORLD, m.grid, &m.x);
    HYPRE_StructVectorInitialize(m.x);
    m.values.resize(7 * size());
}

StructSolver::~StructSolver() {
    HYPRE_StructVectorDestroy(impl_->x);
    HYPRE_StructVectorDestroy(impl_->b);
    HYPRE_StructMatrixDestroy(impl_->A);
    HYPRE_StructStencilDestroy(impl_->stencil);
    HYPRE_StructGridDestroy(impl_->grid);
    delete impl_;
}

SolveStats StructSolver::solve(const StencilSystem& sys, const std::vector<double>& rhs,
                               std::vector<double>& sol, double tol, int maxIterations) {
    Impl& m = *impl_;
    const std::size_t n = size();
    if (sys.diag.size() != n || rhs.size() != n || sol.size() != n)
        throw SimulationError("StructSolver: system size does not match the grid");
    for (std::size_t c = 0; c < n; ++c) {
        double* v = &m.values[7 * c];
        v[0] = sys.diag[c];
        for (int f = 0; f < 6; ++f) v[1 + f] = -sys.off[f][c];
    }
    HYPRE_Int entries[7] = {0, 1, 2, 3, 4, 5, 6};
    HYPRE_StructMatrixSetBoxValues(m.A, m.lower, m.upper, 7, entries, m.values.data());
    HYPRE_StructMatrixAssemble(m.A);
    HYPRE_StructVectorSetBoxValues(m.b, m.lower, m.upper, const_cast<double*>(rhs.data()));
    HYPRE_StructVectorAssemble(m.b);
    HYPRE_StructVectorSetBoxValues(m.x, m.lower, m.upper, sol.data());
    HYPRE_StructVectorAssemble(m.x);

    HYPRE_StructSolver pcg;
    HYPRE_StructPCGCreate(MPI_COMM_WORLD, &pcg);
    HYPRE_StructPCGSetTol(pcg, tol);
    HYPRE_StructPCGSetMaxIter(pcg, maxIterations);
    HYPRE_StructPCGSetTwoNorm(pcg, 1);
    HYPRE_StructPCGSetRelChange(pcg, 0);
    HYPRE_StructPCGSetPrintLevel(pcg, 0);
    HYPRE_StructSolver pfmg = nullptr;
    if (pc_ == Preconditioner::Multigrid) {
        HYPRE_StructPFMGCreate(MPI_COMM_WORLD, &pfmg);
        HYPRE_StructPFMGSetMaxIter(pfmg, 1);
        HYPRE_StructPFMGSetTol(pfmg, 0.0);
        HYPRE_StructPFMGSetZeroGuess(pfmg);
        HYPRE_StructPFMGSetRelaxType(pfmg, 2); // red-black Gauss-Seidel, symmetric pre/post
        HYPRE_StructPFMGSetNumPreRelax(pfmg, 1);
        HYPRE_StructPFMGSetNumPostRelax(pfmg, 1);
        HYPRE_StructPFMGSetSkipRelax(pfmg, 1);
        HYPRE_StructPCGSetPrecond(pcg, HYPRE_StructPFMGSolve, HYPRE_StructPFMGSetup, pfmg);
    } else {
        HYPRE_StructPCGSetPrecond(pcg, HYPRE_StructDiagScale, HYPRE_StructDiagScaleSetup, nullptr);
    }
    HYPRE_StructPCGSetup(pcg, m.A, m.b, m.x);
    HYPRE_StructPCGSolve(pcg, m.A, m.b, m.x);
    SolveStats st;
    HYPRE_Int its = 0;
    HYPRE_StructPCGGetNumIterations(pcg, &its);
    HYPRE_StructPCGGetFinalRelativeResidualNorm(pcg, &st.relativeResidual);
    st.iterations = int(its);
    HYPRE_StructPCGDestroy(pcg);
    if (pfmg) HYPRE_StructPFMGDestroy(pfmg);
    HYPRE_StructVectorGetBoxValues(m.x, m.lower, m.upper, sol.data());
    return st;
}

} // namespace granula
