#include "app/case_types.hpp"

#include "coupling/drying_case.hpp"
#include "fluid/fluid_case.hpp"
#include "particles/dem_case.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

namespace granula {

const std::vector<CaseType>& caseTypes() {
    static const std::vector<CaseType> types = {
        {"dem", "particles only: the DEM engine with walls and body forces", declareDemCase,
         runDemCase, infoDemCase, [](const Case& c) { checkDemCase(c); }},
        {"capillary", "one particle at a fixed liquid surface: capillary force, drag",
         declareCapillaryCase, runCapillaryCase, infoCapillaryCase, checkCapillaryCase},
        {"fluid", "two-phase flow: a drop in a box (VoF, surface tension, evaporation)",
         declareFluidCase, runFluidCase, infoFluidCase, checkFluidCase},
        {"drying", "a drop of suspension drying into a granule (fluid + DEM + capillary coupling)",
         declareDryingCase, runDryingCase, infoDryingCase, checkDryingCase, dryingWork},
    };
    return types;
}

void declareCommonKeys(Schema& s) {
    std::vector<std::string> names;
    for (const auto& t : caseTypes()) names.push_back(t.name);
    s.text("simulation.type", "what the case simulates").oneOf(names);
    s.real("simulation.end_time", "s", "simulated time to reach").positive();
    s.real("output.interval", "s", "time between VTK snapshots").positive();
    s.real("output.history_interval", "s", "time between rows of history.csv").positive();
    s.boolean("output.vtk", "write VTK snapshots").defaultsTo(true);
    s.real("output.checkpoint_minutes", "min", "wall-clock minutes between checkpoints")
        .positive()
        .defaultsTo(10.0);
}

std::pair<const CaseType*, Case> readCaseFile(const std::filesystem::path& file,
                                              const std::vector<std::string>& overrides,
                                              Schema& schema,
                                              const std::vector<std::string>& overrideOrigins) {
    // First pass: only the type, so the right schema checks every other key.
    Schema typeOnly;
    declareCommonKeys(typeOnly);
    std::string type;
    {
        const toml::table t = readTomlFile(file, "case file");
        if (auto v = t["simulation"]["type"].value<std::string>()) type = *v;
        for (const auto& o : overrides)
            if (o.rfind("simulation.type=", 0) == 0) type = o.substr(16);
    }
    if (type.empty())
        throw CaseError("simulation.type",
                        fmt::format("{}: missing required key 'simulation.type' (what the case "
                                    "simulates)",
                                    file.string()));
    const CaseType* ct = nullptr;
    for (const auto& t : caseTypes())
        if (t.name == type) ct = &t;
    if (!ct) {
        std::string names;
        for (const auto& t : caseTypes()) names += (names.empty() ? "\"" : ", \"") + t.name + "\"";
        throw CaseError("simulation.type",
                        fmt::format("{}: simulation.type = \"{}\" is not valid: allowed one of {}",
                                    file.string(), type, names));
    }
    declareCommonKeys(schema);
    ct->declare(schema);
    Case c = loadCase(file, schema, overrides, overrideOrigins);
    if (ct->check) ct->check(c);
    return {ct, std::move(c)};
}

std::optional<std::pair<Vec3, Vec3>> boxOf(const Case& c) {
    if (!c.has("domain.max")) return std::nullopt;
    if (c.has("domain.walls") && !c.boolean("domain.walls")) return std::nullopt;
    return std::pair{c.has("domain.min") ? c.vector("domain.min") : Vec3{}, c.vector("domain.max")};
}

} // namespace granula
