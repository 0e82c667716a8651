// Case-file checking: every error class names the key (and where useful the line, the range
// and the closest valid key).
#include "app/case_types.hpp"
#include "core/case_file.hpp"
#include "particles/dem_case.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

using namespace granula;

namespace {

const char* kBase = R"(
[simulation]
type = "dem"
end_time = 1e-4
[output]
interval = 1e-5
history_interval = 1e-6
[particles]
radius = 10e-6
density = 2000.0
youngs_modulus = 1.7e6
poisson_ratio = 0.35
damping = 0.2
friction_coefficient = 2.0
cohesion_dry = 150e3
[insertion]
centre = [5e-4, 5e-4, 5e-4]
diameter = 200e-6
solid_fraction = 0.3
[domain]
min = [0.0, 0.0, 0.0]
max = [1e-3, 1e-3, 1e-3]
)";

Schema demSchema() {
    Schema s;
    declareCommonKeys(s);
    declareDemCase(s);
    return s;
}

// Returns the error message, or "" if the case was accepted.
std::string errorOf(const std::string& text, std::vector<std::string> overrides = {},
                    std::string* key = nullptr) {
    Schema s = demSchema();
    try {
        Case c = parseCase(text, "case.toml", s, overrides);
        buildDem(c);
    } catch (const CaseError& e) {
        if (key) *key = e.key();
        return e.what();
    }
    return "";
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
    auto p = s.find(from);
    EXPECT_NE(p, std::string::npos) << from;
    return s.replace(p, from.size(), to);
}

} // namespace

TEST(CaseFile, BaseCaseIsAccepted) {
    EXPECT_EQ(errorOf(kBase), "");
}

TEST(CaseFile, UnknownKeyNamesKeyLineAndClosestValidKey) {
    std::string key;
    const auto e = errorOf(replace(kBase, "radius = 10e-6", "raduis = 10e-6"), {}, &key);
    EXPECT_EQ(key, "particles.raduis");
    EXPECT_NE(e.find("case.toml:9"), std::string::npos) << e;
    EXPECT_NE(e.find("did you mean 'particles.radius'"), std::string::npos) << e;
}

TEST(CaseFile, UnknownTableIsAnError) {
    const auto e = errorOf(std::string(kBase) + "[partcles]\nradius = 1.0\n");
    EXPECT_NE(e.find("unknown key 'partcles"), std::string::npos) << e;
    // A misspelt table is matched against the tables, not against every key's full name.
    EXPECT_NE(e.find("did you mean 'particles'?"), std::string::npos) << e;
}

TEST(CaseFile, AnErrorInASetValueIsPlacedOnTheCommandLine) {
    const auto e = errorOf(kBase, {"particles.poisson_ratio=0.7"});
    EXPECT_EQ(e.rfind("--set: particles.poisson_ratio = 0.7 is out of range", 0), 0u) << e;
    const auto u = errorOf(kBase, {"particles.poison_ratio=0.3"});
    EXPECT_EQ(u.rfind("--set: unknown key 'particles.poison_ratio'; did you mean "
                      "'particles.poisson_ratio'?",
                      0),
              0u)
        << u;
}

TEST(CaseFile, MissingRequiredKeyNamesKeyAndRange) {
    std::string key;
    const auto e = errorOf(replace(kBase, "poisson_ratio = 0.35\n", ""), {}, &key);
    EXPECT_EQ(key, "particles.poisson_ratio");
    EXPECT_NE(e.find("missing required key 'particles.poisson_ratio'"), std::string::npos) << e;
    EXPECT_NE(e.find("(-1, 0.5)"), std::string::npos) << e;
}

// A check's window: 0 switches it off, else it must lie in its range (drying.stall_window).
TEST(CaseFile, ARangeOrZeroAllowsZeroAndNamesBoth) {
    KeySpec k;
    k.path = "drying.stall_window";
    k.range(0.01, 10.0).orZero("no check");
    EXPECT_TRUE(k.inRange(0.0));
    EXPECT_TRUE(k.inRange(0.01));
    EXPECT_TRUE(k.inRange(10.0));
    EXPECT_FALSE(k.inRange(0.005));
    EXPECT_FALSE(k.inRange(-0.0 - 1e-9));
    EXPECT_FALSE(k.inRange(std::nan("")));
    EXPECT_EQ(k.rangeText(), "0 (no check) or [0.01, 10]");
    KeySpec plain;
    plain.range(0.01, 10.0);
    EXPECT_FALSE(plain.inRange(0.0));
}

TEST(CaseFile, WrongTypeNamesKey) {
    std::string key;
    const auto e = errorOf(replace(kBase, "density = 2000.0", "density = \"heavy\""), {}, &key);
    EXPECT_EQ(key, "particles.density");
    EXPECT_NE(e.find("wrong type"), std::string::npos) << e;
}

TEST(CaseFile, OutOfRangeNamesKeyAndAllowedRange) {
    std::string key;
    auto e = errorOf(replace(kBase, "radius = 10e-6", "radius = -1e-6"), {}, &key);
    EXPECT_EQ(key, "particles.radius");
    EXPECT_NE(e.find("out of range"), std::string::npos) << e;
    EXPECT_NE(e.find("(0, inf) m"), std::string::npos) << e;
    e = errorOf(replace(kBase, "poisson_ratio = 0.35", "poisson_ratio = 0.5"), {}, &key);
    EXPECT_EQ(key, "particles.poisson_ratio");
    EXPECT_NE(e.find("(-1, 0.5)"), std::string::npos) << e;
}

