#include "app/analyze.hpp"

#include "analysis/granule_report.hpp"
#include "app/case_types.hpp"
#include "app/sweep.hpp"
#include "core/grid.hpp"
#include "io/vtk.hpp"
#include "io/vtu_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace granula {

namespace {

// The run's last particle snapshot: the last entry of particles.pvd (a file a stopped session
// wrote after its last checkpoint may still lie in vtk/), else the last in vtk/; none if none.
std::optional<std::filesystem::path> lastSnapshot(const std::filesystem::path& dir) {
    std::filesystem::path last;
    if (const auto e = readPvdEntries(dir / "particles.pvd"); !e.empty())
        last = dir / e.back().second;
    if (!last.empty() && std::filesystem::exists(last)) return last;
    last.clear();
    if (std::filesystem::is_directory(dir / "vtk"))
        for (const auto& e : std::filesystem::directory_iterator(dir / "vtk"))
            if (e.path().extension() == ".vtu" &&
                e.path().filename().string().rfind("particles_", 0) == 0 &&
                (last.empty() || e.path().filename() > last.filename()))
                last = e.path();
    if (last.empty()) return std::nullopt;
    return last;
}

} // namespace

std::optional<double> snapshotTime(const std::filesystem::path& pvd,
                                   const std::filesystem::path& snapshot) {
    namespace fs = std::filesystem;
    auto same = [](const fs::path& a, const fs::path& b) {
        std::error_code ec;
        if (fs::exists(a, ec) && fs::exists(b, ec)) return fs::equivalent(a, b, ec);
        return fs::absolute(a).lexically_normal() == fs::absolute(b).lexically_normal();
    };
    try {
        for (const auto& [t, file] : readPvdEntries(pvd))
            if (same(pvd.parent_path() / file, snapshot)) return t;
    } catch (const std::exception&) { // a timestep that is not a number
    }
    return std::nullopt;
}

namespace {
std::vector<std::string> splitCsv(const std::string& line) {
    std::vector<std::string> v;
    std::stringstream s(line);
    for (std::string x; std::getline(s, x, ',');) v.push_back(x);
    return v;
}

// Calls row(time, values of `columns`) for each well-formed row of a history.csv, until it
// returns false; false if the file, its time column or one of the columns is absent.
bool forEachHistoryRow(const std::filesystem::path& csv, const std::vector<std::string>& columns,
                       const std::function<bool(double, const std::vector<double>&)>& row) {
    std::ifstream in(csv);
    std::string line;
    if (!std::getline(in, line)) return false;
    const auto names = splitCsv(line);
    if (names.empty() || names[0] != "time") return false;
    std::vector<std::size_t> want;
    for (const auto& c : columns) {
        const auto it = std::find(names.begin(), names.end(), c);
        if (it == names.end()) return false;
        want.push_back(std::size_t(it - names.begin()));
    }
    std::vector<double> values(want.size());
    while (std::getline(in, line)) {
        const auto v = splitCsv(line);
        if (v.size() != names.size()) continue;
        try {
            for (std::size_t k = 0; k < want.size(); ++k) values[k] = std::stod(v[want[k]]);
            if (!row(std::stod(v[0]), values)) break;
        } catch (const std::exception&) { // a cell that is not a number: the row is skipped
        }
    }
    return true;
}
} // namespace

std::optional<double> historyValueAt(const std::filesystem::path& csv, const std::string& column,
                                     double t) {
    std::optional<double> best;
    double bestGap = std::numeric_limits<double>::infinity();
    forEachHistoryRow(csv, {column}, [&](double time, const std::vector<double>& v) {
        if (const double gap = std::abs(time - t); gap < bestGap) bestGap = gap, best = v[0];
        return true;
    });
    return best;
}

namespace {
// The rows on the history's times (historyRowIn).
bool forEachHistoryTimeRow(const std::filesystem::path& csv,
                           const std::vector<std::string>& columns, double every,
                           const std::function<bool(double, const std::vector<double>&)>& row) {
    // Summed as the run sums it, from its first row at t = 0 (0 + every is every). The run
    // moves its next history time on where it lies within 1e-12 of a step's end, which lands
    // on it to an ulp; here within 1e-9, the times being read to 10 digits.
    double next = 0;
    return forEachHistoryRow(csv, columns, [&](double time, const std::vector<double>& v) {
        if (every > 0) {
            if (time < next * (1 - 1e-9)) return true;
            while (next <= time * (1 + 1e-9)) next += every;
        }
        return row(time, v);
    });
}
} // namespace

