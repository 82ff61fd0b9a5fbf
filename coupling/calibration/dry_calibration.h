// The dry calibration of a Mohr-Coulomb continuum from DEM cells: a test per
// confining pressure from the same cell, the fits through their peaks and
// residual states, and their secant stiffness (rve's Loading/Path =
// calibration, fe2's Coupling/Fidelity = continuum).
#pragma once

#include "coupling/calibration/history.h"
#include "coupling/calibration/loading_path.h"
#include "coupling/calibration/mohr_coulomb_fit.h"
#include "coupling/calibration/secant_stiffness.h"
#include "micro/cell.h"

#include <vector>

namespace coupling
{
/// The two envelopes of a dry calibration, and the tests' secant stiffness.
struct DryCalibration
{
  MohrCoulombFit peak;     ///< through the peak state of each test
  MohrCoulombFit residual; ///< through the mean state of each test's last 10 % of rows
  std::vector<SecantStiffness> stiffness; ///< per confining pressure, in order
};

/// rve's calibration path without files: for each confining pressure a copy
/// of `cell` is consolidated isotropically (servo gain 0.05, tolerance 1 %)
/// and sheared (triaxial compression or plane strain, `test`) to
/// `target_strain` at the inertial number `inertial`; fit_mohr_coulomb of the
/// (p, q) or fit_mohr_coulomb_plane of the (s, t) of the peaks and of the
/// residual states (the rows' mean over the last 10 % of each path). Throws
/// std::runtime_error when a test does not finish. S: a contact scene
/// (coupling/point/scenes.h).
template <typename S>
DryCalibration calibrate_dry(const micro::Cell<S> &cell,
                             const std::vector<double> &pressures,
                             double inertial,
                             double target_strain,
                             CalibrationTest test);

/// The fit of `test` through one state of each of its paths: the peak (the
/// largest q, triaxial; the largest in-plane radius t, plane strain) or, with
/// `residual`, the mean of the path's last rows.
MohrCoulombFit fit_states(const std::vector<PathSummary> &paths,
                          CalibrationTest test,
                          bool residual = false);

/// secant_stiffness of a path's rows.
SecantStiffness secant_of(const std::vector<Row> &rows, CalibrationTest test);
} // namespace coupling
