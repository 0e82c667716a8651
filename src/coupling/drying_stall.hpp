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
// study run's radius of gyration scattered by 1.4·10⁻⁴ of itself (standard deviation) about its
// mean for 0.5 s, with no trend, where the limit is 10⁻⁴: whether its two window ends lay within
// the limit was a coin toss. So the size's change over a window is that of a straight line fitted
// by least squares through the sizes on all the window's history rows (`sample`), and it settles
// where that change plus twice its standard error is below the limit: the change is below the
// limit with about 98 % confidence. The fits of that run's windows moved by 3–8·10⁻⁶, with
// standard errors of 3–6·10⁻⁵ (about σ √(12/n) over n rows), where its window ends differed by
// 1.2–4.8·10⁻⁴. A size that jumps about (the few particles of the largest cluster early in a
// run) has a large standard error and does not settle; a lump that joins the granule in one row
// moves the line by about its jump. Below kLeastRows rows a window has no fit: its two ends are
// compared against the limit.
#include <cmath>
#include <optional>
#include <vector>

namespace granula {

struct DryingStallLimits {
    double window = 0;       // s of simulated time; 0: never stalls
    double liquidLoss = 0.1; // stalled when less than this fraction of the liquid left goes ...
    double shrinkage = 1e-4; // ... and the granule's radius of gyration moves less than this
    // (A liquid loss of 0: the liquid is not judged, and only a done granule (granuleEnd) that
    // has settled stalls: the check over short windows that ends a run on its granule.)
    // Settled only along a line fitted through at least kLeastRows rows: a short window's two
    // ends alone are too little to go by.
    bool fitOnly = false;
};

// Whether the granule is done drying in the sense that lets a run end once its size has
// settled (DryingStall::check's `granuleDone`), the liquid elsewhere still going. All in
// fractions of the drop's liquid; `share`: of the particles in the granule (the largest
// contact cluster).
// - dry (`endWhenDry`): less than `endLiquid` lies within a cell of it, and it holds half of
//   the particles (a few particles in contact early on, or strays dry on a wall while the drop
//   dries elsewhere, are no granule);
// - only wall films left (`endOnWalls`): less than `endLiquid` lies outside the cells along the
//   box's walls. Flat films there dry slowly under eq. 12, and a granule that met the wall
//   keeps some of that film around it: the drag study's 10σ0 runs kept 0.8 % of the drop's
//   liquid within a cell of their granules, which had not moved for 0.3 s, while the 8.5 % on
//   the walls dried by a fifth each tenth of a second. Here the drop is gone, so this holds for
//   a granule of any share: a drop torn apart on the walls (the drag study's 10σ0,
//   ω_wet/ω_dry = 1 run: 1 363 of 4 687 particles in its largest cluster, whose size had held
//   since 0.22 s, with only wall films left from 0.782 s) ends once its largest piece has
//   settled, as a whole granule with strays on the walls does, instead of drying its films
//   on to the long stall window's end (1.248 s).
struct GranuleEnd {
    bool dry = false, onWalls = false;
    bool any() const { return dry || onWalls; }
};
inline GranuleEnd granuleEnd(double liquidAtGranule, double share, double liquidLeft,
                             double liquidOnWalls, double endLiquid, bool endWhenDry,
                             bool endOnWalls) {
    GranuleEnd e;
    if (!(share > 0)) return e; // no particles, or no share to go by
    e.dry = endWhenDry && share >= 0.5 && liquidAtGranule < endLiquid;
    e.onWalls = endOnWalls && liquidLeft - liquidOnWalls < endLiquid;
    return e;
}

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
    // The granule's size on a history row at time t between checks, for the window's fit.
    void sample(double t, double granuleSize) {
        if (!enabled() || !hasReference_ || !(refSize_ > 0) || !std::isfinite(granuleSize)) return;
        fit_.add(t - refTime_, granuleSize / refSize_ - 1.0);
    }
    // The fitted line's change over the window so far (to time t), of the size at its start,
    // and its standard error; none below kLeastRows rows.
    struct Trend {
        double change = 0, standardError = 0;
    };
    std::optional<Trend> trend(double t) const {
        if (fit_.n < kLeastRows || !(fit_.ctt > 0)) return std::nullopt;
        const double slope = fit_.cty / fit_.ctt;
        const double residual = std::max(0.0, fit_.cyy - slope * fit_.cty);
        const double slopeError = std::sqrt(residual / double(fit_.n - 2) / fit_.ctt);
        const double span = t - refTime_;
        return Trend{slope * span, slopeError * span};
    }
    // At the end of a window (and once at the start of the run, for the first window's
    // start): has the run stalled since the last check? Then the next window starts at t.
    // `granuleDone`: the granule is dry, or only wall films are left (granuleEnd); the run
    // then ends once its size has settled, however fast the liquid elsewhere goes.
    // The window's end is its last row: call it instead of `sample` there.
    bool check(double t, double liquidLeft, double granuleSize, bool granuleDone = false) {
        if (!enabled()) return false;
        sample(t, granuleSize);
        // A size of nothing (a "cluster" of one particle) or not a number settles nothing.
        const bool judged = hasReference_ && refSize_ > 0 && std::isfinite(granuleSize);
        const auto line = judged ? trend(t) : std::nullopt;
        const double change = !judged ? 0.0
                              : line  ? std::abs(line->change)
                                      : std::abs(granuleSize - refSize_) / refSize_;
        const double error = line ? line->standardError : 0.0;
        const bool settled =
            judged && (line || !limits_.fitOnly) && change + 2.0 * error < limits_.shrinkage;
        const bool slow = limits_.liquidLoss > 0 && hasReference_ &&
                          refLiquid_ - liquidLeft < limits_.liquidLoss * refLiquid_;
        stalled_ = settled && (slow || granuleDone);
        granuleEnd_ = stalled_ && !slow;
        if (stalled_) {
            lossFraction_ = (refLiquid_ - liquidLeft) / refLiquid_;
            shrinkageFraction_ = change;
            span_ = t - refTime_;
            standardError_ = error;
            fittedRows_ = line ? double(fit_.n) : 0.0;
        }
        refTime_ = t, refLiquid_ = liquidLeft, refSize_ = granuleSize, hasReference_ = true;
        startFit();
        advancePast(t);
        return stalled_;
    }
    bool stalled() const { return stalled_; }
    // It ended because its granule was done (granuleEnd) and settled, the liquid elsewhere
    // still going.
    bool endedOnGranule() const { return granuleEnd_; }
    // A restart whose granule no longer counts as done (the switch for its end turned off):
    // the next check judges the next window.
    void forgetGranuleEnd() {
        if (granuleEnd_) stalled_ = granuleEnd_ = false;
    }
    // Over the span that stalled (the time between its two checks):
    double lossFraction() const { return lossFraction_; }
    double shrinkageFraction() const { return shrinkageFraction_; }
    double span() const { return span_; }
    // Of the stalled span's fit: the standard error of its change and the rows it went through
    // (0 where the ends were compared).
    double standardError() const { return standardError_; }
    double fittedRows() const { return fittedRows_; }
    const DryingStallLimits& limits() const { return limits_; }

