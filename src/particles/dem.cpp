#include "particles/dem.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

namespace granula {

// Below this many particles a parallel region costs more than it saves (and a few-particle
// test on a busy machine would wait on the scheduler at every barrier).
constexpr std::size_t kParallelMin = 64;

Dem::Dem(Particles particles, const Material& material, std::vector<Wall> walls, double dt,
         double skin)
    : p_(std::move(particles)), material_(material), law_(ContactLaw::from(material)),
      walls_(std::move(walls)), dt_(dt) {
    for (auto& w : walls_) {
        w.shear.assign(p_.size(), Vec3{});
        w.flags.assign(p_.size(), 0);
        ContactLaw l = law_;
        l.cohesion = l.cohesion && w.cohesion;
        l.friction = l.friction && w.friction;
        wallLaw_.push_back(l);
    }
    list_.setSkin(skin);
    list_.build(p_);
    computeForces();
}

double Dem::kineticEnergy() const {
    double e = 0.0;
    const std::size_t n = p_.size();
#pragma omp parallel for schedule(static) reduction(+ : e) if (n >= kParallelMin)
    for (std::size_t i = 0; i < n; ++i) e += 0.5 * p_.mass[i] * norm2(p_.velocity[i]);
    return e;
}

// Velocity Verlet. The first half kick, the drift and the first rebuild test (has any particle
// moved more than skin/2 since the list was built?) share one pass; only then does the exact
// test run (NeighborList::mustRebuild). The second half kick is done inside the force
// evaluation, as soon as a particle's force is complete. When no rebuild is due (most steps)
// the drift and the force evaluation run in one parallel region, so a step costs one fork and
// two barriers (three when some particle is beyond skin/2).
void Dem::step() {
    const std::size_t n = p_.size();
    const bool mayRebuild = list_.positionsAtBuild().size() != n || list_.builds() == 0;
    time_ += dt_;
    if (mayRebuild || couplingForces) {
        // The coupling callback runs between the drift and the forces, outside any region.
        int rebuild = mayRebuild;
#pragma omp parallel if (n >= kParallelMin)
        {
            const int t = omp_get_thread_num(), nt = omp_get_num_threads();
            if (drift(n * t / nt, n * (t + 1) / nt)) {
#pragma omp atomic write
                rebuild = 1;
            }
        }
        if (rebuild && (mayRebuild || mustRebuild())) list_.build(p_);
        forces(true);
    } else {
        ForcePass pass = prepareForces();
        int rebuild = 0;
#pragma omp parallel if (n >= kParallelMin)
        {
            const int t = omp_get_thread_num(), nt = omp_get_num_threads();
            if (drift(n * t / nt, n * (t + 1) / nt)) {
#pragma omp atomic write
                rebuild = 1;
            }
#pragma omp barrier
#pragma omp single
            if (rebuild) rebuild = mustRebuild();
            // (the single's implicit barrier publishes its answer)
            int again;
#pragma omp atomic read
            again = rebuild;
            if (!again) threadForces(pass, t, nt, true);
        }
        if (rebuild) {
            list_.build(p_);
            recordNext_ = pass.record; // the evaluation below is the one to record
            forces(true);
        } else {
            finishDiagnostics(pass);
        }
    }
    ++steps_;
}

bool Dem::mustRebuild() const {
    if (list_.mustRebuild(p_)) return true;
    // Pairs are settled; a mover beyond the full skin may have reached a wall it was not near
    // at the build (the candidates are those within r + skin then).
    const std::size_t n = p_.size();
    const double skin2 = list_.skin() * list_.skin();
    const auto& xb = list_.positionsAtBuild();
    // Candidates not taken for these walls and this build yet: they will be, after the drift.
    bool wallsMoved = wallsAtRefresh_.size() != walls_.size() || nearWall_.size() != n ||
                      wallCandidatesBuild_ != list_.builds();
    for (std::size_t w = 0; !wallsMoved && w < walls_.size(); ++w)
        wallsMoved = norm2(walls_[w].point - wallsAtRefresh_[w].first) != 0.0 ||
                     norm2(walls_[w].normal - wallsAtRefresh_[w].second) != 0.0;
    for (const std::uint32_t i : list_.movers()) {
        const Vec3 x = p_.position[i];
        if (norm2(x - xb[i]) < skin2) continue;
        if (wallsMoved) return true;
        if (nearWall_[i]) continue;
        for (const auto& wall : walls_)
            if (dot(x - wall.point, wall.normal) < p_.radius[i]) return true;
    }
    return false;
}

bool Dem::drift(std::size_t begin, std::size_t end) {
    Vec3* x = p_.position.data();
    Vec3* v = p_.velocity.data();
    const Vec3* f = p_.force.data();
    const double* im = p_.invMass.data();
    const double h = 0.5 * dt_, dt = dt_;
    const Vec3* xb = list_.positionsAtBuild().data();
    const bool check = list_.positionsAtBuild().size() == p_.size();
    const double limit2 = 0.25 * list_.skin() * list_.skin();
    bool moved = false;
    for (std::size_t i = begin; i < end; ++i) {
        v[i] += (h * im[i]) * f[i];
        x[i] += dt * v[i];
        if (check) moved |= norm2(x[i] - xb[i]) > limit2;
    }
    return moved;
}

// The contact point of a pair, where the wet/dry rule samples alpha: the centre of the
// intersection circle (MODEL.md §1).
static inline Vec3 contactPoint(const Vec3& xi, const Vec3& n, double d, double ri, double rj) {
    return xi - ((d * d + ri * ri - rj * rj) / (2.0 * d)) * n;
}

static inline std::uint8_t updateWetness(std::uint8_t fl, bool liquid, const LiquidFractionView& a,
                                         const Vec3& cp) {
    if (!(fl & kTouching)) return liquid && a.at(cp) >= 0.5 ? kTouching : (kTouching | kDry);
    if (liquid && !(fl & kDry) && a.at(cp) < 0.5) fl |= kDry; // dried bonds never re-wet
    return fl;
}

// The same rule where it is known whether α ≥ 1/2 at the contact point.
static inline std::uint8_t updateWetnessKnown(std::uint8_t fl, bool wet) {
    if (!(fl & kTouching)) return wet ? kTouching : (kTouching | kDry);
    if (!(fl & kDry) && !wet) fl |= kDry;
    return fl;
}

// The pairs of particles begin..end-1 with their later neighbours. Everything the loop reads
// is copied to locals first: the force and history stores could otherwise alias the engine's
// members, and the compiler would reload them for every contact.
template <bool Record, bool Liquid, bool FixedStiffness>
void Dem::pairForces(std::size_t begin, std::size_t end, Vec3* f, ContactDiagnostics* d, int* coord,
                     double* fmag) {
    const Vec3* x = p_.position.data();
    const Vec3* v = p_.velocity.data();
    const double* r = p_.radius.data();
    const std::uint32_t* offset = list_.offset.data();
    const std::uint32_t* nb = list_.neighbor.data();
    Vec3* hist = list_.shear.data();
    std::uint8_t* fl = list_.flags.data();
    const ContactLaw law = law_;
    const double dt = dt_;
    const LiquidFractionView liquid = liquid_;
    const LiquidBlocks& blocks = blocks_;
    const double reach = blocks.reach();
    for (std::size_t i = begin; i < end; ++i) {
        const Vec3 xi = x[i], vi = v[i];
        const double ri = r[i];
        Vec3 fi{};
        std::int8_t block = 2; // where i sits: LiquidBlocks::at, looked up at its first contact
        for (std::uint32_t k = offset[i], kEnd = offset[i + 1]; k < kEnd; ++k) {
            const std::uint32_t j = nb[k];
            const Vec3 dx = xi - x[j];
            const double d2 = norm2(dx), rj = r[j], rs = ri + rj;
            if (d2 >= rs * rs) {
                if (fl[k]) fl[k] = 0, hist[k] = Vec3{}; // the contact opened: history is dropped
                continue;
            }
            // rbar depends on the radii only, so its division runs beside the square root.
            const double rbar = ri * rj / rs;
            const double dist = std::sqrt(d2);
            const double invDist = 1.0 / dist;
            const Vec3 n = dx * invDist;
            const double overlap = rs - dist;
            const double a2 = intersectionRadius2(ri, rj, d2, invDist * invDist);
            if constexpr (Liquid) {
                // The rule reads α only for a new contact or a wet one. Deep in the liquid or
                // in a dried pore the blocks know the answer: the contact point lies within
                // |d² + ri² − rj²| / 2d of xi.
                const std::uint8_t was = fl[k];
                if (!(was & kTouching) || !(was & kDry)) {
                    if (block == 2) block = blocks.at(xi);
                    fl[k] =
                        block != 0 && std::abs(d2 + ri * ri - rj * rj) * (0.5 * invDist) <= reach
                            ? updateWetnessKnown(was, block > 0)
                            : updateWetness(was, true, liquid, contactPoint(xi, n, dist, ri, rj));
                }
            } else {
                fl[k] = updateWetness(fl[k], false, liquid, xi);
            }
            double elastic;
            const Vec3 fij = contactForce<FixedStiffness>(law, n, overlap, rbar, a2, vi - v[j], dt,
                                                          hist[k], fl[k] & kDry, elastic);
            fi += fij;
            f[j] -= fij;
            if constexpr (Record) {
                d->elasticEnergy += elastic;
                d->contacts += 1;
                d->maxOverlapOverRadius =
                    std::max(d->maxOverlapOverRadius, overlap / std::min(ri, rj));
                const double m = norm(fij);
                coord[i] += 1, coord[j] += 1;
                fmag[i] += m, fmag[j] += m;
            }
        }
        f[i] += fi;
    }
}

void Dem::refreshWallCandidates() {
    const std::size_t n = p_.size();
    nearWall_.assign(n, 0);
    wallsAtRefresh_.clear();
    const auto& xb = list_.positionsAtBuild();
    const Vec3* x = p_.position.data();
    const Vec3* x0 = xb.size() == n ? xb.data() : x;
    const double skin = list_.skin();
    for (auto& wall : walls_) {
        wallsAtRefresh_.push_back({wall.point, wall.normal});
        for (std::size_t i = 0; i < n; ++i) {
            // One farther than r + skin, both where it was at the build and where it is now,
            // cannot touch the wall before it has moved a full skin from the build, and then
            // mustRebuild checks it against the walls: it has no contact state either. (Where
            // it is now counts too: a particle may be far from its build position, and a
            // moved wall may have followed it.)
            const double reach = p_.radius[i] + skin;
            if (dot(x0[i] - wall.point, wall.normal) < reach ||
                dot(x[i] - wall.point, wall.normal) < reach)
                nearWall_[i] = 1;
            else if (wall.flags[i])
                wall.flags[i] = 0, wall.shear[i] = Vec3{};
        }
    }
    wallCandidatesBuild_ = list_.builds();
}

// The wall contacts of particle i (only called for particles near a wall); returns the force.
template <bool Record> Vec3 Dem::wallForces(std::size_t i, ContactDiagnostics* d, double* fmag) {
    const Vec3 x = p_.position[i], v = p_.velocity[i];
    const double r = p_.radius[i];
    Vec3 f{};
    for (std::size_t w = 0; w < walls_.size(); ++w) {
        Wall& wall = walls_[w];
        const double gap = dot(x - wall.point, wall.normal);
        const double overlap = r - gap;
        if (overlap <= 0.0) {
            if (wall.flags[i]) wall.flags[i] = 0, wall.shear[i] = Vec3{};
            continue;
        }
        const Vec3 cp = x - gap * wall.normal;
        wall.flags[i] = updateWetness(wall.flags[i], liquid_.present(), liquid_, cp);
        double elastic;
        const Vec3 fw =
            contactForce(wallLaw_[w], wall.normal, overlap, r, wallIntersectionRadius2(r, overlap),
                         v, dt_, wall.shear[i], wall.flags[i] & kDry, elastic);
        f += fw;
        if constexpr (Record) {
            d->elasticEnergy += elastic;
            d->wallContacts += 1;
            d->maxOverlapOverRadius = std::max(d->maxOverlapOverRadius, overlap / r);
            fmag[i] += norm(fw);
        }
    }
    return f;
}

// Completes the forces of particles begin..end-1: the other threads' pair contributions, walls,
// body and external forces, then (kick) the second half kick. Per particle, no sharing between
// threads; the engine's members are read into locals once for the range.
template <bool Record>
void Dem::finishForces(std::size_t begin, std::size_t end, int nt, ContactDiagnostics* d,
                       double* fmag, bool kick) {
    const Vec3* x = p_.position.data();
    Vec3* v = p_.velocity.data();
    Vec3* force = p_.force.data();
    const Vec3* external = p_.external.data();
    const double* mass = p_.mass.data();
    const double* im = p_.invMass.data();
    const std::uint8_t* near = nearWall_.data();
    const Vec3 g = body.gravity, centre = body.centre;
    const double drag = body.viscousDrag, h = 0.5 * dt_;
    const double pull = time_ < body.centralPullEnd ? body.centralAcceleration : 0.0;
    // Buffers of the other threads that reach into this range (they start at their thread's
    // first particle; thread 0 listed them before the barrier).
    const Vec3* const* other = otherBuffer_.data();
    const std::size_t* otherStart = otherStart_.data();
    const int others = nt - 1;
    for (std::size_t i = begin; i < end; ++i) {
        const double m = mass[i];
        Vec3 f = force[i];
        for (int s = 0; s < others && otherStart[s] <= i; ++s) f += other[s][i];
        f += external[i] + m * g - drag * v[i];
        if (pull != 0.0) {
            const Vec3 c = centre - x[i];
            const double l = norm(c);
            if (l > 0.0) f += (m * pull / l) * c;
        }
        if (near[i]) f += wallForces<Record>(i, d, fmag);
        force[i] = f;
        if (kick) v[i] += (h * im[i]) * f;
    }
}

Dem::ForcePass Dem::prepareForces() {
    const std::size_t n = p_.size();
    ForcePass pass;
    pass.record = recordNext_;
    recordNext_ = false;
    bool wallsMoved = wallsAtRefresh_.size() != walls_.size();
    for (std::size_t w = 0; !wallsMoved && w < walls_.size(); ++w)
        wallsMoved = norm2(walls_[w].point - wallsAtRefresh_[w].first) != 0.0 ||
                     norm2(walls_[w].normal - wallsAtRefresh_[w].second) != 0.0;
    if (wallsMoved || wallCandidatesBuild_ != list_.builds() || nearWall_.size() != n)
        refreshWallCandidates();
    const int maxThreads = omp_get_max_threads();
    if (int(threadForce_.size()) < maxThreads) threadForce_.resize(maxThreads);
    otherBuffer_.resize(maxThreads), otherStart_.resize(maxThreads);
    for (int t = 1; t < maxThreads; ++t)
        if (threadForce_[t].size() < n) threadForce_[t].resize(n);
    if (pass.record) {
        threadCoord_.resize(maxThreads);
        threadForceMag_.resize(maxThreads);
        partial_.assign(maxThreads, ContactDiagnostics{});
    }
    return pass;
}

void Dem::forces(bool kick) {
    if (couplingForces) couplingForces(time_, p_);
    ForcePass pass = prepareForces();
#pragma omp parallel if (p_.size() >= kParallelMin)
    threadForces(pass, omp_get_thread_num(), omp_get_num_threads(), kick);
    finishDiagnostics(pass);
}

// One thread's share of a force evaluation (called inside a parallel region by every thread).
// Thread t takes the particles [n t/nt, n (t+1)/nt): the split depends on nothing but n and the
// thread count, so a restart or a rebuild at another moment sums in the same order. Thread 0
// accumulates straight into the force array; thread t > 0 writes only to particles from its
// first one on (the list holds j > i), so its buffer is zeroed and summed from there. Fixed
// order, no atomics.
void Dem::threadForces(const ForcePass& pass, int t, int nt, bool kick) {
    const std::size_t n = p_.size();
    const bool record = pass.record;
    const bool liquid = liquid_.present();
    const bool fixed = law_.fixedStiffness >= 0.0;
    auto first = [&](int s) { return n * std::size_t(s) / std::size_t(nt); };
    const std::size_t begin = first(t), end = first(t + 1);
    Vec3* f = t == 0 ? p_.force.data() : threadForce_[t].data();
    std::fill(f + (t == 0 ? 0 : begin), f + n, Vec3{});
    if (t == 0)
        for (int s = 1; s < nt; ++s)
            otherBuffer_[s - 1] = threadForce_[s].data(), otherStart_[s - 1] = first(s);
    int* coord = nullptr;
    double* fmag = nullptr;
    ContactDiagnostics* d = nullptr;
    if (record) {
        threadCoord_[t].assign(n, 0);
        threadForceMag_[t].assign(n, 0.0);
        coord = threadCoord_[t].data();
        fmag = threadForceMag_[t].data();
        d = &partial_[t];
    }
    if (record) {
        if (liquid)
            fixed ? pairForces<true, true, true>(begin, end, f, d, coord, fmag)
                  : pairForces<true, true, false>(begin, end, f, d, coord, fmag);
        else
            fixed ? pairForces<true, false, true>(begin, end, f, d, coord, fmag)
                  : pairForces<true, false, false>(begin, end, f, d, coord, fmag);
    } else {
        if (liquid)
            fixed ? pairForces<false, true, true>(begin, end, f, d, coord, fmag)
                  : pairForces<false, true, false>(begin, end, f, d, coord, fmag);
        else
            fixed ? pairForces<false, false, true>(begin, end, f, d, coord, fmag)
                  : pairForces<false, false, false>(begin, end, f, d, coord, fmag);
    }
#pragma omp barrier
    if (record) {
        for (std::size_t i = begin; i < end; ++i)
            for (int s = 1; s < nt; ++s) {
                threadCoord_[0][i] += threadCoord_[s][i];
                threadForceMag_[0][i] += threadForceMag_[s][i];
            }
        finishForces<true>(begin, end, nt, d, threadForceMag_[0].data(), kick);
    } else {
        finishForces<false>(begin, end, nt, nullptr, nullptr, kick);
    }
}

void Dem::finishDiagnostics(const ForcePass& pass) {
    if (!pass.record) return;
    diag_ = ContactDiagnostics{};
    for (const auto& d : partial_) {
        diag_.elasticEnergy += d.elasticEnergy;
        diag_.contacts += d.contacts;
        diag_.wallContacts += d.wallContacts;
        diag_.maxOverlapOverRadius = std::max(diag_.maxOverlapOverRadius, d.maxOverlapOverRadius);
    }
    diag_.coordination = threadCoord_[0];
    diag_.contactForceMagnitude = threadForceMag_[0];
}

} // namespace granula
