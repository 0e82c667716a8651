#pragma once
// Built-in validations: small complete simulations compared with an analytic or independent
// reference, each printing its measured error beside its tolerance. `granula validate NAME`
// runs one at full size; the test suite runs the same code at reduced size.
#include <filesystem>
#include <string>
#include <vector>

namespace granula {

struct Check {
    std::string name;
    double measured = 0; // the error (or quantity) measured
    double tolerance = 0;
    bool passed = false;
    std::string detail;
};

struct ValidationOptions {
    std::filesystem::path outputDir;
    bool reduced = false; // the test suite's smaller version
};

struct Validation {
    std::string name;
    std::string doc;
    std::vector<Check> (*run)(const ValidationOptions&);
};

const std::vector<Validation>& validations();
// Prints the checks as a table; returns true when all passed.
bool reportChecks(const std::string& name, const std::vector<Check>& checks);
Check makeCheck(std::string name, double measured, double tolerance, std::string detail = {});

// Each validation lives in its own file.
std::vector<Check> validateDem(const ValidationOptions& o);
std::vector<Check> validateStaticDrop(const ValidationOptions& o);
std::vector<Check> validateDeformation(const ValidationOptions& o);
std::vector<Check> validateD2Law(const ValidationOptions& o);
std::vector<Check> validateOscillatingDrop(const ValidationOptions& o);
std::vector<Check> validateCapillaryEnergy(const ValidationOptions& o);
std::vector<Check> validateCapillaryPinning(const ValidationOptions& o);

} // namespace granula
