// The DEM runs of fe2 (Coupling/Fidelity = full | adaptive | continuum):
// every Gauss point a periodic DEM cell (dry, or wet at its point's suction),
// prepared to its point's initial stress ("prepare once, copy": points with
// equal rounded states share one preparation), the cost of every cell
// measured, the rank imbalance reported per step, optional repartitioning of
// the mesh by measured cost; adaptive points run DEM only where the
// effective-stress Mohr-Coulomb utilisation or the strain since the last DEM
// update is large. `continuum` calibrates the Mohr-Coulomb surrogate from DEM
// cells and runs the continuum. docs/fe2.md §DEM runs.
#pragma once

#include "coupling/calibration/secant_stiffness.h"
#include "coupling/fe2/driver.h"
#include "coupling/fe2/run_loop.h"
#include "coupling/point/dem_material_point.h"

#include <memory>

namespace coupling
{
/// A DEM point that runs its cell only when needed (Fidelity adaptive):
/// trial(eps) runs the cell when this is the first trial, when the committed
/// effective-stress utilisation exceeds `utilisation`, or when |eps -
/// eps_DEM|_F exceeds `strain_bound` (eps_DEM: the strain of the last DEM
/// commit); otherwise it returns the linearised update sigma_DEM + C_DEM :
/// (eps - eps_DEM) with the tangent C_DEM of the last DEM commit. Once the
/// cell has run in a step it runs for every later trial of that step (until
/// commit or revert), so a Newton iteration never switches back.
template <typename Scene>
class AdaptivePoint : public DemPoint
{
 public:
  AdaptivePoint(DemMaterialPoint<Scene> point, double utilisation, double strain_bound);
  macro::MaterialResponse trial(const macro::Strain3 &strain) override;
  void commit() override;
  void revert() override;
  macro::MaterialState state() const override;
  /// The DEM point's record, then the linearised state (docs/fe2.md).
  void save(std::vector<double> &data) const override;
  void load(const std::vector<double> &data) override;
  std::unique_ptr<macro::MaterialPoint> clone() const override;
  void output_fields(std::vector<double> &values) const override;
  /// The cell's record at its last DEM update.
  void record(PointRecord &r) const override { dem_.record(r); }
  const PointCost &dem_cost() const override { return dem_.dem_cost(); }
  bool wet() const override { return dem_.wet(); }
  /// The cell's S_r at its last DEM update (its unit weight follows it).
  double degree_of_saturation() const override { return dem_.degree_of_saturation(); }
  macro::MaterialState cell_state() const override { return dem_.state(); }
  /// The cell at its last DEM update.
  ParticleSnapshot particles() const override { return dem_.particles(); }
  const DemMaterialPoint<Scene> &dem() const { return dem_; }
  /// Trials that ran the cell / that were linearised [-].
  std::uint64_t dem_trials() const { return dem_trials_; }
  std::uint64_t linear_trials() const { return linear_trials_; }

 private:
  DemMaterialPoint<Scene> dem_;
  double utilisation_, strain_bound_;
  bool started_   = false; // a DEM trial has been committed
  bool dem_now_   = false; // this step runs the cell
  bool trial_dem_ = false; // the last trial ran the cell
  macro::Tangent3 C_;      // tangent of the last DEM commit [Pa]
  macro::Tangent3 C_trial_;
  macro::Strain3 eps_n_, eps_t_; // committed / trial strain
  macro::Stress3 sig_n_, sig_t_; // committed / trial total stress
  macro::MaterialState state_n_; // committed state (linear or DEM)
  std::uint64_t dem_trials_ = 0, linear_trials_ = 0;
};

/// Suction stress p_s of a wet DEM point's committed state [Pa] (docs/coupling.md
/// §state); NaN for a dry or continuum point.
double point_suction_stress(const macro::MaterialPoint &p);

/// The driver of the DEM fidelities full and adaptive.
template <int dim>
std::unique_ptr<Fe2Driver<dim>> make_fe2_dem_driver(const Fe2Parameters &p,
                                                    MPI_Comm comm);

/// What the DEM calibration of the continuum surrogate found.
struct CalibrationReport
{
  std::string test;              ///< "triaxial" | "plane strain"
  double friction_angle_deg = 0; ///< dry fit (rve's calibration path)
  double cohesion           = 0; ///< dry fit [Pa]
  double rms_residual       = 0; ///< [Pa]
  /// fit through the residual states (last 10 % of each test) [deg], [Pa]
  double residual_friction_angle_deg = 0, residual_cohesion = 0;
  double softening_plastic_strain = 0;          ///< used by the continuum; 0: none
  std::vector<double> pressures;                ///< of the dry tests [Pa]
  std::vector<SecantStiffness> secants;         ///< E_50, nu_50 of each dry test
  double youngs_modulus = 0, poisson_ratio = 0; ///< used by the continuum
  bool stiffness_calibrated = false; ///< they are the secant means (else Material's)
  std::vector<double> suctions, suction_stresses; ///< wet cells [Pa]
  double seconds = 0;                             ///< wall time [s]
};

/// Fidelity continuum: the dry friction angle (and cohesion) from triaxial or
/// plane-strain tests (Coupling/Calibration test) on the template cell of subsection
/// `Micro` at the Calibration pressures (rve's calibration code path), and p_s(s) at the
/// suctions of the macro field (uniform: Loading/Suction; hydrostatic: 1/3, 2/3 and 1 of
/// the cap) from wet cells prepared to the Packing pressure; returns
/// Material with friction angle, dilatancy angle (= friction angle, as the
/// continuum examples), cohesion and suction stress table replaced; with
/// Calibration softening plastic strain > 0 also the residual friction angle
/// (fit through the residual states, at most the peak one) and the softening
/// plastic strain; with Calibration stiffness the Young modulus and Poisson
/// ratio (means of the tests' secant values at half their peak). The
/// same on every rank (rank 0 computes, the values are broadcast).
macro::MaterialParameters
calibrate_continuum(const Fe2Parameters &p, MPI_Comm comm, CalibrationReport &report);

/// The suctions [Pa] at which calibrate_continuum() prepares wet cells:
/// uniform: Loading/Suction; hydrostatic: 1/3, 2/3 and 1 of the cap;
/// Type = suction change: 1/4, 1/2, 3/4 and 1 of the largest suction of the
/// run (initial field or Final suction), and Final suction when it is
/// positive and smaller (p_s is linear between them and from (0, 0)).
std::vector<double> calibration_suctions(const macro::LoadingParameters &ld);
} // namespace coupling
