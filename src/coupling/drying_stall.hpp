#pragma once
// Drying that has stalled. The paper's evaporation (MODEL.md eq. 12) removes liquid in
// proportion to the local curvature, and none where the surface is concave. Once the last few
// per cent of the liquid lie as a film wrapped into the particle network, most of its surface
// is concave: the drop then loses a few per cent of what is left per tenth of a second, and the
// particles no longer move. A run that waited for it to dry would spend hours on a granule
// that no longer changes. The check compares the run at the ends of fixed windows of simulated
// time (multiples of the window from t = 0, so a restart checks at the same times).
#include <cmath>
#include <vector>

namespace granula {

struct DryingStallLimits {
    double window = 0;       // s of simulated time; 0: never stalls
    double liquidLoss = 0.1; // stalled when less than this fraction of the liquid left goes ...
    double shrinkage = 1e-4; // ... and the mean distance to the centre moves less than this
};

class DryingStall {
  public:
    DryingStall() = default;
    explicit DryingStall(const DryingStallLimits& l) : limits_(l), nextCheck_(l.window) {}

    bool enabled() const { return limits_.window > 0; }
    // Whether the run at time t has reached the end of a window.
    bool due(double t) const { return enabled() && t >= nextCheck_ * (1 - 1e-12); }
    // At the end of a window (and once at the start of the run, for the first window's
    // start): has the run stalled over it? Then the next window starts at t.
    bool check(double t, double liquidLeft, double meanDistance) {
        if (!enabled()) return false;
        stalled_ = hasReference_ && refLiquid_ - liquidLeft < limits_.liquidLoss * refLiquid_ &&
                   std::abs(meanDistance - refDistance_) < limits_.shrinkage * refDistance_;
        if (stalled_) {
            lossFraction_ = (refLiquid_ - liquidLeft) / refLiquid_;
            shrinkageFraction_ = std::abs(meanDistance - refDistance_) / refDistance_;
        }
        refLiquid_ = liquidLeft, refDistance_ = meanDistance, hasReference_ = true;
        advancePast(t);
        return stalled_;
    }
    bool stalled() const { return stalled_; }
    double lossFraction() const { return lossFraction_; }           // over the stalled window
    double shrinkageFraction() const { return shrinkageFraction_; } // over the stalled window
    const DryingStallLimits& limits() const { return limits_; }

    // The state a checkpoint keeps, as numbers: the next check, what the run was at the
    // window's start, and whether (and by how much) it has stalled. A stalled run restarted
    // with the check on ends at once, as a dry one does.
    std::vector<double> state() const {
        return {nextCheck_,         refLiquid_,    refDistance_,      hasReference_ ? 1. : 0.,
                stalled_ ? 1. : 0., lossFraction_, shrinkageFraction_};
    }
    bool restore(const std::vector<double>& s) {
        if (s.size() != 7 || !(s[0] > 0)) return false;
        nextCheck_ = s[0], refLiquid_ = s[1], refDistance_ = s[2], hasReference_ = s[3] != 0;
        stalled_ = s[4] != 0, lossFraction_ = s[5], shrinkageFraction_ = s[6];
        return true;
    }
    // A run restarted from a checkpoint that did not keep the state: the check after t is where
    // a run from the start would make it; the window before it starts at what the run was at
    // windowStart(t) (read from its history).
    void restoreAt(double t, double refLiquid, double refDistance) {
        nextCheck_ = limits_.window;
        advancePast(t);
        refLiquid_ = refLiquid, refDistance_ = refDistance, hasReference_ = true;
    }
    double windowStart(double t) const {
        if (!enabled()) return 0.0;
        double next = limits_.window;
        while (next <= t * (1 + 1e-12)) next += limits_.window;
        return next - limits_.window;
    }

  private:
    // The same sums as a run from the start makes: windows of the same ends on a restart.
    void advancePast(double t) {
        if (!enabled()) return;
        while (nextCheck_ <= t * (1 + 1e-12)) nextCheck_ += limits_.window;
    }
    DryingStallLimits limits_;
    double nextCheck_ = 0;
    double refLiquid_ = 0, refDistance_ = 0;
    bool hasReference_ = false, stalled_ = false;
    double lossFraction_ = 0, shrinkageFraction_ = 0;
};

} // namespace granula
