// insertion.positions_file: particles read from a LAMMPS data file (the format LIGGGHTS reads),
// and every way the file or its cross-checks with the case can be wrong names the key.
#include "app/case_types.hpp"
#include "core/case_file.hpp"
#include "particles/dem_case.hpp"
#include "particles/positions_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

using namespace granula;

namespace {

const std::string kCase = R"(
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
[domain]
min = [0.0, 0.0, 0.0]
max = [1e-3, 1e-3, 1e-3]
)";

std::filesystem::path tempDir() {
    auto d =
        std::filesystem::temp_directory_path() /
        ("granula_positions_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
    std::filesystem::create_directories(d);
    return d;
}

// The files these tests write go when the test program ends.
struct RemoveTempDir : ::testing::Environment {
    void TearDown() override { std::filesystem::remove_all(tempDir()); }
};
[[maybe_unused]] ::testing::Environment* const kRemoveTempDir =
    ::testing::AddGlobalTestEnvironment(new RemoveTempDir);

std::filesystem::path writeFile(const std::string& name, const std::string& text) {
    const auto p = tempDir() / name;
    std::ofstream(p) << text;
    return p;
}

// Three particles, ids out of order, a comment and a Velocities section after the atoms.
const std::string kData =
    "# title line: not parsed\n\n3 atoms\n1 atom types\n\n"
    "0 0.001 xlo xhi\n0 0.001 ylo yhi\n0 0.001 zlo zhi\n\nAtoms # granular\n\n"
    "2 1 2.000000e-05 2000.0 5.2e-4 5.0e-4 5.0e-4\n"
    "1 1 2.000000e-05 2000.0 5.0e-4 5.0e-4 5.0e-4\n"
    "3 1 2.000000e-05 2000 5.0e-4 5.25e-4 5.0e-4  # last\n\n"
    "Velocities\n\n1 0 0 0 0 0 0\n";

Schema demSchema() {
    Schema s;
    declareCommonKeys(s);
    declareDemCase(s);
    return s;
}

std::string withFile(const std::filesystem::path& p) {
    return "positions_file = \"" + p.string() + "\"\n";
}

// The [insertion] table is the last but one; put the key into it.
std::string inInsertion(const std::string& line) {
    std::string c = kCase;
    c.insert(c.find("[domain]"), line);
    return c;
}

} // namespace

TEST(PositionsFile, ReadsRowsInIdOrder) {
    const auto rows = readLammpsData(writeFile("ok.data", kData));
    ASSERT_EQ(rows.size(), 3u);
    EXPECT_EQ(rows[0].id, 1);
    EXPECT_EQ(rows[1].id, 2);
    EXPECT_DOUBLE_EQ(rows[1].position.x, 5.2e-4);
    EXPECT_DOUBLE_EQ(rows[2].position.y, 5.25e-4);
    EXPECT_DOUBLE_EQ(rows[0].radius, 1e-5); // the file gives diameters
    EXPECT_DOUBLE_EQ(rows[2].density, 2000.0);
}

TEST(PositionsFile, BuildsTheEngineFromTheFile) {
    Schema s = demSchema();
    Case c = parseCase(inInsertion(withFile(writeFile("ok.data", kData))), "case.toml", s);
    DemSetup d = buildDem(c);
    const Particles& p = d.dem->particles();
    ASSERT_EQ(p.size(), 3u);
    EXPECT_EQ(caseParticleCount(c), 3u);
    // Whatever order the engine keeps, the file's ids map to the file's positions.
    std::set<std::int64_t> ids(p.id.begin(), p.id.end());
    EXPECT_EQ(ids, (std::set<std::int64_t>{1, 2, 3}));
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.id[i] == 2) {
            EXPECT_DOUBLE_EQ(p.position[i].x, 5.2e-4);
        }
        if (p.id[i] == 3) {
            EXPECT_DOUBLE_EQ(p.position[i].y, 5.25e-4);
        }
        EXPECT_DOUBLE_EQ(p.radius[i], 1e-5);
    }
    // Three spheres of radius r in the 100 um insertion sphere.
    EXPECT_NEAR(d.achievedSolidFraction, 3.0 * std::pow(1e-5 / 1e-4, 3), 1e-12);
}

TEST(PositionsFile, ErrorsNameTheKey) {
    auto expectKeyError = [](const std::string& data, const std::string& what) {
        std::string key;
        Schema s = demSchema();
        std::string msg;
        try {
            Case c = parseCase(inInsertion(withFile(writeFile("bad.data", data))), "case.toml", s);
            buildDem(c);
        } catch (const CaseError& e) {
            key = e.key();
            msg = e.what();
        }
        EXPECT_EQ(key, "insertion.positions_file") << what << ": " << msg;
        EXPECT_NE(msg.find("insertion.positions_file"), std::string::npos) << msg;
        return msg;
    };
    auto replaced = [](std::string s, const std::string& from, const std::string& to) {
        s.replace(s.find(from), from.size(), to);
        return s;
    };
    EXPECT_NE(expectKeyError(replaced(kData, "3 atoms", "4 atoms"), "count").find("4 atoms"),
              std::string::npos);
    expectKeyError(replaced(kData, "Atoms # granular", "Bonds"), "no Atoms section");
    EXPECT_NE(expectKeyError(replaced(kData, "5.2e-4 5.0e-4 5.0e-4", "5.2e-4 5.0e-4"), "short row")
                  .find(":12"),
              std::string::npos); // names the line
    expectKeyError(replaced(kData, "5.2e-4 5.0e-4 5.0e-4", "5.2e-4 x 5.0e-4"), "not a number");
    expectKeyError(replaced(kData, "2 1 2.000000e-05", "1 1 2.000000e-05"), "duplicate id");
    EXPECT_NE(expectKeyError(replaced(kData, "2 1 2.000000e-05", "2 1 3.000000e-05"), "radius")
                  .find("particles.radius"),
              std::string::npos);
    EXPECT_NE(expectKeyError(replaced(kData, "2000 5.0e-4", "2500 5.0e-4"), "density")
                  .find("particles.density"),
              std::string::npos);
    expectKeyError(replaced(kData, "5.2e-4 5.0e-4 5.0e-4", "5.2e-4 5.0e-4 1.5e-3"), "outside");

    // A missing file, and a file given together with random insertion.
    std::string key;
    const std::string missing = withFile(tempDir() / "does_not_exist.data");
    std::string msg;
    {
        Schema s = demSchema();
        try {
            buildDem(parseCase(inInsertion(missing), "case.toml", s));
        } catch (const CaseError& e) {
            key = e.key(), msg = e.what();
        }
    }
    EXPECT_EQ(key, "insertion.positions_file") << msg;
    key.clear();
    {
        Schema s = demSchema();
        try {
            buildDem(parseCase(
                inInsertion(withFile(writeFile("ok.data", kData)) + "solid_fraction = 0.3\n"),
                "case.toml", s));
        } catch (const CaseError& e) {
            key = e.key(), msg = e.what();
        }
    }
    EXPECT_EQ(key, "insertion.positions_file") << msg;
}
