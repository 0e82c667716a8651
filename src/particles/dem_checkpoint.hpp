#pragma once
// The DEM engine's full state in a checkpoint: particle arrays, forces of the last evaluation
// (the next half kick uses them), every open contact with its friction history and wet/dry
// state, wall contacts, and the clock. Restored into an engine built from the same case, the
// run continues bit for bit: the neighbour list is rebuilt, which changes no force, because a
// pair that is in the list but not in contact contributes nothing and the summation order is
// fixed by the particle order.
#include "io/checkpoint.hpp"
#include "particles/dem.hpp"

namespace granula {

void saveDem(CheckpointWriter& w, const Dem& dem);
// Throws std::runtime_error if the checkpoint does not fit the engine (other particle count).
void restoreDem(const CheckpointReader& r, Dem& dem);

} // namespace granula
