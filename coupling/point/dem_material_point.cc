#include "coupling/point/dem_material_point.h"

#include "coupling/io/cell_state_io.h"
#include "coupling/point/wet_stress.h"
#include "micro/capillary/suction.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <macro/materials/mohr_coulomb.h>
#include <micro/packing.h>
#include <mutex>
#include <random>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <type_traits>
#include <utility>

namespace coupling
{
namespace
{
using micro::Mat3;
using micro::Vec3;
using Clock = std::chrono::steady_clock;

double seconds_since(const Clock::time_point t0)
{
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

bool all_finite(const macro::Stress3 &s)
{
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = i; j < 3; ++j)
      if (!std::isfinite(s[i][j]))
        return false;
  return true;
}

bool all_finite(const macro::Tangent3 &c)
{
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      for (unsigned int k = 0; k < 3; ++k)
        for (unsigned int l = 0; l < 3; ++l)
          if (!std::isfinite(c[i][j][k][l]))
            return false;
  return true;
}

constexpr double save_tag     = 7401.0; // DemMaterialPoint record
constexpr double save_version = 4.0;    // 3: past-peak flag after the suction;
                                        // 4: the last moduli with contacts after it

const std::array<std::array<unsigned int, 2>, 6> voigt = {
    {{{0, 0}}, {{1, 1}}, {{2, 2}}, {{0, 1}}, {{0, 2}}, {{1, 2}}}};
} // namespace

// ---------------------------------------------------------------- running ----

template <typename Scene>
double bounded_strain_rate(const micro::Cell<Scene> &cell, const DemControl &c)
{
  const double p = std::max(cell.measure().inv.p, c.reference_pressure);
  double rate    = c.max_inertial_number /
                (cell.mean_diameter() * std::sqrt(cell.parameters().density / p));
  if (c.max_strain_rate > 0.0)
    rate = std::min(rate, c.max_strain_rate);
  return rate;
}

template <typename Scene>
RunReport impose_and_relax(micro::Cell<Scene> &cell,
                           const macro::Strain3 &d_eps,
                           const double rate,
                           const DemControl &c)
{
  RunReport r;
  const double norm = frobenius(d_eps);
  if (!std::isfinite(norm))
    throw std::invalid_argument("DemMaterialPoint: the strain increment is not finite");
  if (norm > 0.0)
  {
    if (!(rate > 0.0))
      throw std::invalid_argument("DemMaterialPoint: strain rate must be > 0");
    const double dt     = cell.time_step();
    const double n_real = std::ceil(norm / (rate * dt));
    if (!(n_real < 1e11))
    {
      std::ostringstream m;
      m << "DemMaterialPoint: strain increment " << norm << " at " << rate
        << " 1/s would take " << n_real << " DEM steps";
      throw std::invalid_argument(m.str());
    }
    const std::uint64_t n =
        std::max<std::uint64_t>(1, static_cast<std::uint64_t>(n_real));
    const Mat3 L     = velocity_gradient(d_eps, static_cast<double>(n) * dt);
    const double tol = c.unbalanced_tolerance;
    // a cell without any pair force (no contact, no bridge) has nothing to
    // relax (stress 0, free flight): stop at once instead of spending the
    // whole budget; distant capillary bridges still pull (contacts counts
    // overlaps only), so a wet cell relaxes until they are gone or balanced
    auto stop = [tol](const micro::CellMeasure &m)
    { return m.unbalanced < tol || m.interactions == 0; };
    cell.set_control(micro::BoundaryControl::strain_rate(L));
    // step(n) and the stop test; the last step is fully measured (the
    // bridges' accumulators) only if no relaxation follows it, otherwise
    // the relaxation's last step is (micro::Cell::step_and_check)
    const bool stopped = cell.step_and_check(n, stop, c.max_relaxation_steps == 0);
    cell.set_control(micro::BoundaryControl::strain_rate(Mat3::Zero()));
    r.strain_steps = n;
    r.strain_rate  = micro::sym(L).norm();
    if (!stopped)
      r.relaxation_steps =
          c.relaxation == RelaxationMethod::fire
              ? cell.relax_fire(stop, c.check_interval, c.max_relaxation_steps, c.fire)
              : cell.run_until(stop, c.check_interval, c.max_relaxation_steps);
  }
  r.unbalanced = cell.measure().unbalanced;
  // no increment: the committed state stands (it was judged when committed)
  r.converged = norm == 0.0 || r.unbalanced < c.unbalanced_tolerance;
  return r;
}

// --------------------------------------------------------------- tangents ----

template <typename Scene>
macro::Tangent3 micromechanical_tangent(const micro::Cell<Scene> &cell,
                                        const bool bridges)
{
  using Pair = typename Scene::Pair;
  static_assert(Pair::template contains<micro::LinearContact>(),
                "the micromechanical tangent needs LinearContact in the scene");
  constexpr std::size_t k = Pair::template index<micro::LinearContact>();
  const auto &cp          = std::get<k>(cell.pair_params());
  Stiffness81 C{};
  const double V = cell.cell().volume();
  for (const auto &p : cell.pairs())
  {
    const micro::PairGeometry g = cell.geometry(p);
    if (!(g.gap < 0.0))
      continue;
    const double kn = micro::LinearContact::stiffness(cp, g.r1, g.r2);
    double ks       = cp.stiffness_ratio * kn;
    const double fn = -kn * g.gap;
    // tangential force on sphere 2 (the spring, capped states included)
    const Vec3 ft = -ks * std::get<k>(p.state).spring;
    if (ft.norm() >= cp.friction * fn * (1.0 - 1e-9))
      ks = 0.0; // sliding: no tangential stiffness on loading
    const Vec3 &n = g.normal;
    const Vec3 &l = g.branch;
    // the force fn n + ft turns with the branch: fn dn = (fn / |l|) (I - n n)
    // dl, and the spring carried with the contact plane gives dft = -n (ft .
    // dl) / |l| (docs/coupling.md §Tangents)
    const double kr = fn / g.distance;
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int a = 0; a < 3; ++a)
      {
        const double K = (kn - ks + kr) * n[i] * n[a] + (i == a ? ks - kr : 0.0) +
                         n[i] * ft[a] / g.distance;
        for (unsigned int j = 0; j < 3; ++j)
          for (unsigned int b = 0; b < 3; ++b)
            C[i][j][a][b] += K * l[j] * l[b] / V;
      }
  }
  if constexpr (Pair::template contains<micro::capillary::PendularBridge>())
    if (bridges)
    {
      // Bridges: the force on sphere 2 is f = -F(gap) n, so under dl
      // df = -[F' n n + (F / |l|) (I - n n)] dl with F' = dF/dgap (< 0: the
      // attraction falls as the gap opens, a negative normal stiffness; the
      // second term is the rotation of the attraction with the branch).
      using Bridge             = micro::capillary::PendularBridge;
      constexpr std::size_t kb = Pair::template index<Bridge>();
      const auto &bp           = std::get<kb>(cell.pair_params());
      for (const auto &p : cell.pairs())
      {
        const auto &st = std::get<kb>(p.state);
        if (!st.exists)
          continue;
        const micro::PairGeometry g = cell.geometry(p);
        if (g.gap > st.rupture_gap)
          continue;
        const double F         = Bridge::attraction(bp, g, st);
        const double d         = 1e-4 * std::min(g.r1, g.r2);
        micro::PairGeometry lo = g, hi = g;
        lo.gap -= d;
        hi.gap = std::min(g.gap + d, st.rupture_gap);
        const double dF =
            hi.gap > lo.gap
                ? (Bridge::attraction(bp, hi, st) - Bridge::attraction(bp, lo, st)) /
                      (hi.gap - lo.gap)
                : 0.0;
        const double kt = F / g.distance;
        const Vec3 &n   = g.normal;
        const Vec3 &l   = g.branch;
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int a = 0; a < 3; ++a)
          {
            const double K = (dF - kt) * n[i] * n[a] + (i == a ? kt : 0.0);
            for (unsigned int j = 0; j < 3; ++j)
              for (unsigned int b = 0; b < 3; ++b)
                C[i][j][a][b] += K * l[j] * l[b] / V;
          }
      }
    }
  const macro::Stress3 s = to_macro_stress(cell.measure().stress);
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      for (unsigned int a = 0; a < 3; ++a)
        for (unsigned int b = 0; b < 3; ++b)
          C[i][j][a][b] += (j == a ? s[i][b] : 0.0) - (a == b ? s[i][j] : 0.0);
  return to_macro_tangent(C);
}

