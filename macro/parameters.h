// Parameters of the macro boundary-value problem (.prm subsections `Macro`,
// `Loading`, `Output`); `Material` is MaterialParameters
// (macro/materials/material_parameters.h). One struct per subsection with
// declare_parameters / parse_parameters (deal.II step-44 style); every entry
// is documented with its unit and range in `fe2 --help`.
#pragma once

#include "macro/solver_choices.h"

#include <deal.II/base/parameter_handler.h>
#include <string>

namespace macro
{
/// Macro/Geometry.
enum class Geometry
{
  footing, ///< half domain with a rigid strip footing (x = 0 symmetry)
  slope    ///< plane-strain slope or vertical cut, crest at y = 0
};

/// Loading/Type: what a run's stage applies.
enum class LoadingType
{
  settlement,         ///< the footing pushed down to Maximum settlement
  gravity_increase,   ///< gravity multiplied up to Maximum gravity factor
  strength_reduction, ///< factor of safety by bisection on c/F, tan(phi)/F
  suction_change      ///< gravity to 1, then the suction field changes
};

/// Loading/Suction distribution: the initial suction field.
enum class SuctionDistribution
{
  uniform,    ///< Suction everywhere
  hydrostatic ///< rho_w g (y - y_w) above the water table, capped
};

/// Loading/Suction change: what a suction-change stage does to the field.
enum class SuctionChange
{
  uniform,      ///< from the initial field to Final suction everywhere
  water_table,  ///< the table of the hydrostatic field moves
  wetting_front ///< a horizontal front descends, Final suction above it
};

/// Loading/Suction path of a uniform suction change.
enum class SuctionPath
{
  linear,   ///< s0 + lambda (s1 - s0)
  geometric ///< s0^(1 - lambda) s1^lambda
};

/// The .prm names of the choices above ("footing", "gravity increase",
/// "water table", ...): for output labels and messages.
std::string to_string(Geometry g);
std::string to_string(LoadingType t);
std::string to_string(SuctionChange c);

/// Subsection `Macro`: geometry, mesh, finite element, solvers.
struct MacroParameters
{
  unsigned int dimension = 2; ///< 2 (plane strain) or 3
  Geometry geometry      = Geometry::footing;
  std::string mesh_file;       ///< optional mesh (.msh, .ucd, .inp); empty: generated
  double width         = 10.0; ///< [m] footing: half domain; slope: domain
  double depth         = 6.0;  ///< [m] footing: depth below the surface
  double length        = 1.0;  ///< [m] 3D extent in z
  double footing_width = 2.0;  ///< B [m] (half of it is modelled, x = 0 symmetry)
  bool rough_footing   = true;
  unsigned int cells_under_footing = 4, cells_beside_footing = 10, cells_in_depth = 8,
               cells_in_length   = 2;
  double slope_height            = 5.0;  ///< H [m]
  double slope_angle             = 90.0; ///< [deg], 90: vertical cut
  double toe_distance            = 10.0; ///< [m] from x = 0 to the toe
  double depth_below_toe         = 5.0;  ///< [m]
  double cell_size               = 1.0;  ///< [m] slope mesh
  unsigned int refinements       = 0;
  unsigned int fe_degree         = 2;
  bool b_bar                     = false; ///< B-bar strain (volumetric projection)
  bool reduced_integration       = false; ///< Quadrature = reduced (QGauss(k))
  LinearSolver linear_solver     = LinearSolver::direct;
  double linear_tolerance        = 1e-10;
  unsigned int threads_per_rank  = 1; ///< threads running the points of a rank
  double newton_tolerance        = 1e-8;
  double newton_noise_tolerance  = 0.0; ///< accept a stagnating |r| below this (0: off)
  double newton_stagnation_ratio = 0.5; ///< stagnating: |r_k| > this |r_{k-1}|
  unsigned int newton_patience   = 0;   ///< see SolverSettings::newton_patience
  unsigned int max_newton_iterations  = 15;
  bool line_search                    = true;
  SolutionStrategy solution_strategy  = SolutionStrategy::newton;
  double impl_ex_tolerance            = 0.0; ///< see SolverSettings::impl_ex_tolerance
  unsigned int impl_ex_iterations     = 1;   ///< see SolverSettings::impl_ex_iterations
  unsigned int impl_ex_acceleration   = 0;   ///< see SolverSettings::impl_ex_acceleration
  unsigned int explicit_substeps      = 50;  ///< see ExplicitSettings::substeps
  double explicit_mass_safety         = 2.0; ///< see ExplicitSettings::mass_safety
  double explicit_damping             = 0.8; ///< see ExplicitSettings::damping
  double explicit_tolerance           = 0.0; ///< see ExplicitSettings::tolerance
  unsigned int explicit_hold_substeps = 1000; ///< see ExplicitSettings::hold_substeps
  double explicit_motion_tolerance    = 0.0;  ///< see ExplicitSettings::motion_tolerance

