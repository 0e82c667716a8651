// The warning before a run on more threads than the idle cores (app/busy_machine.hpp).
#include "app/busy_machine.hpp"

#include <gtest/gtest.h>

using namespace granula;

TEST(BusyMachine, ThreadsBeyondTheIdleCoresAreNamedWithWhatFits) {
    // 2 cores, two other runs busy: 2 threads would share them; 1 fits (as many as are idle,
    // but at least one).
    EXPECT_EQ(threadsForIdleCores(2.0, 2, 2), 1);
    EXPECT_EQ(threadsForIdleCores(1.0, 8, 8), 7);
    EXPECT_EQ(threadsForIdleCores(5.6, 8, 4), 2);
    // They fit: an idle machine, a light load within the half-process slack, one thread.
    EXPECT_FALSE(threadsForIdleCores(0.0, 2, 2));
    EXPECT_FALSE(threadsForIdleCores(0.4, 2, 2));
    EXPECT_FALSE(threadsForIdleCores(3.0, 8, 4));
    EXPECT_FALSE(threadsForIdleCores(7.0, 2, 1));
    // Nothing to go by.
    EXPECT_FALSE(threadsForIdleCores(-1.0, 2, 2));
}