std::optional<std::vector<double>> historyRowIn(const std::filesystem::path& csv,
                                                const std::vector<std::string>& columns, double t0,
                                                double t1, double every) {
    std::optional<std::vector<double>> found;
    forEachHistoryTimeRow(csv, columns, every, [&](double time, const std::vector<double>& v) {
        if (time < t0 * (1 - 1e-9) || time > t1 * (1 + 1e-9)) return true;
        found = std::vector<double>{time};
        found->insert(found->end(), v.begin(), v.end());
        return false;
    });
    return found;
}

HistoryColumn historyColumnIn(const std::filesystem::path& csv, const std::string& column,
                              double t0, double t1, double every) {
    HistoryColumn c;
    forEachHistoryTimeRow(csv, {column}, every, [&](double time, const std::vector<double>& v) {
        if (time <= t0 * (1 + 1e-9) || time > t1 * (1 + 1e-9)) return true;
        c.time.push_back(time), c.value.push_back(v[0]);
        return true;
    });
    return c;
}

namespace {
// The part of the liquid left that lies in the cells along the walls, from the run's fluid
// snapshot at time t (fluid.pvd): for runs whose history does not have it.
std::optional<double> liquidOnWallsFromFluidSnapshot(const std::filesystem::path& dir, double t,
                                                     const std::array<bool, 3>& periodic,
                                                     double liquidLeft) {
    try {
        for (const auto& [time, file] : readPvdEntries(dir / "fluid.pvd")) {
            if (std::abs(time - t) > 1e-9 * std::abs(t)) continue;
            const GridScalar a = readGridVtiScalar(dir / file, "alpha");
            Grid g;
            g.nx = a.n[0], g.ny = a.n[1], g.nz = a.n[2];
            const double all = std::accumulate(a.values.begin(), a.values.end(), 0.0);
            if (!(all > 0)) return 0.0;
            return liquidLeft * sumOverWallCells(g, periodic, a.values) / all;
        }
    } catch (const std::exception& e) { // then not measured
        fmt::print(stderr, "note: the liquid on the walls is not measured: {}\n", e.what());
    }
    return std::nullopt;
}
} // namespace

