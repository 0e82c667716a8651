#include "particles/dem_case.hpp"

#include "particles/insertion.hpp"
#include "particles/positions_file.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>

namespace granula {

void declareDemKeys(Schema& s, DemKeyOptions o) {
    s.real("particles.radius", "m", "particle radius").positive();
    s.real("particles.density", "kg/m^3", "particle density").positive();
    s.real("particles.youngs_modulus", "Pa", "Young's modulus E").positive();
    s.real("particles.poisson_ratio", "", "Poisson ratio nu").range(-1.0, 0.5, true, true);
    s.real("particles.damping", "Pa s", "viscous damping gamma (eq. 5)").nonNegative();
    s.real("particles.friction_coefficient", "", "Coulomb friction mu (eq. 7)").nonNegative();
    s.real("particles.tangential_stiffness", "N/m", "k of eq. 7 (unset: Mindlin, 8 G* rbar)")
        .positive()
        .optional();
    s.real("particles.cohesion_dry", "N/m^2", "dry cohesion omega_dry (eq. 6)").nonNegative();
    s.real("particles.cohesion_wet", "N/m^2", "wet cohesion omega_wet, used where alpha >= 0.5")
        .nonNegative()
        .defaultsTo(0.0);

    if (o.insertionSphere) {
        s.vector("insertion.centre", "m", "centre of the sphere the particles are placed in");
        s.real("insertion.diameter", "m", "diameter of that sphere (the drop)").positive();
    }
    s.real("insertion.solid_fraction", "", "solid volume fraction to fill (or give count)")
        .range(0.0, 0.38, true, false)
        .optional();
    s.integer("insertion.count", "number of particles (or give solid_fraction)")
        .range(1, 1e8)
        .optional();
    s.text("insertion.region", "whole: every sphere inside the insertion sphere; centres: only "
                               "the centres (spheres stick out by up to a radius)")
        .oneOf({"whole", "centres"})
        .defaultsTo(std::string("whole"));
    s.integer("insertion.seed", "random seed of the insertion").range(0, 9.2e18).defaultsTo(1LL);
    s.text("insertion.positions_file",
           "LAMMPS data file with the particles (instead of random insertion), relative to the "
           "case file")
        .optional();

    if (o.box) {
        s.vector("domain.min", "m", "lower corner of the box");
        s.vector("domain.max", "m", "upper corner of the box");
    }
    s.boolean("domain.walls", "the six box faces are walls").defaultsTo(true);
    s.boolean("domain.wall_cohesion", "cohesion acts at the box walls").defaultsTo(true);
    s.boolean("domain.wall_friction", "friction acts at the box walls").defaultsTo(true);
    Schema& w = s.tableArray("walls", "extra plane walls");
    w.vector("point", "m", "a point on the plane");
    w.vector("normal", "", "normal, pointing to the particles' side (normalised)");
    w.boolean("cohesion", "cohesion acts at this wall").defaultsTo(true);
    w.boolean("friction", "friction acts at this wall").defaultsTo(true);

    s.real("dem.time_step", "s", "DEM time step (unset: rayleigh_fraction x Rayleigh time)")
        .positive()
        .optional();
    s.real("dem.rayleigh_fraction", "", "time step as a fraction of the Rayleigh time")
        .range(0.0, 0.5, true, false)
        .defaultsTo(0.2);
    s.real("dem.skin", "m", "Verlet-list skin (unset: 0.4 radius)").positive().optional();

    s.vector("body.gravity", "m/s^2", "gravitational acceleration").defaultsTo(Vec3{});
    s.real("body.central_acceleration", "m/s^2", "uniform pull towards the insertion centre")
        .nonNegative()
        .defaultsTo(0.0);
    s.real("body.central_pull_end", "s", "time the central pull stops (unset: never)")
        .nonNegative()
        .optional();
    s.real("body.viscous_drag", "N s/m", "drag -c v on every particle")
        .nonNegative()
        .defaultsTo(0.0);
}

Material readMaterial(const Case& c) {
    Material m;
    m.density = c.real("particles.density");
    m.youngsModulus = c.real("particles.youngs_modulus");
    m.poissonRatio = c.real("particles.poisson_ratio");
    m.damping = c.real("particles.damping");
    m.friction = c.real("particles.friction_coefficient");
    m.cohesionDry = c.real("particles.cohesion_dry");
    m.cohesionWet = c.real("particles.cohesion_wet");
    if (auto k = c.realIfSet("particles.tangential_stiffness")) m.tangentialStiffness = *k;
    return m;
}

double demTimeStep(const Case& c, const Material& m, double radius) {
    const double tR = m.rayleighTime(radius);
    if (auto dt = c.realIfSet("dem.time_step")) {
        // Beyond half the Rayleigh time the explicit step is unstable for these contacts.
        if (*dt > 0.5 * tR)
            c.fail("dem.time_step",
                   fmt::format("above the stability limit: allowed (0, {:.4g}] s (0.5 x Rayleigh "
                               "time {:.4g} s)",
                               0.5 * tR, tR));
        return *dt;
    }
    return c.real("dem.rayleigh_fraction") * tR;
}

namespace {

// A relative path is taken from the case file's folder, so a case and its data travel together.
std::filesystem::path positionsFile(const Case& c) {
    std::filesystem::path file = c.text("insertion.positions_file");
    const std::filesystem::path caseFile = c.source();
    if (file.is_relative() && std::filesystem::is_regular_file(caseFile))
        file = caseFile.parent_path() / file;
    return file;
}

// The particles to insert at random: insertion.count, or as many as insertion.solid_fraction
// of the sphere of radius R holds; random insertion places at most 0.38.
std::size_t insertionCount(const Case& c, double radius, double R) {
    const bool hasFraction = c.has("insertion.solid_fraction"), hasCount = c.has("insertion.count");
    if (hasFraction == hasCount)
        c.fail("insertion.solid_fraction", "give exactly one of insertion.solid_fraction and "
                                           "insertion.count");
    const std::size_t n = hasCount
                              ? std::size_t(c.integer("insertion.count"))
                              : particleCountFor(R, radius, c.real("insertion.solid_fraction"));
    if (double(n) * std::pow(radius / R, 3) > 0.38)
        c.fail(hasCount ? "insertion.count" : "insertion.solid_fraction",
               "more particles than random insertion can place (solid fraction above 0.38)");
    return n;
}

Particles insertParticles(const Case& c, DemSetup& s, const Vec3& centre, double R) {
    const bool hasCount = c.has("insertion.count");
    s.count = insertionCount(c, s.radius, R);

    const auto t0 = std::chrono::steady_clock::now();
    InsertionResult ins;
    try {
        ins =
            insertInSphere(centre, R, s.radius, s.count, std::uint64_t(c.integer("insertion.seed")),
                           c.text("insertion.region") == "centres");
    } catch (const std::runtime_error& e) {
        c.fail(
            hasCount ? "insertion.count" : "insertion.solid_fraction",
            std::string(e.what()) +
                (c.text("insertion.region") == "whole"
                     ? "; or let spheres stick out of a small drop: insertion.region = \"centres\""
                     : ""));
    }
    s.insertionSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    s.insertionAttempts = ins.attempts;
    s.achievedSolidFraction = ins.solidFraction;

    Particles p;
    p.reserve(s.count);
    for (const auto& x : ins.centres) p.add(x, Vec3{}, s.radius, s.material.density);
    return p;
}

// The particles of a peer code's data file: same radius and density as the case declares (the
// engine's material and time step are derived from those), centres inside the box.
Particles particlesFromFile(const Case& c, DemSetup& s, const Vec3& lo, const Vec3& hi, double R) {
    const std::string key = "insertion.positions_file";
    const std::filesystem::path file = positionsFile(c);
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<FileParticle> rows;
    try {
        rows = readLammpsData(file);
    } catch (const std::runtime_error& e) {
        c.fail(key, e.what());
    }
    if (rows.empty()) c.fail(key, "the file holds no particles");
    double volume = 0.0;
    std::vector<Vec3> x(rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const FileParticle& f = rows[i];
        if (std::abs(f.radius - s.radius) > 1e-6 * s.radius)
            c.fail(key, fmt::format("particle {} has radius {:.6g} m, the case declares "
                                    "particles.radius = {:.6g} m",
                                    i + 1, f.radius, s.radius));
        if (std::abs(f.density - s.material.density) > 1e-6 * s.material.density)
            c.fail(key, fmt::format("particle {} has density {:.6g} kg/m^3, the case declares "
                                    "particles.density = {:.6g} kg/m^3",
                                    i + 1, f.density, s.material.density));
        for (int k = 0; k < 3; ++k)
            if (!(f.position[k] > lo[k] && f.position[k] < hi[k]))
                c.fail(key, fmt::format("particle {} lies outside the domain box", i + 1));
        volume += 4.0 / 3.0 * std::numbers::pi * std::pow(f.radius, 3);
        x[i] = f.position;
    }
    // The file's order is arbitrary (often the order of insertion): put neighbours close in
    // memory, as random insertion does.
    double extent = 0.0;
    for (int k = 0; k < 3; ++k) extent = std::max(extent, hi[k] - lo[k]);
    const auto order = spaceFillingOrder(x, lo, extent);
    Particles p;
    p.reserve(rows.size());
    for (std::size_t k : order) {
        p.add(rows[k].position, Vec3{}, s.radius, s.material.density);
        p.id.back() = rows[k].id; // output then names particles as the file does
    }
    s.achievedSolidFraction = volume / (4.0 / 3.0 * std::numbers::pi * R * R * R);
    s.insertionSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return p;
}

} // namespace

std::size_t caseParticleCount(const Case& c, std::optional<InsertionSphere> sphere) {
    const double r = c.real("particles.radius");
    const double R = sphere ? sphere->radius : 0.5 * c.real("insertion.diameter");
    if (c.has("insertion.positions_file")) {
        try {
            return readLammpsData(positionsFile(c)).size();
        } catch (const std::runtime_error& e) {
            c.fail("insertion.positions_file", e.what());
        }
    }
    if (c.has("insertion.count")) return std::size_t(c.integer("insertion.count"));
    if (c.has("insertion.solid_fraction"))
        return particleCountFor(R, r, c.real("insertion.solid_fraction"));
    return 0;
}

void checkDemCase(const Case& c, std::optional<InsertionSphere> sphere) {
    const double radius = c.real("particles.radius");
    demTimeStep(c, readMaterial(c), radius);
    const Vec3 lo = c.vector("domain.min"), hi = c.vector("domain.max");
    for (int k = 0; k < 3; ++k)
        if (!(hi[k] > lo[k])) c.fail("domain.max", "must exceed domain.min in every component");
    const Vec3 centre = sphere ? sphere->centre : c.vector("insertion.centre");
    const double R = sphere ? sphere->radius : 0.5 * c.real("insertion.diameter");
    for (int k = 0; k < 3; ++k)
        if (centre[k] - R < lo[k] || centre[k] + R > hi[k])
            c.fail(sphere ? sphere->key : "insertion.diameter",
                   "the insertion sphere must lie inside the domain box");
    if (2.0 * radius >= R) c.fail("particles.radius", "particles must be smaller than the drop");
    if (!c.has("insertion.positions_file"))
        insertionCount(c, radius, R);
    else if (c.given("insertion.solid_fraction") || c.given("insertion.count"))
        c.fail("insertion.positions_file", "give either insertion.positions_file or "
                                           "insertion.solid_fraction / insertion.count, not both");
}

DemSetup buildDem(const Case& c, std::optional<InsertionSphere> sphere) {
    checkDemCase(c, sphere);
    DemSetup s;
    s.material = readMaterial(c);
    s.radius = c.real("particles.radius");
    s.rayleighTime = s.material.rayleighTime(s.radius);
    s.dt = demTimeStep(c, s.material, s.radius);

    const Vec3 lo = c.vector("domain.min"), hi = c.vector("domain.max");
    const Vec3 centre = sphere ? sphere->centre : c.vector("insertion.centre");
    const double R = sphere ? sphere->radius : 0.5 * c.real("insertion.diameter");

    Particles p;
    if (c.has("insertion.positions_file"))
        p = particlesFromFile(c, s, lo, hi, R);
    else
        p = insertParticles(c, s, centre, R);
    s.count = p.size();

    std::vector<Wall> walls;
    if (c.boolean("domain.walls"))
        walls =
            boxWalls(lo, hi, c.boolean("domain.wall_cohesion"), c.boolean("domain.wall_friction"));
    for (const auto& w : c.elements("walls")) {
        const Vec3 n = w.vector("normal");
        if (!(norm(n) > 0.0)) w.fail("normal", "must not be zero");
        walls.push_back(
            {w.vector("point"), n / norm(n), w.boolean("cohesion"), w.boolean("friction"), {}, {}});
    }

    // 0.4 r: in a drying run the list is rebuilt a quarter as often as with 0.2 r for a third
    // more pairs to test, 26 % less DEM time (docs/BENCHMARKS.md).
    const double skin = c.has("dem.skin") ? c.real("dem.skin") : 0.4 * s.radius;
    s.dem = std::make_unique<Dem>(std::move(p), s.material, std::move(walls), s.dt, skin);
    s.dem->body.gravity = c.vector("body.gravity");
    s.dem->body.centralAcceleration = c.real("body.central_acceleration");
    s.dem->body.centre = centre;
    if (c.has("body.central_pull_end"))
        s.dem->body.centralPullEnd = c.real("body.central_pull_end");
    s.dem->body.viscousDrag = c.real("body.viscous_drag");
    return s;
}

} // namespace granula
