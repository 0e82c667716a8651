// The stalled-drying check (coupling/drying_stall.hpp) on drying curves with known answers: a
// drop that follows the d²-law never stalls, whatever its particles do; a tail that loses a
// few per cent a window, with the particles at rest, stalls at the end of its second window;
// particles that still move keep it going; the windows end at the same times after a restart.
#include "coupling/drying_stall.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

using namespace granula;

namespace {
constexpr double kDryingTime = 0.6; // s, the d²-law's
constexpr double kHistory = 1e-3;   // s between the checks' chances (history rows)
constexpr double kEndLiquid = 1e-3; // dry below this
const DryingStallLimits kDefault{0.2 * kDryingTime, 0.1, 1e-4};

// The liquid left of the d²-law: V/V0 = (1 - t/td)^(3/2).
double d2Law(double t) {
    return std::pow(std::max(0.0, 1.0 - t / kDryingTime), 1.5);
}

struct Outcome {
    bool stalled = false;
    double time = 0; // when it stalled, or dried
};

// Runs the check on the rows of a history from t = 0 to dryness or 2 s.
Outcome run(DryingStall s, const std::function<double(double)>& liquid,
            const std::function<double(double)>& distance) {
    s.check(0.0, liquid(0.0), distance(0.0));
    for (long k = 1; k <= 2000; ++k) {
        const double t = double(k) * kHistory;
        if (liquid(t) < kEndLiquid) return {false, t};
        if (s.due(t) && s.check(t, liquid(t), distance(t))) return {true, t};
    }
    return {false, 2.0};
}
} // namespace

TEST(DryingStall, TheD2LawNeverStallsEvenWithParticlesAtRest) {
    // The d²-law loses at least 1 - 0.8^1.5 = 28 % of what is left in a window of 0.2 td, far
    // from the 10 % that a stall needs, even where the particles do not move at all.
    const Outcome o = run(DryingStall(kDefault), d2Law, [](double) { return 2e-4; });
    EXPECT_FALSE(o.stalled);
    EXPECT_NEAR(o.time, kDryingTime * (1 - std::pow(kEndLiquid, 2.0 / 3.0)), 2 * kHistory);
}

TEST(DryingStall, ATailOfAFewPerCentAWindowStallsAtItsSecondWindow) {
    // The d²-law to 3 % left at t1, then an exponential tail losing 0.7 of itself a second
    // (the paper's study at 3 sigma0: 8 % a window), particles at rest from t1 on.
    const double t1 = kDryingTime * (1 - std::pow(0.03, 2.0 / 3.0));
    auto liquid = [&](double t) { return t < t1 ? d2Law(t) : 0.03 * std::exp(-0.7 * (t - t1)); };
    auto distance = [&](double t) { return 2e-4 * (1 + 0.1 * std::max(0.0, t1 - t)); };
    const Outcome o = run(DryingStall(kDefault), liquid, distance);
    ASSERT_TRUE(o.stalled);
    // The first window wholly in the tail is the one that ends the run.
    const double w = kDefault.window;
    const double firstWholeWindowEnd = (std::floor(t1 / w) + 2) * w;
    EXPECT_NEAR(o.time, firstWholeWindowEnd, kHistory + 1e-12);
    // The check at the start only takes the first window's reference.
    DryingStall first(kDefault);
    EXPECT_FALSE(first.check(0.0, 0.03, 2e-4));
    EXPECT_FALSE(first.due(0.5 * kDefault.window));
}

TEST(DryingStall, ParticlesThatStillMoveKeepItGoing) {
    const double t1 = kDryingTime * (1 - std::pow(0.03, 2.0 / 3.0));
    auto liquid = [&](double t) { return t < t1 ? d2Law(t) : 0.03 * std::exp(-0.7 * (t - t1)); };
    // The mean distance still shrinks by 0.1 % a window, ten times the limit.
    auto distance = [&](double t) { return 2e-4 * (1 - 0.001 * t / kDefault.window); };
    EXPECT_FALSE(run(DryingStall(kDefault), liquid, distance).stalled);
    // The same tail with the limit above that motion stalls.
    DryingStallLimits loose = kDefault;
    loose.shrinkage = 2e-3;
    EXPECT_TRUE(run(DryingStall(loose), liquid, distance).stalled);
}

