// DEM throughput on the LIGGGHTS comparison case (bench/cluster_bench.toml): the cluster is
// pulled together once, then the timed phase (no pull, drag on) is measured in particle-steps
// per second ("items_per_second") at 1 and 2 threads. The same case runs as a whole, side by
// side with LIGGGHTS, in bench/run_dem_vs_liggghts.sh.
#include "app/case_types.hpp"
#include "particles/dem_case.hpp"

#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <omp.h>

#include <cstdlib>
#include <filesystem>

namespace {

using namespace granula;

const std::filesystem::path kCase =
    std::filesystem::path(GRANULA_SOURCE_DIR) / "bench" / "cluster_bench.toml";
const std::filesystem::path kPeer =
    std::filesystem::path(GRANULA_SOURCE_DIR) / "bench" / "peers" / "liggghts";

// The particle file is the one LIGGGHTS reads; write it with the peer's generator if absent.
bool ensureParticleFile() {
    if (std::filesystem::exists(kPeer / "particles_4900.data")) return true;
    const std::string cmd = fmt::format("cd '{}' && /usr/bin/python3 gen_positions.py "
                                        "particles_4900.data 4900 > /dev/null",
                                        kPeer.string());
    return std::system(cmd.c_str()) == 0 && std::filesystem::exists(kPeer / "particles_4900.data");
}

// The state at the end of the pull phase, computed once (at 2 threads) and copied by every
// benchmark. GRANULA_BENCH_PULL_STEPS shortens the pull for a quick look.
const Dem* packedCluster() {
    static std::unique_ptr<Dem> dem = []() -> std::unique_ptr<Dem> {
        if (!ensureParticleFile()) return nullptr;
        Schema schema;
        auto [type, c] = readCaseFile(kCase, {}, schema);
        DemSetup s = buildDem(c);
        long steps = std::lround(s.dem->body.centralPullEnd / s.dem->dt());
        if (const char* e = std::getenv("GRANULA_BENCH_PULL_STEPS")) steps = std::atol(e);
        omp_set_num_threads(2);
        for (long k = 0; k < steps; ++k) s.dem->step();
        s.dem->body.centralAcceleration = 0.0; // the timed phase has no pull
        return std::move(s.dem);
    }();
    return dem.get();
}

// LIGGGHTS's own cluster at the end of its timed phase (bench/dump_to_data.py writes it from
// the peer's dump.final): the same configuration, so the same contacts, for both codes.
const Dem* peerCluster() {
    static std::unique_ptr<Dem> dem = []() -> std::unique_ptr<Dem> {
        const auto file = kPeer / "packed_liggghts.data";
        if (!std::filesystem::exists(file)) return nullptr;
        Schema schema;
        auto [type, c] = readCaseFile(
            kCase, {"insertion.positions_file=" + file.string(), "body.central_acceleration=0.0"},
            schema);
        return std::move(buildDem(c).dem);
    }();
    return dem.get();
}

double contactsPerParticle(Dem& dem) {
    dem.recordNextForces();
    dem.computeForces();
    return 2.0 * double(dem.diagnostics().contacts) / double(dem.particles().size());
}

void timeSteps(benchmark::State& state, const Dem& start) {
    Dem dem = start;
    const int threads = int(state.range(0));
    omp_set_num_threads(threads);
    const long builds0 = dem.neighbors().builds();
    for (auto _ : state) dem.step();
    const auto n = std::int64_t(dem.particles().size());
    state.SetItemsProcessed(state.iterations() * n);
    state.counters["threads"] = threads;
    state.counters["contacts_per_particle"] = contactsPerParticle(dem);
    state.counters["steps_per_rebuild"] =
        double(state.iterations()) / double(std::max(1L, dem.neighbors().builds() - builds0));
}

void TimedPhase(benchmark::State& state) {
    if (const Dem* packed = packedCluster())
        timeSteps(state, *packed);
    else
        state.SkipWithError("no particle file (bench/peers/liggghts/gen_positions.py failed)");
}
BENCHMARK(TimedPhase)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMicrosecond);

void TimedPhaseOnPeerCluster(benchmark::State& state) {
    if (const Dem* packed = peerCluster())
        timeSteps(state, *packed);
    else
        state.SkipWithError("no bench/peers/liggghts/packed_liggghts.data: run "
                            "bench/run_dem_vs_liggghts.sh first");
}
BENCHMARK(TimedPhaseOnPeerCluster)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMicrosecond);

// One neighbour-list build of the packed cluster (the cost a rebuild adds to its step).
void NeighborListBuild(benchmark::State& state) {
    const Dem* packed = packedCluster();
    if (!packed) {
        state.SkipWithError("no particle file");
        return;
    }
    Dem dem = *packed;
    omp_set_num_threads(int(state.range(0)));
    for (auto _ : state) dem.neighbors().build(dem.particles());
    state.SetItemsProcessed(state.iterations() * std::int64_t(dem.particles().size()));
    state.counters["threads"] = double(state.range(0));
}
BENCHMARK(NeighborListBuild)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMicrosecond);

} // namespace

BENCHMARK_MAIN();
