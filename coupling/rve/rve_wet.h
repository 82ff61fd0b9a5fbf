// The wet part of the `rve` application: checks of the capillary settings
// that need no bridge table. The history columns of a wet cell (the stress
// decomposition of docs/physics.md §3) are in coupling/point/wet_stress.h.
#pragma once

#include "coupling/io/bridge_table_io.h"
#include "coupling/point/wet_stress.h"
#include "micro/capillary/wet_walls.h"

#include <string>
#include <vector>

namespace coupling
{
/// Checks of `b` that need no table (entry ranges, s* range of the scene with
/// radii in [r_min, r_max] [m] when r_min > 0). Throws InputError naming the
/// entry.
void check_bridge_settings(const BridgeParameters &b, double r_min, double r_max);

} // namespace coupling