TEST(DryingStall, OffWithAWindowOfZero) {
    const DryingStall s(DryingStallLimits{0.0, 0.1, 1e-4});
    EXPECT_FALSE(s.enabled());
    EXPECT_FALSE(s.due(1.0));
    EXPECT_FALSE(run(
                     s, [](double) { return 0.5; }, [](double) { return 2e-4; })
                     .stalled);
}

TEST(DryingStall, TheNumbersOfTheStalledWindowAreKept) {
    DryingStall s(kDefault);
    s.check(0.0, 0.05, 2e-4);
    ASSERT_TRUE(s.due(kDefault.window));
    EXPECT_TRUE(s.check(kDefault.window, 0.048, 2e-4 * (1 + 5e-5)));
    EXPECT_NEAR(s.lossFraction(), 0.04, 1e-12);
    EXPECT_NEAR(s.shrinkageFraction(), 5e-5, 1e-12);
    EXPECT_NEAR(s.span(), kDefault.window, 1e-15);
}

TEST(DryingStall, ARestartChecksAtTheSameTimesWithTheSameReference) {
    const DryingStallLimits l{0.1237, 0.1, 1e-4};
    auto liquid = [](double t) { return 1.0 - 0.9 * t; };
    // A run from the start, checked at every history row; its state after each check.
    DryingStall straight(l);
    straight.check(0.0, liquid(0.0), 2e-4);
    std::vector<std::vector<double>> states;
    std::vector<double> atRow400;
    for (long k = 1; k <= 1000; ++k) {
        const double t = double(k) * kHistory;
        if (k == 400) atRow400 = straight.state();
        if (straight.due(t)) {
            straight.check(t, liquid(t), 2e-4);
            if (k >= 400) states.push_back(straight.state());
        }
    }
    ASSERT_EQ(states.size(), 5u);
    auto replay = [&](DryingStall s) {
        std::vector<std::vector<double>> out;
        for (long k = 400; k <= 1000; ++k) {
            const double t = double(k) * kHistory;
            if (s.due(t)) s.check(t, liquid(t), 2e-4), out.push_back(s.state());
        }
        return out;
    };
    // Restored from the state before the row at 0.4 s: the same checks, the same references.
    DryingStall restored(l);
    ASSERT_EQ(restored.restore(atRow400), DryingStall::Restored::Exactly);
    EXPECT_EQ(replay(restored), states);
    // From the history instead (a checkpoint without the state): the window ends a run from
    // the start has passed by 0.4 s are 0, w, 2w, 3w, and its last check took the row at the
    // first millisecond at or after 3w.
    DryingStall fromHistory(l);
    const auto ends = fromHistory.windowEndsUpTo(0.4);
    ASSERT_EQ(ends.size(), 4u);
    EXPECT_DOUBLE_EQ(ends.back(), 3 * l.window);
    const double row = std::ceil(ends.back() / kHistory) * kHistory;
    fromHistory.restoreFromHistory(ends.back() + l.window, row, liquid(row), 2e-4);
    const auto rebuilt = replay(fromHistory);
    ASSERT_EQ(rebuilt.size(), states.size());
    for (std::size_t i = 0; i < rebuilt.size(); ++i)
        for (std::size_t j = 3; j < 8; ++j) // next check, reference time, liquid, distance
            EXPECT_NEAR(rebuilt[i][j], states[i][j], 1e-15) << i << " " << j;
    // Other limits: the same windows; another window, or no state, is not restored.
    DryingStall looser(DryingStallLimits{l.window, 0.2, 1e-4});
    EXPECT_EQ(looser.restore(atRow400), DryingStall::Restored::NewLimits);
    DryingStall longer(DryingStallLimits{2 * l.window, 0.1, 1e-4});
    EXPECT_EQ(longer.restore(atRow400), DryingStall::Restored::No);
    EXPECT_EQ(restored.restore({1.0, 2.0}), DryingStall::Restored::No);
    // A state of the earlier layout, whose size was the particles' mean distance: not restored.
    auto earlier = atRow400;
    earlier.resize(12);
    EXPECT_EQ(DryingStall(l).restore(earlier), DryingStall::Restored::No);
    auto otherMeasure = atRow400;
    otherMeasure[12] = 0;
    EXPECT_EQ(DryingStall(l).restore(otherMeasure), DryingStall::Restored::No);
}

