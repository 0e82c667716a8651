// A DEM run stopped, checkpointed and restored into a fresh engine continues bit for bit.
#include "io/history.hpp"
#include "particles/dem_checkpoint.hpp"
#include "particles/insertion.hpp"
#include "validation/dem_scenarios.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

using namespace granula;

namespace {
std::unique_ptr<Dem> makeDem() {
    const double r = kTableTwoRadius;
    Material m = tableTwoMaterial();
    auto ins = insertInSphere({5e-4, 5e-4, 5e-4}, 80e-6, r, 150, 11);
    Particles p;
    for (const auto& x : ins.centres) p.add(x, {}, r, m.density);
    auto dem =
        std::make_unique<Dem>(std::move(p), m, boxWalls({0, 0, 0}, {1e-3, 1e-3, 1e-3}, true, true),
                              0.2 * m.rayleighTime(r), 0.2 * r);
    dem->body.centralAcceleration = 3000;
    dem->body.centre = {5e-4, 5e-4, 5e-4};
    return dem;
}
} // namespace

TEST(Checkpoint, DemRestartIsBitForBit) {
    auto straight = makeDem();
    for (int s = 0; s < 3000; ++s) straight->step();

    auto first = makeDem();
    for (int s = 0; s < 1500; ++s) first->step();
    const auto file = std::filesystem::temp_directory_path() / "granula_checkpoint_test.bin";
    {
        CheckpointWriter w(file);
        saveDem(w, *first);
        w.commit();
    }
    first.reset();
    auto resumed = makeDem();
    restoreDem(CheckpointReader(file), *resumed);
    EXPECT_EQ(resumed->steps(), 1500);
    for (int s = 0; s < 1500; ++s) resumed->step();

    ASSERT_EQ(resumed->steps(), straight->steps());
    EXPECT_EQ(resumed->time(), straight->time());
    for (std::size_t i = 0; i < straight->particles().size(); ++i) {
        ASSERT_EQ(resumed->particles().position[i].x, straight->particles().position[i].x) << i;
        ASSERT_EQ(resumed->particles().velocity[i].y, straight->particles().velocity[i].y) << i;
    }
    std::filesystem::remove(file);
}

TEST(Checkpoint, RefusesAnotherCase) {
    const auto file = std::filesystem::temp_directory_path() / "granula_checkpoint_other.bin";
    {
        CheckpointWriter w(file);
        w.write("dem.position", std::vector<Vec3>(3));
        w.commit();
    }
    auto dem = makeDem();
    EXPECT_THROW(restoreDem(CheckpointReader(file), *dem), std::runtime_error);
    std::filesystem::remove(file);
}

TEST(HistoryCsv, ResumeKeepsTheRowsUpToTheCheckpointAndRefusesOtherColumns) {
    const auto file = std::filesystem::temp_directory_path() / "granula_history_resume.csv";
    {
        HistoryCsv h(file, {"time", "a"});
        for (double t : {0.0, 0.1, 0.2, 0.3}) h.row({t, 10 * t});
    }
    {
        HistoryCsv h = HistoryCsv::resume(file, {"time", "a"}, 0.2); // rows after 0.2 dropped
        h.row({0.25, 7});
    }
    std::ifstream in(file);
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    EXPECT_EQ(text, "time,a\n0,0\n0.1,1\n0.2,2\n0.25,7\n");
    // A history of a version that wrote fewer columns goes on under this one's header, its
    // rows padded with nan; one with other columns is refused.
    {
        HistoryCsv h = HistoryCsv::resume(file, {"time", "a", "b", "c"}, 0.1);
        h.row({0.15, 3, 4, 5});
    }
    std::ifstream again(file);
    const std::string padded((std::istreambuf_iterator<char>(again)), {});
    EXPECT_EQ(padded, "time,a,b,c\n0,0,nan,nan\n0.1,1,nan,nan\n0.15,3,4,5\n");
    try {
        HistoryCsv::resume(file, {"time", "b"}, 0.2);
        FAIL() << "resumed a history of other columns";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("other columns"), std::string::npos) << e.what();
    }
    std::filesystem::remove(file);
}
