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
    // At the end of a window (and once at the start of the run, for the first window's
    // start): has the run stalled since the last check? Then the next window starts at t.
    // `granuleDry`: no liquid wets the granule any more (DryingRun::granule); the
    // run then ends once its size has settled, however fast the liquid elsewhere goes.
    bool check(double t, double liquidLeft, double granuleSize, bool granuleDry = false) {
        if (!enabled()) return false;
        const bool settled =
            hasReference_ && std::abs(granuleSize - refSize_) < limits_.shrinkage * refSize_;
        const bool slow =
            hasReference_ && refLiquid_ - liquidLeft < limits_.liquidLoss * refLiquid_;
        stalled_ = settled && (slow || granuleDry);
        dryGranule_ = stalled_ && !slow;
        if (stalled_) {
            lossFraction_ = (refLiquid_ - liquidLeft) / refLiquid_;
            shrinkageFraction_ = std::abs(granuleSize - refSize_) / refSize_;
            span_ = t - refTime_;
        }
        refTime_ = t, refLiquid_ = liquidLeft, refSize_ = granuleSize, hasReference_ = true;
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
    const DryingStallLimits& limits() const { return limits_; }

    // What the size is, in the state: 1, the granule's radius of gyration. (A state of 12
    // numbers, without it, was of the particles' mean distance to their centre: a restart from
    // it takes its reference again.) Whether it stalled is 1, or 2 where it ended on a dry
    // granule.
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
                kSizeMeasure};
    }
    enum class Restored { Exactly, NewLimits, No };
    // Exactly: as the checkpoint left it. NewLimits: the same windows, the stall judged again
    // at the next check by the new liquid and shrinkage limits. No: another window, another
    // measure of the size (or no state): the caller restores from the run's history
    // (restoreFromHistory).
    Restored restore(const std::vector<double>& s) {
        if (!enabled() || s.size() != 13 || s[12] != kSizeMeasure || s[0] != limits_.window ||
            !(s[3] > 0))
            return Restored::No;
        nextCheck_ = s[3], refTime_ = s[4], refLiquid_ = s[5], refSize_ = s[6];
        hasReference_ = s[7] != 0;
        const bool same = s[1] == limits_.liquidLoss && s[2] == limits_.shrinkage;
        stalled_ = same && s[8] != 0;
        dryGranule_ = stalled_ && s[8] == 2;
        lossFraction_ = s[9], shrinkageFraction_ = s[10], span_ = s[11];
        return same ? Restored::Exactly : Restored::NewLimits;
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
    void restoreFromHistory(double nextCheck, double refTime, double refLiquid, double refSize) {
        nextCheck_ = nextCheck, refTime_ = refTime, refLiquid_ = refLiquid;
        refSize_ = refSize, hasReference_ = true, stalled_ = dryGranule_ = false;
    }
    // A restart with no reference to go by: the next check takes it, and the window after that
    // is the first judged. (A reference taken at the restart would judge a window cut short.)
    void restoreWithoutReference(double nextCheck) {
        nextCheck_ = nextCheck, hasReference_ = false, stalled_ = dryGranule_ = false;
    }

  private:
    void advancePast(double t) {
        if (!enabled()) return;
        while (nextCheck_ <= t * (1 + 1e-12)) nextCheck_ += limits_.window;
    }
    DryingStallLimits limits_;
    double nextCheck_ = 0;
    double refTime_ = 0, refLiquid_ = 0, refSize_ = 0;
    bool hasReference_ = false, stalled_ = false, dryGranule_ = false;
    double lossFraction_ = 0, shrinkageFraction_ = 0, span_ = 0;
};

} // namespace granula
