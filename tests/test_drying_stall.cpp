// The stalled-drying check (coupling/drying_stall.hpp) on drying curves with known answers: a
// drop that follows the d²-law never stalls, whatever its particles do; a tail that loses a
// few per cent a window, with the particles at rest, stalls at the end of its second window;
// particles that still move keep it going; the windows end at the same times after a restart.
#include "coupling/drying_stall.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <optional>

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
    EXPECT_TRUE(s.endedOnGranule());
    EXPECT_NEAR(s.lossFraction(), 0.2, 1e-12);
    // The slow tail of the stall itself is not a dry granule's end, dry flag or not.
    DryingStall slow(kDefault);
    slow.check(0.0, 0.05, 2e-4, true);
    EXPECT_TRUE(slow.check(w, 0.048, 2e-4, true));
    EXPECT_FALSE(slow.endedOnGranule());
    // The state says 2 for a dry granule's end; restored, it ends at once, until forgotten.
    const auto state = s.state();
    EXPECT_EQ(state[8], 2.0);
    DryingStall again(kDefault);
    ASSERT_EQ(again.restore(state), DryingStall::Restored::Exactly);
    EXPECT_TRUE(again.stalled() && again.endedOnGranule());
    again.forgetGranuleEnd();
    EXPECT_FALSE(again.stalled());
    EXPECT_FALSE(again.check(4 * w, films(4 * w), 2e-4 * (1 + 1e-3 + 1e-5), false));
    // A stalled state restored: forgetting the dry granule leaves a plain stall alone.
    DryingStall plain(kDefault);
    ASSERT_EQ(plain.restore(slow.state()), DryingStall::Restored::Exactly);
    plain.forgetGranuleEnd();
    EXPECT_TRUE(plain.stalled());
}

// When a granule counts as done for the settled-size end (the fractions of the drop's liquid
// of the drag study's 10σ0 runs at t = 1 s: 8.5 % left, all but 6·10⁻⁷ of it in the wall
// cells, 0.8 % within a cell of the granule).
TEST(DryingStall, AGranuleIsDoneWhenDryOrWhenOnlyWallFilmsAreLeft) {
    const double end = 1e-3;
    // Wet by the wall film it met: not dry, but only wall films are left.
    GranuleEnd e = granuleEnd(0.008, 0.97, 0.0848, 0.0848 - 6e-7, end, true, true);
    EXPECT_FALSE(e.dry);
    EXPECT_TRUE(e.onWalls && e.any());
    EXPECT_FALSE(granuleEnd(0.008, 0.97, 0.0848, 0.0848 - 6e-7, end, true, false).any());
    // Liquid left away from the walls (in the granule or in a drop elsewhere): not done, though
    // the granule itself may be dry.
    EXPECT_FALSE(granuleEnd(0.008, 0.97, 0.0848, 0.0828, end, true, true).any());
    e = granuleEnd(2e-4, 0.97, 0.05, 0.03, end, true, true);
    EXPECT_TRUE(e.dry && !e.onWalls);
    EXPECT_FALSE(granuleEnd(2e-4, 0.97, 0.05, 0.03, end, false, true).any());
    // Both at once (a dry granule away from the films), each by its own switch.
    e = granuleEnd(0.0, 0.97, 0.02, 0.02, end, true, true);
    EXPECT_TRUE(e.dry && e.onWalls);
    // A dry cluster of under half of the particles is no granule (half of them is one), while
    // the drop still dries elsewhere; with no share to go by nothing is done.
    EXPECT_FALSE(granuleEnd(0.0, 0.4, 0.05, 0.02, end, true, true).any());
    EXPECT_TRUE(granuleEnd(0.0, 0.5, 0.05, 0.02, end, true, true).dry);
    EXPECT_FALSE(granuleEnd(0.0, std::nan(""), 0.02, 0.02, end, true, true).any());
    EXPECT_FALSE(granuleEnd(0.0, 0.0, 0.02, 0.02, end, true, true).any());
    EXPECT_TRUE(granuleEnd(0.0, 0.5, 0.02, 0.02, end, true, true).onWalls);
    // With only wall films left the drop is gone: a drop torn apart on the walls is done
    // whatever its largest piece holds (the drag study's torn 10σ0 run at 1.2 s: 1 363 of
    // 4 687 particles, 8.6 % of the liquid left, all but 10⁻⁷ of it on the walls), but its
    // piece is not judged dry.
    e = granuleEnd(0.0, 1363.0 / 4687.0, 0.0858, 0.0858 - 1e-7, end, true, true);
    EXPECT_TRUE(e.onWalls && !e.dry);
    EXPECT_FALSE(granuleEnd(0.0, 1363.0 / 4687.0, 0.0858, 0.0858 - 1e-7, end, true, false).any());
    // Twice end_liquid_fraction away from the walls is not done.
    EXPECT_FALSE(granuleEnd(1.0, 0.97, 0.5, 0.498, end, true, true).any());
}

