// The macroscopic quasi-static boundary-value problem: small-strain
// equilibrium div(sigma) + b = 0 in plane strain (dim 2) or 3D, FE_Q(degree)^dim
// on a p4est mesh, PETSc matrices, Newton-Raphson with line search and step
// cutting, one MaterialPoint per quadrature point (CellDataStorage), load
// stepping controlled by the effective-stress Mohr-Coulomb check.
// Shape of deal.II step-40 / step-44 (setup_system, assemble_system, solve,
// output_results, run). Tension positive inside; user output compression positive.
#pragma once

#include "macro/material_point.h"
#include "macro/solver_choices.h"

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/function.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/quadrature_point_data.h>
#include <deal.II/base/tensor.h>
#include <deal.II/base/timer.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/component_mask.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/generic_linear_algebra.h>
#include <deal.II/lac/vector.h>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace macro
{
namespace LA = dealii::LinearAlgebraPETSc;

/// A Dirichlet condition: on boundary `boundary_id`, the components in `mask`
/// follow `value` (displacement [m] at multiplier 1; nullptr: zero) times the
/// stage's Dirichlet multiplier.
template <int dim>
struct DirichletCondition
{
  dealii::types::boundary_id boundary_id = 0;
  dealii::ComponentMask mask;
  std::shared_ptr<const dealii::Function<dim>> value;
};

/// A rigid strip footing on the surface (boundary id 3), occupying
/// x in [0, half_width] (x = 0 is the symmetry plane) and, in 3D, the whole z
/// extent. Its vertical displacement is imposed (settlement), its reaction
/// recorded. The footing faces get boundary id 6.
struct FootingSettings
{
  double half_width = 0.0;  ///< [m]; 0: no footing
  bool rough        = true; ///< rough: u_x (and u_z) = 0 under it; smooth: free
};

/// Quasi-static explicit dynamics (SolutionStrategy::explicit_dynamics).
struct ExplicitSettings
{
  /// Time steps per load step: the loading rate (twice as many halve it).
  unsigned int substeps = 50;
  /// Mass scaling: nodal mass m_i = mass_safety sum_j |K_ij| dt^2 / 4 from the
  /// committed tangent K at the start of each load step, never below the
  /// stage's earlier masses (a point past its peak unloads along a stiffer
  /// branch than its committed tangent). By Gershgorin's
  /// theorem omega_max dt <= 2 / sqrt(mass_safety), so central differences
  /// are stable for mass_safety > 1.
  double mass_safety = 2.0;
  /// Local non-viscous damping (Cundall): the damping force on a dof is
  /// -damping |r_i| sign(v_i), in [0, 1).
  double damping = 0.8;
  /// Equilibrium at the end of a load step: when the out-of-balance force
  /// after the substeps exceeds this share of |f_int| + |f_ext|, further
  /// time steps run with the boundary held (dynamic relaxation) until it is
  /// below, at most hold_substeps of them (0: no hold).
  double tolerance = 0.0;
  /// Time steps of the hold at most; a step that ends above the tolerance is
  /// kept (the points are committed) and its residual_ratio says so.
  unsigned int hold_substeps = 0;
  /// Equilibrium of the motion as well as of the forces (0: off). The hold
  /// also continues until the largest nodal velocity (displacement per time
  /// step, over the free dofs) is at most this share of the loading's
  /// velocity (the largest displacement component of the load step over its
  /// substeps). The out-of-balance force is a share of the forces of the whole
  /// domain; a slope's mechanism is a local block, which can slide on while
  /// that share is small. A sliding block does not come to rest: a hold that
  /// has run 5 x substeps time steps with the free dofs still at the
  /// loading's velocity or faster ends (a runaway), and run_stage stops a
  /// load-controlled stage there (StageResult::did_not_rest).
  double motion_tolerance = 0.0;
};

/// Linear solver and Newton settings.
struct SolverSettings
{
  /// Threads of this rank that run the cells' material points in the
  /// assembly (run_in_order in problem.cc); the contributions are added in
  /// the cells' order, so results are bit for bit those of one thread.
  /// Points must not share mutable state (a DEM point owns its cell).
  unsigned int threads      = 1;
  SolutionStrategy strategy = SolutionStrategy::newton;
  /// IMPL-EX: a step whose out-of-balance force after the points ran exceeds
  /// this share of |f_int| + |f_ext| is cut (0: never cut).
  double impl_ex_tolerance = 0.0;
  /// IMPL-EX: evaluations of the points per step at most; after the first,
  /// each further one follows a solve with the same committed matrix for the
  /// out-of-balance force (a modified-Newton corrector), until that force is
  /// below impl_ex_tolerance / 2, or below impl_ex_tolerance once an
  /// iteration gains less than 20 %. 1: pure IMPL-EX.
  unsigned int impl_ex_iterations = 1;
  /// IMPL-EX corrector: Anderson acceleration over this many previous
  /// corrections (0: plain modified Newton with the committed matrix). The
  /// corrector is a fixed-point iteration x <- x + K_n^{-1} r(x) that
  /// converges linearly once points soften; mixing the last corrections
  /// (Walker & Ni 2011, type II) takes the slow directions out.
  unsigned int impl_ex_acceleration = 0;
  ExplicitSettings explicit_dynamics;
  unsigned int fe_degree = 2; ///< FE_Q degree, 1 or 2
  /// B-bar strain: volumetric strain projected onto P_{k-1} per cell
  /// (macro/volumetric_projection.h); cures volumetric locking.
  bool b_bar = false;
  /// Reduced integration: QGauss(degree) instead of QGauss(degree + 1), i.e.
  /// 2x2 (2x2x2) points for Q2; removes the locking of fully integrated Q2
  /// under plastic flow (limit loads). Degree 2 only.
  bool reduced_integration           = false;
  LinearSolver linear_solver         = LinearSolver::direct;
  double linear_tolerance            = 1e-10; ///< relative, iterative solvers
  unsigned int max_linear_iterations = 2000;
  double newton_tolerance            = 1e-8; ///< relative residual |r| / |f_int|+|f_ext|
  double newton_abs_tolerance = 1e-9; ///< absolute residual [N] (per unit length in 2D)
  unsigned int max_newton_iterations = 15;
  /// Noise floor of the residual (e.g. DEM points relaxed to a finite
  /// unbalanced-force tolerance): a step is also accepted when |r| <=
  /// noise_tolerance (|f_int| + |f_ext|) and the residual stagnates (|r| >
  /// stagnation_ratio |r_previous|, from the second iteration on); the step
  /// reports it (StepInfo::at_noise_floor). 0: off.
  double newton_noise_tolerance  = 0.0;
  double newton_stagnation_ratio = 0.5;
  /// Iterations in a row without a new smallest residual after which Newton
  /// gives up on the step (0: only max_newton_iterations). A step that ends
  /// so, or at max_newton_iterations, is still accepted at the noise floor
  /// when its best iterate (the smallest |r| from the first iteration on) lies
  /// below noise_tolerance (|f_int| + |f_ext|): the solution goes back to that
  /// iterate and the points are re-evaluated there.
  unsigned int newton_patience = 0;
  bool line_search = true;  ///< backtracking when an iteration raises the residual
  bool verbose     = false; ///< print the residual of every Newton iteration
};

/// Load-step controller: step size in the stage's load factor.
struct StepControl
{
  double initial_step          = 0.1;  ///< first increment of the load factor
  double min_step              = 1e-3; ///< below this the stage stops (limit state)
  double max_step              = 0.2;  ///< increments never exceed this
  double growth                = 1.5;  ///< factor after a fast step
  double cut                   = 0.5;  ///< factor after a failed step
  unsigned int fast_iterations = 4;    ///< Newton iterations at most for a "fast" step
  /// Reject and cut a converged step when more than this share of all
  /// quadrature points newly reached the envelope in it.
  double max_new_failure_share = 0.05;
  /// Peak-load detection: the stage stops when the load rise per load-factor
  /// step falls below this share of the initial (first-step) rate, twice.
  double plateau_ratio = 0.01;
  /// Peak-load detection over a settlement window [m] (settlement stages):
  /// when > 0 the stage stops once the settlement has grown by this much
  /// since the largest reaction so far without exceeding it, instead of the
  /// consecutive-step rate test (which a noisy curve, e.g. of DEM points
  /// accepted at their noise floor, trips at its first two drops).
  double peak_window     = 0.0;
  unsigned int max_steps = 500;
};

/// How a stage's limit state is recognised.
enum class LimitMode
{
  none,           ///< run to the end; a failure to converge is an error
  peak_load,      ///< displacement control: the reaction stops rising
  non_convergence ///< load control: no equilibrium at the minimum step
};

/// One loading stage in a load factor lambda in [0, end]. The functions map
/// lambda to the applied loads; empty ones mean zero (dirichlet: 1).
struct LoadStage
{
  std::string name = "load";
  double end       = 1.0;
  std::function<double(double)> gravity;    ///< multiplier of the body force
  std::function<double(double)> settlement; ///< footing settlement [m], downward positive
  std::function<double(double)> dirichlet;  ///< multiplier of DirichletCondition values
  /// A stage that changes the suction (wetting or drying): the matric suction
  /// [Pa] at height y [m] (the vertical coordinate x[1]) at load factor
  /// lambda; before each trial every point gets set_suction() of its height
  /// (MaterialPoint::set_suction; a model that cannot follow is an error),
  /// and its body force is ProblemSettings::body_force_at_suction when set.
  /// Empty: the points keep their suction.
  std::function<double(double y, double lambda)> suction;
  /// Explicit dynamics with a motion hold: the smallest loading velocity [m
  /// per time step] the rest and runaway checks compare with (0: the step's
  /// own, its largest displacement component over its Explicit substeps). A
  /// stage that prescribes no motion (a suction change) moves the skeleton
  /// only by the creep of a small p_s change, below the DEM cells' noise: it
  /// takes the earlier stages' loading velocity (largest_loading_speed()).
  double motion_reference = 0.0;
  LimitMode limit         = LimitMode::none;
  StepControl control;
};

/// What one converged load step reports.
struct StepInfo
{
  std::string stage;
  unsigned int step        = 0;   ///< converged steps in this stage (1, 2, ...)
  unsigned int global_step = 0;   ///< converged steps over all stages
  double load_factor       = 0.0; ///< lambda
  double gravity           = 0.0; ///< body-force multiplier
  double settlement        = 0.0; ///< [m] imposed footing settlement, downward positive
  double reaction = 0.0; ///< [N/m] (2D) or [N] (3D): footing force, compression positive
  double pressure = 0.0; ///< [Pa] mean footing pressure, reaction / footing area
  unsigned int newton_iterations = 0;
  /// Accepted at the noise floor (SolverSettings::newton_noise_tolerance),
  /// not at the Newton tolerance.
  bool at_noise_floor = false;
  /// |r| / (|f_int| + |f_ext|) of the accepted iterate (the equilibrium error
  /// the step leaves; it is carried into the next step's residual).
  double residual_ratio   = 0.0;
  unsigned int cuts       = 0;   ///< step cuts before this step converged
  double failed_share     = 0.0; ///< share of quadrature points on the envelope
  double new_failed_share = 0.0; ///< share that reached it in this step
  double max_utilisation  = 0.0; ///< max f/f_max
  /// Largest displacement component |u_i| of the committed state [m] (slope
  /// collapse: it grows without bound).
  double max_displacement = 0.0;
  /// Explicit dynamics: the largest nodal velocity of the free dofs at the
  /// end of the step over the loading's velocity (ExplicitSettings::
  /// motion_tolerance) [-]; 0 for the other strategies.
  double motion_ratio = 0.0;
  /// Explicit dynamics: kinetic energy of the (scaled) mass at the end of the
  /// step over the external work done since the start of the stage [-]
  /// (quasi-static when small); 0 for the other strategies.
  double kinetic_energy_ratio = 0.0;
  bool band_to_surface = false; ///< a connected band of failed cells links the footing
                                ///< (or base) to the free surface
  double wall_time = 0.0;       ///< [s] since the Problem was set up
};

/// Outcome of a stage.
struct StageResult
{
  bool reached_end         = false; ///< lambda reached `end`
  bool limit_detected      = false; ///< limit state recognised (by the stage's LimitMode)
  double limit_load_factor = 0.0;   ///< last converged lambda at the limit (or end)
  double peak_reaction     = 0.0;   ///< [N/m] or [N]
  double peak_pressure     = 0.0;   ///< [Pa]
  unsigned int steps = 0, newton_iterations = 0, cuts = 0;
  std::string message; ///< why the stage stopped
  /// Explicit dynamics: a load step in which a point failed is not kept (the
  /// state goes back to the last converged step), but how far it ran is: the
  /// load factor reached when the point failed (< 0: no such step) and the
  /// largest displacement component then [m]. A slope that runs away before
  /// a cell breaks is a collapse (docs/fe2.md, "Failure detection").
  /// Explicit dynamics with a motion hold: the stage stopped at its last
  /// step because that step did not come to rest (a sliding mechanism).
  bool did_not_rest                  = false;
  double failed_attempt_load_factor  = -1.0;
  double failed_attempt_displacement = 0.0;
};

/// Loop state of run_stage after a converged step. A stage resumed from it
/// (run_stage(stage, callback, &state)) continues as the uninterrupted loop
/// (checkpoint/restart).
struct StageState
{
  double lambda            = 0.0;   ///< last converged load factor
  double step              = 0.0;   ///< next load-factor increment of the controller
  double previous_reaction = 0.0;   ///< reaction of the last step (peak detection)
  double first_rate        = -1.0;  ///< initial reaction rate (< 0: not yet known)
  unsigned int plateau     = 0;     ///< consecutive plateau steps
  double peak_settlement   = 0.0;   ///< settlement of the largest reaction so far [m]
  bool finished            = false; ///< the stage ended; `result` is final
  StageResult result;               ///< so far
};

/// Everything the Problem needs besides the mesh and the material.
template <int dim>
struct ProblemSettings
{
  SolverSettings solver;
  std::vector<DirichletCondition<dim>> dirichlet;
  FootingSettings footing;
  /// Body force at gravity multiplier 1 [N/m^3] (e.g. (0, -gamma)); empty: none.
  std::function<dealii::Tensor<1, dim>(const dealii::Point<dim> &)> body_force;
  /// Body force at gravity multiplier 1 [N/m^3] of a point at x with suction s
  /// [Pa], used in stages with a suction field (LoadStage::suction), so that
  /// the unit weight follows the degree of saturation S_r(s) of the point;
  /// empty: body_force.
  std::function<dealii::Tensor<1, dim>(const dealii::Point<dim> &, double)>
      body_force_at_suction;
  /// Body force at gravity multiplier 1 [N/m^3] of a point at x whose own
  /// degree of saturation is S_r [-] (MaterialPoint::degree_of_saturation()
  /// >= 0: a wet DEM cell), in every stage; it takes precedence over
  /// body_force_at_suction and body_force, which stay the fallback of points
  /// without their own S_r (continuum points). Empty: not used.
  std::function<dealii::Tensor<1, dim>(const dealii::Point<dim> &, double)>
      body_force_at_saturation;
  /// Surcharge: a uniform pressure [Pa] on the faces with boundary id
  /// `surcharge_id` (the free ground surface beside a footing: 3), normal to
  /// the face and pointing into the body; a dead load, always fully applied
  /// (the initial stress of the points must carry it). 0: none.
  double surcharge                        = 0.0;
  dealii::types::boundary_id surcharge_id = 3;
  /// Cells that touch the free surface: boundary ids treated as "surface" for
  /// the failed-band check (default: 3).
  std::vector<dealii::types::boundary_id> surface_ids = {3};
  /// The band counts when it reaches the surface at least this far [m] from
  /// the footing edge (default: one footing half width); cells right at the
  /// edge fail at once (stress singularity) and say nothing about a mechanism.
  double band_min_distance = -1.0;
  /// Names of the extra per-point scalars (MaterialPoint::output_fields),
  /// written as cell averages in output_results (empty: none).
  std::vector<std::string> point_field_names;
};

/// Per quadrature point storage.
struct QuadraturePointData
{
  std::unique_ptr<MaterialPoint> point;
  bool was_failed = false; ///< at the envelope at the previous committed step
};

/// Creates the material point of the quadrature point at `x` [m]; the strength
/// of a Mohr-Coulomb point is reduced by `strength_reduction` (c/F, tan(phi)/F)
/// for the strength-reduction method (1: none). A point that carries an
/// initial stress returns it from trial() at zero strain.
template <int dim>
using MaterialFactory = std::function<std::unique_ptr<MaterialPoint>(
    const dealii::Point<dim> &x, double strength_reduction)>;

/// Called after each converged step (all ranks).
using StepCallback = std::function<void(const StepInfo &)>;

/// The quasi-static boundary-value problem.
///
/// Usage: construct, build the mesh in triangulation() (e.g. with
/// make_box_domain), setup(factory), then run_stage() once per stage (gravity,
/// footing, ...); state carries over between stages. factor_of_safety() runs
/// the strength-reduction method. output_results() writes .vtu/.pvtu/.pvd.
template <int dim>
class Problem
{
 public:
  Problem(MPI_Comm comm, const ProblemSettings<dim> &settings);
  ~Problem();

  /// The mesh; fill it before setup().
  dealii::parallel::distributed::Triangulation<dim> &triangulation() { return tria_; }

  /// Check the mesh (no inverted cell, throws std::runtime_error naming the
  /// cell), distribute DoFs, build the constraints, sparsity and matrices, and
  /// create one material point per quadrature point with `factory`. Resets the
  /// displacement to zero. May be called again (strength reduction).
  void setup(const MaterialFactory<dim> &factory, double strength_reduction = 1.0);

  /// In-situ stress balancing: store the out-of-balance force of the current
  /// committed state under the body force times `gravity` (the condensed
  /// residual f_ext - f_int at zero displacement) and subtract it from every
  /// later residual, so the initial stress field of the points is an
  /// equilibrium state even if it does not satisfy the equations exactly
  /// (e.g. DEM cells prepared to rounded stresses). Returns |residual| [N]
  /// (per unit length in 2D). Call after setup(); setup() clears it.
  double balance_initial_state(double gravity);

  /// Run one loading stage with the step controller; `callback` after each
  /// converged step.
  StageResult run_stage(const LoadStage &stage,
                        const StepCallback &callback = {},
                        const StageState *resume     = nullptr);
  /// Loop state after the last converged step (valid in the callback).
  const StageState &stage_state() const { return stage_state_; }
  /// The largest loading velocity of the explicit load steps so far [m per
  /// time step] (LoadStage::motion_reference; 0 before any).
  double largest_loading_speed() const { return largest_loading_speed_; }

  /// Restart: the committed displacement (owned entries), the converged steps
  /// so far and the committed footing reaction (material points are restored
  /// through point_data()). Call after setup().
  void
  restore(const LA::MPI::Vector &displacement, unsigned int global_step, double reaction);
  unsigned int global_step() const { return global_step_; }

  /// The state of explicit dynamics that a restart needs to continue bit for
  /// bit (zero in Newton and implicit-explicit runs): the nodal velocity and
  /// the stage's lumped mass (both with ghost entries, as solution()), and the
  /// kinetic energy and external work so far.
  struct DynamicsState
  {
    LA::MPI::Vector velocity, mass;
    double kinetic_energy = 0.0, external_work = 0.0;
    /// the largest loading speed of the explicit load steps so far (the
    /// motion reference of a later suction stage)
    double largest_loading_speed = 0.0;
  };
  DynamicsState dynamics_state() const;
  /// Restart of explicit dynamics (after restore()): the owned entries of the
  /// velocity and mass, and the energies. The next run_stage() that resumes
  /// a stage keeps this mass instead of starting the stage's mass afresh.
  void restore_dynamics(const LA::MPI::Vector &velocity,
                        const LA::MPI::Vector &mass,
                        double kinetic_energy,
                        double external_work,
                        double largest_loading_speed);

  /// The first point (lowest rank) of the last assembly whose trial was not
  /// ok: its cell, position and, when known, why ("no equilibrium: ...", an
  /// exception's message). Collective; none when no point failed.
  std::optional<std::string> point_failure() const;

  /// Weight of a locally owned active cell for repartition() (> 0).
  using CellWeight = std::function<unsigned int(
      const typename dealii::Triangulation<dim>::cell_iterator &)>;
  /// Cost-weighted repartitioning between converged steps: p4est repartitions
  /// the active cells so that the sum of `weight` is balanced over the ranks
  /// (contiguous pieces of the space-filling curve: balanced to within about
  /// one cell's weight); the DoFs, constraints, matrix and vectors are set up
  /// again; the committed displacement and the balance force of
  /// balance_initial_state() move with their cells as per-cell DoF values;
  /// every point's committed state moves with its cell (MaterialPoint::save
  /// packed into the cell's variable-size data, deal.II register_data_attach
  /// / notify_ready_to_unpack) and is loaded into a point from `factory`
  /// (the setup() factory, called with the same strength reduction); points
  /// of cells that stay keep their objects. Returns the number of cells that
  /// changed rank (all ranks). Invalidates cell iterators held elsewhere:
  /// partition_version() counts the calls.
  unsigned int repartition(const CellWeight &weight, const MaterialFactory<dim> &factory);
  unsigned int partition_version() const { return partition_version_; }
  /// (time, file) records of the .pvd written by output_results().
  std::vector<std::pair<double, std::string>> &output_records() { return pvd_records_; }

  /// Strength-reduction method: for each trial factor F, setup() with F and run
  /// `gravity_stage` (load control to its end); bisection between the largest
  /// stable and smallest unstable F until their gap is below `tolerance`.
  /// Returns the largest stable F. `report(F, stable)` after each trial.
  double factor_of_safety(
      const MaterialFactory<dim> &factory,
      const LoadStage &gravity_stage,
      double f_low,
      double f_high,
      double tolerance,
      const std::function<void(double, bool, const StageResult &)> &report = {});

  /// Write the fields of the current committed state to
  /// `directory/basename_NNNN.{pvtu,vtu}` and update `directory/basename.pvd`
  /// (written to a temporary name and renamed). `time` labels the step in the
  /// .pvd (the load factor or global step).
  void output_results(const std::string &directory,
                      const std::string &basename,
                      unsigned int index,
                      double time);

  /// Footing reaction of the committed state [N/m] (2D) or [N] (3D),
  /// compression positive.
  double footing_reaction() const { return reaction_; }
  /// Footing area of the model [m] (2D, per unit length) or [m^2] (3D).
  double footing_area() const { return footing_area_; }

  const dealii::DoFHandler<dim> &dof_handler() const { return dof_handler_; }
  /// Displacement [m] with ghost entries (read only).
  const LA::MPI::Vector &solution() const { return solution_; }
  /// The material points of a locally owned cell.
  template <class CellIterator>
  std::vector<std::shared_ptr<QuadraturePointData>> point_data(const CellIterator &cell)
  {
    return qp_data_.get_data(cell);
  }
  const dealii::Quadrature<dim> &quadrature() const { return quadrature_; }
  dealii::ConditionalOStream &pcout() { return pcout_; }
  dealii::TimerOutput &timer() { return timer_; }
  MPI_Comm communicator() const { return comm_; }
  unsigned int n_quadrature_points() const { return n_qp_global_; }

  /// Volume average of the committed total stress sigma = sigma' + p_s I [Pa]
  /// (tension positive; p_s >= 0 the suction stress, Bishop) over the mesh.
  dealii::SymmetricTensor<2, 3> mean_stress() const;

 private:
  /// The loads of one evaluation of the points: the body-force multiplier and,
  /// in a stage that changes the suction, the suction [Pa] at height y.
  struct Loads
  {
    double gravity = 0.0;
    std::function<double(double)> suction; ///< empty: the points keep theirs
  };
  /// The loads of `stage` at load factor `lambda`.
  static Loads loads_at(const LoadStage &stage, double lambda);

  struct Norms
  {
    double residual = 0.0; ///< |r| over free dofs [N]
    double scale    = 0.0; ///< |f_int| + |f_ext| [N]
    bool points_ok  = true;
  };

  void check_mesh() const;
  void setup_system();
  void setup_quadrature_point_data(const MaterialFactory<dim> &factory, double reduction);
  void make_constraints(dealii::AffineConstraints<double> &constraints,
                        const LoadStage *stage,
                        double lambda_old,
                        double lambda_new) const;
  /// The residual (and, with_matrix, the tangent) of the loads at the current
  /// solution: every locally owned cell by assemble_cell, added in the cells'
  /// order (bit for bit whatever SolverSettings::threads), then
  /// finish_assembly.
  Norms assemble_system(bool with_matrix,
                        const dealii::AffineConstraints<double> &constraints,
                        const Loads &loads);
  /// One cell into `c` (the per-cell copy of problem.cc): its points' trials
  /// (the DEM cells run here), its internal and external forces and, with
  /// with_matrix, its tangent. `dof_values` are the cell's values of the
  /// solution (read by the caller: this runs on several threads, and PETSc
  /// vectors must not be read from two at once). `sc` is its work space
  /// (FEValues, B-bar).
  template <class CellIterator, class Scratch, class Copy>
  void assemble_cell(const CellIterator &cell,
                     const std::vector<double> &dof_values,
                     Scratch &sc,
                     Copy &c,
                     bool with_matrix,
                     const Loads &loads);
  /// The body force [N/m^3] at x: gravity times the unit weight at the point's
  /// own S_r (a wet DEM cell), else at Material's S_r(s) of the stage's
  /// suction, else the constant one; zero without gravity.
  dealii::Tensor<1, dim> body_force(const dealii::Point<dim> &x,
                                    const MaterialPoint &point,
                                    const Loads &loads,
                                    double suction) const;
  /// The surcharge's share of a cell's external force (its faces on the
  /// loaded boundary, SolverSettings::surcharge_id).
  template <class CellIterator>
  void add_surcharge(const CellIterator &cell,
                     dealii::FEFaceValues<dim> &ff,
                     dealii::Vector<double> &external) const;
  /// Compress the global system, take off the initial-state balance, and the
  /// norms (points_ok: every point of every rank succeeded).
  Norms finish_assembly(bool with_matrix, bool points_ok);
  unsigned int solve(LA::MPI::Vector &increment,
                     const dealii::AffineConstraints<double> &constraints);
  /// Newton iterations for the loads at lambda_new; true when converged.
  bool solve_step(const LoadStage &stage,
                  double lambda_old,
                  double lambda_new,
                  unsigned int &iterations,
                  bool &at_noise_floor,
                  double &residual_ratio);
  /// One IMPL-EX step (SolutionStrategy::impl_ex); false when a point failed
  /// or the out-of-balance exceeds SolverSettings::impl_ex_tolerance.
  bool impl_ex_step(const LoadStage &stage,
                    double lambda_old,
                    double lambda_new,
                    unsigned int &iterations,
                    double &residual_ratio);
  /// One load step of explicit dynamics (ExplicitSettings::substeps time
  /// steps, then the hold to ExplicitSettings::tolerance); the points are
  /// committed after every time step but the last (run_stage commits that
  /// one). time_steps: the time steps taken; motion_ratio: the largest
  /// nodal velocity at the end over the loading's (0 unless
  /// ExplicitSettings::motion_tolerance > 0). false when a point failed.
  bool explicit_step(const LoadStage &stage,
                     double lambda_old,
                     double lambda_new,
                     unsigned int &time_steps,
                     double &residual_ratio,
                     double &motion_ratio);
  /// run_stage's explicit load step from lambda by step: explicit_step, and
  /// on a point's failure the points and the solution back at the step's
  /// start with res.message and res.failed_attempt_* set. false then.
  bool explicit_load_step(const LoadStage &stage,
                          double lambda,
                          double step,
                          unsigned int &its,
                          double &ratio,
                          double &motion,
                          StageResult &res);
  /// run_stage after a converged step to lnew: commit the solution and the
  /// points, the reaction, the step counters of res, and the step's row.
  StepInfo commit_step(const LoadStage &stage,
                       double lnew,
                       unsigned int its,
                       bool at_floor,
                       double ratio,
                       double motion,
                       unsigned int cuts,
                       StageResult &res);
  /// run_stage's peak controller after a committed step of length step: the
  /// peak reaction so far, the peak window or the plateau count of the stage
  /// state. true when the stage's peak is reached.
  bool update_peak(const LoadStage &stage, const StepInfo &info, double step);
  /// run_stage after the step's callback: true (with res.message) when the
  /// stage ends at this step: an explicit load-controlled step that did not
  /// come to rest (ExplicitSettings::motion_tolerance), or the peak.
  bool stage_stops(const LoadStage &stage,
                   bool peak,
                   unsigned int its,
                   double motion,
                   double lambda,
                   StageResult &res);
  /// Nodal masses of explicit dynamics from the matrix just assembled, never
  /// below the stage's earlier ones (run_stage zeroes them).
  void update_lumped_mass();
  void commit_points(double &failed_share, double &new_share, double &max_util);
  void revert_points();
  double compute_reaction() const;
  bool failed_band_reaches_surface() const;

  MPI_Comm comm_;
  ProblemSettings<dim> settings_;
  dealii::ConditionalOStream pcout_;
  dealii::TimerOutput timer_;
  dealii::Timer wall_;

  dealii::parallel::distributed::Triangulation<dim> tria_;
  std::unique_ptr<dealii::FESystem<dim>> fe_;
  dealii::DoFHandler<dim> dof_handler_;
  dealii::QGauss<dim> quadrature_;
  dealii::IndexSet owned_, relevant_;

  dealii::AffineConstraints<double> hanging_;          // hanging nodes only
  dealii::AffineConstraints<double> step_constraints_; // inhomogeneous (first iteration)
  dealii::AffineConstraints<double> zero_constraints_; // homogeneous

  LA::MPI::SparseMatrix matrix_;
  LA::MPI::Vector rhs_;      // f_ext - f_int, condensed
  LA::MPI::Vector f_int_;    // internal forces, not condensed (reactions)
  LA::MPI::Vector f_ext_;    // external forces
  LA::MPI::Vector solution_; // ghosted
  LA::MPI::Vector owned_solution_;
  LA::MPI::Vector committed_; // owned, last converged displacement
  // explicit dynamics: velocity (pseudo-time, dt = 1), lumped mass, energies
  LA::MPI::Vector velocity_, mass_;
  // the first point of the last assembly on this rank whose trial was not ok
  // (which point, where, why; empty: none)
  std::string point_failure_;
  double kinetic_energy_ = 0.0, external_work_ = 0.0;
  // restore_dynamics() set mass_: a resumed stage keeps it (else it starts at 0)
  bool restored_mass_           = false;
  double largest_loading_speed_ = 0.0; // of the explicit load steps [m per time step]

  dealii::CellDataStorage<typename dealii::Triangulation<dim>::cell_iterator,
                          QuadraturePointData>
      qp_data_;
  unsigned int n_qp_global_ = 0;
  LA::MPI::Vector balance_; // subtracted from every residual (balance_initial_state)
  bool balanced_ = false;
  dealii::IndexSet footing_dofs_;        // y components on the footing
  double footing_area_            = 0.0; // [m] or [m^2]
  bool system_ready_              = false;
  double reaction_                = 0.0;
  double committed_reaction_      = 0.0;
  unsigned int global_step_       = 0;
  unsigned int partition_version_ = 0;
  double reduction_               = 1.0; // strength reduction of the last setup()
  StageState stage_state_;
  std::vector<std::pair<double, std::string>> pvd_records_;
};
} // namespace macro
