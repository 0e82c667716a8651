#pragma once
// VTK XML output that ParaView opens: particles as .vtu (points with per-particle data),
// cell fields as .vti, and a .pvd collection that strings snapshots into a time series.
// Data are written inline as base64 so each file stands alone.
#include "core/grid.hpp"
#include "core/vec3.hpp"

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace granula {

struct PointData {
    std::vector<std::pair<std::string, const std::vector<double>*>> scalars;
    std::vector<std::pair<std::string, const std::vector<Vec3>*>> vectors;
};

void writeParticlesVtu(const std::filesystem::path& file, const std::vector<Vec3>& points,
                       const PointData& data);

struct CellData {
    std::vector<std::pair<std::string, const std::vector<double>*>> scalars;
    std::vector<std::pair<std::string, const std::vector<Vec3>*>> vectors;
};
void writeGridVti(const std::filesystem::path& file, const Grid& grid, const CellData& data);

// A growing .pvd time series; rewritten on every add so it is valid after any stop.
class PvdSeries {
  public:
    explicit PvdSeries(std::filesystem::path file) : file_(std::move(file)) {}
    void add(double time, const std::string& relativeFile);
    // Reload the entries of an existing series up to `time` (restart); returns their number.
    std::size_t resume(double time);

  private:
    std::filesystem::path file_;
    std::vector<std::pair<double, std::string>> entries_;
};

// The (timestep, file) entries of a .pvd series as PvdSeries writes them; none if absent.
std::vector<std::pair<double, std::string>> readPvdEntries(const std::filesystem::path& file);

std::string base64(const void* data, std::size_t bytes);

} // namespace granula