TEST(DryingStall, WithNoLiquidLossOnlyADrySettledGranuleStalls) {
    // The short windows' check of a dry granule (drying.dry_granule_window): a loss limit of 0
    // judges no liquid. A drop at rest that loses nothing, or gains a little by round-off,
    // does not stall on it; a dry granule that has settled does, however fast the films dry.
    // (Its windows' ends alone here: fitOnly off.)
    const double w = 0.05 * kDryingTime;
    const DryingStallLimits dryOnly{w, 0.0, 1e-4};
    DryingStall held(dryOnly);
    held.check(0.0, 0.3, 2e-4);
    EXPECT_FALSE(held.check(w, 0.3, 2e-4));
    EXPECT_FALSE(held.check(2 * w, 0.3 * (1 + 1e-12), 2e-4));
    EXPECT_FALSE(held.stalled());
    DryingStall dry(dryOnly);
    dry.check(0.0, 0.06, 2e-4, true);
    EXPECT_FALSE(dry.check(w, 0.03, 2e-4 * (1 + 1e-3), true)); // still settling
    ASSERT_TRUE(dry.check(2 * w, 0.015, 2e-4 * (1 + 1e-3 + 1e-5), true));
    EXPECT_TRUE(dry.endedOnGranule());
    EXPECT_NEAR(dry.lossFraction(), 0.5, 1e-12);
    // Its windows end at multiples of its own length.
    EXPECT_EQ(DryingStall(dryOnly).windowEndsUpTo(3 * w + 1e-9).size(), 4u);
}

TEST(DryingStall, FitOnlySettlesAlongALineThroughEnoughRowsAndNotByTwoEnds) {
    const double w = 0.05 * kDryingTime;
    const DryingStallLimits fitOnly{w, 0.0, 1e-4, true};
    // Two ends that agree, and nothing between them: not judged.
    DryingStall ends(fitOnly);
    ends.check(0.0, 0.05, 2e-4, true);
    EXPECT_FALSE(ends.check(w, 0.04, 2e-4, true));
    EXPECT_FALSE(ends.check(2 * w, 0.03, 2e-4, true));
    // The same granule on the rows between them (a row every w/30): settled at the first
    // window judged.
    DryingStall rows(fitOnly);
    rows.check(0.0, 0.05, 2e-4, true);
    bool stalled = false;
    double when = 0;
    for (int k = 1; k <= 90 && !stalled; ++k) {
        const double t = k * w / 30;
        if (rows.due(t))
            stalled = rows.check(t, 0.05 - 1e-4 * k, 2e-4, true), when = t;
        else
            rows.sample(t, 2e-4);
    }
    EXPECT_TRUE(stalled);
    EXPECT_NEAR(when, w, 1e-12);
    EXPECT_GT(rows.fittedRows(), 10.0);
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
            s.sample(t, size(k));
            continue;
        }
        if (s.check(t, liquid(t), size(k))) return {true, t};
    }
    return {false, double(rows) * kHistory};
}

double slowTail(double t) {
    return 0.03 * std::exp(-0.1 * t);
} // 1.2 % a window

// The standard error of a least-squares line's change over n equally spaced rows with
// independent scatter of standard deviation sigma: sigma sqrt(12 (n - 1) / (n (n + 1))).
double lineChangeError(double sigma, long n) {
    return sigma * std::sqrt(12.0 * double(n - 1) / (double(n) * double(n + 1)));
}
} // namespace