std::filesystem::path analyzeRun(const AnalyzeOptions& o) {
    const std::filesystem::path& dir = o.runDir;
    const auto last = lastSnapshot(dir);
    if (o.snapshot.empty() && !last)
        throw std::runtime_error("no particle snapshot in " + (dir / "vtk").string());
    const std::filesystem::path snapshot = o.snapshot.empty() ? *last : o.snapshot;
    const bool isLast =
        last && std::filesystem::exists(snapshot) && std::filesystem::equivalent(snapshot, *last);
    // The run's own files are measured again only where the run wrote them (it finished):
    // a granule.json in the run's directory is what tells a sweep the run is done. An earlier
    // snapshot's granule, or one of a run that has not finished, goes beside them.
    const bool finished = std::filesystem::exists(dir / "granule.json");
    const std::filesystem::path out = !o.outputDir.empty() ? o.outputDir
                                      : isLast && finished ? dir
                                                           : dir / "analysis" / snapshot.stem();
    std::filesystem::create_directories(out);
    const auto s = readParticlesVtu(snapshot);
    RunFacts facts;
    std::optional<double> endLiquid;
    std::array<bool, 3> periodic{}; // the fluid's sides, where the case says (else walls)
    if (std::filesystem::exists(dir / "case.toml")) { // the run's resolved case: its box
        try {
            Schema schema;
            const auto [type, c] = readCaseFile(dir / "case.toml", {}, schema);
            facts.box = boxOf(c);
            if (schema.find("drying.end_liquid_fraction"))
                endLiquid = c.real("drying.end_liquid_fraction");
            for (int d = 0; d < 3; ++d)
                if (const std::string key = std::string("boundary.") + "xyz"[d] + "_low";
                    schema.find(key))
                    periodic[d] = c.text(key) == "periodic";
        } catch (const std::exception& e) { // the box is optional: measure without it
            fmt::print(stderr, "note: {}: {}; the granule's distance to the box is not measured\n",
                       (dir / "case.toml").string(), e.what());
        }
    }
    // The snapshot's time and liquid come from the run that wrote it: RUN_DIR's, or the run
    // whose vtk/ holds it (a snapshot of another run measured in RUN_DIR's box), by the
    // particles.pvd that lists that very file.
    std::filesystem::path from = dir;
    auto t = snapshotTime(dir / "particles.pvd", snapshot);
    if (!t) {
        from = std::filesystem::absolute(snapshot).parent_path().parent_path();
        t = snapshotTime(from / "particles.pvd", snapshot);
    }
    if (t) {
        facts.simulatedTime = *t;
        facts.liquidLeft = historyValueAt(from / "history.csv", "liquid_left", *t);
        if (facts.liquidLeft && endLiquid) facts.dry = *facts.liquidLeft < *endLiquid;
        // nan in a history continued from a version that did not write it
        facts.liquidOnWalls = historyValueAt(from / "history.csv", "liquid_on_walls", *t);
        if (facts.liquidOnWalls && !std::isfinite(*facts.liquidOnWalls))
            facts.liquidOnWalls.reset();
        facts.liquidAtGranule = historyValueAt(from / "history.csv", "liquid_at_granule", *t);
        if (facts.liquidAtGranule && !std::isfinite(*facts.liquidAtGranule))
            facts.liquidAtGranule.reset();
        // Else from the fluid snapshot of the same time, where the run wrote one.
        if (!facts.liquidOnWalls && facts.liquidLeft)
            facts.liquidOnWalls =
                liquidOnWallsFromFluidSnapshot(from, *t, periodic, *facts.liquidLeft);
    } else {
        fmt::print(stderr,
                   "note: no particles.pvd lists {} (neither {}'s nor that of the run whose vtk/ "
                   "holds it): its time is not known, granule.json says simulated_time 0 and "
                   "has no liquid figures\n",
                   snapshot.string(), dir.string());
    }
    // For its last snapshot, what the run itself recorded stands where nothing else says it
    // (a case.toml this version cannot read: then no end_liquid_fraction, so no "dry"), and the
    // wall time is always the run's.
    if (isLast && finished) {
        const auto was = readFlatJson(dir / "granule.json");
        auto number = [&](const char* key) -> std::optional<double> {
            const auto it = was.find(key);
            if (it == was.end()) return std::nullopt;
            try {
                return std::stod(it->second);
            } catch (const std::exception&) {
                return std::nullopt;
            }
        };
        if (const auto w = number("wall_time")) facts.wallTime = *w;
        if (!facts.liquidLeft) facts.liquidLeft = number("liquid_left");
        if (!facts.liquidOnWalls) facts.liquidOnWalls = number("liquid_on_walls");
        if (!facts.liquidAtGranule) facts.liquidAtGranule = number("liquid_at_granule");
        if (!facts.dry)
            if (const auto d = number("dry")) facts.dry = *d != 0.0;
        if (facts.simulatedTime == 0)
            if (const auto t = number("simulated_time")) facts.simulatedTime = *t;
        // How the run ended holds for the state it ended in: the last snapshot of that time.
        const auto t = number("simulated_time");
        if (t && std::abs(*t - facts.simulatedTime) <= 1e-5 * std::abs(*t)) {
            auto flag = [&](const char* key) -> std::optional<bool> {
                const auto v = number(key);
                return v ? std::optional<bool>(*v != 0.0) : std::nullopt;
            };
            facts.stalled = flag("stalled");
            facts.granuleDry = flag("granule_dry");
            facts.wallFilmsLeft = flag("wall_films_left");
        }
    }
    const auto m = writeGranuleReport(out, s.position, s.radius, facts);
    fmt::print("{}: {} particles, granule of {} ({} strays) at t = {:.6g} s\n", snapshot.string(),
               m.particles, m.granule, m.strays, facts.simulatedTime);
    fmt::print("packing density {:.4f} in the hull, {:.4f} in the sphere of the hull's volume; "
               "outer radius {:.4g} m, radius of gyration {:.4g} m, mean coordination {:.3f}\n",
               m.packingDensityHull, m.packingDensityEquivalentSphere, m.outerRadius,
               m.radiusOfGyration, m.meanCoordination);
    fmt::print("wrote granule.json, radial_profile.csv, cross_section.csv and cross_section.png "
               "in {}\n",
               out.string());
    return out;
}

} // namespace granula
