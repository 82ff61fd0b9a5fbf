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

namespace wet_stress_detail
{
/// The wet columns from the pieces: pair-force stresses sc (the effective
/// share), scap (the suction share) over V [Pa], the total stress [Pa], the
/// bridges' accumulator summed in volume V; the identity residual is the
/// bridges' own (their stress against s chi + B + M + clamp).
std::vector<double> values(const micro::capillary::CapillaryStress &cs,
                           const micro::Mat3 &sc,
                           const micro::Mat3 &scap,
                           const micro::Mat3 &bridge_stress,
                           const micro::Mat3 &total,
                           double suction,
                           std::size_t overlapping_menisci);

template <typename S>
std::vector<double> wet_values(const micro::Cell<S> &cell,
                               const double V,
                               const double f,
                               const micro::Mat3 &total)
{
  using micro::capillary::PendularBridge;
  using Pair = typename S::Pair;
  static_assert(Pair::template contains<PendularBridge>(),
                "the wet columns are those of a scene with pendular bridges");
  const auto cs = micro::capillary::capillary_stress(
      cell.template accumulator<PendularBridge>(), V, V - cell.solid_volume());
  const double suction =
      std::get<Pair::template index<PendularBridge>()>(cell.pair_params()).suction;
  return values(cs,
                micro::Mat3(f * cell.share_stress(micro::StressShare::effective)),
                micro::Mat3(f * cell.share_stress(micro::StressShare::suction)),
                micro::Mat3(f * cell.template effect_stress<PendularBridge>()),
                total,
                suction,
                micro::capillary::overlapping_menisci(cell).size());
}
} // namespace wet_stress_detail

/// Values of the wet columns at the last measured step of `cell` (a
/// periodic scene with pendular bridges): for each
/// tensor sigc (contact: the effective share, micro/effects.h), sigcap
/// (capillary forces: the suction share), schi, B, M, clamp,
/// sigtot (all forces) and sigeff (sigtot + s chi + B) the components xx, yy,
/// zz, xy, xz, yz [Pa], the mean p and yy - xx [Pa]; then Sr, liquid_fraction,
/// bridges, contact_bridges, distant_bridges, overlapping_menisci, suction
/// [Pa] and identity_residual [-].
/// `L_last` [1/s] is the velocity gradient of the cell's last (measured) step
/// (the servo changes it after the step): it gives the volume the forces were
/// evaluated in, without which the identity shows a residual of the order of
/// the volume change per step.
template <typename S>
std::vector<double> wet_history_values(const micro::Cell<S> &cell,
                                       const micro::Mat3 &L_last)
{
  // The forces of the measured step were evaluated in the cell before that
  // step's deformation A = I + dt L (micro/cell_impl.h divides them by that
  // volume): V is that volume.
  const micro::Mat3 A = micro::Mat3::Identity() + cell.time_step() * L_last;
  const double V      = cell.cell().volume() / A.determinant();
  return wet_stress_detail::wet_values(cell, V, 1.0, cell.measure().stress);
}

/// The same columns for a wet wall box (micro/walls.h): the pair-force
/// tensors and chi, B, M over the box volume `box_volume` [m^3], sigtot the
/// wall stress `wall_stress` [Pa] (what the boundary carries), sigeff =
/// sigtot + s chi + B.
template <typename S>
std::vector<double> wet_history_values(const micro::Cell<S> &cell,
                                       const double box_volume,
                                       const micro::Mat3 &wall_stress)
{
  // the host cell is not deformed: its stresses scale by V_host / V_box
  return wet_stress_detail::wet_values(
      cell, box_volume, cell.cell().volume() / box_volume, wall_stress);
}

} // namespace coupling