// The dry 10 sigma0 study granule: its size scattered by 1.4e-4 of itself about its mean with no
// trend, where the limit is 1e-4 (here a sine of amplitude a, a scatter of a/sqrt 2 = 1.06e-4). The
// line fitted through the window's 121 rows moves by far less than the limit, its standard error is
// that of independent scatter, and with twice that the change stays below the limit: the first
// window judged stalls. Judged by its two ends alone, that window (a change of 1.33e-4) goes on.
TEST(DryingStall, AGranuleThatOnlyFluctuatesSettles) {
    const double a = 1.5e-4;
    auto size = [&](long k) { return fluctuating(k, a); };
    const Outcome o = runSampled(DryingStall(kDefault), slowTail, size);
    ASSERT_TRUE(o.stalled);
    EXPECT_NEAR(o.time, kDefault.window, 1e-12);
    DryingStall s(kDefault);
    s.check(0.0, slowTail(0.0), size(0));
    for (long k = 1; k < 120; ++k) s.sample(double(k) * kHistory, size(k));
    s.sample(kDefault.window, size(120));
    const auto line = s.trend(kDefault.window);
    ASSERT_TRUE(line);
    EXPECT_NEAR(line->standardError, lineChangeError(a / std::sqrt(2.0), 121),
                0.05 * lineChangeError(a / std::sqrt(2.0), 121));
    EXPECT_LT(std::abs(line->change) + 2 * line->standardError, 1e-4);
    DryingStall judged(kDefault);
    judged.check(0.0, slowTail(0.0), size(0));
    for (long k = 1; k < 120; ++k) judged.sample(double(k) * kHistory, size(k));
    ASSERT_TRUE(judged.check(kDefault.window, slowTail(kDefault.window), size(120)));
    EXPECT_EQ(judged.fittedRows(), 121.0);
    EXPECT_NEAR(judged.standardError(), line->standardError, 1e-15);
    EXPECT_NEAR(judged.shrinkageFraction(), std::abs(line->change), 1e-15);
    EXPECT_FALSE(judged.trend(kDefault.window)); // the next window starts afresh
    DryingStall unsampled(kDefault);
    unsampled.check(0.0, slowTail(0.0), size(0));
    EXPECT_FALSE(unsampled.check(kDefault.window, slowTail(kDefault.window), size(120)));
}

// The line's change and standard error against hand-computed ones: rows on an exact line move
// by its change with no error; ten rows of 0, +e, -e, ... about a still size have the standard
// error of their least-squares line (n - 2 degrees of freedom).
TEST(DryingStall, TheLineThroughAWindowsRows) {
    DryingStall s(kDefault);
    s.check(0.0, 0.03, 2e-4);
    for (long k = 1; k <= 50; ++k) s.sample(double(k) * kHistory, 2e-4 * (1 + 3e-5 * double(k)));
    const auto exact = s.trend(50 * kHistory);
    ASSERT_TRUE(exact);
    EXPECT_NEAR(exact->change, 3e-5 * 50, 1e-15);
    EXPECT_LT(exact->standardError, 1e-8 * exact->change); // round-off of the residual only
    const double e = 1e-4;
    std::vector<double> t, y;
    DryingStall ten(kDefault);
    ten.check(0.0, 0.03, 2e-4);
    t.push_back(0.0), y.push_back(0.0);
    for (long k = 1; k < 10; ++k) {
        const double yk = k % 2 ? e : -e;
        ten.sample(double(k) * kHistory, 2e-4 * (1 + yk));
        t.push_back(double(k) * kHistory), y.push_back(yk);
    }
    // By hand: the slope, the residuals' sum of squares, the slope's standard error.
    double mt = 0, my = 0;
    for (int i = 0; i < 10; ++i) mt += t[i] / 10, my += y[i] / 10;
    double stt = 0, sty = 0;
    for (int i = 0; i < 10; ++i) stt += (t[i] - mt) * (t[i] - mt), sty += (t[i] - mt) * (y[i] - my);
    const double b = sty / stt;
    double rss = 0;
    for (int i = 0; i < 10; ++i) rss += std::pow(y[i] - my - b * (t[i] - mt), 2);
    const double span = 9 * kHistory;
    const auto line = ten.trend(span);
    ASSERT_TRUE(line);
    EXPECT_NEAR(line->change, b * span, 1e-18);
    EXPECT_NEAR(line->standardError, std::sqrt(rss / 8 / stt) * span, 1e-15);
    EXPECT_GT(line->standardError, 0.5 * e); // far above a limit of 1e-4 / 2: not settled
    EXPECT_FALSE(ten.check(span + kHistory, 0.03, 2e-4 * (1 + e)));
}

