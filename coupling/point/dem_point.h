// coupling::DemPoint: what every Gauss point backed by a DEM cell tells the
// rest of coupling, whatever its scene (dry, wet, rolling, ...) and whatever
// wraps the cell (DemMaterialPoint<Scene>, the adaptive AdaptivePoint<Scene>
// of coupling/fe2/dem_runs.h). The field output, the histories
// (coupling/io/histories.h, through RecordedPoint), the cost bookkeeping and
// the suction-stress reports see this base, never a concrete point, so a
// new scene reaches them without an edit.
#pragma once

#include "coupling/io/histories.h"
#include "coupling/io/particle_snapshot.h"

#include <cstdint>
#include <macro/material_point.h>

namespace coupling
{
/// Accumulated cost of a point's trials (all Newton iterations).
struct PointCost
{
  std::uint64_t trials   = 0; ///< trial() calls [-]
  std::uint64_t steps    = 0; ///< DEM steps incl. tangents [-]
  double seconds         = 0; ///< wall time in trial() [s]
  std::uint64_t warnings = 0; ///< trials with a warning [-]
};

class DemPoint : public macro::MaterialPoint, public RecordedPoint
{
 public:
  /// Accumulated cost since construction.
  virtual const PointCost &dem_cost() const = 0;
  /// Whether the cell carries a suction stress (capillary bridges): the
  /// scene's carries_suction_stress (coupling/point/scenes.h), from the
  /// stress shares of its effects (micro/effects.h).
  virtual bool wet() const = 0;
  /// The committed state of the cell itself (an adaptive point's state() may
  /// be its linearised update instead).
  virtual macro::MaterialState cell_state() const = 0;
  /// The committed cell as a picture (spheres, contacts, bridges, box) for
  /// the particle output (docs/fe2.md, Output/Particle points), with the
  /// cell's own count of its contacts and bridges in that state.
  virtual ParticleSnapshot particles() const = 0;
};

/// Cost of a point of any DEM kind (nullptr for a continuum point).
inline const PointCost *point_cost(const macro::MaterialPoint &p)
{
  const auto *d = dynamic_cast<const DemPoint *>(&p);
  return d ? &d->dem_cost() : nullptr;
}
} // namespace coupling
