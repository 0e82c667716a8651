#pragma once
// Reads back the particle snapshots granula writes (.vtu, inline base64 Float64 arrays), so
// `granula analyze` can measure any snapshot of a run.
#include "core/vec3.hpp"

#include <filesystem>
#include <vector>

namespace granula {

struct ParticleSnapshot {
    std::vector<Vec3> position;
    std::vector<double> radius;
};

ParticleSnapshot readParticlesVtu(const std::filesystem::path& file);
std::vector<unsigned char> decodeBase64(const std::string& text);

} // namespace granula