// A window whose reference size is nothing (the largest cluster a single particle, whose radius
// of gyration is 0) or not a number does not settle, whatever the rows.
TEST(DryingStall, NoSizeToGoByDoesNotSettle) {
    for (double bad : {0.0, std::nan("")}) {
        DryingStall s(kDefault);
        s.check(0.0, 0.03, bad);
        EXPECT_FALSE(s.check(kDefault.window, 0.03, bad)) << bad;
        EXPECT_FALSE(s.check(2 * kDefault.window, 0.03, 2e-4)) << bad;
        EXPECT_TRUE(s.check(3 * kDefault.window, 0.03, 2e-4)) << bad; // then a size: judged
    }
    DryingStall later(kDefault);
    later.check(0.0, 0.03, 2e-4);
    EXPECT_FALSE(later.check(kDefault.window, 0.03, std::nan("")));
}

// A granule that still shrinks goes on through the fluctuation: at 2e-3 and at 3e-4 a window;
// without the fluctuation at twice the limit. A shrinkage of 3e-5 a window stalls (with twice
// its standard error, 4.4e-5, below the limit). A size that jumps about by 1e-3 a row with no
// trend is not known to be still to the limit (a standard error of 2.2e-4): it goes on.
TEST(DryingStall, AShrinkageAboveTheLimitGoesOnThroughTheFluctuation) {
    const double perWindow = 1.0 / kDefault.window;
    auto shrinking = [&](double change, double a) {
        return runSampled(DryingStall(kDefault), slowTail,
                          [=](long k) { return fluctuating(k, a, change * perWindow); });
    };
    EXPECT_FALSE(shrinking(2e-3, 2e-4).stalled);
    EXPECT_FALSE(shrinking(3e-4, 1e-4).stalled);
    EXPECT_FALSE(shrinking(2e-4, 0.0).stalled);
    EXPECT_TRUE(shrinking(3e-5, 1e-4).stalled);
    EXPECT_FALSE(shrinking(0.0, 1e-3).stalled);
}

// A lump of particles that joins the granule in one row moves its size by 5e-3: the line
// through the window's rows moves by about as much, and the window goes on; the window after,
// without the jump, stalls.
TEST(DryingStall, ALumpThatJoinsInOneRowIsAChangeNotAFluctuation) {
    // Shrinking by 1 % over the first window, then still but for the lump.
    auto size = [](long k) {
        return 2e-4 * (k < 120 ? 1 + 1e-2 * double(120 - k) / 120 : 1.0) * (k >= 150 ? 1.005 : 1.0);
    };
    const Outcome o = runSampled(DryingStall(kDefault), slowTail, size);
    ASSERT_TRUE(o.stalled);
    EXPECT_NEAR(o.time, 3 * kDefault.window, 1e-12);
}

// Below ten rows in a window, its start and end included, there is no line: its two ends are
// compared against the limit. Rows alternating by 5e-4 about a still size, the window's ends
// alike: nine rows stall by the ends; ten go on by the line, whose standard error is far above
// the limit.
TEST(DryingStall, AWindowOfAFewRowsComparesItsEnds) {
    auto size = [](long k) { return 2e-4 * (1 + (k % 2 ? 5e-4 : -5e-4)); };
    auto window = [&](long rows) {
        DryingStall s(DryingStallLimits{double(rows - 1) * kHistory, 0.1, 1e-4});
        s.check(0.0, 0.03, size(0));
        for (long k = 1; k < rows - 1; ++k) s.sample(double(k) * kHistory, size(k));
        const bool hasLine = bool(s.trend(double(rows - 1) * kHistory));
        const bool stalled = s.check(double(rows - 1) * kHistory, 0.03, size(0));
        return std::pair{hasLine, stalled};
    };
    EXPECT_EQ(window(9), std::pair(false, true));
    EXPECT_EQ(window(10), std::pair(false, false)); // the check's own row makes the tenth
}

