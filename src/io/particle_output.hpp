#pragma once
// Particle snapshots: position, velocity, radius, coordination number and contact force
// magnitude per particle, as .vtu files collected in particles.pvd.
#include "io/vtk.hpp"
#include "particles/dem.hpp"

#include <filesystem>

namespace granula {

class ParticleSnapshots {
  public:
    explicit ParticleSnapshots(const std::filesystem::path& dir);
    // `d` must hold diagnostics of the current state (Dem::recordNextForces before the step).
    void write(const Dem& dem, const ContactDiagnostics& d);
    void resume(double time) { count_ = int(series_.resume(time)); }
    void writeFile(const std::filesystem::path& file, const Dem& dem,
                   const ContactDiagnostics& d) const;

  private:
    std::filesystem::path dir_;
    PvdSeries series_;
    int count_ = 0;
};

} // namespace granula
