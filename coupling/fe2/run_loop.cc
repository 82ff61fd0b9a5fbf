#include "coupling/fe2/run_loop.h"

#include "coupling/app/errors.h"
#include "coupling/app/json.h"
#include "coupling/app/provenance.h"
#include "coupling/fe2/particle_points.h"
#include "coupling/io/checkpoint.h"
#include "coupling/io/csv_units.h"
#include "coupling/io/histories.h"
#include "macro/atomic_file.h"
#include "macro/choice.h"
#include "macro/limit_analysis.h"
#include "macro/limit_detection.h"
#include "macro/mesh.h"
#include "macro/problem.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deal.II/grid/grid_in.h>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace coupling
{
namespace
{
const macro::Choices<Fe2LimitKind> limit_kind_names = {
    {"none", Fe2LimitKind::none},
    {"peak", Fe2LimitKind::peak},
    {"plateau", Fe2LimitKind::plateau},
    {"collapse", Fe2LimitKind::collapse},
    {"no equilibrium", Fe2LimitKind::no_equilibrium},
    {"factor of safety", Fe2LimitKind::factor_of_safety}};
} // namespace

std::string to_string(const Fe2LimitKind k)
{
  return macro::choice_name(k, limit_kind_names);
}

Fe2LimitKind fe2_limit_kind(const macro::LimitKind k)
{
  switch (k)
  {
    case macro::LimitKind::peak:
      return Fe2LimitKind::peak;
    case macro::LimitKind::plateau:
      return Fe2LimitKind::plateau;
    case macro::LimitKind::collapse:
      return Fe2LimitKind::collapse;
    case macro::LimitKind::none:
      break;
  }
  return Fe2LimitKind::none;
}

namespace
{
using namespace dealii;

/// curve.csv as written: the rows with the units line after the header
/// (coupling/io/csv_units.h; the reaction of a 3D model is a force).
std::string curve_file(const std::string &curve, const int dim)
{
  return with_units_line(curve, {{"reaction", dim == 2 ? "N/m" : "N"}});
}

/// The values of `column` in the rows of `stage` of a curve.csv text (its
/// header names the columns).
std::vector<double>
curve_values(const std::string &csv, const std::string &stage, const std::string &column)
{
  std::istringstream in(csv);
  std::string line, cell;
  std::getline(in, line);
  std::vector<std::string> names;
  for (std::istringstream h(line); std::getline(h, cell, ',');)
    names.push_back(cell);
  const auto find = [&](const std::string &n)
  { return std::find(names.begin(), names.end(), n) - names.begin(); };
  const std::size_t c = find(column), st = find("stage");
  if (c == names.size() || st == names.size())
    throw std::logic_error("curve.csv has no column " + column);
  std::vector<double> v;
  while (std::getline(in, line))
  {
    std::vector<std::string> row;
    for (std::istringstream r(line); std::getline(r, cell, ',');)
      row.push_back(cell);
    if (row.size() > std::max(c, st) && row[st] == stage)
      v.push_back(std::stod(row[c]));
  }
  return v;
}

/// Thrown by the step callback at Output/Stop after steps.
struct StopRun
{
};

// Bearing capacity factors of a strip footing (phi in radians): Prandtl-Reissner
// N_q and N_c (exact for a weightless Mohr-Coulomb soil), Vesic's N_gamma
// (an estimate; the weight term has no closed form).
double prandtl_nq(const double phi)
{
  return std::exp(M_PI * std::tan(phi)) * std::pow(std::tan(M_PI / 4 + phi / 2), 2);
}
double prandtl_nc(const double phi)
{
  return (prandtl_nq(phi) - 1.0) / std::tan(phi);
}
double vesic_ngamma(const double phi)
{
  return 2.0 * (prandtl_nq(phi) + 1.0) * std::tan(phi);
}

template <int dim>
void make_mesh(const macro::MacroParameters &m,
               parallel::distributed::Triangulation<dim> &tria)
{
  if (!m.mesh_file.empty())
  {
    GridIn<dim> in;
    in.attach_triangulation(tria);
    if (!std::ifstream(m.mesh_file))
      throw std::runtime_error("fe2: cannot open Macro/Mesh file \"" + m.mesh_file +
                               "\"");
    try
    {
      in.read(m.mesh_file);
    }
    catch (const std::exception &e)
    {
      throw std::runtime_error("fe2: cannot read Macro/Mesh file \"" + m.mesh_file +
                               "\": " + e.what());
    }
    tria.refine_global(m.refinements);
    return;
  }
  if (m.geometry == macro::Geometry::footing)
    macro::make_footing_domain<dim>(tria,
                                    m.width,
                                    m.depth,
                                    m.length,
                                    0.5 * m.footing_width,
                                    m.cells_under_footing,
                                    m.cells_beside_footing,
                                    m.cells_in_depth,
                                    m.cells_in_length,
                                    m.refinements);
  else if constexpr (dim == 2)
    macro::make_slope_domain(tria,
                             m.width,
                             m.slope_height,
                             m.depth_below_toe,
                             m.toe_distance,
                             m.slope_angle,
                             m.cell_size,
                             m.refinements);
}

/// Solver entries of subsection Macro, the footing, the boundary and the body
/// force of a run (the macro::Problem's settings).
template <int dim>
macro::ProblemSettings<dim> problem_settings(const Fe2Parameters &p,
                                             const Fe2Driver<dim> *driver)
{
  const auto &m  = p.macro;
  const auto &ld = p.loading;
  macro::ProblemSettings<dim> s;
  s.solver.fe_degree                          = m.fe_degree;
  s.solver.b_bar                              = m.b_bar;
  s.solver.reduced_integration                = m.reduced_integration;
  s.solver.linear_solver                      = m.linear_solver;
  s.solver.linear_tolerance                   = m.linear_tolerance;
  s.solver.threads                            = m.threads_per_rank;
  s.solver.newton_tolerance                   = m.newton_tolerance;
  s.solver.newton_noise_tolerance             = m.newton_noise_tolerance;
  s.solver.newton_stagnation_ratio            = m.newton_stagnation_ratio;
  s.solver.newton_patience                    = m.newton_patience;
  s.solver.max_newton_iterations              = m.max_newton_iterations;
  s.solver.line_search                        = m.line_search;
  s.solver.strategy                           = m.solution_strategy;
  s.solver.impl_ex_tolerance                  = m.impl_ex_tolerance;
  s.solver.impl_ex_iterations                 = m.impl_ex_iterations;
  s.solver.impl_ex_acceleration               = m.impl_ex_acceleration;
  s.solver.explicit_dynamics.substeps         = m.explicit_substeps;
  s.solver.explicit_dynamics.mass_safety      = m.explicit_mass_safety;
  s.solver.explicit_dynamics.tolerance        = m.explicit_tolerance;
  s.solver.explicit_dynamics.hold_substeps    = m.explicit_hold_substeps;
  s.solver.explicit_dynamics.motion_tolerance = m.explicit_motion_tolerance;
  s.solver.explicit_dynamics.damping          = m.explicit_damping;
  s.solver.verbose                            = p.dem.print_newton;
  const bool footing                          = m.geometry == macro::Geometry::footing;
  if (footing)
  {
    s.footing.half_width = 0.5 * m.footing_width;
    s.footing.rough      = m.rough_footing;
  }
  ComponentMask mx(dim, false), all(dim, true);
  mx.set(0, true);
  s.dirichlet = {{0, mx, nullptr}, {1, mx, nullptr}, {2, all, nullptr}};
  if constexpr (dim == 3)
  {
    ComponentMask mz(dim, false);
    mz.set(2, true);
    s.dirichlet.push_back({4, mz, nullptr});
    s.dirichlet.push_back({5, mz, nullptr});
  }
  const macro::MaterialParameters &mat = p.material;
  const bool weight = ld.self_weight || ld.type != macro::LoadingType::settlement;
  if (weight)
  {
    // gamma(s) = g [(1 - n) rho_s + n S_r(s) rho_w] at the point's suction
    // (constant without Material/Degree of saturation table)
    const double g = ld.gravity, rho_w = mat.water_density;
    s.body_force = [mat, ld, g, rho_w](const Point<dim> &x)
    {
      Tensor<1, dim> b;
      b[1] = -mat.unit_weight_at(ld.suction_at(x[1], rho_w), g);
      return b;
    };
    s.body_force_at_suction = [mat, g](const Point<dim> &, const double suction)
    {
      Tensor<1, dim> b;
      b[1] = -mat.unit_weight_at(suction, g);
      return b;
    };
    // a wet DEM point's own S_r (its cell's liquid over void volume) first:
    // gamma = g [(1 - n) rho_s + n S_r,cell rho_w]; continuum points keep
    // Material's S_r(s) above
    s.body_force_at_saturation = [mat, g](const Point<dim> &, const double sr)
    {
      Tensor<1, dim> b;
      b[1] = -mat.unit_weight_at_saturation(sr, g);
      return b;
    };
  }
  if (footing && weight && !mat.saturation_table.empty() &&
      ld.suction_distribution != macro::SuctionDistribution::uniform)
    throw std::runtime_error(
        "fe2: Material/Degree of saturation table with a footing under self weight "
        "needs Loading/Suction distribution = uniform (the geostatic stress uses one "
        "unit weight)");

  const double q0 = ld.surcharge;
  if (q0 > 0.0 && !(footing && ld.type == macro::LoadingType::settlement))
    throw std::runtime_error("fe2: Loading/Surcharge (" + std::to_string(q0) +
                             " Pa) needs Macro/Geometry = footing and Loading/Type = "
                             "settlement; allowed: 0 otherwise");
  s.surcharge = q0;
  if (driver)
    s.point_field_names = driver->point_fields();
  return s;
}

/// The collapse rule of a suction stage (docs/fe2.md, "Suction change"): the
/// last step k whose rate (u_k - u_{k-1}) / (x_k - x_{k-1}) exceeds `ratio`
/// times the first step's, u_0 / x_0 (from u = 0 at x = 0); 0 when none. The
/// last, not the first: a slope that runs away at the end may have had a
/// local snap before (a rate jump it recovered from). x strictly increasing.
std::size_t
last_rate_jump(const std::vector<double> &x, const std::vector<double> &u, double ratio)
{
  if (x.size() < 2 || !(x[0] > 0.0))
    return 0;
  const double r0  = u[0] / x[0];
  std::size_t last = 0;
  for (std::size_t k = 1; k < x.size(); ++k)
    if (r0 > 0.0 && (u[k] - u[k - 1]) / (x[k] - x[k - 1]) > ratio * r0)
      last = k;
  return last;
}

/// Loading's step control and limit criteria.
macro::StepControl step_control(const macro::LoadingParameters &ld)
{
  macro::StepControl ctl;
  ctl.initial_step          = ld.initial_step;
  ctl.min_step              = ld.min_step;
  ctl.max_step              = ld.max_step;
  ctl.growth                = ld.growth;
  ctl.fast_iterations       = ld.fast_iterations;
  ctl.max_new_failure_share = ld.max_new_failure_share;
  ctl.plateau_ratio         = ld.plateau_ratio;
  ctl.peak_window           = ld.peak_window;
  ctl.max_steps             = ld.max_steps;
  return ctl;
}

macro::LimitCriteria limit_criteria(const macro::LoadingParameters &ld)
{
  macro::LimitCriteria criteria;
  criteria.drop              = ld.limit_drop;
  criteria.plateau_tolerance = ld.plateau_tolerance;
  criteria.window            = ld.plateau_window;
  criteria.collapse_ratio    = ld.collapse_ratio;
  return criteria;
}

/// One run of fe2, in the order of its steps: the constructor sets up the
/// problem and its points (setup_points), run() opens the outputs
/// (open_outputs), runs the stages of Loading/Type (run_settlement,
/// run_gravity_increase, run_strength_reduction; each converged step through
/// on_step), reads the limit from the curve, puts the analytic reference
/// beside it (footing_reference, slope_reference) and writes summary.json
/// (write_summary).
template <int dim>
class Fe2Run
{
 public:
  Fe2Run(const Fe2Parameters &p,
         MPI_Comm comm,
         const std::string &used_prm,
         Fe2Driver<dim> *driver);
  Fe2Result run();

 private:
  // set-up
  void setup_points();
  void warn_loose_slope_hold() const;
  void open_outputs();
  // the steps
  void write_fields(double time);
  void checkpoint();
  void on_step(const macro::StepInfo &i);
  macro::StageResult run_stage(unsigned int k, const macro::LoadStage &st);
  // the stages of Loading/Type
  void run_settlement();
  void run_gravity_increase(macro::LoadStage st);
  void run_strength_reduction(macro::LoadStage st);
  void run_load_control();
  void run_suction_change();
  macro::StageResult run_suction_gravity();
  macro::StageResult run_suction_stage();
  void read_suction_limit(const macro::StageResult &r);
  void record_failure_state();
  void suction_reference();
  void suction_reference_cells();
  // analytic references and the summary
  std::pair<double, bool> analytic_cohesion(double phi) const;
  void footing_reference();
  void slope_reference();
  void report_explicit_warnings() const;
  void write_summary();

  const Fe2Parameters &p;
  const MPI_Comm comm;
  const std::string &used_prm;
  Fe2Driver<dim> *const driver;
  const bool root;
  const macro::MacroParameters &m;
  const macro::LoadingParameters &ld;
  const macro::MaterialParameters &mat;
  const std::string &dir;
  const bool footing;
  const double gamma; ///< [N/m^3]
  const bool weight;
  const double q0; ///< Loading/Surcharge [Pa]
  const bool geostatic;
  const bool srm; ///< Loading/Type = strength reduction
  const bool mc;  ///< Material/Model = mohr coulomb

  macro::ProblemSettings<dim> s;
  std::unique_ptr<macro::Problem<dim>> problem;
  // The envelope of the analytic references: the cells' calibrated one in a
  // DEM run that has it (Coupling/Envelope = calibrated), else Material's.
  std::optional<CellEnvelope> envelope;
  double c_prime = 0.0, phi_ref = 0.0, phi_ref_residual = 0.0;
  std::string phi_name;
  Fe2Context<dim> context;
  macro::MaterialFactory<dim> factory;
  const macro::LimitCriteria criteria;
  const macro::StepControl ctl;

  Fe2Result res;
  std::ostringstream curve;
  std::string fingerprint;
  bool resumed = false;
  RunState rs;
  std::unique_ptr<HistoryWriter<dim>> histories;
  std::unique_ptr<Fe2ParticleOutput<dim>> particles;
  unsigned int field_index = 0;
  Timer wall;
  double last_written = -1.0;
  double stage_end    = 1.0;
  // the wall time and load factor at which this invocation began the stage
  // (the ETA on stderr)
  double eta_start_time = 0.0, eta_start_lambda = 0.0;
  macro::StepInfo last;
  // explicit dynamics with a hold: steps that ended above Explicit tolerance
  unsigned int unbalanced_steps = 0;
  double worst_unbalance        = 0.0;
  unsigned int current_stage = 0, steps_this_run = 0;
  // Type = suction change: the owned displacement at the start of the
  // suction stage (its collapse is read from the displacement since then)
  bool suction_stage = false;
  std::vector<double> stage_start;
  double stage_start_suction = 0.0; ///< mean p_s of the points then [Pa]
  double mean_point_suction_stress() const;
  /// Mean S_r [-] and unit weight gamma [N/m^3] of the points (a wet DEM
  /// point's own S_r, else Material's S_r(s) at its suction; collective).
  std::pair<double, double> mean_point_saturation_and_weight() const;
  /// at the suction stage's start: mean S_r and gamma of the points
  double stage_start_saturation = 0.0, stage_start_weight = 0.0;
  /// the points' mean S_r at the failure suction (curve row of the limit)
  double saturation_at_failure = -1.0;
};

template <int dim>
Fe2Run<dim>::Fe2Run(const Fe2Parameters &p_,
                    MPI_Comm comm_,
                    const std::string &used_prm_,
                    Fe2Driver<dim> *driver_)
    : p(p_)
    , comm(comm_)
    , used_prm(used_prm_)
    , driver(driver_)
    , root(Utilities::MPI::this_mpi_process(comm_) == 0)
    , m(p_.macro)
    , ld(p_.loading)
    , mat(p_.material)
    , dir(p_.output.directory)
    , footing(m.geometry == macro::Geometry::footing)
    , gamma(mat.unit_weight_at(ld.suction_at(0.0, mat.water_density), ld.gravity))
    , weight(ld.self_weight || ld.type != macro::LoadingType::settlement)
    , q0(ld.surcharge)
    , geostatic(footing && weight)
    , srm(ld.type == macro::LoadingType::strength_reduction)
    , mc(mat.model == macro::MaterialParameters::Model::mohr_coulomb)
    , criteria(limit_criteria(ld))
    , ctl(step_control(ld))
{
  if (root)
  {
    std::filesystem::create_directories(dir);
    macro::write_file_atomically(dir + "/used.prm", used_prm);
  }
  MPI_Barrier(comm);
  s       = problem_settings<dim>(p, driver);
  problem = std::make_unique<macro::Problem<dim>>(comm, s);
  make_mesh<dim>(m, problem->triangulation());
  setup_points();
}

/// The points at the Gauss points (the driver's, else Material's continuum)
/// and the references' envelope.
template <int dim>
void Fe2Run<dim>::setup_points()
{
  envelope = driver ? driver->envelope() : std::optional<CellEnvelope>();
  c_prime  = envelope ? envelope->cohesion : mat.cohesion;
  phi_ref  = envelope ? envelope->friction_angle_deg : mat.friction_angle;
  phi_ref_residual =
      envelope ? envelope->residual_friction_angle_deg
               : (mat.softening_plastic_strain > 0.0 ? mat.residual_friction_angle : 0.0);
  phi_name = envelope ? "phi = the cells' calibrated " + envelope->test + " peak angle"
                      : "phi = " + (driver ? driver->material_angle_name()
                                           : std::string("Material/Friction angle"));
  const double k0     = 1.0 - std::sin(mat.friction_angle * M_PI / 180.0);
  context.unit_weight = weight ? gamma : 0.0;
  context.geostatic   = geostatic;
  context.suction     = [this](const Point<dim> &x)
  { return ld.suction_at(x[1], mat.water_density); };
  // sigma_v = q0 + gamma depth (ground surface at y = 0), K0 sigma_v horizontally
  const double g = gamma, q = q0;
  const bool geo         = geostatic;
  context.initial_stress = [g, k0, q, geo](const Point<dim> &x)
  {
    macro::Stress3 sigma0;
    if (geo || q > 0.0)
    {
      sigma0[1][1] = -q + (geo ? g * std::min(x[1], 0.0) : 0.0);
      sigma0[0][0] = sigma0[2][2] = k0 * sigma0[1][1];
    }
    return sigma0;
  };
  factory = [this](const Point<dim> &x, const double reduction)
  {
    return macro::make_material_point(
        mat, context.suction(x), context.initial_stress(x), reduction, true);
  };
  if (driver)
    if (auto f = driver->factory(*problem, context))
      factory = f;
  problem->setup(factory);
  if (driver)
    driver->after_setup(*problem);
}

// A slope's collapse under explicit dynamics: the out-of-balance is measured
// over the whole domain, the mechanism is local, so a loose hold lets a
// slope past its collapse creep on "in equilibrium" (the continuum slope of
// verification/fe2_explicit_slope_collapse stands to gravity factor 2.25 at
// 5e-3, 1.8 at 1e-3, and collapses as with Newton, 1.65-1.69, at 5e-4). A
// motion hold (the block must come to rest) finds it at 5e-3 too: 1.65 with
// Explicit motion tolerance 0.1 or 0.02.
template <int dim>
void Fe2Run<dim>::warn_loose_slope_hold() const
{
  constexpr double slope_tolerance = 5e-4, motion_limit = 0.1;
  const macro::ExplicitSettings &ex = s.solver.explicit_dynamics;
  const bool force_hold = ex.tolerance > 0.0 && ex.tolerance <= slope_tolerance;
  const bool motion_hold =
      ex.motion_tolerance > 0.0 && ex.motion_tolerance <= motion_limit;
  if (root && ld.type != macro::LoadingType::settlement &&
      s.solver.strategy == macro::SolutionStrategy::explicit_dynamics && !force_hold &&
      !motion_hold)
    std::fprintf(
        stderr,
        "[fe2] warning: Macro/Explicit tolerance = %g, Explicit motion tolerance "
        "= %g: a load-controlled stage (Loading/Type = %s) finds its collapse "
        "only with a hold to at most %g or a motion hold to at most %g "
        "(docs/fe2.md, \"Failure detection\")\n",
        ex.tolerance,
        ex.motion_tolerance,
        macro::to_string(ld.type).c_str(),
        slope_tolerance,
        motion_limit);
}

/// The checkpoint to continue from (fe2 --restart) or curve.csv's header, the
/// point histories and the particle files.
template <int dim>
void Fe2Run<dim>::open_outputs()
{
  fingerprint = restart_fingerprint(used_prm);
  resumed     = !p.restart_dir.empty();
  if (resumed)
  {
    if (srm)
      throw std::runtime_error(
          "fe2 --restart: Loading/Type = strength reduction writes no checkpoints");
    rs = read_checkpoint<dim>(p.restart_dir + "/checkpoint.h5", *problem, fingerprint);
    if (driver)
      driver->restore_counters(rs.driver_counters);
    curve << rs.curve;
    res.steps             = rs.steps_before;
    res.newton_iterations = rs.newton_before;
    if (root)
      std::fprintf(stderr,
                   "[fe2] restart from %s/checkpoint.h5 at step %u\n",
                   p.restart_dir.c_str(),
                   problem->global_step());
  }
  else if (srm)
    curve << "trial,strength_reduction_factor,stable,steps,newton_iterations,cuts,wall_"
             "time_s\n";
  else
    curve << "step,stage,load_factor,gravity_factor,settlement_m,reaction,pressure_Pa,"
             "newton_iterations,newton_at_floor,residual_ratio,cuts,failed_share,new_"
             "failed_share,"
             "max_utilisation,"
             "band_to_surface,wall_time_s,max_displacement_m,kinetic_energy_ratio,"
             "motion_ratio"
          << (ld.type == macro::LoadingType::suction_change
                  ? ",suction_Pa,stage_displacement_m,mean_"
                    "suction_stress_Pa,mean_degree_of_"
                    "saturation,mean_unit_weight_N_m3"
                  : "")
          << (driver ? driver->curve_columns() : std::string()) << "\n";
  if (p.histories && !srm)
    histories = std::make_unique<HistoryWriter<dim>>(
        dir, *problem, resumed ? p.restart_dir : "", rs.history_rows);
  if (p.particle_interval > 0 && driver && !srm)
    particles = std::make_unique<Fe2ParticleOutput<dim>>(
        p, *problem, dir, resumed, resumed ? problem->global_step() : 0);
  field_index          = resumed ? rs.field_index : 0;
  last_written         = resumed ? rs.last_written : -1.0;
  last.settlement      = rs.last_settlement;
  last.band_to_surface = rs.last_band;
  last.global_step     = rs.last_global_step;
}

template <int dim>
void Fe2Run<dim>::write_fields(const double time)
{
  if (p.output.write_fields && time != last_written)
    problem->output_results(dir, "fields", field_index++, time);
  last_written = time;
}

template <int dim>
void Fe2Run<dim>::checkpoint()
{
  Timer t;
  rs.stage            = current_stage;
  rs.stage_state      = problem->stage_state();
  rs.steps_before     = res.steps;
  rs.newton_before    = res.newton_iterations;
  rs.last_settlement  = last.settlement;
  rs.last_band        = last.band_to_surface;
  rs.last_global_step = last.global_step;
  rs.field_index      = field_index;
  rs.last_written     = last_written;
  rs.curve            = curve.str();
  rs.history_rows     = histories ? histories->rows() : 0;
  if (driver)
    rs.driver_counters = driver->counters(*problem);
  if (histories)
    histories->flush();
  RunState w = rs;
  w.wall_before += wall.wall_time();
  write_checkpoint<dim>(dir + "/checkpoint.h5", *problem, w, fingerprint);
  if (root)
    std::fprintf(stderr,
                 "[fe2] checkpoint at step %u: %s/checkpoint.h5, %.3g MB in %.3g s\n",
                 problem->global_step(),
                 dir.c_str(),
                 std::filesystem::file_size(dir + "/checkpoint.h5") / 1e6,
                 t.wall_time());
}

/// After each converged step: the curve.csv row, the progress line, the
/// fields, histories, particles and checkpoint; Output/Stop after steps.
template <int dim>
void Fe2Run<dim>::on_step(const macro::StepInfo &i)
{
  last = i;
  if (s.solver.strategy == macro::SolutionStrategy::explicit_dynamics &&
      s.solver.explicit_dynamics.tolerance > 0.0 &&
      i.residual_ratio > s.solver.explicit_dynamics.tolerance * (1.0 + 1e-9))
  {
    ++unbalanced_steps;
    worst_unbalance = std::max(worst_unbalance, i.residual_ratio);
  }
  curve << i.global_step << ',' << i.stage << ',' << i.load_factor << ',' << i.gravity
        << ',' << i.settlement << ',' << i.reaction << ',' << i.pressure << ','
        << i.newton_iterations << ',' << (i.at_noise_floor ? 1 : 0) << ','
        << i.residual_ratio << ',' << i.cuts << ',' << i.failed_share << ','
        << i.new_failed_share << ',' << i.max_utilisation << ','
        << (i.band_to_surface ? 1 : 0) << ',' << i.wall_time << ',' << i.max_displacement
        << ',' << i.kinetic_energy_ratio << ',' << i.motion_ratio;
  if (ld.type == macro::LoadingType::suction_change)
  {
    // the suction at y = 0 and the largest displacement since the suction
    // stage began (0 in the gravity stage)
    const double lambda = suction_stage ? i.load_factor : 0.0;
    double du           = 0.0;
    if (suction_stage)
    {
      std::size_t k = 0;
      for (const auto j : problem->dof_handler().locally_owned_dofs())
        du = std::max(du, std::abs(problem->solution()(j) - stage_start[k++]));
      du = Utilities::MPI::max(du, comm);
    }
    const auto [sr, gw] = mean_point_saturation_and_weight();
    curve << ',' << ld.suction_change_at(0.0, lambda, mat.water_density) << ',' << du
          << ',' << mean_point_suction_stress() << ',' << sr << ',' << gw;
  }
  std::string extra;
  if (driver)
    driver->after_step(*problem, i, curve, extra);
  curve << '\n';
  if (root)
  {
    macro::write_file_atomically(dir + "/curve.csv", curve_file(curve.str(), dim));
    // share of the stage done in this invocation, and the time it took
    const double f0  = std::min(eta_start_lambda / stage_end, 1.0 - 1e-9);
    const double f   = std::max(1e-9, (i.load_factor / stage_end - f0) / (1.0 - f0));
    const double t   = wall.wall_time();
    const double eta = (t - eta_start_time) * (1.0 - f) / f;
    std::fprintf(
        stderr,
        "[fe2] %s step %u  lambda %.4g  settlement %.4g m  q %.5g Pa  newton %u  "
        "failed %.3f  elapsed %.1f s  ETA %.1f s%s\n",
        i.stage.c_str(),
        i.step,
        i.load_factor,
        i.settlement,
        i.pressure,
        i.newton_iterations,
        i.failed_share,
        t,
        eta,
        extra.c_str());
  }
  if (p.output.every > 0 && i.global_step % p.output.every == 0)
    write_fields(i.global_step);
  if (histories)
    histories->append(i);
  if (particles)
    particles->after_step(i.global_step);
  const bool stop = p.stop_after > 0 && ++steps_this_run >= p.stop_after;
  if (!srm &&
      ((p.checkpoint_interval > 0 && i.global_step % p.checkpoint_interval == 0) || stop))
    checkpoint();
  if (stop)
    throw StopRun();
}

template <int dim>
macro::StageResult Fe2Run<dim>::run_stage(const unsigned int k,
                                          const macro::LoadStage &st)
{
  current_stage = k;
  if (resumed && k < rs.stage)
    return macro::StageResult(); // finished before the checkpoint (counted in rs)
  // the ETA counts from where this invocation starts the stage (a restart:
  // the checkpoint's load factor, not 0)
  eta_start_time   = wall.wall_time();
  eta_start_lambda = resumed && k == rs.stage ? rs.stage_state.lambda : 0.0;
  return problem->run_stage(
      st,
      [this](const macro::StepInfo &i) { on_step(i); },
      resumed && k == rs.stage ? &rs.stage_state : nullptr);
}

/// Loading/Type = settlement: the geostatic stage (under self weight), then
/// the footing pushed to Maximum settlement; the capacity is what the curve
/// shows, whatever stopped the stage.
template <int dim>
void Fe2Run<dim>::run_settlement()
{
  if (!footing)
    throw std::runtime_error(
        "fe2: Loading/Type = settlement needs Macro/Geometry = footing");
  if (geostatic)
  {
    macro::LoadStage g;
    g.name                 = "geostatic";
    g.gravity              = [](double) { return 1.0; };
    g.control              = ctl;
    g.control.initial_step = g.control.max_step = 1.0;
    stage_end                                   = 1.0;
    const auto r                                = run_stage(0, g);
    res.steps += r.steps;
    res.newton_iterations += r.newton_iterations;
  }
  macro::LoadStage st;
  st.name        = "footing";
  const bool geo = geostatic;
  st.gravity     = [geo](double) { return geo ? 1.0 : 0.0; };
  const double d = ld.max_settlement;
  st.settlement  = [d](double l) { return d * l; };
  st.limit =
      ld.stop_at_peak ? macro::LimitMode::peak_load : macro::LimitMode::non_convergence;
  st.control   = ctl;
  stage_end    = 1.0;
  const auto r = run_stage(geostatic ? 1 : 0, st);
  res.steps += r.steps;
  res.newton_iterations += r.newton_iterations;
  res.message           = r.message;
  res.peak_pressure     = r.peak_pressure;
  res.limit_reaction    = r.peak_reaction;
  res.settlement_at_end = last.settlement;
  res.band_to_surface   = last.band_to_surface;
  const macro::LimitFinding f =
      macro::find_footing_limit(curve_values(curve.str(), "footing", "settlement_m"),
                                curve_values(curve.str(), "footing", "pressure_Pa"),
                                criteria,
                                curve_values(curve.str(), "footing", "residual_ratio"));
  res.limit_kind        = fe2_limit_kind(f.kind);
  res.limit_detected    = f.kind != macro::LimitKind::none;
  res.limit_pressure    = res.limit_detected ? f.value : 0.0;
  res.residual_pressure = f.residual;
  res.limit_description = "settlement " + f.description;
  if ((mc || envelope) && ld.suction_distribution == macro::SuctionDistribution::uniform)
    footing_reference();
}

/// c = c' + p_s tan(phi) of the analytic references: p_s of the prepared DEM
/// cells (their mean) in a DEM run, else Material's suction stress; second:
/// whether it came from the cells.
template <int dim>
std::pair<double, bool> Fe2Run<dim>::analytic_cohesion(const double phi) const
{
  const double ps_cells =
      driver ? driver->cells_suction_stress() : std::numeric_limits<double>::quiet_NaN();
  const bool cells = std::isfinite(ps_cells);
  return {c_prime +
              (cells ? ps_cells * std::tan(phi) : mat.apparent_cohesion(ld.suction)),
          cells};
}

/// Prandtl-Reissner (weightless) or the superposition estimate (with self
/// weight) at the reference's peak and residual angles.
template <int dim>
void Fe2Run<dim>::footing_reference()
{
  const double phi      = phi_ref * M_PI / 180.0;
  const auto [c, cells] = analytic_cohesion(phi);
  res.analytic_cohesion = c;
  auto capacity         = [&](const double angle, const double cohesion)
  {
    double q = cohesion * prandtl_nc(angle) + q0 * prandtl_nq(angle);
    if (geostatic)
      q += 0.5 * gamma * m.footing_width * vesic_ngamma(angle);
    return q;
  };
  res.analytic                    = capacity(phi, c);
  res.analytic_friction_angle_deg = phi_ref;
  if (phi_ref_residual > 0.0)
  {
    const double phi_r    = phi_ref_residual * M_PI / 180.0;
    res.analytic_residual = capacity(phi_r, analytic_cohesion(phi_r).first);
  }
  const std::string terms =
      "c = c' + p_s tan(phi), " + phi_name + ", q = Loading/Surcharge" +
      (cells ? ", p_s = mean suction stress of the prepared DEM cells" : "") + ") [Pa]";
  res.analytic_name = "Prandtl-Reissner c N_c + q N_q (weightless soil, exact; " + terms;
  if (geostatic)
    res.analytic_name =
        "c N_c + q N_q + gamma B N_gamma / 2 (superposition, an estimate; "
        "Prandtl-Reissner N_c, N_q, Vesic N_gamma = 2 (N_q + 1) tan(phi); " +
        terms;
}

/// Loading/Type = gravity increase: collapse where the displacement runs
/// away (any strategy); Newton's non-convergence counts only with a failed
/// band to the surface.
template <int dim>
void Fe2Run<dim>::run_gravity_increase(macro::LoadStage st)
{
  st.end = stage_end = ld.max_gravity_factor;
  for (double *v : {&st.control.initial_step, &st.control.min_step, &st.control.max_step})
    *v *= st.end;
  const auto r          = run_stage(0, st);
  res.steps             = r.steps;
  res.newton_iterations = r.newton_iterations;
  res.message           = r.message;
  res.band_to_surface   = last.band_to_surface;
  // An explicit step in which a point failed is not in the curve, but how
  // far it ran before the point failed is a rate too (a lower bound: the
  // motion was cut short).
  std::vector<double> factors = curve_values(curve.str(), "gravity", "gravity_factor");
  std::vector<double> displacements =
      curve_values(curve.str(), "gravity", "max_displacement_m");
  const bool attempt = r.failed_attempt_load_factor >= 0.0 && !factors.empty() &&
                       r.failed_attempt_load_factor > factors.back();
  if (attempt)
  {
    factors.push_back(r.failed_attempt_load_factor);
    displacements.push_back(r.failed_attempt_displacement);
  }
  const macro::LimitFinding f = macro::find_collapse(factors, displacements, criteria);
  res.limit_description       = "gravity factor " + f.description;
  if (attempt && f.kind == macro::LimitKind::collapse &&
      f.value == factors[factors.size() - 2])
    res.limit_description += " (the step in which a point failed: the displacement "
                             "ran away before the point's cell broke)";
  if (f.kind == macro::LimitKind::collapse)
  {
    res.limit_kind           = Fe2LimitKind::collapse;
    res.limit_gravity_factor = f.value;
  }
  else if (r.did_not_rest && factors.size() >= 2)
  {
    // the motion hold: the last step's mechanism did not come to rest (its
    // hold stopped once the block kept the loading's velocity, so its
    // displacement may be too short for the rate rule)
    res.limit_kind           = Fe2LimitKind::collapse;
    res.limit_gravity_factor = factors[factors.size() - 2];
    res.limit_description    = "gravity factor collapse: the step to " +
                            std::to_string(factors.back()) + " did not come to rest (" +
                            r.message + ")";
  }
  else if (r.limit_detected && last.band_to_surface)
  {
    res.limit_kind           = Fe2LimitKind::no_equilibrium;
    res.limit_gravity_factor = r.limit_load_factor;
    res.limit_description    = "gravity factor: no equilibrium beyond " +
                            std::to_string(r.limit_load_factor) +
                            " at the minimum step, with a band of failed points "
                            "from the base of the slope to its surface";
  }
  res.limit_detected = res.limit_kind != Fe2LimitKind::none;
  if (!res.limit_detected)
    res.limit_gravity_factor = r.limit_load_factor; // the last that stood
}

/// Loading/Type = strength reduction: the factor of safety by bisection, a
/// curve.csv row per trial.
template <int dim>
void Fe2Run<dim>::run_strength_reduction(macro::LoadStage st)
{
  unsigned int trial = 0;
  st.end = stage_end   = 1.0;
  res.factor_of_safety = problem->factor_of_safety(
      factory,
      st,
      ld.fs_low,
      ld.fs_high,
      ld.fs_tolerance,
      [&](double f, bool stable, const macro::StageResult &r)
      {
        ++trial;
        res.steps += r.steps;
        res.newton_iterations += r.newton_iterations;
        curve << trial << ',' << f << ',' << (stable ? 1 : 0) << ',' << r.steps << ','
              << r.newton_iterations << ',' << r.cuts << ',' << wall.wall_time() << '\n';
        if (root)
        {
          macro::write_file_atomically(dir + "/curve.csv", curve_file(curve.str(), dim));
          std::fprintf(stderr,
                       "[fe2] strength reduction trial %u  F %.4f  %s  elapsed %.1f s\n",
                       trial,
                       f,
                       stable ? "stable" : "unstable",
                       wall.wall_time());
        }
      });
  res.limit_detected    = true;
  res.limit_kind        = Fe2LimitKind::factor_of_safety;
  res.message           = "bisection bracket below FS tolerance";
  res.limit_description = "factor of safety " + std::to_string(res.factor_of_safety) +
                          " (bisection to Loading/FS tolerance)";
}

/// The slope's load-controlled stage (gravity increase or strength reduction).
template <int dim>
void Fe2Run<dim>::run_load_control()
{
  if (!mc)
    throw std::runtime_error("fe2: Loading/Type = " + macro::to_string(ld.type) +
                             " needs Material/Model = mohr coulomb");
  macro::LoadStage st;
  st.name    = "gravity";
  st.gravity = [](double l) { return l; };
  st.limit   = macro::LimitMode::non_convergence;
  st.control = ctl;
  if (ld.type == macro::LoadingType::gravity_increase)
    run_gravity_increase(st);
  else
    run_strength_reduction(st);
  if (m.geometry == macro::Geometry::slope && m.slope_angle >= 90.0 &&
      ld.suction_distribution == macro::SuctionDistribution::uniform)
    slope_reference();
}

/// Loading/Type = suction change (a slope), in its steps: gravity to 1 at the
/// initial suction field (run_suction_gravity), then the suction stage
/// (LoadingParameters::suction_change_at) in lambda from 0 to 1
/// (run_suction_stage); its collapse is read from the displacement since the
/// stage began (read_suction_limit), the suction at failure is the field's at
/// y = 0 at the last lambda that stood, with the points' S_r and unit weight
/// there (record_failure_state); then the analytic reference.
template <int dim>
void Fe2Run<dim>::run_suction_change()
{
  const auto gravity    = run_suction_gravity();
  res.steps             = gravity.steps;
  res.newton_iterations = gravity.newton_iterations;
  const auto r          = run_suction_stage();
  res.steps += r.steps;
  res.newton_iterations += r.newton_iterations;
  res.message         = r.message;
  res.band_to_surface = last.band_to_surface;
  read_suction_limit(r);
  record_failure_state();
  if (m.slope_angle >= 90.0 &&
      ld.suction_distribution == macro::SuctionDistribution::uniform &&
      ld.suction_change == macro::SuctionChange::uniform)
  {
    if (p.dem.fidelity == Fidelity::full)
      suction_reference_cells();
    else
      suction_reference();
  }
}

/// The gravity stage of a suction change (the slope must stand under its own
/// weight), then the state the suction stage is measured from.
template <int dim>
macro::StageResult Fe2Run<dim>::run_suction_gravity()
{
  if (!mc || footing)
    throw std::runtime_error("fe2: Loading/Type = suction change needs Macro/Geometry = "
                             "slope and Material/Model = mohr coulomb");
  if (resumed)
    throw std::runtime_error("fe2 --restart: Loading/Type = suction change cannot be "
                             "continued from a checkpoint (not implemented)");
  macro::LoadStage g;
  g.name    = "gravity";
  g.gravity = [](double l) { return l; };
  g.limit   = macro::LimitMode::non_convergence;
  // the gravity ramp in steps of 0.25 (cut when needed); Loading's step
  // sizes are the suction stage's (they set how finely the failure suction
  // is found)
  g.control              = ctl;
  g.control.initial_step = g.control.max_step = 0.25;
  stage_end                                   = 1.0;
  const auto r                                = run_stage(0, g);
  // a last gravity step that did not come to rest (explicit dynamics with a
  // motion hold) reaches the stage's end but does not stand either
  if (!r.reached_end || r.did_not_rest)
    throw std::runtime_error(
        "fe2: Loading/Type = suction change: the slope does not stand under its own "
        "weight at the initial suction (" +
        r.message + "); raise Loading/Suction or lower the slope");
  for (const auto j : problem->dof_handler().locally_owned_dofs())
    stage_start.push_back(problem->solution()(j));
  stage_start_suction = mean_point_suction_stress();
  std::tie(stage_start_saturation, stage_start_weight) =
      mean_point_saturation_and_weight();
  suction_stage = true;
  return r;
}

/// The suction stage: lambda from 0 to 1 at full gravity.
template <int dim>
macro::StageResult Fe2Run<dim>::run_suction_stage()
{
  macro::LoadStage st;
  st.name                                = "suction";
  st.gravity                             = [](double) { return 1.0; };
  const macro::LoadingParameters loading = ld;
  const double rho_w                     = mat.water_density;
  st.suction = [loading, rho_w](const double y, const double lambda)
  { return loading.suction_change_at(y, lambda, rho_w); };
  st.limit   = macro::LimitMode::non_convergence;
  st.control = ctl;
  // explicit dynamics with a motion hold: rest and runaway are judged against
  // the gravity stage's loading velocity (a suction step's own, the creep of
  // a small change of p_s, lies below the DEM cells' noise: the FE² cut's
  // first step from 100 kPa "ran away" at 1.5 times it, 0.76 mm in 600 time
  // steps)
  st.motion_reference = problem->largest_loading_speed();
  return run_stage(1, st);
}

/// The limit of the suction stage from its curve rows: a motion that did not
/// come to rest, a collapse by the rate rule, or no equilibrium with a band
/// of failed points to the surface; else the last load factor that stood.
template <int dim>
void Fe2Run<dim>::read_suction_limit(const macro::StageResult &r)
{
  // The collapse rule on the displacement against the change of the mean
  // suction stress of the points, |p_s,mean - p_s,mean(start)| (the load the
  // stage puts on the skeleton), not against lambda: a water table or a
  // wetting front changes no point in its first steps (the first rate would
  // be 0), and p_s(s) may be flat at the start (cells' bridges: dp_s/ds small
  // at high suction), which would make any later rate look like a collapse.
  // Steps that changed no suction stress are skipped.
  const std::vector<double> lambdas = curve_values(curve.str(), "suction", "load_factor");
  const std::vector<double> du =
      curve_values(curve.str(), "suction", "stage_displacement_m");
  const std::vector<double> means =
      curve_values(curve.str(), "suction", "mean_suction_stress_Pa");
  std::vector<double> change, moved, at;
  const double tiny = 1e-9 * std::max(1.0, stage_start_suction);
  for (std::size_t k = 0; k < lambdas.size(); ++k)
  {
    const double x = std::abs(means[k] - stage_start_suction);
    if (x > (change.empty() ? 0.0 : change.back()) + tiny)
    {
      change.push_back(x);
      moved.push_back(du[k]);
      at.push_back(lambdas[k]);
    }
  }
  const std::size_t k = last_rate_jump(change, moved, criteria.collapse_ratio);
  std::ostringstream os;
  if (r.did_not_rest && !lambdas.empty())
  {
    // explicit dynamics with a motion hold: the last step's mechanism did not
    // come to rest (it ran away); the failure is the last suction at rest, the
    // step before it (the suction stage's start when it was the first step).
    // The runaway itself marks the collapse, whatever the rate rule reads
    // from a flat p_s(s).
    res.limit_kind        = Fe2LimitKind::collapse;
    res.limit_load_factor = lambdas.size() >= 2 ? lambdas[lambdas.size() - 2] : 0.0;
    os << "suction stage collapse: the step to load factor " << lambdas.back()
       << " did not come to rest (" << r.message << ")";
  }
  else if (k > 0 && !r.reached_end)
  {
    res.limit_kind        = Fe2LimitKind::collapse;
    res.limit_load_factor = at[k - 1];
    os << "suction stage collapse: the rate of the displacement per unit change of the "
          "points' mean suction stress exceeded "
       << criteria.collapse_ratio << " times its initial value last between load factors "
       << at[k - 1] << " and " << at[k];
  }
  else
  {
    os << "suction stage: no collapse";
    if (k > 0)
      os << " (the displacement rate jumped between load factors " << at[k - 1] << " and "
         << at[k] << ", but the slope stood to the end of the stage)";
  }
  res.limit_description = os.str();
  if (res.limit_kind != Fe2LimitKind::collapse && r.limit_detected &&
      last.band_to_surface)
  {
    res.limit_kind        = Fe2LimitKind::no_equilibrium;
    res.limit_load_factor = r.limit_load_factor;
    res.limit_description = "suction stage: no equilibrium beyond load factor " +
                            std::to_string(r.limit_load_factor) +
                            " at the minimum step, with a band of failed points "
                            "from the base of the slope to its surface";
  }
  else if (res.limit_kind != Fe2LimitKind::collapse)
  {
    res.limit_load_factor = r.limit_load_factor; // the last that stood
    if (r.limit_detected)
      res.limit_description += "; the stage stopped: " + r.message +
                               " (no band of failed points from the base to the "
                               "surface: not counted as a collapse)";
  }
  res.limit_detected = res.limit_kind != Fe2LimitKind::none;
}

/// The suction at failure (the field's at y = 0), and the points' mean S_r
/// and gamma there (its curve row; the stage's start when it failed in its
/// first step).
template <int dim>
void Fe2Run<dim>::record_failure_state()
{
  res.failure_suction =
      ld.suction_change_at(0.0, res.limit_load_factor, mat.water_density);
  const std::vector<double> lambdas = curve_values(curve.str(), "suction", "load_factor");
  const std::vector<double> srs =
      curve_values(curve.str(), "suction", "mean_degree_of_saturation");
  const std::vector<double> gws =
      curve_values(curve.str(), "suction", "mean_unit_weight_N_m3");
  saturation_at_failure      = stage_start_saturation;
  res.unit_weight_at_failure = stage_start_weight;
  for (std::size_t j = 0; j < lambdas.size(); ++j)
    if (std::abs(lambdas[j] - res.limit_load_factor) < 1e-12)
    {
      saturation_at_failure      = srs[j];
      res.unit_weight_at_failure = gws[j];
    }
}

/// The mean S_r and unit weight of the Gauss points (collective).
template <int dim>
std::pair<double, double> Fe2Run<dim>::mean_point_saturation_and_weight() const
{
  double sr = 0.0, gw = 0.0, n = 0.0;
  for (const auto &cell : problem->triangulation().active_cell_iterators())
    if (cell->is_locally_owned())
      for (const auto &d : problem->point_data(cell))
      {
        const double own = d->point->degree_of_saturation();
        const double s =
            own >= 0.0 ? own : mat.degree_of_saturation_at(d->point->state().suction);
        sr += s;
        gw += mat.unit_weight_at_saturation(s, ld.gravity);
        n += 1.0;
      }
  n = Utilities::MPI::sum(n, comm);
  if (!(n > 0.0))
    return {0.0, 0.0};
  return {Utilities::MPI::sum(sr, comm) / n, Utilities::MPI::sum(gw, comm) / n};
}

/// The vertical cut's log-spiral bound along the FE² suction stage, from the
/// cells themselves: at every suction of the curve, H_c(s) = N_s c(s) /
/// gamma(s) with c = c' + p_s(s) tan(phi), p_s(s) the points' mean suction
/// stress and gamma(s) their mean unit weight (their cells' S_r) in that row,
/// phi the reference angle (the cells' calibrated angle with Coupling/Envelope
/// = calibrated). The bound at the failure suction, and s_c where H_c(s)
/// crosses the cut's height (linear between the rows; 0 when it does not
/// within the stage).
template <int dim>
void Fe2Run<dim>::suction_reference_cells()
{
  const double phi = phi_ref * M_PI / 180.0;
  const double ns  = macro::vertical_cut_stability_number(phi);
  std::vector<double> s{ld.suction}, ps{stage_start_suction}, gw{stage_start_weight};
  for (const auto &[v, column] : {std::pair{&s, "suction_Pa"},
                                  std::pair{&ps, "mean_suction_stress_Pa"},
                                  std::pair{&gw, "mean_unit_weight_N_m3"}})
  {
    const std::vector<double> c = curve_values(curve.str(), "suction", column);
    v->insert(v->end(), c.begin(), c.end());
  }
  auto height = [&](const std::size_t j)
  { return ns * (c_prime + ps[j] * std::tan(phi)) / gw[j]; };
  const double H                  = m.slope_height;
  res.analytic_friction_angle_deg = phi_ref;
  for (std::size_t j = 0; j < s.size(); ++j)
    if (std::abs(s[j] - res.failure_suction) <= 1e-6 * std::max(1.0, s[j]))
    {
      res.critical_height_at_failure = height(j);
      res.suction_stress_at_failure  = ps[j];
    }
  for (std::size_t j = 1; j < s.size(); ++j)
  {
    const double a = height(j - 1) - H, b = height(j) - H;
    if (a > 0.0 && b <= 0.0)
    {
      const double t = a / (a - b);
      res.analytic   = s[j - 1] + t * (s[j] - s[j - 1]);
      res.analytic_cohesion =
          c_prime + (ps[j - 1] + t * (ps[j] - ps[j - 1])) * std::tan(phi);
      break;
    }
  }
  res.analytic_name =
      "suction s_c [Pa] at which the vertical cut's critical height N_s c(s) / gamma(s) "
      "equals Macro/Slope height along the suction stage, N_s the log-spiral upper bound "
      "(Chen 1975), c = c' + p_s(s) tan(phi) with p_s(s) the points' mean suction stress "
      "and gamma(s) their mean unit weight from their cells' S_r (curve.csv), " +
      phi_name;
}

/// The mean committed suction stress p_s of the Gauss points [Pa] (collective).
template <int dim>
double Fe2Run<dim>::mean_point_suction_stress() const
{
  double sum = 0.0, n = 0.0;
  for (const auto &cell : problem->triangulation().active_cell_iterators())
    if (cell->is_locally_owned())
      for (const auto &d : problem->point_data(cell))
      {
        sum += d->point->state().suction_stress;
        n += 1.0;
      }
  n = Utilities::MPI::sum(n, comm);
  return n > 0.0 ? Utilities::MPI::sum(sum, comm) / n : 0.0;
}

/// The suction s_c at which the vertical cut's log-spiral bound equals its
/// height, N_s(phi) c(s) / gamma(s) = H with c = c' + p_s(s) tan(phi) and
/// gamma(s) from S_r(s) (bisection between the stage's end suctions; 0 when
/// the bound does not cross H there), and the bound at the failure suction.
template <int dim>
void Fe2Run<dim>::suction_reference()
{
  const double phi = phi_ref * M_PI / 180.0;
  const double ns  = macro::vertical_cut_stability_number(phi);
  auto height      = [&](const double suction)
  {
    const double c = c_prime + mat.suction_stress(suction) * std::tan(phi);
    return ns * c / mat.unit_weight_at(suction, ld.gravity);
  };
  const double H                  = m.slope_height;
  double lo                       = std::min(ld.suction, ld.final_suction),
         hi                       = std::max(ld.suction, ld.final_suction);
  res.analytic_friction_angle_deg = phi_ref;
  res.critical_height_at_failure  = height(res.failure_suction);
  res.unit_weight_at_failure      = mat.unit_weight_at(res.failure_suction, ld.gravity);
  if ((height(lo) - H) * (height(hi) - H) > 0.0)
    return; // the bound does not reach H within the stage
  for (int k = 0; k < 200 && hi - lo > 1e-9 * std::max(1.0, hi); ++k)
  {
    const double mid                                        = 0.5 * (lo + hi);
    ((height(mid) - H) * (height(lo) - H) <= 0.0 ? hi : lo) = mid;
  }
  res.analytic          = 0.5 * (lo + hi);
  res.analytic_cohesion = c_prime + mat.suction_stress(res.analytic) * std::tan(phi);
  res.analytic_name =
      "suction s_c [Pa] at which the vertical cut's critical height N_s c(s) / "
      "gamma(s) equals Macro/Slope height, N_s the log-spiral upper bound (Chen 1975; "
      "6.687 at phi = 30 deg), c = c' + p_s(s) tan(phi), gamma(s) = g [(1-n) rho_s + "
      "n S_r(s) rho_w], " +
      phi_name;
}

/// The vertical cut's log-spiral upper bound (Chen 1975) at the reference's
/// angle: the critical gravity factor, or the factor of safety.
template <int dim>
void Fe2Run<dim>::slope_reference()
{
  const double phi                = phi_ref * M_PI / 180.0;
  const auto [c, cells]           = analytic_cohesion(phi);
  res.analytic_cohesion           = c;
  res.analytic_friction_angle_deg = phi_ref;
  if (ld.type == macro::LoadingType::gravity_increase)
  {
    res.analytic = macro::vertical_cut_stability_number(phi) * c / gamma / m.slope_height;
    res.analytic_name =
        std::string("critical gravity factor H_c / H, H_c = N_s c / gamma, N_s the "
                    "log-spiral upper bound (Chen 1975; 6.687 at phi = 30 deg), c = "
                    "c' + p_s tan(phi), ") +
        phi_name + (cells ? ", p_s = mean suction stress of the prepared DEM cells" : "");
  }
  else
  {
    res.analytic =
        c > 0.0 ? macro::vertical_cut_factor_of_safety(c, phi, gamma, m.slope_height)
                : 0.0;
    res.analytic_name =
        "factor of safety F with H_c(c/F, tan(phi)/F) = H, H_c the log-spiral "
        "upper bound (Chen 1975), c = c' + p_s tan(phi)";
  }
}

template <int dim>
void Fe2Run<dim>::report_explicit_warnings() const
{
  if (s.solver.strategy == macro::SolutionStrategy::explicit_dynamics && root &&
      last.kinetic_energy_ratio > 1e-3)
    std::fprintf(stderr,
                 "[fe2] warning: explicit dynamics is not quasi-static: kinetic energy / "
                 "external work = %.3g > 1e-3 at the last step; raise Macro/Explicit "
                 "substeps (a slower loading rate)\n",
                 last.kinetic_energy_ratio);
  if (root && unbalanced_steps > 0)
    std::fprintf(
        stderr,
        "[fe2] warning: explicit dynamics: %u step(s) ended above Macro/Explicit "
        "tolerance = %g (largest out-of-balance %.3g of the load scale; "
        "curve.csv residual_ratio): raise Macro/Explicit hold substeps\n",
        unbalanced_steps,
        s.solver.explicit_dynamics.tolerance,
        worst_unbalance);
}

template <int dim>
Fe2Result Fe2Run<dim>::run()
{
  res.type = ld.type;
  curve << std::setprecision(10);
  warn_loose_slope_hold();
  open_outputs();
  wall.restart();
  try
  {
    if (ld.type == macro::LoadingType::settlement)
      run_settlement();
    else if (ld.type == macro::LoadingType::suction_change)
      run_suction_change();
    else
      run_load_control();
  }
  catch (const StopRun &)
  {
    res.stopped = true;
    res.message = "stopped after " + std::to_string(steps_this_run) +
                  " steps (Output/Stop after steps); continue with fe2 --restart " + dir;
  }
  res.wall_time = rs.wall_before + wall.wall_time();
  if (histories)
    histories->finish();
  report_explicit_warnings();
  if (res.stopped)
  {
    problem->timer().print_summary();
    return res;
  }
  write_fields(last.global_step);
  if (!srm)
    checkpoint(); // at the end: a restart from it reproduces the outputs
  problem->timer()
      .print_summary(); // setup, material setup, assembly, linear solver, output
  write_summary();
  return res;
}

/// The wall time split, then summary.json (rank 0; the driver's block and the
/// provenance are collective).
template <int dim>
void Fe2Run<dim>::write_summary()
{
  {
    const auto t = problem->timer().get_summary_data(TimerOutput::total_wall_time);
    auto get     = [&t](const char *k)
    {
      const auto it = t.find(k);
      return it == t.end() ? 0.0 : it->second;
    };
    res.split.total = res.wall_time;
    res.split.dem   = driver ? Utilities::MPI::max(driver->dem_seconds(), comm) : 0.0;
    res.split.setup = get("setup") + get("material setup");
    // the DEM seconds are summed over the points, thus over a rank's threads:
    // its share of the assembly's wall time is about that over the threads
    const double threads = std::max(1u, m.threads_per_rank);
    res.split.assembly =
        std::max(0.0, get("assembly") - (driver ? driver->dem_seconds() / threads : 0.0));
    res.split.solve  = get("linear solver");
    res.split.output = get("output");
  }
  Json driver_json; // its members (collective: computed on all ranks)
  if (driver)
    driver->summary(*problem, driver_json);
  const Json run_provenance = provenance(comm); // collective
  if (!root)
    return;
  macro::write_file_atomically(dir + "/curve.csv", curve_file(curve.str(), dim));
  const double measured = srm ? res.factor_of_safety
                          : ld.type == macro::LoadingType::settlement ? res.limit_pressure
                          : ld.type == macro::LoadingType::suction_change
                              ? res.failure_suction
                              : res.limit_gravity_factor;
  auto num              = [](const double v) { return json_number(v); };
  Json js;
  js["type"]              = macro::to_string(res.type);
  js["geometry"]          = macro::to_string(m.geometry);
  js["dimension"]         = dim;
  js["cells"]             = problem->triangulation().n_global_active_cells();
  js["dofs"]              = problem->dof_handler().n_dofs();
  js["quadrature_points"] = problem->n_quadrature_points();
  js["mpi_ranks"]         = Utilities::MPI::n_mpi_processes(comm);
  js["limit_detected"]    = res.limit_detected;
  js["limit_kind"]        = to_string(res.limit_kind);
  js["limit_description"] = res.limit_description;
  js["message"]           = res.message;
  if (ld.type == macro::LoadingType::settlement && res.limit_detected)
    js["limit_pressure_Pa"] = num(res.limit_pressure);
  js["peak_pressure_Pa"]            = num(res.peak_pressure);
  js["residual_pressure_Pa"]        = num(res.residual_pressure);
  js["limit_reaction"]              = num(res.limit_reaction);
  js["footing_area"]                = num(problem->footing_area());
  js["settlement_at_end_m"]         = num(res.settlement_at_end);
  js["limit_gravity_factor"]        = num(res.limit_gravity_factor);
  js["factor_of_safety"]            = num(res.factor_of_safety);
  js["band_to_surface"]             = res.band_to_surface;
  js["analytic"]                    = num(res.analytic);
  js["analytic_name"]               = res.analytic_name;
  js["analytic_cohesion_Pa"]        = num(res.analytic_cohesion);
  js["analytic_residual"]           = num(res.analytic_residual);
  js["analytic_friction_angle_deg"] = num(res.analytic_friction_angle_deg);
  // a relative error only of a limit that was found
  if (res.analytic > 0.0 && res.limit_detected)
    js["relative_error"] = num(measured / res.analytic - 1.0);
  if (ld.type == macro::LoadingType::suction_change)
  {
    Json &sc                 = js["suction_change"];
    sc["kind"]               = macro::to_string(ld.suction_change);
    sc["limit_load_factor"]  = num(res.limit_load_factor);
    sc["failure_suction_Pa"] = num(res.failure_suction);
    if (ld.suction_change == macro::SuctionChange::water_table)
      sc["failure_water_table_depth_m"] =
          num((1.0 - res.limit_load_factor) * ld.water_table_depth +
              res.limit_load_factor * ld.final_water_table_depth);
    if (ld.suction_change == macro::SuctionChange::wetting_front)
      sc["failure_front_depth_m"] = num(res.limit_load_factor * ld.final_front_depth);
    sc["unit_weight_initial_N_m3"] = num(gamma);
    // the points' mean S_r and gamma (a wet DEM cell's own S_r, else
    // Material's S_r(s)) at the stage's start and at the failure suction
    sc["mean_degree_of_saturation_initial"]    = num(stage_start_saturation);
    sc["mean_unit_weight_initial_N_m3"]        = num(stage_start_weight);
    sc["mean_degree_of_saturation_at_failure"] = num(saturation_at_failure);
    if (res.unit_weight_at_failure > 0.0)
      sc["unit_weight_at_failure_N_m3"] = num(res.unit_weight_at_failure);
    if (res.critical_height_at_failure > 0.0)
    {
      sc["critical_height_at_failure_m"] = num(res.critical_height_at_failure);
      sc["suction_stress_at_failure_Pa"] =
          num(p.dem.fidelity == Fidelity::full ? res.suction_stress_at_failure
                                               : mat.suction_stress(res.failure_suction));
    }
    if (p.dem.fidelity == Fidelity::full && res.analytic > 0.0)
      sc["bound_suction_Pa"] = num(res.analytic);
  }
  js["steps"]             = res.steps;
  js["newton_iterations"] = res.newton_iterations;
  js["fidelity"]          = to_string(p.dem.fidelity);
  for (const auto &[key, value] : driver_json.items())
    js[key] = value;
  Json &split                   = js["wall_time_split_s"];
  split["dem"]                  = num(res.split.dem);
  split["assembly_without_dem"] = num(res.split.assembly);
  split["linear_solver"]        = num(res.split.solve);
  split["output"]               = num(res.split.output);
  split["setup"]                = num(res.split.setup);
  js["wall_time_s"]             = num(res.wall_time);
  js["provenance"]              = run_provenance;
  macro::write_file_atomically(dir + "/summary.json", json_text(js));
}

} // namespace

template <int dim>
Fe2Result run_fe2_with(const Fe2Parameters &p,
                       MPI_Comm comm,
                       const std::string &used_prm,
                       Fe2Driver<dim> *driver)
{
  return Fe2Run<dim>(p, comm, used_prm, driver).run();
}

void Fe2Parameters::declare_parameters(dealii::ParameterHandler &prm)
{
  macro::MacroParameters::declare_parameters(prm);
  macro::MaterialParameters::declare_parameters(prm);
  macro::LoadingParameters::declare_parameters(prm);
  macro::OutputParameters::declare_parameters(prm);
  declare_micro_parameters(prm);
  declare_coupling_parameters(prm);
  Fe2DemOptions::declare_parameters(prm);
  declare_bridge_parameters(prm);
  prm.enter_subsection("Output");
  prm.declare_entry("Checkpoint interval",
                    "10",
                    Patterns::Integer(0),
                    "Write checkpoint.h5 every this many converged steps (0: only at "
                    "the end; always at the end). Continue a run with fe2 --restart DIR "
                    "(not for strength reduction).");
  prm.declare_entry("Stop after steps",
                    "0",
                    Patterns::Integer(0),
                    "Stop with a checkpoint after this many converged steps of this "
                    "invocation (0: never), e.g. to split a run into batch jobs.");
  prm.declare_entry("Histories",
                    "true",
                    Patterns::Bool(),
                    "Write histories.h5: stresses and state of every quadrature point "
                    "at every converged step (docs/fe2.md).");
  prm.declare_entry("Particle interval",
                    "0",
                    Patterns::Integer(0),
                    "0: off. N > 0: every N converged steps write the DEM cells of "
                    "Output/Particle points for ParaView (spheres, contacts and "
                    "bridges as lines, the box; VTU files with .pvd time series) into "
                    "Output/Directory/particles (docs/fe2.md). Fidelities full and "
                    "adaptive.");
  prm.declare_entry("Particle points",
                    "largest utilisation",
                    Patterns::Anything(),
                    "The points whose cells Particle interval writes: a comma-separated "
                    "list of point indices (the histories.h5 numbering, 0 to the number "
                    "of quadrature points - 1; each into particles/point_INDEX), or "
                    "'largest utilisation' (at each output the point of the largest "
                    "Mohr-Coulomb utilisation, into particles/largest_utilisation, its "
                    "index in points.csv there).");
  prm.leave_subsection();
}

void Fe2Parameters::parse_parameters(dealii::ParameterHandler &prm)
{
  macro.parse_parameters(prm);
  material.parse_parameters(prm);
  loading.parse_parameters(prm);
  output.parse_parameters(prm);
  micro   = parse_micro_parameters(prm);
  control = parse_coupling_parameters(prm);
  dem.parse_parameters(prm);
  bridges = parse_bridge_parameters(prm);
  prm.enter_subsection("Output");
  checkpoint_interval = prm.get_integer("Checkpoint interval");
  stop_after          = prm.get_integer("Stop after steps");
  histories           = prm.get_bool("Histories");
  particle_interval   = prm.get_integer("Particle interval");
  {
    const std::string v = dealii::Utilities::trim(prm.get("Particle points"));
    particle_points.clear();
    particle_largest_utilisation = v == "largest utilisation";
    if (!particle_largest_utilisation)
      for (const std::string &t : dealii::Utilities::split_string_list(v, ','))
      {
        std::size_t end      = 0;
        unsigned long long k = 0;
        try
        {
          if (t.empty() || t[0] == '-')
            throw std::invalid_argument(t);
          k = std::stoull(t, &end);
        }
        catch (const std::exception &)
        {
          end = 0;
        }
        if (end == 0 || end != t.size())
          throw InputError("fe2: Output/Particle points: '" + t +
                           "' is not a point index; allowed: a comma-separated list of "
                           "point indices (0 to the number of quadrature points - 1) or "
                           "'largest utilisation'");
        particle_points.push_back(k);
      }
    if (!particle_largest_utilisation && particle_points.empty())
      throw InputError("fe2: Output/Particle points is empty; allowed: a comma-separated "
                       "list of point indices or 'largest utilisation'");
  }
  prm.leave_subsection();
}

Fe2Result
run_fe2_continuum(const Fe2Parameters &p, MPI_Comm comm, const std::string &used_prm)
{
  if (p.macro.dimension == 2)
    return run_fe2_with<2>(p, comm, used_prm, nullptr);
  return run_fe2_with<3>(p, comm, used_prm, nullptr);
}

unsigned long long count_points(const Fe2Parameters &p, MPI_Comm comm)
{
  const unsigned int q1 = p.macro.fe_degree + (p.macro.reduced_integration ? 0 : 1);
  auto count            = [&](auto d) -> unsigned long long
  {
    constexpr int dim = decltype(d)::value;
    parallel::distributed::Triangulation<dim> tria(comm);
    make_mesh<dim>(p.macro, tria);
    unsigned long long n = tria.n_global_active_cells();
    for (int k = 0; k < dim; ++k)
      n *= q1;
    return n;
  };
  return p.macro.dimension == 2 ? count(std::integral_constant<int, 2>())
                                : count(std::integral_constant<int, 3>());
}

void check_particle_points(const Fe2Parameters &p, MPI_Comm comm)
{
  if (p.particle_interval == 0)
    return;
  if (p.dem.fidelity != Fidelity::full && p.dem.fidelity != Fidelity::adaptive)
    throw InputError(
        "fe2: Output/Particle interval = " + std::to_string(p.particle_interval) +
        " needs DEM cells at the points: Coupling/Fidelity = full or "
        "adaptive (is " +
        to_string(p.dem.fidelity) + "); allowed otherwise: 0");
  if (p.particle_largest_utilisation)
    return;
  const unsigned long long n = count_points(p, comm);
  for (const unsigned long long k : p.particle_points)
    if (k >= n)
      throw InputError("fe2: Output/Particle points: point index " + std::to_string(k) +
                       " is out of range; allowed: 0 to " + std::to_string(n - 1) +
                       " (the mesh has " + std::to_string(n) +
                       " quadrature points, numbered as in histories.h5) or 'largest "
                       "utilisation'");
}

template Fe2Result
run_fe2_with<2>(const Fe2Parameters &, MPI_Comm, const std::string &, Fe2Driver<2> *);
template Fe2Result
run_fe2_with<3>(const Fe2Parameters &, MPI_Comm, const std::string &, Fe2Driver<3> *);
} // namespace coupling
