#pragma once
// Initial particles read from a LAMMPS/LIGGGHTS data file (atom_style granular/sphere: rows
// "id type diameter density x y z" under an "Atoms" header), so that granula can start from
// exactly the packing a peer code runs. SI units as in the file (m, kg/m^3).
#include "core/vec3.hpp"

#include <cstdint>
#include <filesystem>
#include <vector>

namespace granula {

struct FileParticle {
    long long id = 0; // the file's atom id
    Vec3 position;
    double radius = 0;
    double density = 0;
};

// Throws std::runtime_error naming the file and line for anything it cannot read: missing
// file, no "N atoms" header or "Atoms" section, short or non-numeric rows, a row count that
// differs from the header, duplicate ids, non-positive diameter or density. Rows are returned
// in id order.
std::vector<FileParticle> readLammpsData(const std::filesystem::path& file);

} // namespace granula