TEST(DryingStall, WithoutAReferenceTheNextCheckTakesOneAndTheWindowAfterIsJudged) {
    // A restart with nothing to go by, just before a window's end: a window cut that short
    // would look stalled (nothing changed); the check there takes the reference instead.
    DryingStall s(kDefault);
    const double w = kDefault.window;
    s.restoreWithoutReference(3 * w);
    EXPECT_FALSE(s.due(2.99 * w));
    EXPECT_FALSE(s.check(3 * w, 0.05, 2e-4));
    EXPECT_FALSE(s.stalled());
    EXPECT_FALSE(s.due(3.5 * w));
    EXPECT_TRUE(s.check(4 * w, 0.049, 2e-4)); // a whole window: stalled
    EXPECT_NEAR(s.span(), w, 1e-15);
}

TEST(DryingStall, AStalledRunRestoredWithOtherLimitsIsJudgedAgain) {
    DryingStall s(kDefault);
    s.check(0.0, 0.05, 2e-4);
    ASSERT_TRUE(s.check(kDefault.window, 0.048, 2e-4));
    DryingStall same(kDefault);
    ASSERT_EQ(same.restore(s.state()), DryingStall::Restored::Exactly);
    EXPECT_TRUE(same.stalled());
    DryingStall stricter(DryingStallLimits{kDefault.window, 0.01, 1e-4});
    ASSERT_EQ(stricter.restore(s.state()), DryingStall::Restored::NewLimits);
    EXPECT_FALSE(stricter.stalled());
    EXPECT_FALSE(stricter.due(kDefault.window * 1.5));
    EXPECT_TRUE(stricter.due(2 * kDefault.window));
}

TEST(DryingStall, TheD2LawsLeastLossOverAWindow) {
    EXPECT_NEAR(d2LawLeastLoss(0.2), 1 - std::pow(0.8, 1.5), 1e-15);
    EXPECT_NEAR(d2LawLeastLoss(0.2), 0.2845, 1e-4);
    EXPECT_EQ(d2LawLeastLoss(1.0), 1.0);
    EXPECT_EQ(d2LawLeastLoss(3.0), 1.0);
}

// A granule dry and settled while films elsewhere still lose 20 % a window (more than the
// liquid limit): it ends at the window's end where its size has settled, as a dry granule;
// without the dry flag it goes on, and a granule that still moves goes on either way. The
// state keeps why it ended, and a restart without the dry-granule end forgets it.
TEST(DryingStall, ADryGranuleThatHasSettledEndsThoughTheFilmsStillDry) {
    const double w = kDefault.window;
    auto films = [&](double t) { return 0.06 * std::pow(0.8, t / w); }; // 20 % a window
    DryingStall s(kDefault);
    s.check(0.0, films(0.0), 2e-4, true);
    EXPECT_FALSE(s.check(w, films(w), 2e-4 * (1 + 1e-3), true));          // still settling
    EXPECT_FALSE(s.check(2 * w, films(2 * w), 2e-4 * (1 + 1e-3), false)); // not dry
    ASSERT_TRUE(s.check(3 * w, films(3 * w), 2e-4 * (1 + 1e-3 + 1e-5), true));
    EXPECT_TRUE(s.dryGranule());
    EXPECT_NEAR(s.lossFraction(), 0.2, 1e-12);
    // The slow tail of the stall itself is not a dry granule's end, dry flag or not.
    DryingStall slow(kDefault);
    slow.check(0.0, 0.05, 2e-4, true);
    EXPECT_TRUE(slow.check(w, 0.048, 2e-4, true));
    EXPECT_FALSE(slow.dryGranule());
    // The state says 2 for a dry granule's end; restored, it ends at once, until forgotten.
    const auto state = s.state();
    EXPECT_EQ(state[8], 2.0);
    DryingStall again(kDefault);
    ASSERT_EQ(again.restore(state), DryingStall::Restored::Exactly);
    EXPECT_TRUE(again.stalled() && again.dryGranule());
    again.forgetDryGranule();
    EXPECT_FALSE(again.stalled());
    EXPECT_FALSE(again.check(4 * w, films(4 * w), 2e-4 * (1 + 1e-3 + 1e-5), false));
    // A stalled state restored: forgetting the dry granule leaves a plain stall alone.
    DryingStall plain(kDefault);
    ASSERT_EQ(plain.restore(slow.state()), DryingStall::Restored::Exactly);
    plain.forgetDryGranule();
    EXPECT_TRUE(plain.stalled());
}