/// Stress of `cell` after the increment `d` with component (a, b) perturbed
/// by h (`eps_aa += h`, or `eps_ab = eps_ba += h/2`: engineering shear h),
/// imposed and relaxed as a trial; its DEM steps and convergence are added to
/// `steps` and `converged`. Shared by the numerical and algorithmic tangents.
template <typename Scene>
macro::Stress3 perturbed_stress(const micro::Cell<Scene> &cell,
                                const macro::Strain3 &d,
                                const unsigned int a,
                                const unsigned int b,
                                const double h,
                                const double rate,
                                const DemControl &c,
                                std::uint64_t &steps,
                                bool &converged)
{
  macro::Strain3 e = d;
  e[a][b] += (a == b ? h : 0.5 * h);
  micro::Cell<Scene> run = cell;
  const RunReport r      = impose_and_relax(run, e, rate, c);
  steps += r.strain_steps + r.relaxation_steps;
  converged = converged && r.converged;
  return to_macro_stress(run.measure().stress);
}

template <typename Scene>
macro::Tangent3
numerical_tangent(const micro::Cell<Scene> &cell, const DemControl &c, TrialInfo *info)
{
  const double h          = c.perturbation;
  const double rate       = bounded_strain_rate(cell, c);
  const macro::Stress3 s0 = to_macro_stress(cell.measure().stress);
  const macro::Strain3 zero;
  Stiffness81 C{};
  std::uint64_t steps = 0;
  bool converged      = true;
  for (const auto &v : voigt)
  {
    const unsigned int a = v[0], b = v[1];
    const macro::Stress3 sp =
        perturbed_stress(cell, zero, a, b, h, rate, c, steps, converged);
    const macro::Stress3 ds =
        c.scheme == PerturbationScheme::central
            ? (sp - perturbed_stress(cell, zero, a, b, -h, rate, c, steps, converged)) /
                  (2.0 * h)
            : (sp - s0) / h;
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
      {
        C[i][j][a][b] = ds[i][j];
        C[i][j][b][a] = ds[i][j];
      }
  }
  if (info)
  {
    info->tangent_steps += steps;
    info->tangent_converged = info->tangent_converged && converged;
  }
  return to_macro_tangent(C);
}

