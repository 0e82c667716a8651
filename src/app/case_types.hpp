#pragma once
// The kinds of simulation a case file can describe, each with its own key schema. The kind is
// chosen by `simulation.type`; an unknown kind lists the valid ones.
#include "core/case_file.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace granula {

struct RunOptions {
    std::filesystem::path outputDir;
    int threads = 0; // 0: OpenMP's default
    std::vector<std::string> overrides;
    bool restart = false; // continue from outputDir/checkpoint.bin
};

struct CaseType {
    std::string name;
    std::string doc;
    void (*declare)(Schema&);
    int (*run)(const Case&, const RunOptions&);
    void (*info)(const Case&);
    // The checks across keys that the schema cannot make (a drop inside the box, a stable time
    // step, ...), without building the run: readCaseFile makes them, so `info`, `run` and a
    // study's check before its runs all refuse such a case. Null: none.
    void (*check)(const Case&) = nullptr;
    // The run's work in relative units (a study weighs its runs' progress by it); null: 1.
    double (*work)(const Case&) = nullptr;
};

const std::vector<CaseType>& caseTypes();
// Read a case file: find its type, then check it against that type's schema. The overrides'
// origins place their values in messages (loadCase).
std::pair<const CaseType*, Case> readCaseFile(const std::filesystem::path& file,
                                              const std::vector<std::string>& overrides,
                                              Schema& schemaStorage,
                                              const std::vector<std::string>& overrideOrigins = {});
void declareCommonKeys(Schema& s);
// The box's corners (domain.min, domain.max) where its sides are walls, for the granule report.
std::optional<std::pair<Vec3, Vec3>> boxOf(const Case& c);

// Case types (one file each).
void declareDemCase(Schema& s);
int runDemCase(const Case& c, const RunOptions& o);
void infoDemCase(const Case& c);
void declareCapillaryCase(Schema& s);
int runCapillaryCase(const Case& c, const RunOptions& o);
void infoCapillaryCase(const Case& c);
void checkCapillaryCase(const Case& c);
void declareFluidCase(Schema& s);
int runFluidCase(const Case& c, const RunOptions& o);
void infoFluidCase(const Case& c);

void declareDryingCase(Schema& s);
int runDryingCase(const Case& c, const RunOptions& o);
void infoDryingCase(const Case& c);
double dryingWork(const Case& c);

} // namespace granula
