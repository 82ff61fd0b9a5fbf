// A small bridge table shared by the capillary DEM tests (built once per
// theta and process: ratio <= 2, s* in [1, 1000], coarse resolution), the
// bridges of water at a suction, and a wet cell with the shared contact,
// damping and cell parameters of micro_dem_helpers.h.
#pragma once

#include "micro/capillary/bridge_table.h"
#include "micro/capillary/wet.h"
#include "verification/micro_dem_helpers.h"

#include <map>
#include <memory>

namespace dem_test
{
inline std::shared_ptr<const micro::capillary::BridgeTable> bridge_table(double theta)
{
  static std::map<double, std::shared_ptr<const micro::capillary::BridgeTable>> cache;
  if (cache.count(theta))
    return cache[theta];
  micro::capillary::BridgeTableSpec s;
  s.theta             = theta;
  s.ratio_max         = 2.0;
  s.sstar_min         = 1.0;
  s.sstar_max         = 1000.0;
  s.n_ratio           = 4;
  s.sstar_per_decade  = 4;
  s.n_gap             = 16;
  return cache[theta] = std::make_shared<const micro::capillary::BridgeTable>(
             micro::capillary::BridgeTable::build(s));
}

/// Pendular bridges of water (0.0728 N/m, contact angle 0) at `suction` [Pa],
/// tabulated on bridge_table(0) unless `m` is exact.
inline micro::capillary::PendularBridge::Params
pendular_params(micro::capillary::BridgeModel m, double suction)
{
  micro::capillary::PendularBridge::Params p;
  p.suction         = suction;
  p.surface_tension = 0.0728;
  p.contact_angle   = 0.0;
  p.model           = m;
  if (m != micro::capillary::BridgeModel::exact)
    p.table = bridge_table(0.0);
  p.validate();
  return p;
}

/// A wet cell of `packing` with `bridges` and the shared contact, damping and
/// cell parameters.
inline micro::WetCell wet_cell(const micro::Packing &packing,
                               const micro::capillary::PendularBridge::Params &bridges)
{
  return micro::WetCell(packing, {contact(), bridges}, {damping()}, cell_parameters());
}
} // namespace dem_test
