#include "particles/dem_checkpoint.hpp"

#include <stdexcept>

namespace granula {

namespace {
struct ContactRecord {
    std::uint32_t i, j;
    Vec3 shear;
    std::uint64_t flags; // wide, so the record has no padding (checkpoints compare bytewise)
};
} // namespace

void saveDem(CheckpointWriter& w, const Dem& dem) {
    const Particles& p = dem.particles();
    w.write("dem.position", p.position);
    w.write("dem.velocity", p.velocity);
    w.write("dem.force", p.force);
    w.write("dem.external", p.external);
    w.write("dem.radius", p.radius);
    w.write("dem.mass", p.mass);
    w.write("dem.id", p.id);
    w.value("dem.time", dem.time());
    w.value("dem.steps", dem.steps());
    w.value("dem.dt", dem.dt());
    std::vector<ContactRecord> contacts;
    const NeighborList& nl = dem.neighbors();
    for (std::size_t i = 0; i < p.size(); ++i)
        for (auto k = nl.offset[i]; k < nl.offset[i + 1]; ++k)
            if (nl.flags[k])
                contacts.push_back({std::uint32_t(i), nl.neighbor[k], nl.shear[k], nl.flags[k]});
    w.write("dem.contacts", contacts);
    auto& walls = const_cast<Dem&>(dem).walls();
    for (std::size_t k = 0; k < walls.size(); ++k) {
        w.write("dem.wall" + std::to_string(k) + ".shear", walls[k].shear);
        w.write("dem.wall" + std::to_string(k) + ".flags", walls[k].flags);
    }
}

void restoreDem(const CheckpointReader& r, Dem& dem) {
    Particles& p = dem.particles();
    auto x = r.read<Vec3>("dem.position");
    if (x.size() != p.size())
        throw std::runtime_error("checkpoint holds " + std::to_string(x.size()) +
                                 " particles, the case " + std::to_string(p.size()));
    p.position = std::move(x);
    p.velocity = r.read<Vec3>("dem.velocity");
    p.external = r.read<Vec3>("dem.external");
    p.radius = r.read<double>("dem.radius");
    p.mass = r.read<double>("dem.mass");
    p.id = r.read<std::int64_t>("dem.id");
    for (std::size_t i = 0; i < p.size(); ++i) p.invMass[i] = 1.0 / p.mass[i];
    dem.restoreClock(r.value<double>("dem.time"), r.value<long>("dem.steps"));
    dem.setDt(r.value<double>("dem.dt"));
    NeighborList& nl = dem.neighbors();
    nl.build(p);
    std::fill(nl.flags.begin(), nl.flags.end(), 0);
    std::fill(nl.shear.begin(), nl.shear.end(), Vec3{});
    for (const auto& c : r.read<ContactRecord>("dem.contacts")) {
        bool found = false;
        for (auto k = nl.offset[c.i]; k < nl.offset[c.i + 1] && !found; ++k)
            if (nl.neighbor[k] == c.j)
                nl.shear[k] = c.shear, nl.flags[k] = std::uint8_t(c.flags), found = true;
        if (!found) throw std::runtime_error("checkpoint contact not in the neighbour list");
    }
    auto& walls = dem.walls();
    for (std::size_t k = 0; k < walls.size(); ++k) {
        walls[k].shear = r.read<Vec3>("dem.wall" + std::to_string(k) + ".shear");
        walls[k].flags = r.read<std::uint8_t>("dem.wall" + std::to_string(k) + ".flags");
    }
    // The forces last: they are those of the saved step, not recomputed.
    p.force = r.read<Vec3>("dem.force");
}

} // namespace granula
