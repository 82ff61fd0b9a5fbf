// The stress decomposition of a wet DEM cell as named columns (docs/physics.md
// §3, docs/rve.md for the names: stresses in Pa, compression positive): the
// history columns of `rve` and the record of a wet DEM point
// (coupling/point/dem_material_point.cc).
#pragma once

#include "micro/capillary/wet_walls.h"

#include <string>
#include <vector>

namespace coupling
{
/// Names of the wet columns of history.csv, in the order of wet_history_values.
const std::vector<std::string> &wet_history_columns();

/// Index of a wet column by name (throws std::out_of_range if unknown).
std::size_t wet_history_column(const std::string &name);

/// Values of the wet columns at the last measured step of `cell`: for each
/// tensor sigc (contact), sigcap (capillary forces), schi, B, M, clamp,
/// sigtot (all forces) and sigeff (sigtot + s chi + B) the components xx, yy,
/// zz, xy, xz, yz [Pa], the mean p and yy - xx [Pa]; then Sr, liquid_fraction,
/// bridges, contact_bridges, distant_bridges, overlapping_menisci, suction
/// [Pa] and identity_residual [-].
/// `L_last` [1/s] is the velocity gradient of the cell's last (measured) step
/// (the servo changes it after the step): it gives the volume the forces were
/// evaluated in, without which the identity shows a residual of the order of
/// the volume change per step.
std::vector<double> wet_history_values(const micro::WetCell &cell,
                                       const micro::Mat3 &L_last);

/// The same columns for a wet wall box (micro/walls.h): the pair-force
/// tensors and chi, B, M over the box volume `box_volume` [m^3], sigtot the
/// wall stress `wall_stress` [Pa] (what the boundary carries), sigeff =
/// sigtot + s chi + B.
std::vector<double> wet_history_values(const micro::WetWallCell &cell,
                                       double box_volume,
                                       const micro::Mat3 &wall_stress);

} // namespace coupling