/// Bulk and shear moduli of the isotropic part of `c` [Pa] (the projection
/// onto 3K P_vol + 2G P_dev).
std::pair<double, double> isotropic_moduli(const macro::Tangent3 &c)
{
  double c_iijj = 0.0, c_ijij = 0.0;
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
    {
      c_iijj += c[i][i][j][j];
      c_ijij += c[i][j][i][j];
    }
  const double K = c_iijj / 9.0;
  return {K, (c_ijij - 3.0 * K) / 10.0};
}

macro::Tangent3 isotropic_tangent(const double K, const double G)
{
  const macro::Tangent3 vol = dealii::outer_product(dealii::unit_symmetric_tensor<3>(),
                                                    dealii::unit_symmetric_tensor<3>()) /
                              3.0;
  const macro::Tangent3 dev = dealii::identity_tensor<3>() - vol;
  return 3.0 * K * vol + 2.0 * G * dev;
}

macro::Tangent3 isotropic_part(const macro::Tangent3 &c)
{
  const auto [K, G] = isotropic_moduli(c);
  return isotropic_tangent(K, G);
}

// ------------------------------------------------------------ preparation ----

micro::Mat3 isotropic_stress(const double p)
{
  return p * Mat3::Identity();
}

micro::Mat3 k0_stress(const double sigma_v, const double k0, const unsigned int axis)
{
  if (axis > 2)
    throw std::invalid_argument("k0_stress: vertical axis must be 0, 1 or 2");
  Mat3 s        = k0 * sigma_v * Mat3::Identity();
  s(axis, axis) = sigma_v;
  return s;
}

template <typename Scene>
PreparationReport
prepare_cell(micro::Cell<Scene> &cell, const micro::Mat3 &target, const DemControl &c)
{
  c.validate();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
    {
      if (i != j && target(i, j) != 0.0)
        throw std::invalid_argument(
            "prepare_cell: the target stress must be diagonal (got component (" +
            std::to_string(i) + "," + std::to_string(j) +
            ") = " + std::to_string(target(i, j)) + " Pa)");
      if (i == j && !(target(i, i) > 0.0 && std::isfinite(target(i, i))))
        throw std::invalid_argument("prepare_cell: target stress component (" +
                                    std::to_string(i) + "," + std::to_string(i) +
                                    ") must be > 0 [Pa] (compression positive), got " +
                                    std::to_string(target(i, i)));
    }
  // All nine components servoed: the normal ones to the target, the shear
  // ones to 0 (holding them at L = 0 would leave the template's shear stress).
  micro::BoundaryControl ctl;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
    {
      ctl.stress_controlled[i][j] = true;
      ctl.target_stress(i, j)     = target(i, j);
    }
  const double p_t = std::max(target.trace() / 3.0, c.reference_pressure);
  ctl.max_strain_rate =
      c.max_inertial_number /
      (cell.mean_diameter() * std::sqrt(cell.parameters().density / p_t));
  if (c.max_strain_rate > 0.0)
    ctl.max_strain_rate = std::min(ctl.max_strain_rate, c.max_strain_rate);
  cell.set_control(ctl);
  const double scale = target.diagonal().cwiseAbs().maxCoeff();
  auto error         = [&](const micro::CellMeasure &m)
  {
    double e = 0.0;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        e = std::max(e, std::abs(m.stress(i, j) - target(i, j)));
    return e / scale;
  };
  auto done = [&](const micro::CellMeasure &m)
  {
    return m.contacts > 0 && error(m) < c.stress_tolerance &&
           m.unbalanced < c.unbalanced_tolerance;
  };
  PreparationReport r;
  r.steps = cell.run_until(done, c.check_interval, c.max_preparation_steps);
  cell.set_control(micro::BoundaryControl::strain_rate(Mat3::Zero()));
  r.error      = error(cell.measure());
  r.unbalanced = cell.measure().unbalanced;
  r.converged  = done(cell.measure());
  if (!r.converged)
  {
    std::ostringstream m;
    m << "prepare_cell: target stress (" << target(0, 0) << ", " << target(1, 1) << ", "
      << target(2, 2) << ") Pa not reached in " << r.steps
      << " steps (Coupling/Max preparation steps): relative error " << r.error
      << ", unbalanced " << r.unbalanced;
    throw std::runtime_error(m.str());
  }
  return r;
}

