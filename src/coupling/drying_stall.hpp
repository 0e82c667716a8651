#pragma once
// Drying that has stalled. The paper's evaporation (MODEL.md eq. 12) removes liquid in
// proportion to the local curvature, and none where the surface is concave. Once the last few
// per cent of the liquid lie as a film wrapped into the particle network, most of its surface
// is concave: the drop then loses a few per cent of what is left per tenth of a second, and the
// particles no longer move. A run that waited for it to dry would spend hours on a granule
// that no longer changes. The check compares the run at the ends of fixed windows of simulated
// time (multiples of the window from t = 0, summed as a run from the start sums them, so a
// restart checks at the same times). The granule's size is its radius of gyration, of the
// largest contact cluster about its own centre: a granule that travels through the box and
// leaves strays on the walls (the study's 3σ0 runs) keeps it, where the particles' mean
// distance to the centroid of them all grows. A granule that has dried while films still dry
// on the walls (the study's 10σ0 runs lose more than the liquid limit a window from such films)
// ends the same way once its size has settled: the caller says whether it is dry.
//
// A granule still struck by the flow fluctuates about its size: the dry 10σ0, ω_wet/ω_dry = 0.1
// study run's radius of gyration moved by 1.5·10⁻⁴ of itself (standard deviation) from history
// row to row for 0.4 s, with no trend, where the limit is 10⁻⁴: whether it stalled at a window's
// end was a coin toss on two samples. So the size settles where it moved by less than the limit
// plus twice the spread (standard deviation) of its row-to-row changes over the window, sampled
// on the history's rows (`sample`). A steady shrinkage moves every row alike and has no spread;
// a lump that joins the granule in one row spreads the changes by 1/√n of its jump over n rows,
// far below the jump itself. Below kLeastRows rows a window has no spread.
#include <cmath>
#include <vector>

namespace granula {

struct DryingStallLimits {
    double window = 0;       // s of simulated time; 0: never stalls
    double liquidLoss = 0.1; // stalled when less than this fraction of the liquid left goes ...
    double shrinkage = 1e-4; // ... and the granule's radius of gyration moves less than this
};

// The smallest fraction of its liquid a drop drying by the d²-law loses over a window of
// `window` drying times (at its start): 1 − (1 − w)^(3/2).
inline double d2LawLeastLoss(double window) {
    return window >= 1 ? 1.0 : 1.0 - std::pow(1.0 - window, 1.5);
}

class DryingStall {
  public:
    DryingStall() = default;
    explicit DryingStall(const DryingStallLimits& l) : limits_(l), nextCheck_(l.window) {}

    bool enabled() const { return limits_.window > 0; }
    // Whether the run at time t has reached the end of a window.
    bool due(double t) const { return enabled() && t >= nextCheck_ * (1 - 1e-12); }
    static constexpr long kLeastRows = 10;
    // The granule's size on a history row between checks: its change since the last row goes
    // into the window's spread.
    void sample(double granuleSize) {
        if (!enabled()) return;
        if (lastSize_ > 0 && granuleSize > 0) {
            // Welford's running mean and sum of squared deviations.
            const double change = (granuleSize - lastSize_) / lastSize_;
            ++rows_;
            const double delta = change - meanChange_;
            meanChange_ += delta / double(rows_);
            squares_ += delta * (change - meanChange_);
        }
        lastSize_ = granuleSize;
    }
    // The standard deviation of the row-to-row changes of the size (of itself) so far in this
    // window; 0 below kLeastRows of them.
    double spread() const {
        return rows_ >= kLeastRows ? std::sqrt(std::max(0.0, squares_ / double(rows_))) : 0.0;
    }
    // At the end of a window (and once at the start of the run, for the first window's
    // start): has the run stalled since the last check? Then the next window starts at t.
    // `granuleDry`: no liquid wets the granule any more (DryingRun::granule); the
    // run then ends once its size has settled, however fast the liquid elsewhere goes.
    // The window's end is its last row: call it instead of `sample` there.
    bool check(double t, double liquidLeft, double granuleSize, bool granuleDry = false) {
        if (!enabled()) return false;
        sample(granuleSize);
        const double allowance = limits_.shrinkage + 2.0 * spread();
        const bool settled =
            hasReference_ && std::abs(granuleSize - refSize_) < allowance * refSize_;
        const bool slow =
            hasReference_ && refLiquid_ - liquidLeft < limits_.liquidLoss * refLiquid_;
        stalled_ = settled && (slow || granuleDry);
        dryGranule_ = stalled_ && !slow;
        if (stalled_) {
            lossFraction_ = (refLiquid_ - liquidLeft) / refLiquid_;
            shrinkageFraction_ = std::abs(granuleSize - refSize_) / refSize_;
            span_ = t - refTime_;
            allowance_ = allowance;
        }
        refTime_ = t, refLiquid_ = liquidLeft, refSize_ = granuleSize, hasReference_ = true;
        startSpread(granuleSize);
        advancePast(t);
        return stalled_;
    }
    bool stalled() const { return stalled_; }
    // It ended because its granule was dry and settled, the liquid elsewhere still going.
    bool dryGranule() const { return dryGranule_; }
    // A restart that no longer ends on a dry granule (the check for it switched off): the
    // next check judges the next window.
    void forgetDryGranule() {
        if (dryGranule_) stalled_ = dryGranule_ = false;
    }
    // Over the span that stalled (the time between its two checks):
    double lossFraction() const { return lossFraction_; }
    double shrinkageFraction() const { return shrinkageFraction_; }
    double span() const { return span_; }
    // The limit the size's change was below: drying.stall_shrinkage plus twice the spread.
    double allowance() const { return allowance_; }
    const DryingStallLimits& limits() const { return limits_; }