namespace {
// A granule struck by the flow: its size fluctuates by `a` of itself about a trend from history
// row to row, with no period that the windows' ends could share (sin of 1.3 rows).
double fluctuating(long row, double a, double trendPerSecond = 0) {
    const double t = double(row) * kHistory;
    return 2e-4 * (1 - trendPerSecond * t + a * std::sin(1.3 * double(row)));
}

// As run(), with the size sampled on every history row between the checks, as a run does.
Outcome runSampled(DryingStall s, const std::function<double(double)>& liquid,
                   const std::function<double(long)>& size, long rows = 2000) {
    s.check(0.0, liquid(0.0), size(0));
    for (long k = 1; k <= rows; ++k) {
        const double t = double(k) * kHistory;
        if (!s.due(t)) {
            s.sample(size(k));
            continue;
        }
        if (s.check(t, liquid(t), size(k))) return {true, t};
    }
    return {false, double(rows) * kHistory};
}

double slowTail(double t) {
    return 0.03 * std::exp(-0.1 * t);
} // 1.2 % a window
} // namespace

// The dry 10 sigma0 study granule: its size moved by 1.5e-4 of itself from row to row with no
// trend, where the limit is 1e-4. Sampled between the checks, the spread of those changes
// (0.86 a for this fluctuation) widens the limit and the first window judged stalls; judged by
// the two window ends alone, that window (a change of 1.77e-4) goes on.
TEST(DryingStall, AGranuleThatOnlyFluctuatesSettles) {
    const double a = 2e-4;
    auto size = [&](long k) { return fluctuating(k, a); };
    const Outcome o = runSampled(DryingStall(kDefault), slowTail, size);
    ASSERT_TRUE(o.stalled);
    EXPECT_NEAR(o.time, kDefault.window, 1e-12);
    DryingStall s(kDefault);
    s.check(0.0, slowTail(0.0), size(0));
    for (long k = 1; k < 120; ++k) s.sample(size(k));
    const double spread = s.spread(); // of 119 changes; the check adds the 120th
    EXPECT_NEAR(spread, 2 * std::sin(0.65) / std::sqrt(2.0) * a, 0.05 * a);
    ASSERT_TRUE(s.check(kDefault.window, slowTail(kDefault.window), size(120)));
    EXPECT_NEAR(s.shrinkageFraction(), a * std::abs(std::sin(156.0)), 1e-9);
    EXPECT_NEAR(s.allowance(), 1e-4 + 2 * spread, 0.02 * a);
    EXPECT_EQ(s.spread(), 0.0); // the next window starts afresh
    DryingStall unsampled(kDefault);
    unsampled.check(0.0, slowTail(0.0), size(0));
    EXPECT_FALSE(unsampled.check(kDefault.window, slowTail(kDefault.window), size(120)));
}

// The same fluctuation on a granule that still shrinks by 2e-3 a window (0.8 % of that from
// row to row, no spread): it goes on to the end; so does a steady shrinkage of 2e-4 a window
// without fluctuation, twice the limit.
TEST(DryingStall, AShrinkageAboveTheLimitGoesOnThroughTheFluctuation) {
    const double perSecond = 2e-3 / kDefault.window;
    EXPECT_FALSE(runSampled(DryingStall(kDefault), slowTail, [&](long k) {
                     return fluctuating(k, 2e-4, perSecond);
                 }).stalled);
    EXPECT_FALSE(runSampled(DryingStall(kDefault), slowTail, [&](long k) {
                     return fluctuating(k, 0.0, 0.1 * perSecond);
                 }).stalled);
}