micro::Mat3 random_rotation(const std::uint64_t seed,
                            const RotationMode mode,
                            const unsigned int axis)
{
  if (axis > 2)
    throw std::invalid_argument("random_rotation: vertical axis must be 0, 1 or 2");
  if (mode == RotationMode::none)
    return Mat3::Identity();
  std::mt19937_64 rng(seed);
  auto uniform = [&rng]() { return ((rng() >> 11) + 0.5) * (1.0 / 9007199254740992.0); };
  if (mode == RotationMode::vertical)
  {
    const double a = 2.0 * M_PI * uniform();
    Vec3 e         = Vec3::Zero();
    e[axis]        = 1.0;
    return Eigen::AngleAxisd(a, e).toRotationMatrix();
  }
  // Uniform on SO(3): a quaternion of four standard normals (Box-Muller).
  double q[4];
  for (int k = 0; k < 4; k += 2)
  {
    const double r = std::sqrt(-2.0 * std::log(uniform())), t = 2.0 * M_PI * uniform();
    q[k]     = r * std::cos(t);
    q[k + 1] = r * std::sin(t);
  }
  Eigen::Quaterniond quat(q[0], q[1], q[2], q[3]);
  quat.normalize();
  return quat.toRotationMatrix();
}

micro::Packing rotate_packing(const micro::Packing &p, const micro::Mat3 &R)
{
  micro::Packing out = p;
  out.h              = R * p.h;
  for (auto &x : out.position)
    x = R * x;
  for (auto &v : out.velocity)
    v = R * v;
  for (auto &w : out.spin)
    w = R * w;
  return out;
}

template <typename Scene>
PreparedCells<Scene>::PreparedCells(const Cell &template_cell, const DemControl &control)
    : template_(template_cell)
    , control_(control)
{
  control_.validate();
}

template <typename Scene>
std::shared_ptr<const micro::Cell<Scene>> PreparedCells<Scene>::get(const micro::Mat3 &t)
{
  const std::vector<double> key(t.data(), t.data() + 9);
  const auto it = cache_.find(key);
  if (it != cache_.end())
    return it->second;
  Cell c                    = template_;
  const PreparationReport r = prepare_cell(c, t, control_);
  ++preparations_;
  steps_ += r.steps;
  auto ptr    = std::make_shared<const Cell>(std::move(c));
  cache_[key] = ptr;
  return ptr;
}

template <typename Scene>
micro::Cell<Scene> PreparedCells<Scene>::rotated(const micro::Mat3 &target,
                                                 const micro::Mat3 &R)
{
  Cell c = *get(target);
  c.rotate(R); // tangential springs rotated with the cell
  c.set_control(micro::BoundaryControl::strain_rate(Mat3::Zero()));
  const PreparationReport r = prepare_cell(c, target, control_);
  steps_ += r.steps;
  return c;
}

// ------------------------------------------------------- the point itself ----

template <typename S>
DemMaterialPoint<S>::DemMaterialPoint(const Cell &prepared,
                                      const DemControl &control,
                                      const double suction)
    : control_(control)
    , suction_(suction)
    , committed_(prepared)
    , trial_(prepared)
{
  control_.validate();
  if (!(suction >= 0.0 && std::isfinite(suction)))
    throw std::invalid_argument("DemMaterialPoint: suction must be >= 0 [Pa]");
  const macro::Tangent3 c0                = micromechanical_tangent(committed_);
  floor_                                  = control_.tangent_floor * isotropic_part(c0);
  std::tie(contact_bulk_, contact_shear_) = isotropic_moduli(c0);
  if constexpr (!(Cell::vectorised_pairs && Cell::vectorised_integration))
  {
    // once per process and scene: a scene off the vectorised kernels
    static std::once_flag said;
    std::call_once(said,
                   []
                   {
                     std::fprintf(stderr,
                                  "[dem] this scene runs the scalar %s (no vectorised "
                                  "kernel for it; same results, slower)\n",
                                  Cell::vectorised_pairs ? "integration" : "pair loop");
                   });
  }
}

