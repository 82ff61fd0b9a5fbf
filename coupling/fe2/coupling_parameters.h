// The fe2 entries of subsection `Coupling` beyond the DEM point control of
// coupling/point/dem_parameters.h: fidelity, adaptive switching, the initial state
// of the cells, partition weights, the DEM calibration of the continuum
// surrogate. Documented in docs/fe2.md (§DEM runs) and `fe2 --help`.
#pragma once

#include <deal.II/base/parameter_handler.h>
#include <string>
#include <vector>

namespace coupling
{
/// What sits at the Gauss points of an fe2 run.
enum class Fidelity
{
  material,  ///< the continuum of subsection Material as given (no DEM)
  continuum, ///< Mohr-Coulomb calibrated from DEM cells, then the continuum run
  adaptive,  ///< DEM where utilisation or strain since the last DEM update is large
  full       ///< DEM at every point in every Newton iteration
};

/// Coupling/Initial state: the initial total stress of the cells.
enum class InitialState
{
  geostatic, ///< sigma_v under self weight, K0 sigma_v horizontally
  uniform    ///< isotropic Uniform initial pressure
};

/// Coupling/Calibration test of the continuum fidelity.
enum class CalibrationTestChoice
{
  automatic,   ///< "auto": plane strain in 2D, triaxial in 3D
  triaxial,    ///< "triaxial"
  plane_strain ///< "plane strain"
};

struct Fe2DemOptions
{
  Fidelity fidelity           = Fidelity::material;
  double adaptive_utilisation = 0.8;  ///< DEM when the committed utilisation > this [-]
  double adaptive_strain      = 1e-3; ///< or |eps - eps_DEM| > this [-]
  InitialState initial_state  = InitialState::geostatic;
  double uniform_pressure     = 50e3; ///< uniform: isotropic total stress [Pa]
  double k0 = 0.0; ///< geostatic K0; 0: 1 - sin(Coupling/Envelope friction angle)
  double minimum_stress          = 2e3;   ///< floor of each initial normal stress [Pa]
  double stress_bin              = 2e3;   ///< initial stresses rounded to this [Pa]
  double suction_bin             = 1e3;   ///< suctions rounded to this [Pa]
  double minimum_suction         = 1e2;   ///< below: a dry cell [Pa]
  unsigned int repartition_every = 0;     ///< steps between cost repartitions; 0: never
  bool repartition_by_steps      = false; ///< weights: DEM steps (true) or DEM time
  double repartition_threshold =
      0.0; ///< weight imbalance that triggers it; 0: p4est's granularity
  bool print_newton = false; ///< residual of every Newton iteration on stdout
  std::vector<double> calibration_pressures = {20e3, 40e3, 80e3}; ///< [Pa]
  double calibration_strain                 = 0.1;  ///< triaxial target strain [-]
  double calibration_inertial               = 5e-4; ///< inertial number [-]
  /// auto | triaxial | plane strain (auto: plane strain in 2D, triaxial in 3D)
  CalibrationTestChoice calibration_test = CalibrationTestChoice::automatic;
  /// continuum: kappa_r of the softening from the peak to the residual
  /// envelope (Material/Softening plastic strain); 0: peak envelope only
  double calibration_softening = 0.0;
  /// continuum: E and nu from the tests' secant stiffness at half the peak
  /// (mean over the Calibration pressures) instead of Material's
  bool calibration_stiffness = false;
  /// full / adaptive: the dry envelope of the utilisation, the failed share
  /// and the adaptive switch, and the friction angle of the analytic
  /// reference. true (Coupling/Envelope = calibrated): the cells' own peak and
  /// residual envelopes from the Calibration tests (residual once a point has
  /// reached its peak); false (hand-set): Coupling/Envelope friction angle, Envelope
  /// cohesion.
  bool calibrated_envelope = true;

  /// Declare the entries (in subsection `Coupling`).
  static void declare_parameters(dealii::ParameterHandler &prm);
  /// Read them; throws std::invalid_argument naming the entry.
  void parse_parameters(dealii::ParameterHandler &prm);
};

Fidelity fidelity(const std::string &name);
std::string to_string(Fidelity f);
} // namespace coupling
