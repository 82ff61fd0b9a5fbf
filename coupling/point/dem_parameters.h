// Parameters of the DEM material points of an FE² run, as deal.II
// ParameterHandler subsections:
//   `Micro`    the DEM cell: where the template packing comes from, its size,
//              the contact and damping laws, density, time-step safety, and
//              the random rotation that makes cells differ;
//   `Coupling` how a Gauss point drives its cell: strain-rate / inertial
//              number bound, equilibrium tolerance, relaxation budget, tangent
//              type, perturbation size, Mohr-Coulomb envelope for the
//              utilisation, initial-state preparation tolerances.
// Units SI; angles in degrees in the .prm, radians inside (DemControl).
// Documentation of every entry: `rve --help` / `fe2 --help` once declared
// there, and docs/coupling.md.
#pragma once

#include "coupling/point/scenes.h"

#include <cstdint>
#include <deal.II/base/parameter_handler.h>
#include <micro/dry.h>
#include <micro/packing.h>
#include <micro/relaxation.h>
#include <string>

namespace coupling
{
/// Which tangent DemMaterialPoint::trial returns (docs/coupling.md §Tangents).
enum class TangentType
{
  micromechanical, ///< affine (Voigt) contact stiffness: an upper bound
  numerical,       ///< 6 (forward) or 12 (central) strain perturbations of the trial cell
  secant,          ///< micromechanical scaled by the secant ratio of the committed step
  algorithmic      ///< forward differences of the step's increment replayed from the
                   ///< committed cell: the Jacobian of the trial itself
};

/// Where and how often the tangent is evaluated (docs/coupling.md §Tangents).
enum class TangentUpdate
{
  iteration, ///< at the trial cell, in every trial (every Newton iteration)
  step       ///< at the committed (relaxed) cell, once per load step, reused
};

/// Finite-difference scheme of the numerical tangent.
enum class PerturbationScheme
{
  forward, ///< (sigma(eps + h) - sigma(eps)) / h, 6 perturbed runs
  central  ///< (sigma(eps + h) - sigma(eps - h)) / 2h, 12 perturbed runs
};

/// How a cell is relaxed to equilibrium after its strain increment
/// (docs/coupling.md §Relaxation).
enum class RelaxationMethod
{
  damping, ///< leapfrog steps with the cell's local damping alone
  fire     ///< the same steps plus FIRE (micro::Cell::relax_fire)
};

/// Random rotation of the prepared template cell, so that cells differ.
enum class RotationMode
{
  none,    ///< every point gets the template as is
  random,  ///< uniform random rotation (only for isotropic initial states)
  vertical ///< random rotation about the vertical axis (keeps a K0 state)
};

/// How a Gauss point drives its DEM cell (subsection `Coupling`).
struct DemControl
{
  double max_inertial_number  = 1e-3; ///< I = rate d sqrt(rho/p) bound [-]
  double max_strain_rate      = 0.0;  ///< extra cap on |D| [1/s]; <= 0: none
  double reference_pressure   = 1e3;  ///< floor of p in the rate bound [Pa]
  double unbalanced_tolerance = 1e-4; ///< equilibrium: unbalanced force ratio < it [-]
  std::uint64_t max_relaxation_steps = 50000; ///< per relaxation [-]
  std::uint64_t check_interval       = 25;    ///< steps between equilibrium checks [-]
  bool require_equilibrium    = false; ///< no equilibrium -> ok = false (cut the step)
  RelaxationMethod relaxation = RelaxationMethod::damping; ///< after the increment
  micro::FireParameters fire; ///< of RelaxationMethod::fire (Bitzek et al. 2006)
  /// A trial starts from the previous trial of the same step (since the last
  /// commit or revert) instead of the committed cell when its strain is the
  /// nearer of the two (Frobenius norm); false: always from the committed cell.
  bool reuse_trials         = false;
  TangentType tangent       = TangentType::micromechanical;
  PerturbationScheme scheme = PerturbationScheme::central;
  double perturbation = 1e-5; ///< strain perturbation h of the numerical tangent [-]
  /// Algorithmic tangent: h = max(perturbation, this |d_eps|) [-] (|d_eps|:
  /// Frobenius norm of the trial's increment since the commit).
  double algorithmic_perturbation = 1e-2;
  /// Set by a 2D (plane-strain) driver: the algorithmic tangent perturbs
  /// only xx, yy, zz, xy (the out-of-plane shears never change); xz, yz
  /// columns are the scaled micromechanical ones. Not a .prm entry.
  bool plane_strain            = false;
  TangentUpdate tangent_update = TangentUpdate::iteration;
  /// Unbalanced force tolerance of the numerical tangent's perturbed runs
  /// [-]; 0: unbalanced_tolerance.
  double tangent_tolerance = 0.0;
  /// Factor on the micromechanical (affine) tangent, and on the secant one
  /// [-] (1: the affine bound as derived; < 1: a fixed softening).
  double tangent_scale  = 1.0;
  double friction_angle = 0.5235987755982988; ///< dry envelope phi [rad]
  double cohesion       = 0.0;                ///< dry envelope c [Pa]
  /// Residual envelope of a point past its peak (one that has reached the
  /// peak envelope once) [rad], [Pa]; 0: the peak envelope throughout. Set
  /// by the fe2 DEM driver from the cells' calibration (Coupling/Envelope).
  double residual_friction_angle = 0.0;
  double residual_cohesion       = 0.0;
  double tangent_floor           = 1e-3; ///< isotropic floor, fraction of the initial
                                         ///< affine bulk/shear moduli [-]
  /// A committed cell without contacts returns the isotropic part of the
  /// last committed tangent it had with contacts (x tangent_scale) instead
  /// of the floor (Coupling/Tangent without contacts = last). For IMPL-EX,
  /// whose matrix is the committed one: a floor there puts a huge strain on
  /// the point in the next solve.
  bool contactless_last_tangent = false;
  double stress_tolerance       = 1e-2; ///< preparation: |sigma - target| / |target| [-]
  std::uint64_t max_preparation_steps = 500000; ///< preparation budget [-]

