// `rve bridge`: one pendular liquid bridge from the command line.
//
//   rve bridge --r1 R1 --r2 R2 --gap D --suction S --gamma G --theta DEG
//              [--model exact|table|approx] [--table-cache DIR]
//
// Prints a CSV header and one line of values, SI units, angles in degrees:
//   force,volume,delta1,delta2,neck_radius,rupture_gap,area_lg
// force > 0 is attraction; beyond rupture every value but rupture_gap is 0.
// Models (docs/capillary.md): exact Young-Laplace solver; table (default
// resolution, built or read from --table-cache DIR); approx (Willett et al.
// 2000 at the volume of the exact bridge at contact, held constant; delta1,
// delta2, neck_radius and area_lg are not defined by it and print as nan).
#pragma once

#include "micro/capillary/young_laplace.h"

#include <string>

namespace coupling
{
/// One bridge as `rve bridge` prints it (SI units, angles in radians here).
struct BridgeResult
{
  bool exists        = false; ///< false beyond rupture (all but rupture_gap 0)
  double force       = 0;     ///< attraction positive [N]
  double volume      = 0;     ///< liquid volume [m^3]
  double delta1      = 0;     ///< filling angle on sphere 1 [rad] (approx: nan)
  double delta2      = 0;     ///< filling angle on sphere 2 [rad] (approx: nan)
  double neck_radius = 0;     ///< [m] (approx: nan)
  double rupture_gap = 0;     ///< [m]
  double area_lg     = 0;     ///< liquid-gas area [m^2] (approx: nan)
};

/// The bridge of `spec` (validated here) at surface gap `gap` [m] (< 0:
/// overlap, clamped to 0) with `model` exact | table | approx; the table is
/// read from or built in `table_cache` ("" = no cache). Throws
/// std::invalid_argument naming a bad spec entry or model, std::out_of_range
/// when the table does not cover the pair.
BridgeResult solve_bridge(const micro::capillary::BridgeSpec &spec,
                          double gap,
                          const std::string &model,
                          const std::string &table_cache);

/// Run the sub-command on the full argv of `rve` (the word "bridge" among the
/// positional arguments). Returns 0, or 2 after a message on bad input.
int run_bridge_command(int argc, char **argv);

} // namespace coupling
