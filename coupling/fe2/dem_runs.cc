#include "coupling/fe2/dem_runs.h"

#include "coupling/app/cli.h"
#include "coupling/calibration/dry_calibration.h"
#include "macro/choice.h"
#include "macro/materials/mohr_coulomb.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>
#include <deal.II/fe/fe_values.h>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

namespace coupling
{
using dealii::Point;
using micro::Mat3;

// ------------------------------------------------------------ parameters ----

namespace
{
// The names of the choice-valued entries, in the order of their Selection.
const macro::Choices<Fidelity> fidelity_choices = {{"material", Fidelity::material},
                                                   {"continuum", Fidelity::continuum},
                                                   {"adaptive", Fidelity::adaptive},
                                                   {"full", Fidelity::full}};

const macro::Choices<InitialState> initial_state_choices = {
    {"geostatic", InitialState::geostatic}, {"uniform", InitialState::uniform}};

/// Repartition weights: DEM steps (true) or DEM wall time (false).
const macro::Choices<bool> repartition_weight_choices = {{"time", false},
                                                         {"steps", true}};

const macro::Choices<CalibrationTestChoice> calibration_test_choices = {
    {"auto", CalibrationTestChoice::automatic},
    {"triaxial", CalibrationTestChoice::triaxial},
    {"plane strain", CalibrationTestChoice::plane_strain}};

/// Envelope: calibrated (true) or hand-set (false).
const macro::Choices<bool> envelope_choices = {{"calibrated", true}, {"hand-set", false}};
} // namespace

Fidelity fidelity(const std::string &n)
{
  return macro::parse_choice(n, fidelity_choices, "Coupling/Fidelity");
}

std::string to_string(const Fidelity f)
{
  return macro::choice_name(f, fidelity_choices);
}

void Fe2DemOptions::declare_parameters(dealii::ParameterHandler &prm)
{
  using namespace dealii::Patterns;
  prm.enter_subsection("Coupling");
  prm.declare_entry(
      "Fidelity",
      "material",
      Selection(macro::choice_names(fidelity_choices)),
      "What sits at the Gauss points: material (subsection Material as given, no DEM), "
      "continuum (Mohr-Coulomb on effective stress calibrated from DEM cells: dry "
      "friction angle from triaxial tests at the Calibration pressures, suction stress "
      "from wet cells; then the continuum run), adaptive (a DEM cell per point, run "
      "only where the committed utilisation exceeds Adaptive utilisation or the strain "
      "since its last DEM update exceeds Adaptive strain bound; elsewhere the cell's "
      "last tangent), full (the DEM cell of every point in every Newton iteration).");
  prm.declare_entry("Adaptive utilisation",
                    "0.8",
                    Double(0.0, 10.0),
                    "adaptive: a point runs its cell when the effective-stress "
                    "Mohr-Coulomb utilisation of its committed state (envelope: "
                    "Coupling/Envelope friction angle, Envelope cohesion) exceeds this "
                    "[-]; 0: always.");
  prm.declare_entry("Adaptive strain bound",
                    "1e-3",
                    Double(0.0),
                    "adaptive: a point runs its cell when |eps - eps_DEM| (Frobenius, "
                    "strain since its last DEM update) exceeds this [-].");
  prm.declare_entry("Initial state",
                    "geostatic",
                    Selection(macro::choice_names(initial_state_choices)),
                    "Initial total stress of the cells: geostatic (sigma_v = "
                    "Loading/Surcharge + gamma depth under self weight, K0 sigma_v "
                    "horizontally) or uniform "
                    "(isotropic Uniform initial pressure). The macro initial stress is "
                    "the cells' stress.");
  prm.declare_entry("Uniform initial pressure",
                    "50e3",
                    Double(0.0),
                    "Initial state = uniform: isotropic total stress [Pa], compression "
                    "positive.");
  prm.declare_entry("K0",
                    "0",
                    Double(0.0, 3.0),
                    "Geostatic earth pressure ratio [-]; 0: 1 - sin(Coupling/Envelope "
                    "friction angle).");
  prm.declare_entry("Minimum initial stress",
                    "2e3",
                    Double(0.0),
                    "Floor of every initial normal stress of a cell [Pa] (a dry cell "
                    "needs contacts; near the surface the geostatic stress is ~0).");
  prm.declare_entry("Initial stress bin",
                    "2e3",
                    Double(0.0),
                    "The initial vertical stress (geostatic) is rounded to multiples of "
                    "this [Pa] before K0 is applied, so points in nearby states share "
                    "one preparation; 0: exact.");
  prm.declare_entry("Suction bin",
                    "1e3",
                    Double(0.0),
                    "Suctions of wet cells are rounded to multiples of this [Pa]; 0: "
                    "exact.");
  prm.declare_entry("Minimum suction",
                    "100",
                    Double(0.0),
                    "Points with a (rounded) suction below this get a dry cell [Pa].");
  prm.declare_entry("Repartition every",
                    "0",
                    Integer(0),
                    "Repartition the mesh by the measured DEM cost of each mesh cell "
                    "every this many converged steps (the points move with their "
                    "cells); 0: never.");
  prm.declare_entry("Repartition weights",
                    "time",
                    Selection(macro::choice_names(repartition_weight_choices)),
                    "Cost of a mesh cell for Repartition every: time (measured DEM wall "
                    "time of its points since the last repartitioning) or steps (their "
                    "DEM time steps: deterministic, blind to the cost per step).");
  prm.declare_entry("Repartition threshold",
                    "0",
                    Double(0.0),
                    "Repartition only when the summed cell weights max/mean over the "
                    "ranks exceed this [-]; 0: 1 + the largest cell weight / the mean "
                    "rank weight (p4est balances to within one cell, so a partition "
                    "that close is kept); 1: always.");
  prm.declare_entry("Print Newton iterations",
                    "false",
                    Bool(),
                    "Print the residual of every Newton iteration (rank 0, stdout).");
  prm.declare_entry("Calibration pressures",
                    "20e3, 40e3, 80e3",
                    List(Double(1.0), 2, 20),
                    "continuum: confining pressures of the dry calibration tests [Pa].");
  prm.declare_entry("Calibration test",
                    "auto",
                    Selection(macro::choice_names(calibration_test_choices)),
                    "continuum: the dry calibration test. triaxial: sigma_xx = "
                    "sigma_zz held, fit of the peaks (p, q); plane strain: sigma_xx "
                    "held, eps_zz = 0, fit of the in-plane peaks (s, t) (the state of a "
                    "2D macro point); auto: plane strain for Dimension = 2, triaxial "
                    "for 3.");
  prm.declare_entry("Calibration target strain",
                    "0.1",
                    Double(1e-4, 1.0),
                    "continuum: axial strain of each calibration test [-].");
  prm.declare_entry(
      "Calibration softening plastic strain",
      "0",
      Double(0.0),
      "continuum: 0: perfectly plastic at the peak envelope of the calibration "
      "tests; > 0: Mohr-Coulomb softening from the peak friction angle to the "
      "residual one (the fit through the mean state of each test's last 10 % of "
      "rows), reached at this accumulated plastic strain [-] "
      "(Material/Softening plastic strain).");
  prm.declare_entry(
      "Calibration stiffness",
      "false",
      Bool(),
      "continuum: false: Material/Young modulus and Poisson ratio; true: E and nu "
      "from the secant of each calibration test at half its peak deviator "
      "(E_50, nu_50 of isotropic elasticity), averaged over the Calibration "
      "pressures (nu clamped to [0, 0.49]).");
  prm.declare_entry("Calibration inertial number",
                    "5e-4",
                    Double(1e-7, 0.1),
                    "continuum: inertial number of the calibration tests [-].");
  prm.declare_entry(
      "Envelope",
      "calibrated",
      Selection(macro::choice_names(envelope_choices)),
      "full / adaptive: the dry Mohr-Coulomb envelope of the utilisation field, the "
      "failed share that cuts steps, the adaptive switch and the analytic reference. "
      "calibrated: the cells' own peak envelope from the Calibration tests (a few "
      "seconds at start-up), and their residual envelope for a point that has "
      "reached its peak; hand-set: Coupling/Envelope friction angle and Envelope "
      "cohesion.");
  prm.leave_subsection();
}

void Fe2DemOptions::parse_parameters(dealii::ParameterHandler &prm)
{
  prm.enter_subsection("Coupling");
  fidelity             = coupling::fidelity(prm.get("Fidelity"));
  adaptive_utilisation = prm.get_double("Adaptive utilisation");
  adaptive_strain      = prm.get_double("Adaptive strain bound");
  initial_state        = macro::parse_choice(
      prm.get("Initial state"), initial_state_choices, "Coupling/Initial state");
  uniform_pressure      = prm.get_double("Uniform initial pressure");
  k0                    = prm.get_double("K0");
  minimum_stress        = prm.get_double("Minimum initial stress");
  stress_bin            = prm.get_double("Initial stress bin");
  suction_bin           = prm.get_double("Suction bin");
  minimum_suction       = prm.get_double("Minimum suction");
  repartition_every     = prm.get_integer("Repartition every");
  repartition_by_steps  = macro::parse_choice(prm.get("Repartition weights"),
                                             repartition_weight_choices,
                                             "Coupling/Repartition weights");
  repartition_threshold = prm.get_double("Repartition threshold");
  print_newton          = prm.get_bool("Print Newton iterations");
  calibration_pressures.clear();
  for (const auto &v :
       dealii::Utilities::split_string_list(prm.get("Calibration pressures")))
    calibration_pressures.push_back(dealii::Utilities::string_to_double(v));
  calibration_strain   = prm.get_double("Calibration target strain");
  calibration_inertial = prm.get_double("Calibration inertial number");
  calibration_test     = macro::parse_choice(
      prm.get("Calibration test"), calibration_test_choices, "Coupling/Calibration test");
  calibration_softening = prm.get_double("Calibration softening plastic strain");
  calibration_stiffness = prm.get_bool("Calibration stiffness");
  calibrated_envelope =
      macro::parse_choice(prm.get("Envelope"), envelope_choices, "Coupling/Envelope");
  prm.leave_subsection();
  if (repartition_every > 0 && fidelity != Fidelity::full &&
      fidelity != Fidelity::adaptive)
    throw std::invalid_argument(
        "Coupling/Repartition every = " + std::to_string(repartition_every) +
        ": repartitioning by DEM cost needs Coupling/Fidelity = full or adaptive (0 "
        "otherwise)");
  if (initial_state == InitialState::uniform && !(uniform_pressure > 0.0))
    throw std::invalid_argument(
        "Coupling/Uniform initial pressure must be > 0 [Pa] for Initial state = uniform");
  if (initial_state == InitialState::geostatic && !(minimum_stress > 0.0))
    throw std::invalid_argument(
        "Coupling/Minimum initial stress must be > 0 [Pa] for Initial state = geostatic "
        "(a cell at zero stress has no contacts)");
}

// ------------------------------------------------------- adaptive point ----

namespace
{
double norm_of(const macro::Strain3 &e)
{
  return e.norm();
}

constexpr double adaptive_tag = 7402.0;

void push(std::vector<double> &v, const macro::Stress3 &s)
{
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = i; j < 3; ++j)
      v.push_back(s[i][j]);
}
void pull(const std::vector<double> &v, std::size_t &k, macro::Stress3 &s)
{
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = i; j < 3; ++j)
      s[i][j] = v.at(k++);
}
} // namespace