template <typename S>
macro::Stress3 DemMaterialPoint<S>::committed_stress() const
{
  return to_macro_stress(committed_.measure().stress);
}

template <typename S>
macro::Tangent3 DemMaterialPoint<S>::tangent(const TangentType type,
                                             TrialInfo *info) const
{
  return tangent_of(trial_cell(), type, info);
}

template <typename S>
macro::Tangent3 DemMaterialPoint<S>::tangent_of(const Cell &c,
                                                const TangentType type,
                                                TrialInfo *info) const
{
  if (c.measure().contacts == 0)
    return contactless_tangent();
  switch (type)
  {
    case TangentType::micromechanical:
      return control_.tangent_scale * micromechanical_tangent(c);
    case TangentType::numerical:
    case TangentType::algorithmic:
    {
      // algorithmic without an increment to replay (a cell's own tangent,
      // Tangent update = step): the forward numerical tangent, its
      // zero-increment limit
      DemControl t = control_;
      if (type == TangentType::algorithmic)
        t.scheme = PerturbationScheme::forward;
      if (control_.tangent_tolerance > 0.0)
        t.unbalanced_tolerance = control_.tangent_tolerance;
      return numerical_tangent(c, t, info);
    }
    case TangentType::secant:
      return control_.tangent_scale * secant_n_ * micromechanical_tangent(c);
  }
  return floor_;
}

template <typename S>
macro::Tangent3 DemMaterialPoint<S>::contactless_tangent() const
{
  if (control_.contactless_last_tangent && contact_bulk_ > 0.0 && contact_shear_ > 0.0)
    return control_.tangent_scale * isotropic_tangent(contact_bulk_, contact_shear_);
  return floor_;
}

template <typename S>
macro::Tangent3 DemMaterialPoint<S>::algorithmic_tangent(const macro::Strain3 &d,
                                                         const macro::Stress3 &stress,
                                                         TrialInfo *info) const
{
  if (trial_.measure().contacts == 0)
    return contactless_tangent();
  const double h =
      std::max(control_.perturbation, control_.algorithmic_perturbation * frobenius(d));
  const double rate = bounded_strain_rate(committed_, control_);
  // out-of-plane shears of a plane-strain point never change: their columns
  // stay the scaled micromechanical ones (unused by a 2D macro problem)
  macro::Tangent3 C   = control_.plane_strain
                            ? control_.tangent_scale * micromechanical_tangent(trial_)
                            : macro::Tangent3();
  std::uint64_t steps = 0;
  bool converged      = true;
  for (const auto &v : voigt)
  {
    const unsigned int a = v[0], b = v[1];
    if (control_.plane_strain && a != b && (a == 2 || b == 2))
      continue;
    const macro::Stress3 ds =
        (perturbed_stress(committed_, d, a, b, h, rate, control_, steps, converged) -
         stress) /
        h;
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = i; j < 3; ++j)
        C[i][j][a][b] = ds[i][j];
  }
  if (info)
  {
    info->tangent_steps += steps;
    info->tangent_converged = info->tangent_converged && converged;
  }
  return C;
}