// A lump of particles that joins the granule in one row moves its size by 5e-3: over the 120
// rows of the window that spreads the changes by 5e-3/sqrt(120), a tenth of the jump, and the
// window goes on; the window after, without the jump, stalls.
TEST(DryingStall, ALumpThatJoinsInOneRowIsAChangeNotAFluctuation) {
    // Shrinking by 1 % over the first window, then still but for the lump.
    auto size = [](long k) {
        return 2e-4 * (k < 120 ? 1 + 1e-2 * double(120 - k) / 120 : 1.0) * (k >= 150 ? 1.005 : 1.0);
    };
    const Outcome o = runSampled(DryingStall(kDefault), slowTail, size);
    ASSERT_TRUE(o.stalled);
    EXPECT_NEAR(o.time, 3 * kDefault.window, 1e-12);
}

// Below ten rows in a window there is no spread to go by: the limit alone.
TEST(DryingStall, AWindowOfAFewRowsHasNoSpread) {
    DryingStall s(kDefault);
    s.check(0.0, 0.03, fluctuating(0, 2e-4));
    for (long k = 1; k <= 9; ++k) s.sample(fluctuating(k, 2e-4));
    EXPECT_EQ(s.spread(), 0.0); // nine changes
    s.sample(fluctuating(10, 2e-4));
    EXPECT_GT(s.spread(), 0.0); // ten
    // A window's end of nine changes judges by the limit alone.
    DryingStall few(DryingStallLimits{9 * kHistory, 0.1, 1e-4});
    few.check(0.0, 0.03, 2e-4);
    for (long k = 1; k < 9; ++k) few.sample(fluctuating(k, 2e-4));
    EXPECT_FALSE(few.check(9 * kHistory, 0.03, 2e-4 * (1 + 1.5e-4)));
    EXPECT_EQ(few.allowance(), 0.0); // nothing stalled: none recorded
}

// A restart within a window goes on with the spread of its rows so far: from the state, or,
// from a state without it (an earlier version's), from the window's rows given again. Either
// way it stalls where the run in one piece does, with the same numbers.
TEST(DryingStall, ARestartKeepsTheWindowsSpread) {
    auto size = [](long k) { return fluctuating(k, 2e-4); };
    DryingStall straight(kDefault);
    straight.check(0.0, slowTail(0.0), size(0));
    std::vector<double> mid;
    std::vector<double> rowsSinceCheck;
    for (long k = 1; k <= 60; ++k) straight.sample(size(k)), rowsSinceCheck.push_back(size(k));
    mid = straight.state();
    ASSERT_EQ(mid.size(), 18u);
    auto finish = [&](DryingStall s) {
        for (long k = 61; k < 120; ++k) s.sample(size(k));
        const bool stalled = s.check(kDefault.window, slowTail(kDefault.window), size(120));
        return std::vector<double>{double(stalled), s.allowance(), s.shrinkageFraction()};
    };
    const auto expected = finish(straight);
    ASSERT_EQ(expected[0], 1.0);
    DryingStall fromState(kDefault);
    ASSERT_EQ(fromState.restore(mid), DryingStall::Restored::Exactly);
    EXPECT_TRUE(fromState.hasSpread());
    EXPECT_EQ(finish(fromState), expected);
    auto earlier = mid;
    earlier.resize(13);
    DryingStall fromRows(kDefault);
    ASSERT_EQ(fromRows.restore(earlier), DryingStall::Restored::Exactly);
    EXPECT_FALSE(fromRows.hasSpread());
    EXPECT_EQ(fromRows.referenceTime(), 0.0);
    fromRows.restartSpread(rowsSinceCheck);
    const auto again = finish(fromRows);
    EXPECT_EQ(again[0], 1.0);
    EXPECT_NEAR(again[1], expected[1], 1e-15);
    EXPECT_EQ(again[2], expected[2]);
}