// A restart within a window goes on with the fit of its rows so far: from the state, or, from
// a state without it (an earlier version's 13 numbers), from the window's rows given again; a
// state of another length is not restored (the caller goes by the history). Either way it stalls
// where the run in one piece does, with the same numbers.
TEST(DryingStall, ARestartKeepsTheWindowsFit) {
    auto size = [](long k) { return fluctuating(k, 1e-4); };
    DryingStall straight(kDefault);
    straight.check(0.0, slowTail(0.0), size(0));
    std::vector<double> times, sizes;
    for (long k = 1; k <= 60; ++k) {
        straight.sample(double(k) * kHistory, size(k));
        times.push_back(double(k) * kHistory), sizes.push_back(size(k));
    }
    const auto mid = straight.state();
    ASSERT_EQ(mid.size(), 21u);
    auto finish = [&](DryingStall s) {
        for (long k = 61; k < 120; ++k) s.sample(double(k) * kHistory, size(k));
        const bool stalled = s.check(kDefault.window, slowTail(kDefault.window), size(120));
        return std::vector<double>{double(stalled), s.standardError(), s.shrinkageFraction(),
                                   s.fittedRows()};
    };
    const auto expected = finish(straight);
    ASSERT_EQ(expected[0], 1.0);
    DryingStall fromState(kDefault);
    ASSERT_EQ(fromState.restore(mid), DryingStall::Restored::Exactly);
    EXPECT_TRUE(fromState.hasFit());
    EXPECT_EQ(finish(fromState), expected);
    auto earlier = mid;
    earlier.resize(13);
    DryingStall fromRows(kDefault);
    ASSERT_EQ(fromRows.restore(earlier), DryingStall::Restored::Exactly);
    EXPECT_FALSE(fromRows.hasFit());
    fromRows.restartFit(times, sizes);
    EXPECT_EQ(finish(fromRows), expected);
    auto other = mid;
    other.resize(18);
    EXPECT_EQ(DryingStall(kDefault).restore(other), DryingStall::Restored::No);
    // From the history (no state): the reference row's time, then the rows after it.
    DryingStall fromHistory(kDefault);
    fromHistory.restoreFromHistory(kDefault.window, 0.0, slowTail(0.0), size(0));
    EXPECT_FALSE(fromHistory.hasFit());
    EXPECT_EQ(fromHistory.referenceTime(), 0.0);
    fromHistory.restartFit(times, sizes);
    EXPECT_EQ(finish(fromHistory), expected);
}

// A window settles where its line's change plus twice the change's standard error is below the
// limit (about 98 % confidence that the change is): a limit between change + 1 SE and change +
// 2 SE does not settle it, one above change + 2 SE does. A drift with a scatter about it, the
// sizes on 121 rows of a dry granule's short window (granule done, the liquid not judged).
TEST(DryingStall, ItSettlesOnlyWhereTheChangeAndTwiceItsErrorAreBelowTheLimit) {
    const double w = 0.031;
    auto size = [](long k) { return 1e-4 * (1 + 3e-5 * double(k) / 120 + (k % 2 ? 4e-5 : -4e-5)); };
    auto judge = [&](double limit, std::optional<DryingStall::Trend>* seen = nullptr) {
        DryingStall s(DryingStallLimits{w, 0.0, limit, true});
        s.check(0.0, 0.05, size(0), true);
        for (long k = 1; k < 120; ++k) s.sample(w * double(k) / 120, size(k));
        if (seen) {
            s.sample(w, size(120));
            *seen = s.trend(w);
            return false;
        }
        return s.check(w, 0.05, size(120), true);
    };
    std::optional<DryingStall::Trend> line;
    judge(1.0, &line);
    ASSERT_TRUE(line);
    const double change = std::abs(line->change), se = line->standardError;
    ASSERT_GT(se, 0.3 * change); // the error matters beside the change
    EXPECT_FALSE(judge(change + 1.5 * se));
    EXPECT_FALSE(judge(change + 1.99 * se));
    EXPECT_TRUE(judge(change + 2.01 * se));
    EXPECT_TRUE(judge(change + 2.5 * se));
}