template <typename S>
macro::MaterialResponse DemMaterialPoint<S>::trial(const macro::Strain3 &strain)
{
  const auto t0 = Clock::now();
  info_         = TrialInfo{};
  macro::MaterialResponse out;
  // Coupling/Reuse trials: continue from the previous trial of this step
  // when it is nearer to `strain` than the committed state
  const bool reuse = control_.reuse_trials && has_trial_ &&
                     frobenius(strain - strain_t_) < frobenius(strain - strain_n_);
  const macro::Strain3 from = reuse ? strain_t_ : strain_n_;
  strain_t_                 = strain;
  try
  {
    if (!reuse)
      trial_ = suction_pending_ ? *suction_start_ : committed_;
    has_trial_   = true;
    info_.reused = reuse;
    info_.run    = impose_and_relax(
        trial_, strain - from, bounded_strain_rate(trial_, control_), control_);
    out.stress     = to_macro_stress(trial_.measure().stress);
    info_.contacts = trial_.measure().contacts;
    const auto t1  = Clock::now();
    if (control_.tangent == TangentType::algorithmic)
      out.tangent = algorithmic_tangent(strain - strain_n_, out.stress, &info_);
    else if (control_.tangent_update == TangentUpdate::step)
    {
      // once per load step, at the committed (relaxed) cell; reused by every
      // later trial until commit (a revert keeps the committed cell)
      if (!has_step_tangent_)
      {
        step_tangent_     = tangent_of(committed_, control_.tangent, &info_);
        has_step_tangent_ = true;
      }
      // also when the trial cell lost its contacts: the committed stiffness
      // keeps the FE matrix from dropping to the floor while Newton iterates
      out.tangent = step_tangent_;
    }
    else
      out.tangent = tangent(control_.tangent, &info_);
    info_.tangent_seconds = seconds_since(t1);
    if (info_.contacts == 0)
    {
      info_.floor_tangent = true;
      info_.warning       = trial_.measure().interactions == 0
                                ? "the cell has no contacts (stress 0, floor tangent)"
                                : "the cell has no contacts (stress of distant capillary "
                                  "bridges only, floor tangent)";
    }
    if (!info_.run.converged)
    {
      std::ostringstream m;
      m << (info_.warning.empty() ? "" : "; ")
        << "no equilibrium: unbalanced force ratio " << info_.run.unbalanced
        << " >= " << control_.unbalanced_tolerance << " after "
        << info_.run.relaxation_steps << " relaxation steps";
      info_.warning += m.str();
      if (control_.require_equilibrium)
        out.ok = false;
    }
    if (!all_finite(out.stress) || !all_finite(out.tangent))
    {
      info_.warning += (info_.warning.empty() ? "" : "; ");
      info_.warning += "non-finite stress or tangent";
      out.ok = false;
    }
  }
  catch (const micro::DivergenceError &e)
  {
    has_trial_    = false;
    out.ok        = false;
    out.stress    = committed_stress();
    out.tangent   = floor_;
    info_.warning = e.what();
  }
  if (!info_.warning.empty())
  {
    ++warnings_;
    if (warnings_ == 1)
      std::cerr << "DemMaterialPoint: warning (first of this point): " << info_.warning
                << std::endl;
  }
  info_.seconds = seconds_since(t0);
  ++cost_.trials;
  cost_.steps += info_.total_steps();
  cost_.seconds += info_.seconds;
  if (!info_.warning.empty())
    ++cost_.warnings;
  return out;
}

template <typename S>
bool DemMaterialPoint<S>::set_suction(const double suction)
{
  if constexpr (!has_bridges<S>)
  {
    (void)suction;
    return false;
  }
  else
  {
    if (suction == (suction_pending_ ? suction_t_ : suction_))
      return true;      // the iterations of one step: the same start
    has_trial_ = false; // the next trial starts from the new start
    if (suction == suction_)
    {
      suction_pending_ = false;
      suction_start_.reset();
      return true;
    }
    Cell c = committed_;
    micro::capillary::set_suction(c, suction);
    // relaxed at the committed strain (fixed box, L = 0), as a trial relaxes:
    // a trial with no strain increment would otherwise return the stale
    // measure of the cell before the change
    c.measure_step();
    const double tol = control_.unbalanced_tolerance;
    auto stop        = [tol](const micro::CellMeasure &m)
    { return m.unbalanced < tol || m.interactions == 0; };
    if (!stop(c.measure()))
    {
      if (control_.relaxation == RelaxationMethod::fire)
        c.relax_fire(
            stop, control_.check_interval, control_.max_relaxation_steps, control_.fire);
      else
        c.run_until(stop, control_.check_interval, control_.max_relaxation_steps);
    }
    suction_start_   = std::move(c);
    suction_t_       = suction;
    suction_pending_ = true;
    return true;
  }
}

template <typename S>
double DemMaterialPoint<S>::degree_of_saturation() const
{
  if constexpr (!has_bridges<S>)
    return -1.0;
  else
  {
    const Cell &c  = suction_pending_ ? *suction_start_ : committed_;
    const double V = c.cell().volume();
    return micro::capillary::capillary_stress(
               c.template accumulator<micro::capillary::PendularBridge>(),
               V,
               V - c.solid_volume())
        .saturation;
  }
}

template <typename S>
void DemMaterialPoint<S>::commit()
{
  if (suction_pending_)
  {
    // the committed cell at the new suction (the trial started from it)
    if (!has_trial_)
      committed_ = *suction_start_;
    suction_         = suction_t_;
    suction_pending_ = false;
    suction_start_.reset();
  }
  if (!has_trial_)
    return;
  const macro::Strain3 d = strain_t_ - strain_n_;
  if (trial_.measure().contacts > 0 &&
      (control_.contactless_last_tangent || frobenius(d) > 0.0))
  {
    const macro::Tangent3 ct = micromechanical_tangent(trial_);
    if (control_.contactless_last_tangent)
      std::tie(contact_bulk_, contact_shear_) = isotropic_moduli(ct);
    if (frobenius(d) > 0.0)
    {
      const macro::Stress3 ds =
          to_macro_stress(trial_.measure().stress) - committed_stress();
      const double denom = d * (ct * d);
      if (denom > 0.0)
        secant_n_ = std::clamp((ds * d) / denom, 1e-3, 10.0);
    }
  }
  committed_        = trial_;
  strain_n_         = strain_t_;
  has_trial_        = false;
  has_step_tangent_ = false;
  if (!past_peak_)
    past_peak_ = envelope_utilisation(state().effective_stress, control_) >= 1.0;
}