  static void declare_parameters(dealii::ParameterHandler &prm);
  void parse_parameters(dealii::ParameterHandler &prm);
};

/// Subsection `Loading`: what is applied and how the load steps are chosen.
struct LoadingParameters
{
  LoadingType type      = LoadingType::settlement;
  bool self_weight      = false; ///< gravity acts (footing: geostatic initial state)
  double gravity        = 9.81;  ///< [m/s^2]
  double surcharge      = 0.0; ///< [Pa] pressure on the free ground surface (settlement)
  double max_settlement = 0.1; ///< [m]
  double max_gravity_factor = 5.0;                         ///< [-] gravity increase
  double fs_low = 0.5, fs_high = 3.0, fs_tolerance = 0.01; ///< [-] strength reduction
  SuctionDistribution suction_distribution = SuctionDistribution::uniform;
  double suction                           = 0.0; ///< [Pa] uniform value
  double water_table_depth                 = 1.0; ///< [m] below y = 0 (hydrostatic)
  double suction_cap = 1e5; ///< [Pa] hydrostatic suction is capped here
  /// Type = suction change: what the stage does to the suction field
  /// (uniform | water table | wetting front), see suction_change_at().
  SuctionChange suction_change = SuctionChange::uniform;
  double final_suction         = 0.0; ///< [Pa] uniform: s_1; wetting front: above it
  /// uniform change: linear, s0 + lambda (s1 - s0), or geometric, s0^(1-lambda) s1^lambda
  SuctionPath suction_path       = SuctionPath::linear;
  double final_water_table_depth = 0.0; ///< [m] water table: depth at the end
  double final_front_depth       = 1.0; ///< [m] wetting front: depth at the end
  double initial_step = 0.02, min_step = 1e-4, max_step = 0.1, growth = 1.5;
  unsigned int fast_iterations = 6;
  double max_new_failure_share = 0.05;
  double plateau_ratio         = 0.005;
  double peak_window           = 0.0;  ///< see StepControl::peak_window [m]
  bool stop_at_peak            = true; ///< footing: stop at the peak load
  /// failure read from the curve (macro/limit_detection.h, LimitCriteria)
  double limit_drop        = 0.02;
  double plateau_tolerance = 0.01;
  double plateau_window    = 0.02; ///< [m] of settlement
  double collapse_ratio    = 50.0;
  unsigned int max_steps   = 400;

  static void declare_parameters(dealii::ParameterHandler &prm);
  void parse_parameters(dealii::ParameterHandler &prm);
  /// Suction [Pa] at height y [m] (ground surface or crest at y = 0).
  double suction_at(double y, double water_density) const;
  /// Type = suction change: the suction [Pa] at height y [m] at the stage's
  /// load factor lambda in [0, 1] (lambda = 0: suction_at(y)):
  /// uniform: (1 - lambda) suction_at(y) + lambda Final suction (Suction
  /// path = geometric: Suction^(1 - lambda) Final suction^lambda);
  /// water table: the hydrostatic field with the table at depth
  /// (1 - lambda) Water table depth + lambda Final water table depth;
  /// wetting front: Final suction above the depth lambda Final front depth
  /// (below y = 0), suction_at(y) below it.
  double suction_change_at(double y, double lambda, double water_density) const;
};

/// Subsection `Output`.
struct OutputParameters
{
  std::string directory = "out/fe2";
  unsigned int every =
      5; ///< write fields every n converged steps (and the last); 0: last only
  bool write_fields = true;

  static void declare_parameters(dealii::ParameterHandler &prm);
  void parse_parameters(dealii::ParameterHandler &prm);
};
} // namespace macro