    // What the size is, in the state: 1, the granule's radius of gyration. (A state of 12
    // numbers, without it, was of the particles' mean distance to their centre: a restart from
    // it takes its reference again.) Whether it stalled is 1, or 2 where it ended on a dry
    // granule. After those 13, the window's spread so far (the last row's size, the number of
    // changes, their mean and sum of squared deviations) and the allowance of a stall; a state
    // of 13 has none: the caller gives the window's rows again (restartSpread).
    static constexpr double kSizeMeasure = 1;
    // The state a checkpoint keeps, as numbers: the limits it ran with, the next check, what
    // the run was at the last one, and whether (and by how much) it has stalled. A stalled run
    // restarted with the check on and the same limits ends at once, as a dry one does.
    std::vector<double> state() const {
        return {limits_.window,
                limits_.liquidLoss,
                limits_.shrinkage,
                nextCheck_,
                refTime_,
                refLiquid_,
                refSize_,
                hasReference_ ? 1. : 0.,
                stalled_ ? (dryGranule_ ? 2. : 1.) : 0.,
                lossFraction_,
                shrinkageFraction_,
                span_,
                kSizeMeasure,
                lastSize_,
                double(rows_),
                meanChange_,
                squares_,
                allowance_};
    }
    enum class Restored { Exactly, NewLimits, No };
    // Exactly: as the checkpoint left it. NewLimits: the same windows, the stall judged again
    // at the next check by the new liquid and shrinkage limits. No: another window, another
    // measure of the size (or no state): the caller restores from the run's history
    // (restoreFromHistory). `hasSpread()` says whether the state carried the window's spread.
    Restored restore(const std::vector<double>& s) {
        if (!enabled() || (s.size() != 13 && s.size() != 18) || s[12] != kSizeMeasure ||
            s[0] != limits_.window || !(s[3] > 0))
            return Restored::No;
        startSpread(s[6]);
        hasSpread_ = s.size() == 18;
        if (hasSpread_)
            lastSize_ = s[13], rows_ = long(s[14]), meanChange_ = s[15], squares_ = s[16],
            allowance_ = s[17];
        nextCheck_ = s[3], refTime_ = s[4], refLiquid_ = s[5], refSize_ = s[6];
        hasReference_ = s[7] != 0;
        const bool same = s[1] == limits_.liquidLoss && s[2] == limits_.shrinkage;
        stalled_ = same && s[8] != 0;
        dryGranule_ = stalled_ && s[8] == 2;
        lossFraction_ = s[9], shrinkageFraction_ = s[10], span_ = s[11];
        if (!hasSpread_) allowance_ = limits_.shrinkage;
        return same ? Restored::Exactly : Restored::NewLimits;
    }
    bool hasSpread() const { return hasSpread_; }
    double referenceTime() const { return refTime_; }
    // A restore without the window's spread: the sizes on the history's rows after the last
    // check up to the restart, in order (the row of the check itself left out).
    void restartSpread(const std::vector<double>& sizesSinceCheck) {
        startSpread(refSize_);
        for (double size : sizesSinceCheck) sample(size);
        hasSpread_ = true;
    }
    // The window ends a run from the start has passed by time t, 0 first, as it sums them.
    std::vector<double> windowEndsUpTo(double t) const {
        std::vector<double> ends = {0.0};
        if (!enabled()) return ends;
        for (double next = limits_.window; next <= t * (1 + 1e-12); next += limits_.window)
            ends.push_back(next);
        return ends;
    }
    // A restart without the state: the next check, and the run at the last check before it
    // (the history's row there).
    // Then restartSpread with the rows after refTime.
    void restoreFromHistory(double nextCheck, double refTime, double refLiquid, double refSize) {
        nextCheck_ = nextCheck, refTime_ = refTime, refLiquid_ = refLiquid;
        refSize_ = refSize, hasReference_ = true, stalled_ = dryGranule_ = false;
        startSpread(refSize);
        hasSpread_ = false;
    }
    // A restart with no reference to go by: the next check takes it, and the window after that
    // is the first judged. (A reference taken at the restart would judge a window cut short.)
    void restoreWithoutReference(double nextCheck) {
        nextCheck_ = nextCheck, hasReference_ = false, stalled_ = dryGranule_ = false;
        startSpread(0.0);
        hasSpread_ = true; // nothing to give: the first check takes the reference
    }

  private:
    void startSpread(double size) { lastSize_ = size, rows_ = 0, meanChange_ = squares_ = 0; }
    void advancePast(double t) {
        if (!enabled()) return;
        while (nextCheck_ <= t * (1 + 1e-12)) nextCheck_ += limits_.window;
    }
    DryingStallLimits limits_;
    double nextCheck_ = 0;
    double refTime_ = 0, refLiquid_ = 0, refSize_ = 0;
    bool hasReference_ = false, stalled_ = false, dryGranule_ = false;
    double lossFraction_ = 0, shrinkageFraction_ = 0, span_ = 0;
    double lastSize_ = 0, meanChange_ = 0, squares_ = 0, allowance_ = 0;
    long rows_ = 0;
    bool hasSpread_ = true;
};

} // namespace granula