template <typename S>
void DemMaterialPoint<S>::revert()
{
  has_trial_       = false;
  suction_pending_ = false;
  suction_start_.reset();
}

template <typename S>
macro::MaterialState DemMaterialPoint<S>::state() const
{
  macro::MaterialState s;
  // the effective share of the stress (micro/effects.h, stress_share): the
  // contacts'; the suction stress is what the other shares add
  const Mat3 contact   = committed_.share_stress(micro::StressShare::effective);
  s.effective_stress   = to_macro_stress(contact);
  s.suction_stress     = (contact - committed_.measure().stress).trace() / 3.0;
  s.suction            = suction_;
  s.utilisation        = envelope_utilisation(s.effective_stress, control_, past_peak_);
  s.at_failure         = s.utilisation >= 1.0;
  s.plastic_multiplier = 0.0;
  return s;
}

template <typename S>
void DemMaterialPoint<S>::save(std::vector<double> &data) const
{
  data.clear();
  data.insert(data.end(), {save_tag, save_version});
  for (const auto &v : voigt)
    data.push_back(strain_n_[v[0]][v[1]]);
  const macro::Stress3 sig = committed_stress();
  for (const auto &v : voigt)
    data.push_back(sig[v[0]][v[1]]);
  data.push_back(secant_n_);
  data.push_back(suction_);
  data.push_back(past_peak_ ? 1.0 : 0.0);
  data.push_back(contact_bulk_);
  data.push_back(contact_shear_);
  append_cell_state(committed_.export_state(), data);
}

template <typename S>
void DemMaterialPoint<S>::load(const std::vector<double> &data)
{
  auto bad = [](const std::string &what)
  { throw std::invalid_argument("DemMaterialPoint::load: " + what); };
  if (data.size() < 2 || data[0] != save_tag)
    bad("not a DemMaterialPoint record (wrong tag)");
  if (data[1] != save_version && data[1] != 3.0)
    bad("record version " + std::to_string(data[1]) +
        " is not supported (expected 3 or " + std::to_string(save_version) + ")");
  const bool has_moduli    = data[1] >= 4.0;
  const std::size_t header = 2 + 6 + 6 + 3 + (has_moduli ? 2 : 0);
  if (data.size() < header)
    bad("record of " + std::to_string(data.size()) +
        " numbers is shorter than its header");
  std::size_t k = 2;
  macro::Strain3 eps;
  for (const auto &v : voigt)
    eps[v[0]][v[1]] = data[k++];
  k += 6; // committed stress: the cell's measure is restored with it
  const double secant  = data[k++];
  const double suction = data[k++];
  const double peak    = data[k++];
  double bulk = contact_bulk_, shear = contact_shear_;
  if (has_moduli)
  {
    bulk  = data[k++];
    shear = data[k++];
    if (!std::isfinite(bulk) || !std::isfinite(shear))
      bad("the last moduli with contacts are not finite");
  }
  if (!(suction >= 0.0 && std::isfinite(suction)) || !std::isfinite(secant))
    bad("suction or secant ratio is not finite (or suction < 0)");
  if (peak != 0.0 && peak != 1.0)
    bad("past-peak flag " + std::to_string(peak) + " is not 0 or 1");
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      if (!std::isfinite(eps[i][j]))
        bad("committed strain is not finite");
  micro::CellState st;
  try
  {
    st = read_cell_state(data, k);
  }
  catch (const std::invalid_argument &e)
  {
    bad(e.what());
  }
  if (k != data.size())
    bad("record of " + std::to_string(data.size()) + " numbers has " +
        std::to_string(data.size() - k) + " left over after the cell state");
  Cell c = committed_;
  if constexpr (has_bridges<S>)
    if (suction > 0.0)
    {
      // a suction changed in the run: the bridges of the record are at it
      using Pair = typename Cell::Pair;
      std::get<Pair::template index<micro::capillary::PendularBridge>()>(c.pair_params())
          .suction = suction;
    }
  try
  {
    c.import_state(st);
  }
  catch (const std::invalid_argument &e)
  {
    bad(e.what());
  }
  committed_       = c;
  trial_           = c;
  has_trial_       = false;
  suction_pending_ = false;
  suction_start_.reset();
  strain_n_      = eps;
  strain_t_      = eps;
  secant_n_      = secant;
  suction_       = suction;
  past_peak_     = peak == 1.0;
  contact_bulk_  = bulk;
  contact_shear_ = shear;
  // the step tangent is recomputed from the loaded cell (the same numbers)
  has_step_tangent_ = false;
}

