// The `rve` application: one loading path (isotropic, triaxial, simple shear)
// or a calibration (dry triaxial tests at several confining pressures and a
// Mohr-Coulomb fit) on a periodic DEM cell. Documented in docs/rve.md.
#pragma once

#include "micro/dry.h"
#include "micro/tensor.h"

#include <deal.II/base/parameter_handler.h>
#include <string>
#include <utility>
#include <vector>

namespace coupling
{
/// Declare every entry of an rve parameter file (subsections Packing,
/// Material, Loading, Control, Output).
void declare_rve_parameters(dealii::ParameterHandler &prm);

/// Run what `prm` (already read and checked) describes. Output files are
/// kept in memory and written under hidden temporary names, renamed at the
/// end; on failure none of them is left. A loading path of a periodic cell
/// writes checkpoint.h5 every Output/Checkpoint interval DEM steps (removed
/// at the end); `restart_dir` non-empty: continue from its checkpoint.h5
/// (the run then ends as the uninterrupted one). Throws InputError for
/// inconsistent input found before the run (a bad checkpoint too),
/// std::runtime_error when the run fails.
void run_rve(const dealii::ParameterHandler &prm, const std::string &restart_dir = "");

/// Read and validate every setting of `prm` as run_rve does (including the
/// capillary subsection), without running or writing anything. Throws
/// InputError naming the entry on inconsistent input.
void check_rve(const dealii::ParameterHandler &prm);

/// A Mohr-Coulomb envelope fitted to limit states. Triaxial compression:
/// q = M (p + c cot phi) through (p_k, q_k), M = 6 sin phi / (3 - sin phi).
/// Plane strain (the in-plane Mohr circles): t = s sin phi + c cos phi through
/// (s_k, t_k), s = (s1 + s3)/2, t = (s1 - s3)/2.
struct MohrCoulombFit
{
  double friction_angle = 0; ///< phi [deg]
  double cohesion       = 0; ///< c [Pa]
  double slope          = 0; ///< M (triaxial) or sin phi (plane strain) [-]
  double intercept      = 0; ///< q (triaxial) or t (plane strain) at p = s = 0 [Pa]
  double rms_residual   = 0; ///< root mean square of q - fit or t - fit [Pa]
};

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
/// The loading path of a calibration test.
LoadingPath calibration_path(CalibrationTest t);

/// "total" | "contact" (Control/Servo stress) to the enum; throws
/// std::invalid_argument.
micro::ServoStress servo_stress(const std::string &name);
/// The enum's name as in the parameter files.
std::string to_string(micro::ServoStress s);

/// Least-squares line through (p, q) mapped to phi and c (docs/physics.md §1).
/// Throws std::invalid_argument for fewer than 2 points or equal pressures.
MohrCoulombFit fit_mohr_coulomb(const std::vector<double> &p,
                                const std::vector<double> &q);

/// Least-squares line t = s sin phi + c cos phi through the in-plane limit
/// states (s_k, t_k) (plane strain). Throws std::invalid_argument for fewer
/// than 2 points, equal s, or a slope outside [0, 1).
MohrCoulombFit fit_mohr_coulomb_plane(const std::vector<double> &s,
                                      const std::vector<double> &t);

/// Secant elastic constants of one calibration test at half its peak.
struct SecantStiffness
{
  double youngs_modulus = 0; ///< E_50 [Pa]
  double poisson_ratio  = 0; ///< nu_50 [-]
};

/// E_50 and nu_50 of one strain-controlled test along y, from its rows of
/// strain (since the start of shearing) and stress, both compression
/// positive, the first row at the start: read where the deviator
/// sigma_yy - sigma_xx first reaches half its largest rise over the path
/// (linear between the two rows around it), as isotropic linear elasticity
/// would give them. Triaxial (sigma_xx = sigma_zz held): E = d sigma_yy /
/// eps_yy, nu = -eps_xx / eps_yy. Plane strain (sigma_xx held, eps_zz = 0):
/// nu = d sigma_zz / d sigma_yy, E = (1 - nu^2) d sigma_yy / eps_yy. Throws
/// std::invalid_argument when the rows are fewer than 2, of different counts,
/// or the deviator never rises.
SecantStiffness secant_stiffness(const std::vector<micro::Mat3> &strain,
                                 const std::vector<micro::Mat3> &stress,
                                 CalibrationTest test);

/// Mean E and nu of `secants` (one per test); zeros for none.
SecantStiffness mean_secant(const std::vector<SecantStiffness> &secants);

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

/// Mobilised friction angle asin((s1 - s3)/(s1 + s3)) of a compression
/// positive stress [deg] (0 if s1 + s3 <= 0).
double mobilised_friction_angle(const micro::Mat3 &sigma);

/// In-plane (x, y) Mohr circle of a stress: centre s and radius t (compression
/// positive: t / s is the mobilised in-plane sin(phi)).
std::pair<double, double> inplane_circle(const micro::Mat3 &sigma);

} // namespace coupling