    // What the size is, in the state: 1, the granule's radius of gyration. (A state of 12
    // numbers, without it, was of the particles' mean distance to their centre: a restart from
    // it takes its reference again.) Whether it stalled is 1, or 2 where it ended on its
    // granule (dry, or only wall films left). After those 13, the window's fit so far (rows, means,
    // co-moments) and, of a stall, its standard error and fitted rows; a state of 13 numbers has
    // none: the caller gives the window's rows again (restartFit).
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
                stalled_ ? (granuleEnd_ ? 2. : 1.) : 0.,
                lossFraction_,
                shrinkageFraction_,
                span_,
                kSizeMeasure,
                double(fit_.n),
                fit_.mt,
                fit_.my,
                fit_.ctt,
                fit_.cty,
                fit_.cyy,
                standardError_,
                fittedRows_};
    }
    enum class Restored { Exactly, NewLimits, No };
    // Exactly: as the checkpoint left it. NewLimits: the same windows, the stall judged again
    // at the next check by the new liquid and shrinkage limits. No: another window, another
    // measure of the size (or no state): the caller restores from the run's history
    // (restoreFromHistory). `hasFit()` says whether the state carried the window's fit.
    Restored restore(const std::vector<double>& s) {
        if (!enabled() || (s.size() != 13 && s.size() != 21) || s[12] != kSizeMeasure ||
            s[0] != limits_.window || !(s[3] > 0))
            return Restored::No;
        nextCheck_ = s[3], refTime_ = s[4], refLiquid_ = s[5], refSize_ = s[6];
        hasReference_ = s[7] != 0;
        startFit();
        hasFit_ = s.size() == 21;
        standardError_ = fittedRows_ = 0;
        if (hasFit_) {
            fit_ = {long(s[13]), s[14], s[15], s[16], s[17], s[18]};
            standardError_ = s[19], fittedRows_ = s[20];
        }
        const bool same = s[1] == limits_.liquidLoss && s[2] == limits_.shrinkage;
        stalled_ = same && s[8] != 0;
        granuleEnd_ = stalled_ && s[8] == 2;
        lossFraction_ = s[9], shrinkageFraction_ = s[10], span_ = s[11];
        return same ? Restored::Exactly : Restored::NewLimits;
    }
    bool hasFit() const { return hasFit_; }
    double referenceTime() const { return refTime_; }
    // A restore without the window's fit: the times and sizes of the history's rows after the
    // last check up to the restart, in order (the row of the check itself left out).
    void restartFit(const std::vector<double>& times, const std::vector<double>& sizes) {
        startFit();
        for (std::size_t i = 0; i < times.size() && i < sizes.size(); ++i)
            sample(times[i], sizes[i]);
        hasFit_ = true;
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
    // Then restartFit with the rows after refTime.
    void restoreFromHistory(double nextCheck, double refTime, double refLiquid, double refSize) {
        nextCheck_ = nextCheck, refTime_ = refTime, refLiquid_ = refLiquid;
        refSize_ = refSize, hasReference_ = true, stalled_ = granuleEnd_ = false;
        startFit();
        hasFit_ = false;
    }
    // A restart with no reference to go by: the next check takes it, and the window after that
    // is the first judged. (A reference taken at the restart would judge a window cut short.)
    void restoreWithoutReference(double nextCheck) {
        nextCheck_ = nextCheck, hasReference_ = false, stalled_ = granuleEnd_ = false;
        startFit();
        hasFit_ = true; // nothing to give: the first check takes the reference
    }

  private:
    // A least-squares line through (t, y), summed as the rows come (Welford's update of the
    // means and co-moments; sums of squares would cancel).
    struct Fit {
        long n = 0;
        double mt = 0, my = 0, ctt = 0, cty = 0, cyy = 0;
        void add(double t, double y) {
            ++n;
            const double dt = t - mt, dy = y - my;
            mt += dt / double(n);
            my += dy / double(n);
            ctt += dt * (t - mt);
            cty += dt * (y - my);
            cyy += dy * (y - my);
        }
    };
    // The window starts at its reference row: its point (0, 0) is the fit's first.
    void startFit() {
        fit_ = Fit{};
        if (hasReference_) fit_.add(0.0, 0.0);
    }
    void advancePast(double t) {
        if (!enabled()) return;
        while (nextCheck_ <= t * (1 + 1e-12)) nextCheck_ += limits_.window;
    }
    DryingStallLimits limits_;
    double nextCheck_ = 0;
    double refTime_ = 0, refLiquid_ = 0, refSize_ = 0;
    bool hasReference_ = false, stalled_ = false, granuleEnd_ = false;
    double lossFraction_ = 0, shrinkageFraction_ = 0, span_ = 0;
    Fit fit_;
    double standardError_ = 0, fittedRows_ = 0;
    bool hasFit_ = true;
};

} // namespace granula