template <typename S>
AdaptivePoint<S>::AdaptivePoint(DemMaterialPoint<S> point,
                                const double utilisation,
                                const double strain_bound)
    : dem_(std::move(point))
    , utilisation_(utilisation)
    , strain_bound_(strain_bound)
{
  if (!(utilisation >= 0.0) || !(strain_bound >= 0.0))
    throw std::invalid_argument(
        "AdaptivePoint: Coupling/Adaptive utilisation and strain bound must be >= 0");
  eps_n_   = dem_.committed_strain();
  sig_n_   = dem_.committed_stress();
  state_n_ = dem_.state();
}

template <typename S>
macro::MaterialResponse AdaptivePoint<S>::trial(const macro::Strain3 &strain)
{
  eps_t_ = strain;
  if (!dem_now_)
    dem_now_ = !started_ || state_n_.utilisation > utilisation_ ||
               norm_of(strain - dem_.committed_strain()) > strain_bound_;
  if (dem_now_)
  {
    ++dem_trials_;
    trial_dem_                      = true;
    const macro::MaterialResponse r = dem_.trial(strain);
    sig_t_                          = r.stress;
    C_trial_                        = r.tangent;
    return r;
  }
  ++linear_trials_;
  trial_dem_ = false;
  macro::MaterialResponse r;
  r.stress  = dem_.committed_stress() + C_ * (strain - dem_.committed_strain());
  r.tangent = C_;
  sig_t_    = r.stress;
  return r;
}

template <typename S>
void AdaptivePoint<S>::commit()
{
  if (trial_dem_)
  {
    dem_.commit();
    C_       = C_trial_;
    started_ = true;
    state_n_ = dem_.state();
  }
  else
  {
    // linearised: the capillary part is the cell's, the effective stress moves
    const macro::Strain3 d  = eps_t_ - dem_.committed_strain();
    macro::MaterialState st = dem_.state();
    st.effective_stress += C_ * d;
    st.utilisation =
        envelope_utilisation(st.effective_stress, dem_.control(), dem_.past_peak());
    st.at_failure = st.utilisation >= 1.0;
    state_n_      = st;
  }
  eps_n_     = eps_t_;
  sig_n_     = sig_t_;
  dem_now_   = false;
  trial_dem_ = false;
}

template <typename S>
void AdaptivePoint<S>::revert()
{
  dem_.revert();
  dem_now_   = false;
  trial_dem_ = false;
}

template <typename S>
macro::MaterialState AdaptivePoint<S>::state() const
{
  return state_n_;
}

