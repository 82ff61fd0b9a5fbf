// The continuum run of `fe2`: a strip footing or a slope on the macro solver
// (macro::Problem) with the continuum material points of subsection
// `Material` (linear elastic or Mohr-Coulomb on effective stress). Writes
// curve.csv, summary.json, used.prm and the fields (docs/fe2.md).
#pragma once

#include "coupling/fe2/coupling_parameters.h"
#include "coupling/fe2/driver.h"
#include "coupling/io/bridge_table_io.h"
#include "coupling/point/dem_parameters.h"
#include "macro/limit_detection.h"
#include "macro/materials/material_parameters.h"
#include "macro/parameters.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <string>
#include <vector>

namespace coupling
{
/// All subsections read by fe2: the macro problem (Macro, Material,
/// Loading, Output) and the DEM cells (Micro, Coupling, Capillary bridges;
/// used when Coupling/Fidelity is not `material`).
struct Fe2Parameters
{
  macro::MacroParameters macro;
  macro::MaterialParameters material;
  macro::LoadingParameters loading;
  macro::OutputParameters output;
  MicroParameters micro;
  DemControl control;
  Fe2DemOptions dem;
  BridgeParameters bridges;
  /// Output/Checkpoint interval: a checkpoint every this many converged
  /// steps (0: only at the end).
  unsigned int checkpoint_interval = 10;
  /// Output/Stop after steps: stop with a checkpoint after this many
  /// converged steps of this invocation (0: never).
  unsigned int stop_after = 0;
  /// Output/Histories: write histories.h5 (per point, per step).
  bool histories = true;
  /// Output/Particle interval: write the cells of the Particle points for
  /// ParaView every this many converged steps (0: never).
  unsigned int particle_interval = 0;
  /// Output/Particle points: the point indices (histories.h5 numbering)...
  std::vector<unsigned long long> particle_points;
  /// ... or the point of the largest utilisation at each output.
  bool particle_largest_utilisation = false;
  /// Directory of the checkpoint to continue from (fe2 --restart; not a .prm
  /// entry); empty: a fresh run.
  std::string restart_dir;

  static void declare_parameters(dealii::ParameterHandler &prm);
  /// Throws std::invalid_argument naming the entry on values the patterns
  /// cannot check.
  void parse_parameters(dealii::ParameterHandler &prm);
};

/// Quadrature points of the run's mesh (cells x points per cell: the
/// histories.h5 numbering), built as run_fe2 builds it.
unsigned long long count_points(const Fe2Parameters &p, MPI_Comm comm);

/// Output/Particle points against the mesh and the fidelity: throws
/// InputError naming the entry and the allowed range (before any work).
void check_particle_points(const Fe2Parameters &p, MPI_Comm comm);

/// What a run's limit is (Fe2Result::limit_kind): what its curve shows
/// (macro::LimitKind of macro/limit_detection.h: none, peak, plateau,
/// collapse), or what no curve reading gives: no equilibrium (load control:
/// Newton found none at the minimum step while a band of failed points
/// reached the surface) and the factor of safety of a strength reduction.
enum class Fe2LimitKind
{
  none,
  peak,
  plateau,
  collapse,
  no_equilibrium,
  factor_of_safety
};

/// "none", "peak", "plateau", "collapse", "no equilibrium", "factor of
/// safety" (summary.json limit_kind, the headline of fe2).
std::string to_string(Fe2LimitKind k);

/// The limit kind of a curve's finding.
Fe2LimitKind fe2_limit_kind(macro::LimitKind k);

/// What a run found (also written to summary.json).
struct Fe2Result
{
  macro::LoadingType type = macro::LoadingType::settlement; ///< Loading/Type
  bool limit_detected     = false; ///< a limit state was found (limit_kind)
  /// what the curve shows, or no equilibrium, or the factor of safety
  Fe2LimitKind limit_kind = Fe2LimitKind::none;
  std::string limit_description; ///< one sentence: what was found, or not
  std::string message;           ///< why the last stage stopped
  /// [Pa] the footing capacity: the peak or plateau pressure; 0 (and not
  /// written) when no limit was found
  double limit_pressure       = 0.0;
  double peak_pressure        = 0.0; ///< [Pa] largest mean footing pressure
  double residual_pressure    = 0.0; ///< [Pa] post-peak plateau (0: none found)
  double limit_reaction       = 0.0; ///< [N/m] (2D) or [N] (3D), half model
  double settlement_at_end    = 0.0; ///< [m]
  double limit_gravity_factor = 0.0; ///< [-] gravity increase
  double factor_of_safety     = 0.0; ///< [-] strength reduction
  /// Type = suction change: the suction stage's load factor at the limit (the
  /// last that stood) and the suction at y = 0 there [Pa]
  double limit_load_factor = 0.0, failure_suction = 0.0;
  /// Type = suction change of a vertical cut: the unit weight gamma(s) at the
  /// failure suction [N/m^3] and the log-spiral critical height there [m]
  double unit_weight_at_failure = 0.0, critical_height_at_failure = 0.0;
  /// FE²: the points' mean suction stress at the failure suction [Pa]
  double suction_stress_at_failure = 0.0;
  bool band_to_surface             = false;
  double analytic = 0.0; ///< analytic reference (see analytic_name), 0: none
  /// the friction angle of the analytic reference [deg]: the cells' calibrated
  /// peak angle in a DEM run with Coupling/Envelope = calibrated, else
  /// Material/Friction angle
  double analytic_friction_angle_deg = 0.0;
  std::string analytic_name;
  /// c = c' + p_s tan(phi) of the analytic footing value [Pa]
  double analytic_cohesion = 0.0;
  /// the footing's analytic value at the residual friction angle of a
  /// softening Mohr-Coulomb material [Pa], 0: no softening
  double analytic_residual = 0.0;
  unsigned int steps = 0, newton_iterations = 0;
  double wall_time = 0.0; ///< [s] (over all invocations of a restarted run)
  WallSplit split;        ///< rank 0's split of wall_time (DEM: max over ranks)
  bool stopped = false; ///< stopped by Output/Stop after steps (continue with --restart)
};

/// Run the problem described by `p` on `comm` with the continuum points of
/// subsection Material (Fidelity material); `used_prm` is the complete
/// parameter text written to used.prm. Throws std::runtime_error on a mesh
/// or solver failure.
Fe2Result
run_fe2_continuum(const Fe2Parameters &p, MPI_Comm comm, const std::string &used_prm);

/// The run loop with `driver` supplying the points (nullptr: continuum).
template <int dim>
Fe2Result run_fe2_with(const Fe2Parameters &p,
                       MPI_Comm comm,
                       const std::string &used_prm,
                       Fe2Driver<dim> *driver);

/// Run `p` at its Coupling/Fidelity (material, continuum, adaptive, full).
Fe2Result run_fe2(const Fe2Parameters &p, MPI_Comm comm, const std::string &used_prm);
} // namespace coupling