TEST(CaseFile, TimeStepAboveStabilityLimitIsRefused) {
    std::string key;
    const auto e = errorOf(std::string(kBase) + "[dem]\ntime_step = 1e-5\n", {}, &key);
    EXPECT_EQ(key, "dem.time_step");
    EXPECT_NE(e.find("stability limit"), std::string::npos) << e;
}

TEST(CaseFile, NonPhysicalCombinationsAreRefused) {
    std::string key;
    // Both or neither of count and solid_fraction.
    auto e = errorOf(replace(kBase, "solid_fraction = 0.3", "solid_fraction = 0.3\ncount = 10"), {},
                     &key);
    EXPECT_EQ(key, "insertion.solid_fraction");
    // A drop that does not fit the box.
    e = errorOf(replace(kBase, "diameter = 200e-6", "diameter = 2e-3"), {}, &key);
    EXPECT_EQ(key, "insertion.diameter");
    // An unknown simulation type lists the valid ones.
    e = errorOf(replace(kBase, "type = \"dem\"", "type = \"dme\""), {}, &key);
    EXPECT_EQ(key, "simulation.type");
    EXPECT_NE(e.find("\"dem\""), std::string::npos) << e;
}

TEST(CaseFile, SetOverridesAndAreCheckedToo) {
    Schema s = demSchema();
    Case c =
        parseCase(kBase, "case.toml", s, {"particles.damping=0.5", "dem.rayleigh_fraction=0.1"});
    EXPECT_DOUBLE_EQ(c.real("particles.damping"), 0.5);
    EXPECT_EQ(c.where("particles.damping"), "--set");
    EXPECT_TRUE(c.given("dem.rayleigh_fraction"));
    std::string key;
    errorOf(kBase, {"particles.dampign=0.5"}, &key);
    EXPECT_EQ(key, "particles.dampign");
    errorOf(kBase, {"particles.damping=-1"}, &key);
    EXPECT_EQ(key, "particles.damping");
}

TEST(CaseFile, ResolvedCaseShowsDefaultsAndRoundTrips) {
    Schema s = demSchema();
    Case c = parseCase(kBase, "case.toml", s);
    const std::string t = c.toToml();
    EXPECT_NE(t.find("rayleigh_fraction = 0.2"), std::string::npos) << t;
    EXPECT_NE(t.find("default"), std::string::npos);
    Schema s2 = demSchema();
    Case again = parseCase(t, "resolved.toml", s2);
    EXPECT_DOUBLE_EQ(again.real("particles.cohesion_dry"), 150e3);
    EXPECT_EQ(again.vector("insertion.centre").y, 5e-4);
}

TEST(CaseFile, WallArrayElementsAreChecked) {
    std::string key;
    errorOf(std::string(kBase) + "[[walls]]\npoint = [0.0, 0.0, 0.0]\nnormall = [0.0, 0.0, 1.0]\n",
            {}, &key);
    EXPECT_EQ(key, "walls[0].normall");
}

TEST(CaseFile, ResolvedCaseOpensEachTableOnce) {
    // Keys of one table declared apart (as two modules do) still print under one header.
    Schema s;
    s.real("a.x", "", "x").defaultsTo(1.0);
    s.real("b.y", "", "y").defaultsTo(2.0);
    s.real("a.z", "", "z").defaultsTo(3.0);
    const std::string t = parseCase("", "case.toml", s).toToml();
    EXPECT_EQ(t.find("[a]"), t.rfind("[a]")) << t;
    Schema s2;
    s2.real("a.x", "", "x").defaultsTo(1.0);
    s2.real("b.y", "", "y").defaultsTo(2.0);
    s2.real("a.z", "", "z").defaultsTo(3.0);
    EXPECT_DOUBLE_EQ(parseCase(t, "resolved.toml", s2).real("a.z"), 3.0);
}

TEST(CaseFile, ChangedKeysNameEveryDifference) {
    // What a restart reports: a changed value, a key set in one and unset in the other, and
    // a changed element of an array of tables, each by its full name; nothing for equal cases.
    const std::string walls = "[[walls]]\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\n"
                              "[[walls]]\npoint = [0.0, 0.0, 1e-3]\nnormal = [0.0, 0.0, -1.0]\n";
    Schema s1 = demSchema(), s2 = demSchema(), s3 = demSchema();
    const Case a = parseCase(std::string(kBase) + walls, "a.toml", s1);
    EXPECT_TRUE(changedKeys(a, a).empty());
    const Case b = parseCase(replace(std::string(kBase), "damping = 0.2", "damping = 0.1") +
                                 replace(walls, "[0.0, 0.0, 1e-3]", "[0.0, 0.0, 2e-3]"),
                             "b.toml", s2, {"dem.time_step=2e-8"});
    const auto d = changedKeys(a, b);
    ASSERT_EQ(d.size(), 3u) << ::testing::PrintToString(d);
    EXPECT_EQ(d[0], "dem.time_step: (not set) -> 2e-08");
    EXPECT_EQ(d[1], "particles.damping: 0.2 -> 0.1");
    EXPECT_EQ(d[2], "walls[1].point: [0.0, 0.0, 0.001] -> [0.0, 0.0, 0.002]");
    // The other way round, and with a wall fewer.
    const Case c =
        parseCase(std::string(kBase) + walls.substr(0, walls.find("[[walls]]", 2)), "c.toml", s3);
    const auto e = changedKeys(a, c);
    ASSERT_EQ(e.size(), 4u) << ::testing::PrintToString(e); // with its two defaults
    EXPECT_EQ(e[0], "walls[1].cohesion: true -> (none)");
    EXPECT_EQ(e[2], "walls[1].normal: [0.0, 0.0, -1.0] -> (none)");
    EXPECT_EQ(e[3], "walls[1].point: [0.0, 0.0, 0.001] -> (none)");
}
