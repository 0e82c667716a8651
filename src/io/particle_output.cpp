#include "io/particle_output.hpp"

#include <fmt/format.h>

namespace granula {

ParticleSnapshots::ParticleSnapshots(const std::filesystem::path& dir)
    : dir_(dir), series_(dir / "particles.pvd") {}

void ParticleSnapshots::writeFile(const std::filesystem::path& file, const Dem& dem,
                                  const ContactDiagnostics& d) const {
    const Particles& p = dem.particles();
    std::vector<double> coord(p.size()), fmag(p.size()), id(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
        coord[i] = i < d.coordination.size() ? d.coordination[i] : 0.0;
        fmag[i] = i < d.contactForceMagnitude.size() ? d.contactForceMagnitude[i] : 0.0;
        id[i] = double(p.id[i]);
    }
    PointData data;
    data.scalars = {
        {"radius", &p.radius}, {"coordination", &coord}, {"contact_force", &fmag}, {"id", &id}};
    data.vectors = {{"velocity", &p.velocity}};
    writeParticlesVtu(file, p.position, data);
}

void ParticleSnapshots::write(const Dem& dem, const ContactDiagnostics& d) {
    // Made with a snapshot: a run without snapshots leaves no empty folder.
    std::filesystem::create_directories(dir_ / "vtk");
    const std::string name = fmt::format("vtk/particles_{:05d}.vtu", count_++);
    writeFile(dir_ / name, dem, d);
    series_.add(dem.time(), name);
}

} // namespace granula
