// `granula validate dem` at reduced size: every check must pass with its stated tolerance.
#include "validation/validation.hpp"

#include <gtest/gtest.h>

#include <filesystem>

using namespace granula;

TEST(ValidateDem, ReducedRunPassesEveryCheck) {
    ValidationOptions o;
    o.outputDir = std::filesystem::temp_directory_path() / "granula_validate_dem_test";
    o.reduced = true;
    std::filesystem::create_directories(o.outputDir);
    const auto checks = validateDem(o);
    ASSERT_GE(checks.size(), 8u);
    for (const auto& c : checks)
        EXPECT_TRUE(c.passed) << c.name << ": " << c.measured << " vs " << c.tolerance;
    EXPECT_TRUE(std::filesystem::exists(o.outputDir / "dem_validation.csv"));
}
