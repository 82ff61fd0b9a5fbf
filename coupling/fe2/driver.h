// The seam between the fe2 run loop (coupling/fe2/run_loop.cc: mesh, loads,
// stages, curve.csv, summary.json, fields) and what sits at its Gauss points.
// The continuum run uses no driver; the DEM runs (coupling/fe2/dem_runs.h) supply
// the material factory, extra curve columns and summary members, and a hook
// after every converged step. Other layers (checkpoints, histories) hook in
// through after_step() as well: it is called on all ranks, after the points
// have committed and before curve.csv is written.
#pragma once

#include "coupling/app/json.h"
#include "macro/problem.h"

#include <deal.II/base/point.h>
#include <functional>
#include <limits>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace coupling
{
/// What the run loop knows about the initial state when it builds the points.
template <int dim>
struct Fe2Context
{
  /// Initial total stress of the continuum run at x [Pa], tension positive
  /// (geostatic with the run's K0, or zero).
  std::function<macro::Stress3(const dealii::Point<dim> &)> initial_stress;
  /// Matric suction at x [Pa] (the macro suction field).
  std::function<double(const dealii::Point<dim> &)> suction;
  double unit_weight = 0.0;   ///< gamma [N/m^3] (0: no self weight)
  bool geostatic     = false; ///< a geostatic initial state under self weight
};

/// The dry Mohr-Coulomb envelope of the cells at the Gauss points, from
/// their calibration tests (Coupling/Envelope = calibrated).
struct CellEnvelope
{
  std::string test;                       ///< "plane strain" | "triaxial"
  double friction_angle_deg          = 0; ///< peak [deg]
  double cohesion                    = 0; ///< peak fit's intercept [Pa]
  double residual_friction_angle_deg = 0; ///< 0: no softening found
};

/// Wall time of the parts of a step, summed over the run [s].
struct WallSplit
{
  double dem = 0, assembly = 0, solve = 0, output = 0, setup = 0, total = 0;
};

template <int dim>
class Fe2Driver
{
 public:
  virtual ~Fe2Driver() = default;
  /// Extra per-point field names (ProblemSettings::point_field_names).
  virtual std::vector<std::string> point_fields() const { return {}; }
  /// The material factory; an empty function: the continuum points.
  virtual macro::MaterialFactory<dim> factory(macro::Problem<dim> &problem,
                                              const Fe2Context<dim> &context) = 0;
  /// Called once after setup (all ranks), before the first stage.
  virtual void after_setup(macro::Problem<dim> &) {}
  /// Extra curve.csv columns, each preceded by ','.
  virtual std::string curve_columns() const { return ""; }
  /// After each converged step (all ranks): append the values of
  /// curve_columns() (each preceded by ',') to `row`; `progress` receives
  /// extra text for the stderr progress line.
  virtual void after_step(macro::Problem<dim> &,
                          const macro::StepInfo &,
                          std::ostream &row,
                          std::string &progress)
  {
    (void)row;
    (void)progress;
  }
  /// DEM wall time on this rank so far [s] (0: none).
  virtual double dem_seconds() const { return 0.0; }
  /// Mean suction stress p_s of the wet DEM cells in their initial state [Pa],
  /// the same on all ranks (used by the analytic estimate); NaN: no wet cells.
  virtual double cells_suction_stress() const
  {
    return std::numeric_limits<double>::quiet_NaN();
  }
  /// The cells' calibrated envelope, when the run uses one (the analytic
  /// reference then takes its angles instead of Material's).
  virtual std::optional<CellEnvelope> envelope() const { return std::nullopt; }
  /// Where Material's friction angle came from, for the analytic reference's
  /// description when no envelope() is given.
  virtual std::string material_angle_name() const { return "Material/Friction angle"; }
  /// Extra summary.json members, added to `summary` (called on all ranks;
  /// rank 0's is written).
  virtual void summary(macro::Problem<dim> &, Json & /*summary*/) {}
  /// Restart: the counters behind summary() of the run so far (all
  /// invocations), the same on all ranks (collective; stored in the
  /// checkpoint).
  virtual std::vector<double> counters(macro::Problem<dim> &) { return {}; }
  /// Restart: continue the counters of counters() read from a checkpoint
  /// (all ranks, after after_setup(); empty: a checkpoint without them).
  virtual void restore_counters(const std::vector<double> &) {}
};
} // namespace coupling
