// Failure read from a run's curve: the capacity of a footing (the peak of its
// load-settlement curve, or the plateau where the curve levels off) and the
// collapse of a slope (the gravity factor where the displacement grows without
// bound). Pure functions of the curve, independent of the solution strategy
// that produced it, so that every run (Newton, IMPL-EX, explicit dynamics,
// continuum or DEM points) is judged by the same rule. docs/fe2.md, "Failure
// detection".
#pragma once

#include <string>
#include <vector>

namespace macro
{
/// What a curve shows.
enum class LimitKind
{
  none,    ///< still rising (or too short to tell): no limit reached
  peak,    ///< a largest load followed by a fall of more than the drop tolerance
  plateau, ///< levels off within the plateau tolerance over the plateau window
  collapse ///< slope: the displacement rate grew beyond the collapse ratio
};

/// "none", "peak", "plateau", "collapse".
std::string to_string(LimitKind kind);

/// The rule: tolerances of the detection (Loading subsection of fe2).
struct LimitCriteria
{
  /// peak: the load falls below (1 - drop) times its largest value after it [-]
  double drop = 0.02;
  /// plateau: over the last `window` of the abscissa the load stays within
  /// +-tolerance of its mean (relative) [-]
  double plateau_tolerance = 0.01;
  /// plateau window in the abscissa (settlement [m]); <= 0: no plateau test
  double window = 0.0;
  /// collapse: the rate d u / d lambda exceeds this many times its initial value
  double collapse_ratio = 50.0;
};

/// What was found.
struct LimitFinding
{
  LimitKind kind = LimitKind::none;
  double value   = 0.0; ///< the capacity: peak or plateau load; collapse: lambda
  double at      = 0.0; ///< abscissa of the peak (settlement [m]) or lambda
  /// peak: mean load over the last window when the curve levels off after
  /// its peak (a residual plateau); otherwise 0
  double residual = 0.0;
  double end      = 0.0;   ///< last abscissa of the curve
  std::string description; ///< one sentence for the user
};

/// Capacity from a load-settlement curve: abscissae `x` (increasing, e.g.
/// settlement [m]) and loads `q` (e.g. footing pressure [Pa]), equal sizes.
/// A peak (largest q, later fall below (1 - drop) q_max) wins over a plateau;
/// after a peak, `residual` is the mean over the last window when that window
/// levels off. `out_of_balance` (optional, one per row: the step's
/// out-of-balance force / load scale, curve.csv residual_ratio) widens the
/// drop: row k counts as fallen below the peak row p only when
/// q_k < (1 - drop - max(e_p, e_k)) q_max, so that the scatter of steps left
/// out of balance (IMPL-EX without a converged corrector) is not read as a
/// peak. Throws std::invalid_argument on unequal sizes.
LimitFinding find_footing_limit(const std::vector<double> &x,
                                const std::vector<double> &q,
                                const LimitCriteria &criteria,
                                const std::vector<double> &out_of_balance = {});

/// Collapse from a load-displacement curve: load factors `lambda`
/// (increasing) and a displacement measure `u` (e.g. the largest
/// displacement [m]). Collapse is the first lambda at which the secant rate
/// (u_k - u_{k-1}) / (lambda_k - lambda_{k-1}) exceeds collapse_ratio times
/// the rate of the first step; `value` and `at` are the previous lambda (the
/// last state that still stood).
LimitFinding find_collapse(const std::vector<double> &lambda,
                           const std::vector<double> &u,
                           const LimitCriteria &criteria);
} // namespace macro
