// coupling::DemMaterialPoint: the seam between one FE Gauss point
// (macro::MaterialPoint, 3D, tension positive) and one periodic DEM cell
// (micro::Cell, compression positive). docs/design.md "Data flow of one FE² step";
// the derivations and the measured figures are in docs/coupling.md.
//
// trial(eps): restore the committed cell (a plain copy), impose the strain
// increment eps - eps_committed by a homogeneous deformation of the periodic
// cell at a bounded strain rate (symmetric velocity gradient L = d_eps / T,
// n = ceil(|d_eps| / (rate dt)) steps, rate from the inertial-number bound),
// relax with L = 0 until the unbalanced force ratio is below the tolerance (or
// the step budget is spent), return the total stress (Love-Weber of all pair
// forces, tension positive) and the chosen tangent. commit() keeps the trial
// cell, revert() drops it. Plane strain: macro passes eps_zz = 0, the cell
// always gets the full 3D increment.
//
// Not converged within the budget: the stress is returned and ok = true
// unless DemControl::require_equilibrium (then ok = false: the FE step is
// cut); last_trial().converged and the warning say so in both cases.
#pragma once

#include "coupling/point/dem_parameters.h"
#include "coupling/point/dem_point.h"
#include "coupling/point/tensor_convert.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <deal.II/base/point.h>
#include <functional>
#include <macro/material_point.h>
#include <map>
#include <memory>
#include <micro/capillary/wet.h>
#include <micro/cell.h>
#include <micro/dry.h>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace coupling
{
/// What one DEM run (impose an increment, relax) did.
struct RunReport
{
  std::uint64_t strain_steps     = 0;    ///< DEM steps imposing the increment [-]
  std::uint64_t relaxation_steps = 0;    ///< DEM steps relaxing with L = 0 [-]
  bool converged                 = true; ///< unbalanced < tolerance reached
  double strain_rate             = 0.0;  ///< |D| = |sym L| of the imposition [1/s]
  double unbalanced              = 0.0;  ///< final unbalanced force ratio [-]
};

/// Cost and outcome of one trial (with its tangent).
struct TrialInfo
{
  RunReport run;                       ///< the increment itself
  std::uint64_t tangent_steps = 0;     ///< DEM steps of a numerical tangent [-]
  bool tangent_converged      = true;  ///< every perturbed run reached equilibrium
  std::size_t contacts        = 0;     ///< contacts of the trial cell [-]
  double seconds              = 0.0;   ///< wall time of trial() incl. tangent [s]
  double tangent_seconds      = 0.0;   ///< of which the tangent [s]
  bool floor_tangent          = false; ///< no contacts: the isotropic floor was returned
  bool reused                 = false; ///< started from the previous trial (Reuse trials)
  std::string warning;                 ///< empty, or what went wrong
  std::uint64_t total_steps() const
  {
    return run.strain_steps + run.relaxation_steps + tangent_steps;
  }
};

/// Names of DemMaterialPoint::output_fields (the field output of fe2, cell
/// averages; docs/fe2.md): contacts, coordination number, porosity, the
/// means (compression positive) [Pa] of s chi, B and M, S_r, bridges (0 in a
/// dry cell), accumulated DEM steps of the point, and 1 for a point past its
/// peak (DemMaterialPoint::past_peak; the share of such points per cell).
const std::vector<std::string> &dem_point_field_names();

/// Mohr-Coulomb utilisation of an effective stress [Pa] (tension positive)
/// against the dry envelope of `control` [-]: the peak one (friction_angle,
/// cohesion), or for a point `past_peak` the residual one when
/// control.residual_friction_angle > 0.
double envelope_utilisation(const macro::Stress3 &effective,
                            const DemControl &control,
                            bool past_peak = false);

/// Strain rate |D| [1/s] for an increment of `cell`: the inertial-number
/// bound I_max / (d_mean sqrt(rho / max(p, p_ref))) with p the cell's mean
/// stress, capped by DemControl::max_strain_rate when > 0.
template <typename Scene>
double bounded_strain_rate(const micro::Cell<Scene> &cell, const DemControl &control);

/// Impose the tension-positive strain increment `d_eps` [-] on `cell` by
/// homogeneous deformation at `rate` [1/s] (n = max(1, ceil(|d_eps|_F /
/// (rate dt))) steps of L = d_eps / (n dt)), then relax with L = 0 until the
/// unbalanced force ratio < tolerance, checked every check_interval steps, at
/// most max_relaxation_steps. d_eps = 0: nothing is done (converged = true).
template <typename Scene>
RunReport impose_and_relax(micro::Cell<Scene> &cell,
                           const macro::Strain3 &d_eps,
                           double rate,
                           const DemControl &control);

/// Affine (Voigt) tangent of a cell [Pa] (docs/coupling.md §Micromechanical):
/// C_ijkl = (1/V) sum_c [kn n_i n_k + ks (delta_ik - n_i n_k)] l_j l_l over
/// the contacts of LinearContact (ks omitted for sliding contacts), plus the
/// geometric terms sigma_il delta_jk - sigma_ij delta_kl of the current
/// (tension-positive) stress, symmetrised. An upper bound of the relaxed
/// stiffness: the affine field ignores the particles' non-affine relaxation.
/// A wet scene adds every existing pendular bridge: (1/V) sum_b [F' n_i n_k +
/// (F/|l|)(delta_ik - n_i n_k)] l_j l_l with F(gap) the attraction and F' its
/// slope (central difference, 1e-4 min(r1, r2)), F' < 0 (softening).
/// `bridges = false` leaves the bridge stiffness out (the dry formula on a
/// wet cell; for the verification test only).
template <typename Scene>
macro::Tangent3 micromechanical_tangent(const micro::Cell<Scene> &cell,
                                        bool bridges = true);

/// Numerical tangent [Pa] of a relaxed cell: for each of the 6 strain
/// components a copy of `cell` receives the perturbation h (eps_kk = h, or
/// eps_kl = eps_lk = h/2), relaxes, and C_ijkl = d sigma_ij / h (forward) or
/// (sigma(+h) - sigma(-h)) / 2h (central). Steps and convergence go to `info`.
template <typename Scene>
macro::Tangent3 numerical_tangent(const micro::Cell<Scene> &cell,
                                  const DemControl &control,
                                  TrialInfo *info = nullptr);

/// Isotropic tangent 3 K P_vol + 2 G P_dev [Pa] with K = C_iijj / 9 and
/// G = (C_ijij - 3K) / 10 of `c` (its isotropic projection).
macro::Tangent3 isotropic_part(const macro::Tangent3 &c);

/// Result of prepare_cell().
struct PreparationReport
{
  std::uint64_t steps = 0;     ///< DEM steps [-]
  double error        = 0.0;   ///< max |sigma_ij - target_ij| / max |target_ii| [-]
  double unbalanced   = 0.0;   ///< [-]
  bool converged      = false; ///< both below their tolerances
};

/// Bring `cell` to the diagonal target stress `target` [Pa] (compression
/// positive: isotropic p I, or K0: sigma_v on the vertical axis and K0
/// sigma_v on the others) with micro's stress servo on all nine components
/// (shear stresses to 0), at a servo rate cap from the inertial-number bound
/// at the target pressure. Converged when max_ij |sigma_ij - target_ij| <
/// stress_tolerance max|target_ii| and unbalanced < unbalanced_tolerance. Leaves the cell
/// under L = 0. Throws std::invalid_argument for a non-diagonal or non-positive target,
/// std::runtime_error if not converged within max_preparation_steps.
template <typename Scene>
PreparationReport prepare_cell(micro::Cell<Scene> &cell,
                               const micro::Mat3 &target,
                               const DemControl &control);

/// Isotropic target p I [Pa] (compression positive).
micro::Mat3 isotropic_stress(double p);
/// K0 target: sigma_v [Pa] on `vertical_axis`, K0 sigma_v on the others.
micro::Mat3 k0_stress(double sigma_v, double k0, unsigned int vertical_axis);

/// Rotation matrix for the per-point rotation: uniform random (quaternion of
/// 4 normal draws), about `vertical_axis` by a uniform angle, or identity.
/// Deterministic for a seed (raw mt19937_64 draws).
micro::Mat3
random_rotation(std::uint64_t seed, RotationMode mode, unsigned int vertical_axis);

/// The packing rigidly rotated by R (positions, velocities, spins, cell).
micro::Packing rotate_packing(const micro::Packing &packing, const micro::Mat3 &R);

/// "Prepare once, copy": prepared cells of one template, one per distinct
/// target stress (keys compared exactly; round targets before asking).
template <typename Scene>
class PreparedCells
{
 public:
  using Cell = micro::Cell<Scene>;
  PreparedCells(const Cell &template_cell, const DemControl &control);
  /// The template prepared to `target` [Pa] (compression positive); prepared
  /// on the first request, shared afterwards.
  std::shared_ptr<const Cell> get(const micro::Mat3 &target);
  /// A copy of the prepared cell rigidly rotated by R (micro::Cell::rotate:
  /// spheres, cell and tangential springs) and re-prepared to `target` (so R
  /// should leave `target` invariant; otherwise the servo re-loads the cell).
  Cell rotated(const micro::Mat3 &target, const micro::Mat3 &R);
  std::size_t preparations() const { return preparations_; }
  std::uint64_t preparation_steps() const { return steps_; }

 private:
  Cell template_;
  DemControl control_;
  std::map<std::vector<double>, std::shared_ptr<const Cell>> cache_;
  std::size_t preparations_ = 0;
  std::uint64_t steps_      = 0;
};

/// One Gauss point backed by one periodic DEM cell (see the top of this file).
template <typename SceneT>
class DemMaterialPoint : public DemPoint
{
 public:
  using Scene = SceneT;
  using Cell  = micro::Cell<SceneT>;

  /// A point whose committed state is a copy of `prepared` at zero strain
  /// (the cell's stress is the initial stress). `suction` [Pa] is reported in
  /// state() (0 for a dry scene). Throws std::invalid_argument on bad control.
  DemMaterialPoint(const Cell &prepared, const DemControl &control, double suction = 0.0);

  macro::MaterialResponse trial(const macro::Strain3 &strain) override;
  void commit() override;
  void revert() override;
  /// A suction change of a wet cell (macro::MaterialPoint::set_suction): the
  /// following trials start from the committed cell with its bridges at the
  /// new suction (micro::capillary::set_suction: existing bridges follow it,
  /// none forms), commit() keeps that suction, revert() goes back to the
  /// committed cell and suction. Dry scenes: false. Throws std::out_of_range
  /// when the bridge table does not cover the suction.
  bool set_suction(double suction) override;
  /// S_r = V_l / V_voids [-] of the cell at the point's current suction (the
  /// committed cell, or the one re-formed by the last set_suction) from its
  /// bridges' liquid volume of the last measured step: the point's unit
  /// weight follows it (macro::ProblemSettings::body_force_at_saturation).
  /// Dry scenes: -1 (Material's S_r applies).
  double degree_of_saturation() const override;
  macro::MaterialState state() const override;
  /// Exact restart (docs/coupling.md §save): tag, version, committed strain
  /// (6), committed stress (6), secant ratio, suction, past-peak flag (0/1),
  /// then the committed
  /// cell's micro::CellState (coupling/io/cell_state_io.h). load() imports it
  /// into this point's cell (same scene and parameters): the loaded point
  /// continues bit for bit like the saved one. Throws std::invalid_argument
  /// naming what is wrong; the point is unchanged then.
  void save(std::vector<double> &data) const override;
  void load(const std::vector<double> &data) override;
  std::unique_ptr<macro::MaterialPoint> clone() const override;
  /// The values of dem_point_field_names() for the committed cell.
  void output_fields(std::vector<double> &values) const override;
  /// The history record of the committed cell (coupling/io/histories.h):
  /// s chi, B, M tensors, S_r and bridges of a wet scene (0 in a dry one),
  /// porosity and contacts.
  void record(PointRecord &r) const override;
  const PointCost &dem_cost() const override { return cost_; }
  bool wet() const override { return carries_suction_stress<SceneT>; }
  macro::MaterialState cell_state() const override { return state(); }
  ParticleSnapshot particles() const override
  {
    return particle_snapshot_measured(committed_);
  }

  /// Committed total stress [Pa], tension positive.
  macro::Stress3 committed_stress() const;
  /// Committed total strain [-], tension positive.
  const macro::Strain3 &committed_strain() const { return strain_n_; }
  const Cell &committed_cell() const { return committed_; }
  /// The cell of the last trial (the committed cell if none since commit).
  const Cell &trial_cell() const { return has_trial_ ? trial_ : committed_; }
  const TrialInfo &last_trial() const { return info_; }
  std::string last_trial_problem() const override { return info_.warning; }
  /// A tangent of the given type at the last trial cell (for studies).
  macro::Tangent3 tangent(TangentType type, TrialInfo *info = nullptr) const;
  /// A tangent of the given type at `c` (Coupling/Tangent scale and Tangent
  /// tolerance applied).
  macro::Tangent3 tangent_of(const Cell &c, TangentType type, TrialInfo *info) const;
  /// TangentType::algorithmic of the current trial: forward differences of
  /// the increment `d` replayed from the committed cell; `stress` is the
  /// trial's stress at `d`.
  macro::Tangent3 algorithmic_tangent(const macro::Strain3 &d,
                                      const macro::Stress3 &stress,
                                      TrialInfo *info) const;
  /// The tangent of a cell without contacts: the floor, or the isotropic
  /// part of the last committed tangent with contacts
  /// (DemControl::contactless_last_tangent).
  macro::Tangent3 contactless_tangent() const;
  const DemControl &control() const { return control_; }
  void set_tangent_type(TangentType t) { control_.tangent = t; }
  /// Trials that ended with a warning since construction [-].
  std::size_t warnings() const { return warnings_; }
  /// Secant ratio of the committed step (1 before the first) [-].
  double secant_ratio() const { return secant_n_; }
  /// Matric suction of the cell [Pa] (0: dry).
  double suction() const { return suction_; }
  /// The committed state has reached the peak envelope at least once: its
  /// utilisation is measured against the residual envelope from then on.
  bool past_peak() const { return past_peak_; }

 private:
  DemControl control_;
  double suction_ = 0.0; // [Pa]
  // a suction change since the last commit (set_suction): its suction and
  // the committed cell with the bridges at it (the start of the trials)
  bool suction_pending_ = false;
  double suction_t_     = 0.0; // [Pa]
  std::optional<Cell> suction_start_;
  Cell committed_;
  Cell trial_;
  bool has_trial_ = false;
  macro::Strain3 strain_n_; // committed strain [-]
  macro::Strain3 strain_t_; // trial strain [-]
  double secant_n_ = 1.0;   // committed secant ratio [-]
  bool past_peak_  = false; // reached the peak envelope in a committed state
  macro::Tangent3 floor_;   // isotropic floor [Pa]
  // isotropic moduli of the last committed cell with contacts [Pa]
  // (DemControl::contactless_last_tangent)
  double contact_bulk_ = 0.0, contact_shear_ = 0.0;
  TrialInfo info_;
  macro::Tangent3 step_tangent_;  // Tangent update = step: of the committed cell
  bool has_step_tangent_ = false; // computed since the last commit
  std::size_t warnings_  = 0;
  PointCost cost_;
};

using DryMaterialPoint = DemMaterialPoint<micro::DryScene>;
using WetMaterialPoint = DemMaterialPoint<micro::WetScene>;

/// The dry template cell of subsection `Micro`: a packing generated with its
/// entries (micro::generate_packing), as a cell with its contact, damping and
/// cell parameters. Throws std::invalid_argument on bad parameters.
micro::DryCell make_dry_template(const MicroParameters &m,
                                 micro::PackingReport *report = nullptr);
/// The same for contact scene S (coupling/point/scenes.h): the extra
/// effects' parameters from m.effects.
template <typename S>
micro::Cell<S> make_contact_template(const MicroParameters &m,
                                     micro::PackingReport *report = nullptr)
{
  m.validate();
  const micro::Packing p =
      micro::generate_packing(m.packing, m.contact, m.damping, m.cell, report);
  return micro::Cell<S>(p, pair_params<S>(m.contact, m.effects), {m.damping}, m.cell);
}

/// Round every component of a target stress to the nearest multiple of
/// `bin` [Pa] (bin <= 0: unchanged), so that nearby states share one
/// preparation in PreparedCells (geostatic states vary continuously).
micro::Mat3 round_stress(const micro::Mat3 &target, double bin);

/// A deterministic per-point seed from a point's coordinates and a base seed
/// (the same on every rank and in every run).
template <int dim>
std::uint64_t point_seed(const dealii::Point<dim> &x, const std::uint64_t base)
{
  std::uint64_t h = base * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull;
  for (unsigned int d = 0; d < dim; ++d)
  {
    const double v = x[d];
    std::uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    h ^= b + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
  }
  return h;
}

/// Factory of dry DEM points for macro::Problem (same signature as
/// macro::MaterialFactory<dim>): the point at x gets the template prepared to
/// round_stress(target_stress(x), bin) from `cells` (shared), rotated by
/// random_rotation(point_seed(x, micro.rotation_seed), micro.rotation,
/// micro.vertical_axis) unless the rotation mode is none (a rotated cell is
/// re-prepared per point, so rotation costs a preparation per point). A
/// strength reduction factor F != 1 divides the contact friction coefficient
/// by F (the micro analogue of tan(phi)/F; the macro envelope is not exactly
/// reduced by F).
template <int dim>
std::function<std::unique_ptr<macro::MaterialPoint>(const dealii::Point<dim> &, double)>
make_dry_point_factory(
    std::shared_ptr<PreparedCells<micro::DryScene>> cells,
    const DemControl &control,
    const MicroParameters &micro_parameters,
    std::function<micro::Mat3(const dealii::Point<dim> &)> target_stress,
    const double bin)
{
  return [=](const dealii::Point<dim> &x,
             const double reduction) -> std::unique_ptr<macro::MaterialPoint>
  {
    if (!(reduction > 0.0 && std::isfinite(reduction)))
      throw std::invalid_argument("DEM point factory: strength reduction must be > 0");
    const micro::Mat3 target = round_stress(target_stress(x), bin);
    micro::DryCell cell =
        micro_parameters.rotation == RotationMode::none
            ? micro::DryCell(*cells->get(target))
            : cells->rotated(
                  target,
                  random_rotation(point_seed(x, micro_parameters.rotation_seed),
                                  micro_parameters.rotation,
                                  micro_parameters.vertical_axis));
    if (reduction != 1.0)
      cell.params<micro::LinearContact>().friction /= reduction;
    return std::make_unique<DryMaterialPoint>(cell, control);
  };
}

#define COUPLING_EXTERN_POINT(S)                                                         \
  extern template class DemMaterialPoint<S>;                                             \
  extern template class PreparedCells<S>;
COUPLING_POINT_SCENES(COUPLING_EXTERN_POINT)
#undef COUPLING_EXTERN_POINT

} // namespace coupling