template <typename S>
void AdaptivePoint<S>::save(std::vector<double> &data) const
{
  dem_.save(data);
  std::vector<double> tail = {adaptive_tag, started_ ? 1.0 : 0.0};
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = i; j < 3; ++j)
      tail.push_back(eps_n_[i][j]);
  push(tail, sig_n_);
  push(tail, state_n_.effective_stress);
  tail.push_back(state_n_.utilisation);
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = i; j < 3; ++j)
      for (unsigned int k = 0; k < 3; ++k)
        for (unsigned int l = k; l < 3; ++l)
          tail.push_back(C_[i][j][k][l]);
  tail.push_back(static_cast<double>(tail.size() + 1)); // length of the tail
  data.insert(data.end(), tail.begin(), tail.end());
}

template <typename S>
void AdaptivePoint<S>::load(const std::vector<double> &data)
{
  if (data.empty())
    throw std::invalid_argument("AdaptivePoint::load: empty record");
  const std::size_t n_tail = static_cast<std::size_t>(data.back());
  if (n_tail > data.size() || n_tail < 2 || data[data.size() - n_tail] != adaptive_tag)
    throw std::invalid_argument("AdaptivePoint::load: not an adaptive point record");
  dem_.load(std::vector<double>(data.begin(), data.end() - n_tail));
  std::size_t k = data.size() - n_tail + 1;
  started_      = data.at(k++) != 0.0;
  pull(data, k, eps_n_);
  pull(data, k, sig_n_);
  state_n_ = dem_.state();
  pull(data, k, state_n_.effective_stress);
  state_n_.utilisation = data.at(k++);
  state_n_.at_failure  = state_n_.utilisation >= 1.0;
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = i; j < 3; ++j)
      for (unsigned int a = 0; a < 3; ++a)
        for (unsigned int b = a; b < 3; ++b)
          C_[i][j][a][b] = data.at(k++);
  dem_now_ = trial_dem_ = false;
}

template <typename S>
std::unique_ptr<macro::MaterialPoint> AdaptivePoint<S>::clone() const
{
  return std::make_unique<AdaptivePoint<S>>(*this);
}

template <typename S>
void AdaptivePoint<S>::output_fields(std::vector<double> &values) const
{
  dem_.output_fields(values);
}

#define COUPLING_INSTANTIATE_ADAPTIVE(S) template class AdaptivePoint<S>;
COUPLING_POINT_SCENES(COUPLING_INSTANTIATE_ADAPTIVE)
#undef COUPLING_INSTANTIATE_ADAPTIVE

double point_suction_stress(const macro::MaterialPoint &p)
{
  if (auto *d = dynamic_cast<const DemPoint *>(&p); d && d->wet())
    return d->cell_state().suction_stress;
  return std::numeric_limits<double>::quiet_NaN();
}

// ---------------------------------------------------------------- driver ----

namespace
{
using Clock = std::chrono::steady_clock;

double round_to(const double v, const double bin)
{
  return bin > 0.0 ? bin * std::round(v / bin) : v;
}

/// Radii range of a packing [m].
std::pair<double, double> radius_range(const micro::Packing &p)
{
  double lo = std::numeric_limits<double>::max(), hi = 0.0;
  for (const double r : p.radius)
  {
    lo = std::min(lo, r);
    hi = std::max(hi, r);
  }
  return {lo, hi};
}

/// The wet scene of the points of contact scene S: the listed point scene
/// with S's extra effects and bridges (void: none, a run with bridges is
/// refused, require_point_scenes).
template <typename S>
using WetSceneOf = scene_like_t<PointScenes, S, true, false>;

/// The wet template of `dry` at suction s [Pa]: a cell of scene W with the
/// packing, body and effects of `dry`, and the bridges.
template <typename W, typename S>
micro::Cell<W> wet_template(const micro::Cell<S> &dry,
                            const micro::capillary::PendularBridge::Params &bridge,
                            const double suction)
{
  auto b    = bridge;
  b.suction = suction;
  return micro::Cell<W>(dry.packing(),
                        pair_params_from<W>(dry.pair_params(), b),
                        dry.body_params(),
                        dry.parameters());
}

/// Refuses, before any work, a run whose points have no listed scene: the
/// contact scene of the extra effects switched on, and with bridges its wet
/// partner.
void require_point_scenes(const Fe2Parameters &p)
{
  for (const bool bridges : {false, p.bridges.enabled})
    require_scene<PointScenes>(
        {&p.micro.effects, bridges, false},
        {"Micro", "Capillary bridges/Enabled = true", "walls", "COUPLING_POINT_SCENES"});
}

/// Largest suction of the macro field [Pa].
double max_suction(const macro::LoadingParameters &ld)
{
  return ld.suction_distribution == macro::SuctionDistribution::uniform ? ld.suction
                                                                        : ld.suction_cap;
}

/// The DEM fidelities; DryS: the contact scene of the points without
/// bridges, WetS its wet partner (coupling/point/scenes.h; DryS if the list
/// has none, then no point is wet: such a run is refused before).
template <int dim, typename DryS>
class DemDriver : public Fe2Driver<dim>
{
  static constexpr bool has_wet = !std::is_void_v<WetSceneOf<DryS>>;
  using WetS                    = std::conditional_t<has_wet, WetSceneOf<DryS>, DryS>;

 public:
  DemDriver(const Fe2Parameters &p, MPI_Comm comm)
      : p_(p)
      , comm_(comm)
      , root_(dealii::Utilities::MPI::this_mpi_process(comm) == 0)
  {
    const auto t0 = Clock::now();
    dry_ = std::make_unique<micro::Cell<DryS>>(make_contact_template<DryS>(p.micro));
    dry_cells_ = std::make_shared<PreparedCells<DryS>>(*dry_, p.control);
    if (p.bridges.enabled)
    {
      const auto [r_min, r_max] = radius_range(dry_->packing());
      BridgeParameters b        = p.bridges;
      b.suction                 = std::max(max_suction(p.loading), p.dem.minimum_suction);
      bridge_                   = make_pendular_params(b, r_min, r_max);
    }
    template_seconds_ = std::chrono::duration<double>(Clock::now() - t0).count();
    // K0 stays on the hand-set angle: the initial state does not depend on
    // the envelope choice
    k0_      = p.dem.k0 > 0.0 ? p.dem.k0 : 1.0 - std::sin(p.control.friction_angle);
    control_ = p.control;
    if (p.dem.calibrated_envelope)
    {
      calibrate_continuum(p, comm, calibration_);
      const double deg        = M_PI / 180.0;
      control_.friction_angle = calibration_.friction_angle_deg * deg;
      control_.cohesion       = calibration_.cohesion;
      const double phi_r      = calibration_.residual_friction_angle_deg;
      const bool softens      = phi_r > 0.0 && phi_r < calibration_.friction_angle_deg;
      control_.residual_friction_angle = softens ? phi_r * deg : 0.0;
      control_.residual_cohesion       = softens ? calibration_.cohesion : 0.0;
      if (root_)
        std::fprintf(stderr,
                     "[fe2] envelope of the cells (%s tests): peak %.2f deg, c %.4g Pa; "
                     "residual %.2f deg (%.1f s)\n",
                     calibration_.test.c_str(),
                     calibration_.friction_angle_deg,
                     calibration_.cohesion,
                     phi_r,
                     calibration_.seconds);
    }
  }

