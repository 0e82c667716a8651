#pragma once
// Reads back the particle snapshots granula writes (.vtu, inline base64 Float64 arrays), so
// `granula analyze` can measure any snapshot of a run.
#include "core/vec3.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace granula {

struct ParticleSnapshot {
    std::vector<Vec3> position;
    std::vector<double> radius;
};

ParticleSnapshot readParticlesVtu(const std::filesystem::path& file);

// One cell array of a fluid snapshot (.vti) granula wrote, x fastest, and the grid's cells.
struct GridScalar {
    int n[3] = {0, 0, 0};
    std::vector<double> values;
};
GridScalar readGridVtiScalar(const std::filesystem::path& file, const std::string& name);
std::vector<unsigned char> decodeBase64(const std::string& text);

} // namespace granula