template <typename S>
std::unique_ptr<macro::MaterialPoint> DemMaterialPoint<S>::clone() const
{
  return std::make_unique<DemMaterialPoint<S>>(*this);
}

double envelope_utilisation(const macro::Stress3 &effective,
                            const DemControl &control,
                            const bool past_peak)
{
  macro::MohrCoulombParameters mc;
  const bool residual = past_peak && control.residual_friction_angle > 0.0;
  mc.friction_angle = residual ? control.residual_friction_angle : control.friction_angle;
  mc.cohesion       = residual ? control.residual_cohesion : control.cohesion;
  return macro::mohr_coulomb_utilisation(effective, mc);
}

const std::vector<std::string> &dem_point_field_names()
{
  static const std::vector<std::string> n = {"dem_contacts",
                                             "dem_coordination",
                                             "dem_porosity",
                                             "dem_schi_p",
                                             "dem_B_p",
                                             "dem_M_p",
                                             "dem_Sr",
                                             "dem_bridges",
                                             "dem_steps",
                                             "dem_past_peak"};
  return n;
}

template <typename S>
void DemMaterialPoint<S>::output_fields(std::vector<double> &v) const
{
  const micro::CellMeasure &m = committed_.measure();
  v.assign(dem_point_field_names().size(), 0.0);
  v[0] = static_cast<double>(m.contacts);
  v[1] = m.coordination;
  v[2] = m.porosity;
  if constexpr (has_bridges<S>)
  {
    // the committed cell is relaxed under L = 0 (trial and preparation end so)
    const std::vector<double> w = wet_history_values(committed_, Mat3::Zero());
    v[3]                        = w[wet_history_column("schi_p")];
    v[4]                        = w[wet_history_column("B_p")];
    v[5]                        = w[wet_history_column("M_p")];
    v[6]                        = w[wet_history_column("Sr")];
    v[7]                        = w[wet_history_column("bridges")];
  }
  v[8] = static_cast<double>(cost_.steps);
  v[9] = past_peak_ ? 1.0 : 0.0;
}

template <typename S>
void DemMaterialPoint<S>::record(PointRecord &r) const
{
  const micro::CellMeasure &m = committed_.measure();
  r.suction_chi = r.contact_line = r.interface = macro::Stress3();
  r.degree_of_saturation = r.bridges = 0.0;
  r.porosity                         = m.porosity;
  r.contacts                         = static_cast<double>(m.contacts);
  if constexpr (has_bridges<S>)
  {
    // the committed cell is relaxed under L = 0 (trial and preparation end so)
    const std::vector<double> w = wet_history_values(committed_, Mat3::Zero());
    const auto tensor           = [&](const std::string &name)
    {
      Mat3 t;
      const std::size_t c = wet_history_column(name + "_xx");
      // columns xx yy zz xy xz yz (coupling/point/wet_stress.h)
      t << w[c], w[c + 3], w[c + 4], w[c + 3], w[c + 1], w[c + 5], w[c + 4], w[c + 5],
          w[c + 2];
      return to_macro_stress(t); // tension positive, as PointRecord
    };
    r.suction_chi          = tensor("schi");
    r.contact_line         = tensor("B");
    r.interface            = tensor("M");
    r.degree_of_saturation = w[wet_history_column("Sr")];
    r.bridges              = w[wet_history_column("bridges")];
  }
}

micro::DryCell make_dry_template(const MicroParameters &m, micro::PackingReport *report)
{
  return make_contact_template<micro::DryScene>(m, report);
}

micro::Mat3 round_stress(const micro::Mat3 &t, const double bin)
{
  if (!(bin > 0.0))
    return t;
  micro::Mat3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      r(i, j) = bin * std::round(t(i, j) / bin);
  return r;
}

// ----------------------------------------------------- instantiations -------
// The periodic scenes of the DEM point follow their list
// (COUPLING_POINT_SCENES, coupling/point/scenes.h).
#define COUPLING_INSTANTIATE_POINT(S)                                                    \
  template double bounded_strain_rate(const micro::Cell<S> &, const DemControl &);       \
  template RunReport impose_and_relax(                                                   \
      micro::Cell<S> &, const macro::Strain3 &, double, const DemControl &);             \
  template macro::Tangent3 micromechanical_tangent(const micro::Cell<S> &, bool);        \
  template macro::Tangent3 numerical_tangent(                                            \
      const micro::Cell<S> &, const DemControl &, TrialInfo *);                          \
  template PreparationReport prepare_cell(                                               \
      micro::Cell<S> &, const micro::Mat3 &, const DemControl &);                        \
  template class PreparedCells<S>;                                                       \
  template class DemMaterialPoint<S>;
COUPLING_POINT_SCENES(COUPLING_INSTANTIATE_POINT)
#undef COUPLING_INSTANTIATE_POINT

} // namespace coupling