  std::optional<CellEnvelope> envelope() const override
  {
    if (!p_.dem.calibrated_envelope)
      return std::nullopt;
    CellEnvelope e;
    e.test                        = calibration_.test;
    e.friction_angle_deg          = calibration_.friction_angle_deg;
    e.cohesion                    = calibration_.cohesion;
    e.residual_friction_angle_deg = control_.residual_friction_angle * 180.0 / M_PI;
    return e;
  }

  std::vector<std::string> point_fields() const override
  {
    return dem_point_field_names();
  }

  macro::MaterialFactory<dim> factory(macro::Problem<dim> &,
                                      const Fe2Context<dim> &ctx) override
  {
    ctx_ = ctx;
    return [this](const Point<dim> &x, const double reduction)
    { return make_point(x, reduction); };
  }

  void after_setup(macro::Problem<dim> &problem) override
  {
    n_local_points_ = 0;
    double ps_sum = 0.0, n_wet = 0.0;
    for (const auto &cell : problem.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
      {
        n_local_points_ += problem.point_data(cell).size();
        for (const auto &d : problem.point_data(cell))
          if (const double ps = point_suction_stress(*d->point); std::isfinite(ps))
          {
            ps_sum += ps;
            n_wet += 1.0;
          }
      }
    const auto sum = [this](double v) { return dealii::Utilities::MPI::sum(v, comm_); };
    const double n_prep     = sum(static_cast<double>(preparations()));
    const double steps      = sum(static_cast<double>(preparation_steps()));
    const double secs       = dealii::Utilities::MPI::max(preparation_seconds_, comm_);
    prep_summary_           = {n_prep, steps, secs};
    const double wet_points = sum(n_wet);
    cells_ps_               = wet_points > 0.0 ? sum(ps_sum) / wet_points
                                               : std::numeric_limits<double>::quiet_NaN();
    // the cells' stresses are the initial state: rounding and the stress floor
    // leave an out-of-balance force, balanced once (docs/fe2.md)
    initial_imbalance_ = problem.balance_initial_state(ctx_.geostatic ? 1.0 : 0.0);
    // the balancing evaluation (a zero-strain trial of every point) is set-up
    // work, not part of the first step (a restart balances again)
    total_ = local_cost(problem);
    setup_ = total_;
    if (root_)
      std::fprintf(stderr,
                   "[fe2] %s DEM: %u points, %zu spheres per cell, %.0f preparations "
                   "(all ranks, %.3g DEM steps, %.1f s on the slowest rank); initial "
                   "out-of-balance force %.4g N/m balanced\n",
                   to_string(p_.dem.fidelity).c_str(),
                   problem.n_quadrature_points(),
                   dry_->size(),
                   n_prep,
                   steps,
                   secs,
                   initial_imbalance_);
  }

  std::string curve_columns() const override
  {
    return ",dem_trials,dem_steps,dem_points_run,dem_warnings,dem_s_max,dem_s_mean,"
           "imbalance,particle_steps_per_s,repartitioned_cells,weight_imbalance_before,"
           "weight_imbalance_after,weight_cell_max";
  }

  void after_step(macro::Problem<dim> &problem,
                  const macro::StepInfo &info,
                  std::ostream &row,
                  std::string &progress) override
  {
    PointCost now     = offset_;
    std::uint64_t run = 0;
    std::size_t k     = 0;
    for (const auto &cell : problem.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        for (const auto &d : problem.point_data(cell))
        {
          const PointCost *c = point_cost(*d->point);
          if (!c)
            continue;
          if (k >= last_trials_.size())
            last_trials_.resize(k + 1, 0);
          if (c->trials > last_trials_[k])
            ++run;
          last_trials_[k++] = c->trials;
          now.trials += c->trials;
          now.steps += c->steps;
          now.seconds += c->seconds;
          now.warnings += c->warnings;
        }
    const double secs = now.seconds - total_.seconds;
    using dealii::Utilities::MPI::max;
    using dealii::Utilities::MPI::sum;
    const double n_ranks = dealii::Utilities::MPI::n_mpi_processes(comm_);
    const double s_max   = max(secs, comm_);
    const double s_mean  = sum(secs, comm_) / n_ranks;
    const double trials  = sum(static_cast<double>(now.trials - total_.trials), comm_);
    const double steps   = sum(static_cast<double>(now.steps - total_.steps), comm_);
    const double warnings =
        sum(static_cast<double>(now.warnings - total_.warnings), comm_);
    const double points = sum(static_cast<double>(run), comm_);
    const double imb    = s_mean > 0.0 ? s_max / s_mean : 1.0;
    const double rate   = s_mean > 0.0 ? steps * dry_->size() / (s_mean * n_ranks) : 0.0;
    total_              = now;
    imbalance_max_      = std::max(imbalance_max_, imb);
    imbalance_sum_ += imb * s_max;
    weight_sum_ += s_max;
    Repartition rep;
    if (p_.dem.repartition_every > 0 && info.global_step % p_.dem.repartition_every == 0)
      rep = repartition(problem);
    row << std::setprecision(6) << ',' << trials << ',' << steps << ',' << points << ','
        << warnings << ',' << s_max << ',' << s_mean << ',' << imb << ',' << rate << ','
        << rep.moved << ',' << rep.before << ',' << rep.after << ',' << rep.cell_max
        << std::setprecision(10);
    std::ostringstream os;
    os << std::setprecision(3) << "  DEM " << s_max << " s (imbalance " << imb << ", "
       << points << " points ran)";
    if (rep.done)
      os << "  repartitioned: " << rep.moved << " cells moved, weights max/mean "
         << rep.before << " -> " << rep.after;
    progress = os.str();
  }

  double dem_seconds() const override { return total_.seconds; }
  double cells_suction_stress() const override { return cells_ps_; }

  std::vector<double> counters(macro::Problem<dim> &) override
  {
    const Counters c = run_counters();
    return {c.begin(), c.end()};
  }

  void restore_counters(const std::vector<double> &v) override
  {
    if (v.empty())
      return; // a checkpoint without counters: this invocation's only
    if (v.size() != carried_.size())
      throw std::runtime_error("fe2 --restart: the checkpoint holds " +
                               std::to_string(v.size()) + " DEM counters, this " +
                               "version " + std::to_string(carried_.size()));
    std::copy(v.begin(), v.end(), carried_.begin());
    restored_ = true;
  }

  void summary(macro::Problem<dim> &, Json &js) override
  {
    const double n_ranks = dealii::Utilities::MPI::n_mpi_processes(comm_);
    const Counters c     = run_counters();
    const double trials = c[0], steps = c[1], warn = c[2], secs = c[3];
    auto num = [](const double v) { return json_number(v); };
    Json d;
    d["spheres_per_cell"]         = dry_->size();
    d["wet"]                      = p_.bridges.enabled;
    d["preparations"]             = num(prep_summary_[0]);
    d["preparation_steps"]        = num(prep_summary_[1]);
    d["preparation_s_max_rank"]   = num(prep_summary_[2]);
    d["template_s"]               = num(template_seconds_);
    d["initial_out_of_balance_N"] = num(initial_imbalance_);
    d["trials"]                   = num(trials);
    d["steps"]                    = num(steps);
    d["warnings"]                 = num(warn);
    d["seconds_all_ranks"]        = num(secs);
    d["seconds_max_rank"]         = num(c[4]);
    d["particle_steps_per_s_per_rank"] =
        num(secs > 0.0 ? steps * dry_->size() / secs : 0.0);
    d["imbalance_max"]           = num(c[5]);
    d["imbalance_weighted_mean"] = num(c[7] > 0.0 ? c[6] / c[7] : 1.0);
    d["ranks"]                   = num(n_ranks);
    d["repartitions"]            = num(c[8]);
    d["repartition_moved_cells"] = num(c[9]);
    d["repartition_s_max_rank"]  = num(c[10]);
    js["dem"]                    = d;
    Json e;
    e["source"]             = p_.dem.calibrated_envelope ? "calibrated" : "hand-set";
    e["friction_angle_deg"] = num(control_.friction_angle * 180.0 / M_PI);
    e["cohesion_Pa"]        = num(control_.cohesion);
    e["residual_friction_angle_deg"] =
        num(control_.residual_friction_angle * 180.0 / M_PI);
    if (p_.dem.calibrated_envelope)
    {
      e["test"]            = calibration_.test;
      e["rms_residual_Pa"] = num(calibration_.rms_residual);
      e["seconds"]         = num(calibration_.seconds);
    }
    js["envelope"] = e;
  }

 private:
  /// The summary's counters of the whole run: trials, steps, warnings, DEM
  /// seconds (all ranks), DEM seconds of the slowest rank (summed over
  /// invocations), the largest imbalance, the weighted imbalance sum and its
  /// weight, repartitions, moved cells, repartition seconds (slowest rank).
  using Counters = std::array<double, 11>;

  /// This invocation's counters plus those of earlier invocations of a
  /// restarted run (collective). A restarted invocation leaves out the
  /// zero-strain evaluation that balances its initial state: the run it
  /// continues counted that once already.
  Counters run_counters() const
  {
    using dealii::Utilities::MPI::max;
    using dealii::Utilities::MPI::sum;
    const double k  = restored_ ? 1.0 : 0.0;
    const auto less = [k](const auto total, const auto setup)
    { return static_cast<double>(total) - k * static_cast<double>(setup); };
    const double seconds = less(total_.seconds, setup_.seconds);
    Counters c           = {sum(less(total_.trials, setup_.trials), comm_),
                            sum(less(total_.steps, setup_.steps), comm_),
                            sum(less(total_.warnings, setup_.warnings), comm_),
                            sum(seconds, comm_),
                            max(seconds, comm_),
                            imbalance_max_,
                            imbalance_sum_,
                            weight_sum_,
                            static_cast<double>(repartitions_),
                            static_cast<double>(moved_cells_),
                            max(repartition_seconds_, comm_)};
    for (std::size_t i = 0; i < c.size(); ++i)
      c[i] = i == 5 ? std::max(c[i], carried_[i]) : c[i] + carried_[i];
    return c;
  }

  /// What one repartitioning did (curve.csv columns; zeros: none this step).
  struct Repartition
  {
    bool done          = false;
    unsigned int moved = 0; ///< cells that changed rank
    double before      = 0; ///< max/mean over ranks of the summed cell weights
    double after       = 0;
    double cell_max    = 0; ///< largest cell weight / mean rank weight
  };

  /// The cost measure of Repartition weights: DEM seconds or DEM steps.
  double cost_of(const PointCost &c) const
  {
    return p_.dem.repartition_by_steps ? double(c.steps) : c.seconds;
  }

  /// DEM cost of each locally owned cell since the last repartitioning.
  std::map<dealii::CellId, double> cell_costs(macro::Problem<dim> &problem) const
  {
    std::map<dealii::CellId, double> c;
    for (const auto &cell : problem.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
      {
        double s = 0.0;
        for (const auto &d : problem.point_data(cell))
          if (const PointCost *pc = point_cost(*d->point))
            s += cost_of(*pc);
        const auto b  = cost_base_.find(cell->id());
        c[cell->id()] = s - (b == cost_base_.end() ? 0.0 : b->second);
      }
    return c;
  }

  /// Sum of this rank's cell costs [s] and the per-point cost totals.
  PointCost local_cost(macro::Problem<dim> &problem) const
  {
    PointCost t;
    for (const auto &cell : problem.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
        for (const auto &d : problem.point_data(cell))
          if (const PointCost *c = point_cost(*d->point))
          {
            t.trials += c->trials;
            t.steps += c->steps;
            t.seconds += c->seconds;
            t.warnings += c->warnings;
          }
    return t;
  }

  /// Cost-weighted repartitioning (docs/fe2.md §Parallel): the weight of a
  /// mesh cell is the DEM cost (Repartition weights: time or steps) of its
  /// points since the last repartitioning, in units of 1/1000 of the mean cell's (at
  /// least 1); the points' states move with their cells (macro::Problem::repartition).
  Repartition repartition(macro::Problem<dim> &problem)
  {
    Repartition r;
    const auto t0    = Clock::now();
    const auto costs = cell_costs(problem);
    double local     = 0.0;
    for (const auto &c : costs)
      local += c.second;
    using dealii::Utilities::MPI::max;
    using dealii::Utilities::MPI::sum;
    const double total   = sum(local, comm_);
    const double n_cells = problem.triangulation().n_global_active_cells();
    if (!(total > 0.0))
      return r; // nothing measured yet
    std::map<dealii::CellId, unsigned int> w;
    double w_local = 0.0;
    for (const auto &[id, c] : costs)
    {
      const double v =
          std::min(1e6, std::max(1.0, std::round(1e3 * c * n_cells / total)));
      w[id] = static_cast<unsigned int>(v);
      w_local += v;
    }
    const double n_ranks = dealii::Utilities::MPI::n_mpi_processes(comm_);
    const double w_total = sum(w_local, comm_);
    r.before             = max(w_local, comm_) / (w_total / n_ranks);
    r.after              = r.before;
    // p4est cuts the space-filling curve where the prefix sum of the weights
    // crosses k/R of the total: the result is balanced to within one cell's
    // weight, so a partition already that close is left alone (a new one
    // need not be better)
    double w_cell = 0.0;
    for (const auto &c : w)
      w_cell = std::max(w_cell, double(c.second));
    r.cell_max             = max(w_cell, comm_) / (w_total / n_ranks);
    const double threshold = p_.dem.repartition_threshold > 0.0
                                 ? p_.dem.repartition_threshold
                                 : 1.0 + max(w_cell, comm_) / (w_total / n_ranks);
    if (!(r.before > threshold))
      return r;
    // every rank learns every cell's weight (for the balance after the move)
    using Id = dealii::CellId::binary_type;
    std::vector<std::pair<Id, unsigned int>> mine;
    for (const auto &[id, v] : w)
      mine.emplace_back(id.template to_binary<dim>(), v);
    std::map<Id, unsigned int> all;
    for (const auto &v : dealii::Utilities::MPI::all_gather(comm_, mine))
      all.insert(v.begin(), v.end());
    const PointCost before = local_cost(problem);
    r.moved = problem.repartition([&w](const auto &cell) { return w.at(cell->id()); },
                                  [this](const Point<dim> &x, const double reduction)
                                  { return make_point(x, reduction); });
    r.done  = true;
    // cost bookkeeping of the new partition: arrived points start at zero
    const PointCost after = local_cost(problem);
    offset_.trials += before.trials - after.trials;
    offset_.steps += before.steps - after.steps;
    offset_.seconds += before.seconds - after.seconds;
    offset_.warnings += before.warnings - after.warnings;
    cost_base_.clear();
    last_trials_.clear();
    double w_after = 0.0;
    for (const auto &cell : problem.triangulation().active_cell_iterators())
      if (cell->is_locally_owned())
      {
        double s = 0.0;
        for (const auto &d : problem.point_data(cell))
          if (const PointCost *pc = point_cost(*d->point))
          {
            s += cost_of(*pc);
            last_trials_.push_back(pc->trials);
          }
        cost_base_[cell->id()] = s;
        w_after += all.at(cell->id().template to_binary<dim>());
      }
    r.after = max(w_after, comm_) / (w_total / n_ranks);
    ++repartitions_;
    moved_cells_ += r.moved;
    repartition_seconds_ += std::chrono::duration<double>(Clock::now() - t0).count();
    return r;
  }

  std::size_t preparations() const
  {
    std::size_t n = dry_cells_->preparations();
    for (const auto &w : wet_cells_)
      n += w.second->preparations();
    return n;
  }
  std::uint64_t preparation_steps() const
  {
    std::uint64_t n = dry_cells_->preparation_steps();
    for (const auto &w : wet_cells_)
      n += w.second->preparation_steps();
    return n;
  }

  /// Initial total stress of the cell at x [Pa], compression positive.
  Mat3 target_at(const Point<dim> &x) const
  {
    const auto &o = p_.dem;
    Mat3 t        = Mat3::Zero();
    if (o.initial_state == InitialState::uniform)
      t = isotropic_stress(o.uniform_pressure);
    else
    {
      // sigma_v rounded, then K0 (rounding each component would change K0)
      const double sv = round_to(-ctx_.initial_stress(x)[1][1], o.stress_bin);
      t = k0_stress(std::max(sv, o.minimum_stress), k0_, p_.micro.vertical_axis);
    }
    for (int i = 0; i < 3; ++i)
      t(i, i) = std::max(t(i, i), o.minimum_stress);
    return t;
  }

  template <typename Scene>
  std::unique_ptr<macro::MaterialPoint>
  finish(micro::Cell<Scene> cell, const double reduction, const double suction)
  {
    if (!(reduction > 0.0 && std::isfinite(reduction)))
      throw std::invalid_argument("DEM point factory: strength reduction must be > 0");
    if (reduction != 1.0)
      cell.template params<micro::LinearContact>().friction /= reduction;
    DemMaterialPoint<Scene> pt(cell, control_, suction);
    if (p_.dem.fidelity == Fidelity::adaptive)
      return std::make_unique<AdaptivePoint<Scene>>(
          std::move(pt), p_.dem.adaptive_utilisation, p_.dem.adaptive_strain);
    return std::make_unique<DemMaterialPoint<Scene>>(std::move(pt));
  }

  template <typename Scene>
  micro::Cell<Scene>
  prepared(PreparedCells<Scene> &lib, const Mat3 &target, const Point<dim> &x)
  {
    const std::size_t before = lib.preparations();
    const auto t0            = Clock::now();
    micro::Cell<Scene> c =
        p_.micro.rotation == RotationMode::none
            ? micro::Cell<Scene>(*lib.get(target))
            : lib.rotated(target,
                          random_rotation(point_seed(x, p_.micro.rotation_seed),
                                          p_.micro.rotation,
                                          p_.micro.vertical_axis));
    const double dt = std::chrono::duration<double>(Clock::now() - t0).count();
    preparation_seconds_ += dt;
    if (root_ && lib.preparations() > before)
      std::fprintf(
          stderr,
          "[fe2] rank 0 prepared a cell: sigma (%.4g, %.4g, %.4g) kPa in %.1f s\n",
          target(0, 0) / 1e3,
          target(1, 1) / 1e3,
          target(2, 2) / 1e3,
          dt);
    return c;
  }

  std::unique_ptr<macro::MaterialPoint> make_point(const Point<dim> &x,
                                                   const double reduction)
  {
    const Mat3 target = target_at(x);
    const double s    = round_to(ctx_.suction(x), p_.dem.suction_bin);
    if (!p_.bridges.enabled || s < p_.dem.minimum_suction)
      return finish(prepared(*dry_cells_, target, x), reduction, 0.0);
    if constexpr (has_wet)
    {
      auto it = wet_cells_.find(s);
      if (it == wet_cells_.end())
        it = wet_cells_
                 .emplace(s,
                          std::make_shared<PreparedCells<WetS>>(
                              wet_template<WetS>(*dry_, bridge_, s), control_))
                 .first;
      return finish(prepared(*it->second, target, x), reduction, s);
    }
    else
      throw std::logic_error("fe2: a wet point without a wet scene (refused before)");
  }

  const Fe2Parameters &p_;
  MPI_Comm comm_;
  bool root_;
  DemControl control_;            // p_.control with the envelope in force
  CalibrationReport calibration_; // Coupling/Envelope = calibrated
  Fe2Context<dim> ctx_;
  double k0_ = 0.5;
  std::unique_ptr<micro::Cell<DryS>> dry_;
  std::shared_ptr<PreparedCells<DryS>> dry_cells_;
  micro::capillary::PendularBridge::Params bridge_;
  std::map<double, std::shared_ptr<PreparedCells<WetS>>> wet_cells_;
  double template_seconds_ = 0.0, preparation_seconds_ = 0.0, initial_imbalance_ = 0.0;
  double cells_ps_ = std::numeric_limits<double>::quiet_NaN(); ///< mean initial p_s [Pa]
  std::array<double, 3> prep_summary_ = {0, 0, 0};
  std::size_t n_local_points_         = 0;
  std::vector<std::uint64_t> last_trials_;
  PointCost total_;
  PointCost setup_;       // cost of this invocation's initial balancing
  PointCost offset_;      // cost of points that left this rank (repartitioning)
  bool restored_ = false; // counters continue a checkpoint's
  Counters carried_{};    // the checkpoint's run_counters() (all zero: none)
  std::map<dealii::CellId, double> cost_base_; // cell cost at the last repartitioning
  unsigned int repartitions_ = 0, moved_cells_ = 0;
  double repartition_seconds_ = 0.0;
  double imbalance_max_ = 1.0, imbalance_sum_ = 0.0, weight_sum_ = 0.0;
};

/// Summary of the calibration (fidelity continuum).
template <int dim>
class CalibratedDriver : public Fe2Driver<dim>
{
 public:
  explicit CalibratedDriver(const CalibrationReport &r)
      : r_(r)
  {
  }
  macro::MaterialFactory<dim> factory(macro::Problem<dim> &,
                                      const Fe2Context<dim> &) override
  {
    return {};
  }
  std::string material_angle_name() const override
  {
    return "the cells' calibrated " + r_.test +
           " peak angle (Coupling/Fidelity = continuum)";
  }
  void summary(macro::Problem<dim> &, Json &js) override
  {
    auto num = [](const double v) { return json_number(v); };
    Json c;
    c["test"]                        = r_.test;
    c["friction_angle_deg"]          = num(r_.friction_angle_deg);
    c["cohesion"]                    = num(r_.cohesion);
    c["rms_residual"]                = num(r_.rms_residual);
    c["residual_friction_angle_deg"] = num(r_.residual_friction_angle_deg);
    c["residual_cohesion"]           = num(r_.residual_cohesion);
    c["softening_plastic_strain"]    = num(r_.softening_plastic_strain);
    c["stiffness_calibrated"]        = r_.stiffness_calibrated;
    c["youngs_modulus"]              = num(r_.youngs_modulus);
    c["poisson_ratio"]               = num(r_.poisson_ratio);
    Json &secants = c["secant_50"] = Json::array();
    for (std::size_t k = 0; k < r_.secants.size(); ++k)
      secants.push_back({{"pressure", num(r_.pressures[k])},
                         {"youngs_modulus", num(r_.secants[k].youngs_modulus)},
                         {"poisson_ratio", num(r_.secants[k].poisson_ratio)}});
    std::ostringstream table; // "s:p_s, ..." [Pa], 10 digits
    table << std::setprecision(10);
    for (std::size_t k = 0; k < r_.suctions.size(); ++k)
      table << (k ? ", " : "") << r_.suctions[k] << ':' << r_.suction_stresses[k];
    c["suction_stress_table"] = table.str();
    c["seconds"]              = num(r_.seconds);
    js["calibration"]         = c;
  }

 private:
  CalibrationReport r_;
};
} // namespace

template <int dim>
std::unique_ptr<Fe2Driver<dim>> make_fe2_dem_driver(const Fe2Parameters &p, MPI_Comm comm)
{
  require_point_scenes(p);
  std::unique_ptr<Fe2Driver<dim>> d;
  // the DEM points say once when their scene leaves the vectorised kernels
  with_contact_scene(p.micro.effects,
                     false,
                     [&](auto scene)
                     {
                       using S = typename decltype(scene)::type;
                       d       = std::make_unique<DemDriver<dim, S>>(p, comm);
                     });
  return d;
}

template std::unique_ptr<Fe2Driver<2>> make_fe2_dem_driver<2>(const Fe2Parameters &,
                                                              MPI_Comm);
template std::unique_ptr<Fe2Driver<3>> make_fe2_dem_driver<3>(const Fe2Parameters &,
                                                              MPI_Comm);

// ----------------------------------------------------------- calibration ----

std::vector<double> calibration_suctions(const macro::LoadingParameters &ld)
{
  std::vector<double> s;
  if (ld.type != macro::LoadingType::suction_change)
  {
    if (ld.suction_distribution == macro::SuctionDistribution::uniform)
      s = {ld.suction};
    else
      s = {ld.suction_cap / 3.0, 2.0 * ld.suction_cap / 3.0, ld.suction_cap};
    return s;
  }
  // a suction stage: the largest suction of the run and 1/4, 1/2, 3/4 of it,
  // and the smallest positive end of the stage
  const double hi = std::max({max_suction(ld), ld.final_suction});
  for (const double f : {0.25, 0.5, 0.75, 1.0})
    if (f * hi > 0.0)
      s.push_back(f * hi);
  if (ld.final_suction > 0.0 && ld.final_suction < 0.25 * hi)
    s.insert(s.begin(), ld.final_suction);
  return s;
}

macro::MaterialParameters
calibrate_continuum(const Fe2Parameters &p, MPI_Comm comm, CalibrationReport &r)
{
  require_point_scenes(p);
  const auto t0 = Clock::now();
  std::vector<double> v(5, 0.0); // phi, c, rms of the peak fit; phi, c of the residual
  std::vector<double> suctions;
  const auto &ld = p.loading;
  if (p.bridges.enabled)
    suctions = calibration_suctions(ld);
  std::vector<double> ps(suctions.size(), 0.0);
  const CalibrationTest test =
      p.dem.calibration_test == CalibrationTestChoice::automatic
          ? (p.macro.dimension == 2 ? CalibrationTest::plane_strain
                                    : CalibrationTest::triaxial)
      : p.dem.calibration_test == CalibrationTestChoice::plane_strain
          ? CalibrationTest::plane_strain
          : CalibrationTest::triaxial;
  if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
  {
    with_contact_scene(
        p.micro.effects,
        p.dem.fidelity == Fidelity::continuum, // a DEM driver's points say it
        [&](auto scene)
        {
          using S                  = typename decltype(scene)::type;
          const micro::Cell<S> dry = make_contact_template<S>(p.micro);
          std::fprintf(stderr,
                       "[fe2] continuum: calibrating the dry friction angle (%zu %s "
                       "tests, %zu spheres)\n",
                       p.dem.calibration_pressures.size(),
                       calibration_test_name(test).c_str(),
                       dry.size());
          const DryCalibration f = calibrate_dry(dry,
                                                 p.dem.calibration_pressures,
                                                 p.dem.calibration_inertial,
                                                 p.dem.calibration_strain,
                                                 test);
          v                      = {f.peak.friction_angle,
                                    f.peak.cohesion,
                                    f.peak.rms_residual,
                                    f.residual.friction_angle,
                                    f.residual.cohesion};
          for (const SecantStiffness &e : f.stiffness) // v[5 + 2k], v[6 + 2k]
          {
            v.push_back(e.youngs_modulus);
            v.push_back(e.poisson_ratio);
          }
          using W = WetSceneOf<S>;
          if constexpr (!std::is_void_v<W>)
            if (!suctions.empty())
            {
              const auto [r_min, r_max] = radius_range(dry.packing());
              BridgeParameters b        = p.bridges;
              b.suction         = *std::max_element(suctions.begin(), suctions.end());
              const auto bridge = make_pendular_params(b, r_min, r_max);
              PreparedCells<S> lib(dry, p.control);
              for (std::size_t k = 0; k < suctions.size(); ++k)
              {
                micro::Cell<W> c = wet_template<W>(dry, bridge, suctions[k]);
                prepare_cell(c, isotropic_stress(p.micro.packing.pressure), p.control);
                const DemMaterialPoint<W> pt(c, p.control, suctions[k]);
                ps[k] = pt.state().suction_stress;
                std::fprintf(
                    stderr,
                    "[fe2] continuum: suction %.4g kPa -> suction stress %.4g kPa\n",
                    suctions[k] / 1e3,
                    ps[k] / 1e3);
              }
            }
        });
  }
  v                             = dealii::Utilities::MPI::broadcast(comm, v, 0);
  ps                            = dealii::Utilities::MPI::broadcast(comm, ps, 0);
  macro::MaterialParameters mat = p.material;
  mat.friction_angle            = v[0];
  mat.dilatancy_angle           = v[0];
  mat.cohesion                  = std::max(0.0, v[1]);
  r.secants.clear();
  for (std::size_t k = 5; k + 1 < v.size(); k += 2)
    r.secants.push_back({v[k], v[k + 1]});
  if (p.dem.calibration_stiffness)
  {
    const SecantStiffness m = mean_secant(r.secants);
    if (!(m.youngs_modulus > 0.0) || !std::isfinite(m.youngs_modulus))
      throw std::runtime_error("fe2: continuum: the calibration tests give no positive "
                               "secant Young modulus (" +
                               std::to_string(m.youngs_modulus) + " Pa)");
    mat.youngs_modulus = m.youngs_modulus;
    mat.poisson_ratio  = std::clamp(m.poisson_ratio, 0.0, 0.49);
  }
  mat.residual_friction_angle  = 0.0;
  mat.softening_plastic_strain = 0.0;
  if (p.dem.calibration_softening > 0.0)
  {
    // the cohesion stays the peak fit's; a residual fit above the peak (a
    // loose packing that hardens) softens nothing
    mat.residual_friction_angle  = std::min(v[3], v[0]);
    mat.softening_plastic_strain = p.dem.calibration_softening;
  }
  macro::SuctionStress::Table table;
  for (std::size_t k = 0; k < suctions.size(); ++k)
    if (suctions[k] > 0.0)
      table.emplace_back(suctions[k], std::max(0.0, ps[k]));
  if (!table.empty())
    mat.suction_stress = macro::SuctionStress(table, "calibrated suction stress");
  mat.validate();
  r.test                        = calibration_test_name(test);
  r.friction_angle_deg          = v[0];
  r.cohesion                    = mat.cohesion;
  r.rms_residual                = v[2];
  r.residual_friction_angle_deg = v[3];
  r.residual_cohesion           = v[4];
  r.softening_plastic_strain    = mat.softening_plastic_strain;
  r.pressures                   = p.dem.calibration_pressures;
  r.youngs_modulus              = mat.youngs_modulus;
  r.poisson_ratio               = mat.poisson_ratio;
  r.stiffness_calibrated        = p.dem.calibration_stiffness;
  r.suctions                    = suctions;
  r.suction_stresses            = ps;
  r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return mat;
}

// ------------------------------------------------------------- dispatch -----

namespace
{
/// Loading/Type = suction change against the fidelity and the bridge table,
/// before any work: fidelity full follows the suction in every wet cell
/// (DemMaterialPoint::set_suction; the cells must stay wet), adaptive does
/// not yet; the continuum fidelity calibrates p_s(s) from wet cells over the
/// stage's suctions. The bridge table must cover the suctions (s* = s r /
/// gamma for every radius). Throws InputError naming the entry and the
/// allowed range.
void check_suction_change(const Fe2Parameters &p)
{
  if (p.loading.type != macro::LoadingType::suction_change ||
      p.dem.fidelity == Fidelity::material)
    return;
  const auto &ld  = p.loading;
  const bool full = p.dem.fidelity == Fidelity::full;
  if (p.dem.fidelity != Fidelity::continuum && !full)
    throw InputError("Loading/Type = suction change needs Coupling/Fidelity = material, "
                     "continuum or full (allowed); the points of fidelity " +
                     to_string(p.dem.fidelity) + " do not follow a suction change yet");
  if (full &&
      !(p.bridges.enabled &&
        ld.suction_distribution == macro::SuctionDistribution::uniform &&
        ld.suction_change != macro::SuctionChange::water_table &&
        ld.suction >= p.dem.minimum_suction && ld.final_suction >= p.dem.minimum_suction))
  {
    std::ostringstream os;
    os << "Loading/Final suction = " << ld.final_suction
       << " Pa: a suction change with Coupling/Fidelity = full needs wet cells that "
          "stay wet (allowed: Capillary bridges/Enabled = true, Suction distribution = "
          "uniform, Suction change = uniform or wetting front, Suction and Final "
          "suction >= Coupling/Minimum suction = "
       << p.dem.minimum_suction << " Pa)";
    throw InputError(os.str());
  }
  if (!p.bridges.enabled)
    return;
  const auto [r_min, r_max] =
      radius_range(make_contact_template<micro::DryScene>(p.micro).packing());
  const std::vector<double> suctions =
      full ? std::vector<double>{ld.suction, ld.final_suction} : calibration_suctions(ld);
  for (const double s : suctions)
  {
    BridgeParameters b = p.bridges;
    b.suction          = s;
    try
    {
      check_bridge_parameters(b, r_min, r_max);
    }
    catch (const InputError &e)
    {
      std::ostringstream os;
      os << "Loading/Final suction = " << p.loading.final_suction
         << " Pa: the suction stage needs wet cells at s = " << s
         << " Pa, outside the range of the bridge table: " << e.what();
      throw InputError(os.str());
    }
  }
}

template <int dim>
Fe2Result run_dim(const Fe2Parameters &p, MPI_Comm comm, const std::string &used)
{
  check_particle_points(p, comm); // input, before any work
  check_suction_change(p);
  switch (p.dem.fidelity)
  {
    case Fidelity::material:
      return run_fe2_with<dim>(p, comm, used, nullptr);
    case Fidelity::continuum:
    {
      CalibrationReport r;
      Fe2Parameters q = p;
      q.material      = calibrate_continuum(p, comm, r);
      CalibratedDriver<dim> d(r);
      return run_fe2_with<dim>(q, comm, used, &d);
    }
    case Fidelity::adaptive:
    case Fidelity::full:
    default:
    {
      Fe2Parameters q        = p;
      q.control.plane_strain = dim == 2; // the macro points are plane-strain states
      if (p.macro.solution_strategy == macro::SolutionStrategy::explicit_dynamics &&
          q.control.tangent_scale != 1.0)
      {
        // explicit dynamics uses the tangent only for the lumped masses, whose
        // stability bound needs the full (upper-bound) stiffness: a scaled
        // tangent, a device of Newton, would make them too light
        if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
          std::cerr << "[fe2] explicit dynamics: Coupling/Tangent scale = "
                    << q.control.tangent_scale
                    << " ignored (the masses need the unscaled tangent)\n";
        q.control.tangent_scale = 1.0;
      }
      auto d = make_fe2_dem_driver<dim>(q, comm);
      return run_fe2_with<dim>(q, comm, used, d.get());
    }
  }
}
} // namespace

Fe2Result run_fe2(const Fe2Parameters &p, MPI_Comm comm, const std::string &used_prm)
{
  if (p.macro.dimension == 2)
    return run_dim<2>(p, comm, used_prm);
  return run_dim<3>(p, comm, used_prm);
}
} // namespace coupling
