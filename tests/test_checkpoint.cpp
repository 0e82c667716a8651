// A DEM run stopped, checkpointed and restored into a fresh engine continues bit for bit.
#include "particles/dem_checkpoint.hpp"
#include "particles/insertion.hpp"
#include "validation/dem_scenarios.hpp"

#include <gtest/gtest.h>

#include <filesystem>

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
