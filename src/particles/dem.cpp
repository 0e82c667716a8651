#include "particles/dem.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

namespace granula {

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
#pragma omp parallel for schedule(static) reduction(+ : e)
    for (std::size_t i = 0; i < n; ++i) e += 0.5 * p_.mass[i] * norm2(p_.velocity[i]);
    return e;
}

void Dem::step() {
    const std::size_t n = p_.size();
    Vec3* x = p_.position.data();
    Vec3* v = p_.velocity.data();
    const Vec3* f = p_.force.data();
    const double* im = p_.invMass.data();
    const double h = 0.5 * dt_, dt = dt_;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
        v[i] += (h * im[i]) * f[i];
        x[i] += dt * v[i];
    }
    if (list_.needsRebuild(p_)) list_.build(p_);
    time_ += dt_;
    computeForces();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) v[i] += (h * im[i]) * f[i];
    ++steps_;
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

template <bool Record, bool Liquid>
void Dem::pairForces(std::size_t i, Vec3* f, ContactDiagnostics* d, int* coord, double* fmag) {
    const Vec3* x = p_.position.data();
    const Vec3* v = p_.velocity.data();
    const double* r = p_.radius.data();
    const std::uint32_t* nb = list_.neighbor.data();
    Vec3* xi = list_.shear.data();
    std::uint8_t* fl = list_.flags.data();
    const Vec3 xi_ = x[i], vi = v[i];
    const double ri = r[i];
    Vec3 fi{};
    for (std::uint32_t k = list_.offset[i], end = list_.offset[i + 1]; k < end; ++k) {
        const std::uint32_t j = nb[k];
        const Vec3 dx = xi_ - x[j];
        const double d2 = norm2(dx), rs = ri + r[j];
        if (d2 >= rs * rs) {
            if (fl[k]) fl[k] = 0, xi[k] = Vec3{}; // the contact opened: history is dropped
            continue;
        }
        const double dist = std::sqrt(d2);
        const Vec3 n = dx * (1.0 / dist);
        const double overlap = rs - dist;
        const double rbar = ri * r[j] / rs;
        const double a2 = intersectionRadius2(ri, r[j], d2);
        fl[k] = updateWetness(fl[k], Liquid, liquid_,
                              Liquid ? contactPoint(xi_, n, dist, ri, r[j]) : xi_);
        double elastic;
        const Vec3 fij =
            contactForce(law_, n, overlap, rbar, a2, vi - v[j], dt_, xi[k], fl[k] & kDry, elastic);
        fi += fij;
        f[j] -= fij;
        if constexpr (Record) {
            d->elasticEnergy += elastic;
            d->contacts += 1;
            d->maxOverlapOverRadius =
                std::max(d->maxOverlapOverRadius, overlap / std::min(ri, r[j]));
            const double m = norm(fij);
            coord[i] += 1, coord[j] += 1;
            fmag[i] += m, fmag[j] += m;
        }
    }
    f[i] += fi;
}

// Walls, body and external forces: per particle, no sharing between threads.
template <bool Record> void Dem::finishForces(std::size_t i, ContactDiagnostics* d, double* fmag) {
    const Vec3 x = p_.position[i], v = p_.velocity[i];
    const double r = p_.radius[i], m = p_.mass[i];
    Vec3 f = p_.external[i] + m * body.gravity - body.viscousDrag * v;
    if (body.centralAcceleration != 0.0 && time_ < body.centralPullEnd) {
        const Vec3 c = body.centre - x;
        const double l = norm(c);
        if (l > 0.0) f += (m * body.centralAcceleration / l) * c;
    }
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
    p_.force[i] += f;
}

void Dem::computeForces() {
    const std::size_t n = p_.size();
    if (couplingForces) couplingForces(time_, p_);
    const bool record = recordNext_;
    recordNext_ = false;
    const int maxThreads = omp_get_max_threads();
    if (int(threadForce_.size()) < maxThreads) threadForce_.resize(maxThreads);
    if (record) {
        threadCoord_.resize(maxThreads);
        threadForceMag_.resize(maxThreads);
    }
    std::vector<ContactDiagnostics> partial(record ? maxThreads : 0);
    const bool liquid = liquid_.present();

#pragma omp parallel
    {
        const int t = omp_get_thread_num(), nt = omp_get_num_threads();
        // Thread 0 accumulates straight into the force array, the others into their own
        // buffers, summed below in a fixed order: no atomics, and a result that depends on
        // the thread count only through the order of one final sum.
        if (t > 0) threadForce_[t].resize(n);
        Vec3* f = t == 0 ? p_.force.data() : threadForce_[t].data();
        std::fill(f, f + n, Vec3{});
        int* coord = nullptr;
        double* fmag = nullptr;
        ContactDiagnostics* d = nullptr;
        if (record) {
            threadCoord_[t].assign(n, 0);
            threadForceMag_[t].assign(n, 0.0);
            coord = threadCoord_[t].data();
            fmag = threadForceMag_[t].data();
            d = &partial[t];
        }
#pragma omp for schedule(static)
        for (std::size_t i = 0; i < n; ++i) {
            if (record)
                liquid ? pairForces<true, true>(i, f, d, coord, fmag)
                       : pairForces<true, false>(i, f, d, coord, fmag);
            else
                liquid ? pairForces<false, true>(i, f, d, coord, fmag)
                       : pairForces<false, false>(i, f, d, coord, fmag);
        }
#pragma omp for schedule(static)
        for (std::size_t i = 0; i < n; ++i) {
            for (int s = 1; s < nt; ++s) p_.force[i] += threadForce_[s][i];
            if (record) {
                for (int s = 1; s < nt; ++s) {
                    threadCoord_[0][i] += threadCoord_[s][i];
                    threadForceMag_[0][i] += threadForceMag_[s][i];
                }
                finishForces<true>(i, d, threadForceMag_[0].data());
            } else {
                finishForces<false>(i, nullptr, nullptr);
            }
        }
    }
    if (record) {
        diag_ = ContactDiagnostics{};
        for (const auto& d : partial) {
            diag_.elasticEnergy += d.elasticEnergy;
            diag_.contacts += d.contacts;
            diag_.wallContacts += d.wallContacts;
            diag_.maxOverlapOverRadius =
                std::max(diag_.maxOverlapOverRadius, d.maxOverlapOverRadius);
        }
        diag_.coordination = threadCoord_[0];
        diag_.contactForceMagnitude = threadForceMag_[0];
    }
}

} // namespace granula
