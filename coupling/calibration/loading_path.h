// The strain- and stress-controlled paths a periodic DEM cell can be run along
// (rve's Loading/Path) and the test whose peaks a calibration fits
// (Loading/Calibration test of rve, Coupling/Calibration test of fe2), with
// their names in the parameter files.
#pragma once

#include <string>

namespace coupling
{
/// Loading/Path of rve: parsed once from its selection.
enum class LoadingPath
{
  isotropic,    ///< eps_xx = eps_yy = eps_zz rate imposed
  triaxial,     ///< sigma_xx = sigma_zz held, eps_yy rate imposed
  plane_strain, ///< sigma_xx held, eps_zz = 0, eps_yy rate imposed
  simple_shear, ///< dv_x/dy imposed, sigma_yy = sigma_zz held
  calibration,  ///< the Calibration test at each Calibration pressure
  suction       ///< the Suction path at the held isotropic stress
};

/// "isotropic" | "triaxial" | "plane strain" | "simple shear" |
/// "calibration" | "suction" to the enum; throws std::invalid_argument.
LoadingPath loading_path(const std::string &name);
/// The enum's name as in the parameter files.
std::string loading_path_name(LoadingPath p);
/// The names of every loading path joined by '|' (its Selection pattern).
std::string loading_path_names();

/// The test whose peaks a calibration fits.
enum class CalibrationTest
{
  triaxial,    ///< sigma_xx = sigma_zz held, eps_yy imposed: (p, q) at the peak of q
  plane_strain ///< sigma_xx held, eps_zz = 0, eps_yy imposed: (s, t) at the peak of t
};

/// "triaxial" | "plane strain" to the enum; throws std::invalid_argument.
CalibrationTest calibration_test(const std::string &name);
/// The enum's name as in the parameter files.
std::string calibration_test_name(CalibrationTest t);
/// The names of every calibration test joined by '|' (its Selection pattern).
std::string calibration_test_names();
/// The loading path of a calibration test.
LoadingPath calibration_path(CalibrationTest t);
} // namespace coupling