  /// Throws std::invalid_argument naming the entry and its allowed range.
  void validate() const;
};

/// Packing source (rve `Packing/Packing source`, fe2 `Micro/Packing source`).
enum class PackingSource
{
  generate, ///< micro's packing generator with the packing entries
  file      ///< an HDF5 packing (rve only: Packing/File)
};

/// The defaults of the DEM cell's entries that differ between the two
/// programs (a standalone rve cell is larger than a cell at a Gauss point);
/// names, units, ranges and documentation are the same in both
/// (docs/architecture.md, "One vocabulary").
struct CellEntryDefaults
{
  const char *n_spheres;        ///< Number of spheres [-]
  const char *size_ratio;       ///< Size ratio [-]
  const char *packing_pressure; ///< Packing pressure [Pa]
  const char *friction_angle;   ///< Inter-particle friction angle [deg]
  bool file_source;             ///< Packing source may be `file`

  /// rve: 1000 spheres, ratio 3, 100 kPa, 26.565 deg, generate|file.
  static CellEntryDefaults rve();
  /// fe2: 200 spheres, ratio 2, 50 kPa, atan(0.5) deg (mu = 0.5 exactly),
  /// generate only.
  static CellEntryDefaults fe2();
};

/// The DEM cell of every Gauss point (subsection `Micro`).
struct MicroParameters
{
  PackingSource packing_source = PackingSource::generate; ///< only generate for now
  micro::PackingParameters packing;     ///< generator: N, D50, ratio, seed, p, n
  micro::LinearContact::Params contact; ///< E or kn, ks/kn, friction
  micro::LocalDamping::Params damping;  ///< local damping coefficient
  micro::CellParameters cell;           ///< density, time-step safety
  ExtraEffects effects; ///< extra contact effects (coupling/point/scenes.h)
  RotationMode rotation       = RotationMode::none;
  std::uint64_t rotation_seed = 1; ///< seed of the per-point rotations [-]
  unsigned int vertical_axis  = 1; ///< 0 x, 1 y, 2 z: the axis of a K0 state

