// A suction change of a wet cell between steps (docs/physics.md §2, "Suction
// paths"): every existing bridge follows the new suction, none forms.
//
// The bridges are suction controlled (the liquid of a bridge is in
// equilibrium with the pore water at the current suction), so after a change
// from s to s':
//   table / exact - an existing bridge is the model's bridge at s' and its
//     current gap: force, volume and rupture gap D_rupt(s') of the pair (the
//     volume is not held: it follows s' and the gap, as at constant suction);
//   approx - Willett's bridge at the volume of the pair's bridge at contact at
//     s' (the volume the model holds constant at a fixed suction), with its
//     rupture gap;
//   a bridge whose gap exceeds its new rupture gap breaks (drying; at the next
//   step, by PendularBridge::apply, exactly as at constant suction); a pair
//   without a bridge gets none (a bridge forms only at contact, on wetting as
//   on drying), so wetting and drying differ: the pendular hysteresis.
// Suction is the only parameter that changes; the table is dimensionless in
// s* = s R / gamma, so one table serves every suction whose s* range it
// covers (checked here for every radius of the cell, std::out_of_range
// naming the suction and both ranges).
//
// Implemented on the cell's state as numbers (export_state / import_state,
// the path of checkpoints): the cell re-derives its search range from the new
// parameters (D_rupt grows on wetting) and continues from the same state,
// bit for bit so when s' = s. Cost: one export/import and one bridge
// formation per existing bridge (table: a new force curve per pair and
// suction level, kept in the shared curve cache; exact: a solver per pair and
// level, milliseconds each).
#pragma once

#include "micro/capillary/pendular_bridge.h"
#include "micro/cell.h"

#include <algorithm>
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <type_traits>

namespace micro::capillary
{
/// What a suction change did to the bridges.
struct SuctionChange
{
  double from = 0, to = 0; ///< suction before and after [Pa]
  std::size_t bridges = 0; ///< existing bridges, re-formed at the new suction
  std::size_t beyond  = 0; ///< of them beyond their new rupture gap now (they
                           ///< break at the next step, as at constant suction)
};

/// Throws std::out_of_range (model table, or approx with a table) when
/// s* = suction r / gamma leaves the table for a radius in [r_min, r_max] [m],
/// std::invalid_argument for a suction the model cannot take; the message
/// names the suction, the s* range it needs and the table's.
inline void
check_suction(const PendularBridge::Params &p, double suction, double r_min, double r_max)
{
  if (!(suction >= 0) || !std::isfinite(suction))
  {
    std::ostringstream m;
    m << "suction " << suction << " Pa must be finite and >= 0";
    throw std::invalid_argument(m.str());
  }
  if (!p.table || p.model == BridgeModel::exact)
    return;
  const BridgeTableSpec &t = p.table->spec();
  const double lo          = suction * r_min / p.surface_tension;
  const double hi          = suction * r_max / p.surface_tension;
  if (!(suction > 0) || lo < t.sstar_min || hi > t.sstar_max)
  {
    std::ostringstream m;
    m << "suction " << suction << " Pa needs s* = s R / gamma in [" << lo << ", " << hi
      << "] for the radii [" << r_min << ", " << r_max
      << "] m; the bridge table covers s* in [" << t.sstar_min << ", " << t.sstar_max
      << "]";
    throw std::out_of_range(m.str());
  }
}

namespace detail
{
/// Offset of effect E's numbers in a pair state of PairModel<Es...>.
template <typename E, typename... Es>
constexpr std::size_t state_offset(const PairModel<Es...> *)
{
  std::size_t off = 0;
  bool found      = false;
  ((found = found || std::is_same_v<E, Es>,
    off += found ? 0 : micro::detail::state_size_of<Es>()),
   ...);
  return off;
}
} // namespace detail

/// Change the suction of a cell whose scene holds PendularBridge to `suction`
/// [Pa] (see the top of this file). Checks the suction first (check_suction
/// over the cell's radii; the cell is unchanged on an error).
template <typename CellT>
SuctionChange set_suction(CellT &cell, double suction)
{
  using Pair              = typename CellT::Pair;
  constexpr std::size_t b = Pair::template index<PendularBridge>();
  constexpr std::size_t off =
      detail::state_offset<PendularBridge>(static_cast<const Pair *>(nullptr));
  auto &params = std::get<b>(cell.pair_params());
  double r_min = 1e300, r_max = 0;
  for (const auto &s : cell.spheres())
  {
    r_min = std::min(r_min, s.radius);
    r_max = std::max(r_max, s.radius);
  }
  check_suction(params, suction, r_min, r_max);
  PendularBridge::Params next = params;
  next.suction                = suction;
  next.validate();

  SuctionChange out;
  out.from       = params.suction;
  out.to         = suction;
  CellState st   = cell.export_state();
  const auto &pl = cell.pairs();
  for (std::size_t q = 0; q < pl.size(); ++q)
  {
    const auto &old = std::get<b>(pl[q].state);
    if (!old.exists)
      continue;
    const PairGeometry g = cell.geometry(pl[q]);
    PendularBridge::State s;
    PendularBridge::form(next, g, s);
    double *n = st.pair_state.data() + q * Pair::state_size + off;
    ++out.bridges;
    out.beyond += g.gap > s.rupture_gap;
    PendularBridge::save_state(s, n);
  }
  const PendularBridge::Params before = params;
  params                              = next;
  try
  {
    cell.import_state(st); // re-derives the search range from `next`
  }
  catch (...)
  {
    params = before;
    throw;
  }
  return out;
}

} // namespace micro::capillary