  /// The defaults of subsection `Micro` (200 spheres, ratio 2, 50 kPa, ...).
  MicroParameters();
  void validate() const;
};

/// Declare, in the current subsection, the entries of the DEM cell's contact
/// and damping laws that rve (subsection `Material`) and fe2 (subsection
/// `Micro`) share: `Young modulus` [Pa], `Stiffness ratio` [-], `Damping`
/// [-], with one default, range and documentation (the cell's vocabulary:
/// docs/architecture.md). The friction: declare_friction_entries.
void declare_contact_entries(dealii::ParameterHandler &prm);

/// Declare, in the current subsection (rve `Packing`, fe2 `Micro`), the
/// packing generator's entries: `Packing source`, `Number of spheres`, `D50`
/// [m], `Size ratio`, `Seed`, `Packing pressure` [Pa], `Target porosity`,
/// `Initial solid fraction`.
void declare_packing_entries(dealii::ParameterHandler &prm, const CellEntryDefaults &d);
/// Read them (prm in the subsection of the declaration) into `p`; returns
/// the packing source.
PackingSource parse_packing_entries(dealii::ParameterHandler &prm,
                                    micro::PackingParameters &p);

/// Declare, in the current subsection (rve `Material`, fe2 `Micro`), the
/// solid density: `Density` [kg/m^3] and `Density scaling` [-] (the cell's
/// masses use their product).
void declare_density_entries(dealii::ParameterHandler &prm);
/// The solid density of the cell [kg/m^3]: Density x Density scaling.
/// `nominal` (optional) receives Density alone.
double parse_density_entries(dealii::ParameterHandler &prm, double *nominal = nullptr);

/// Declare, in the current subsection (rve `Control`, fe2 `Micro`), `Time
/// step safety` [-]: the time step as a fraction of min sqrt(m/kn).
void declare_time_step_entries(dealii::ParameterHandler &prm);

/// Declare, in the current subsection (rve `Material`, fe2 `Micro`), the
/// grains' friction: `Inter-particle friction angle` phi_mu [deg], mu =
/// tan(phi_mu), the entry of both programs; and the deprecated
/// `Inter-particle friction coefficient` mu [-] (default empty: from the
/// angle), read as given when set.
void declare_friction_entries(dealii::ParameterHandler &prm, const CellEntryDefaults &d);
/// The inter-particle friction coefficient mu of the entries above (prm in
/// their subsection, named `subsection` in messages): the coefficient when
/// it is set (a deprecation warning on stderr, once per process), else
/// tan(angle). Both set (the angle not at its default) is an
/// std::invalid_argument naming both entries.
double parse_friction_entries(dealii::ParameterHandler &prm,
                              const std::string &subsection,
                              const CellEntryDefaults &d);

/// Declare subsection `Coupling` (entries, defaults, Patterns, documentation).
void declare_coupling_parameters(dealii::ParameterHandler &prm);
/// Read subsection `Coupling`; throws std::invalid_argument on values the
/// Patterns cannot check.
DemControl parse_coupling_parameters(dealii::ParameterHandler &prm);

/// Declare subsection `Micro`.
void declare_micro_parameters(dealii::ParameterHandler &prm);
/// Read subsection `Micro`.
MicroParameters parse_micro_parameters(dealii::ParameterHandler &prm);

/// Parse names used by the entries ("micromechanical" -> TangentType ...);
/// throw std::invalid_argument naming the allowed values.
TangentType tangent_type(const std::string &name);
TangentUpdate tangent_update(const std::string &name);
PerturbationScheme perturbation_scheme(const std::string &name);
RotationMode rotation_mode(const std::string &name);
RelaxationMethod relaxation_method(const std::string &name);
PackingSource packing_source(const std::string &name);
std::string to_string(TangentType t);

} // namespace coupling
