// Cost of one DEM trial (coupling::DemMaterialPoint::trial) and its stress
// accuracy, for several relaxation methods A/B in one process.
//
// A trial is what a Gauss point does in every Newton iteration of an FE²
// run: restore the committed cell, impose the strain increment since the
// commit at the inertial-number-bounded rate, relax until the unbalanced
// force ratio is below Coupling/Unbalanced force tolerance, return the stress
// and the (micromechanical) tangent. The cells are those of a .prm's `Micro`,
// `Coupling` and `Capillary bridges` subsections (e.g.
// examples/footing/footing_fe2.prm), prepared to an isotropic pressure, dry
// and wet (pendular bridges at --suction), at each sphere count. Each cell is
// loaded along the strain path of benchmarks/trial_roughness.cc, the path of
// a point beside a footing: plane strain (eps_zz = 0), eps_yy compressed by
// --increment per step, eps_xx found by a fixed-point iteration that holds
// sigma_xx at its initial value within 0.5 %. The iterations of a step are
// its trials, from the same committed cell with slightly different strains,
// as Newton iterations are (at most --iterations per step). The path (the committed
// states) is that of the first method; at every step each method runs the same trials
// from the same committed cell, the methods in turn (interleaved A/B, their order rotated
// step by step), and a reference runs them with
// --reference (a method; default damping:tol=1e-6:inertial=2.5e-4, the
// current relaxation at a tight tolerance after a 4x slower imposition: the
// quasi-static limit the others approximate). Per trial:
//   steps: DEM steps (imposition + relaxation) [-]
//   us:    wall time of trial() [us]; cpu_us: its thread CPU time [us]
//   err:   |sigma - sigma_ref|_F / |sigma_ref - sigma_n|_F, sigma_n the
//          committed stress (error relative to the stress change of the
//          trial) [-]; err_p: |sigma - sigma_ref|_F / p_n [-].
// Printed per scene, size and method (one line each, key=value):
//   trial_us= (wall), trial_cpu_us=, steps_per_trial= (means over the
//   trials), strain_steps=,
//   relax_steps=, err_mean= err_max= (err), errp_mean= errp_max= (err_p),
//   unconverged= (trials that did not reach the tolerance), and the ratios
//   of steps, wall and CPU time to the first method's.
//
// A method is `NAME[:key=value]...`, NAME = damping | fire (Coupling/
// Relaxation), keys: dt (FIRE max time step factor), damp (Micro/Damping of
// the trial cells), tol (Unbalanced force tolerance), every (Check
// interval), inertial (Max inertial number), alpha, nmin (FIRE alpha_start,
// n_min), reuse (1: Coupling/Reuse trials). Example:
//   trial_cost examples/footing/footing_fe2.prm --spheres 150,500,1000
//       --scenes dry,wet --methods damping,fire,fire:dt=2 --steps 8
// Usage: trial_cost PRM [--spheres LIST] [--scenes dry,wet] [--methods LIST]
//   [--pressure PA] [--suction PA] [--increment E] [--steps N]
//   [--iterations N] [--reference METHOD] [--trials-out FILE]
// Not a test: a measurement (docs/performance.md).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <coupling/io/bridge_table_io.h>
#include <coupling/point/dem_material_point.h>
#include <coupling/point/dem_parameters.h>
#include <cstdio>
#include <ctime>
#include <deal.II/base/parameter_handler.h>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unsat_fe2_version.h>
#include <vector>

namespace
{
using Clock = std::chrono::steady_clock;

/// CPU time of the calling thread [s] (the machine is shared: wall time
/// includes other jobs' time slices, CPU time does not).
double thread_seconds()
{
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double norm(const macro::Stress3 &s)
{
  return std::sqrt(s * s);
}

std::vector<std::string> split(const std::string &s, const char sep)
{
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, sep))
    if (!item.empty())
      out.push_back(item);
  return out;
}

struct Method
{
  std::string spec;
  coupling::DemControl control;
  double damping = -1.0; // < 0: the template's
};

Method parse_method(const std::string &spec, const coupling::DemControl &base)
{
  Method m;
  m.spec                               = spec;
  m.control                            = base;
  const std::vector<std::string> parts = split(spec, ':');
  if (parts.empty())
    throw std::invalid_argument("trial_cost: empty method");
  m.control.relaxation = coupling::relaxation_method(parts[0]);
  for (std::size_t k = 1; k < parts.size(); ++k)
  {
    const auto eq = parts[k].find('=');
    if (eq == std::string::npos)
      throw std::invalid_argument("trial_cost: method option without '=': " + parts[k]);
    const std::string key = parts[k].substr(0, eq);
    const double v        = std::stod(parts[k].substr(eq + 1));
    if (key == "dt")
      m.control.fire.max_time_step_factor = v;
    else if (key == "damp")
      m.damping = v;
    else if (key == "tol")
      m.control.unbalanced_tolerance = v;
    else if (key == "every")
      m.control.check_interval = static_cast<std::uint64_t>(v);
    else if (key == "inertial")
      m.control.max_inertial_number = v;
    else if (key == "alpha")
      m.control.fire.alpha_start = v;
    else if (key == "nmin")
      m.control.fire.n_min = static_cast<unsigned>(v);
    else if (key == "reuse")
      m.control.reuse_trials = v != 0.0;
    else
      throw std::invalid_argument("trial_cost: unknown method option " + key);
  }
  m.control.validate();
  return m;
}

struct Tally
{
  double us = 0, cpu_us = 0, steps = 0, strain_steps = 0, relax_steps = 0;
  double err_sum = 0, err_max = 0, errp_sum = 0, errp_max = 0;
  std::size_t trials = 0, unconverged = 0;
};

template <typename Scene>
void run_scene(const std::string &scene,
               const micro::Cell<Scene> &prepared,
               const double suction,
               const std::vector<Method> &methods,
               const double increment,
               const unsigned steps,
               const unsigned iterations,
               const Method &reference,
               FILE *trials_out)
{
  using Point = coupling::DemMaterialPoint<Scene>;
  using Cell  = micro::Cell<Scene>;
  Point path(prepared, methods[0].control, suction);
  const double target              = path.committed_stress()[0][0]; // tension positive
  const double p0                  = prepared.measure().inv.p;
  coupling::DemControl ref_control = reference.control;
  ref_control.max_relaxation_steps = 2000000;
  std::vector<Tally> tally(methods.size());
  const double c_lat =
      0.5 * path.tangent(coupling::TangentType::micromechanical)[0][0][0][0];
  macro::Strain3 eps; // committed strain (tension positive)
  double d_exx = 0.0;
  for (unsigned s = 0; s < steps; ++s)
  {
    // the step's trials: the fixed-point iteration on the path point
    std::vector<macro::Strain3> trials;
    macro::Strain3 trial = eps;
    trial[1][1] -= increment;
    trial[0][0] += d_exx;
    for (unsigned it = 0; it < iterations; ++it)
    {
      trials.push_back(trial);
      const macro::MaterialResponse r = path.trial(trial);
      const double res                = r.stress[0][0] - target;
      if (std::abs(res) <= 5e-3 * std::abs(target))
        break;
      trial[0][0] -= res / c_lat;
    }
    const Cell committed         = path.committed_cell();
    const macro::Stress3 sigma_n = path.committed_stress();
    const double p_n             = std::max(committed.measure().inv.p, 1.0);
    // reference stresses: every trial from the committed cell, tight tolerance
    std::vector<macro::Stress3> ref;
    {
      Cell c = committed;
      if (reference.damping >= 0.0)
        std::get<0>(c.body_params()).coefficient = reference.damping;
      Point pr(c, ref_control, suction);
      for (const macro::Strain3 &t : trials)
        ref.push_back(pr.trial(t - eps).stress);
    }
    // the methods in turn, order rotated per step
    for (std::size_t q = 0; q < methods.size(); ++q)
    {
      const std::size_t k = (q + s) % methods.size();
      const Method &m     = methods[k];
      Cell c              = committed;
      if (m.damping >= 0.0)
        std::get<0>(c.body_params()).coefficient = m.damping;
      Point pt(c, m.control, suction);
      for (std::size_t t = 0; t < trials.size(); ++t)
      {
        const auto t0              = Clock::now();
        const double c0            = thread_seconds();
        const macro::Stress3 sigma = pt.trial(trials[t] - eps).stress;
        const double cpu_us        = 1e6 * (thread_seconds() - c0);
        const double us = 1e6 * std::chrono::duration<double>(Clock::now() - t0).count();
        const coupling::TrialInfo &info = pt.last_trial();
        const double err =
            norm(sigma - ref[t]) / std::max(norm(ref[t] - sigma_n), 1e-300);
        const double errp = norm(sigma - ref[t]) / p_n;
        Tally &y          = tally[k];
        y.us += us;
        y.cpu_us += cpu_us;
        y.steps += static_cast<double>(info.run.strain_steps + info.run.relaxation_steps);
        y.strain_steps += static_cast<double>(info.run.strain_steps);
        y.relax_steps += static_cast<double>(info.run.relaxation_steps);
        y.err_sum += err;
        y.err_max = std::max(y.err_max, err);
        y.errp_sum += errp;
        y.errp_max = std::max(y.errp_max, errp);
        ++y.trials;
        if (!info.run.converged)
          ++y.unconverged;
        if (trials_out)
          std::fprintf(trials_out,
                       "%s %zu %s %u %zu %llu %llu %.1f %.1f %.4e %.4e\n",
                       scene.c_str(),
                       prepared.size(),
                       m.spec.c_str(),
                       s + 1,
                       t + 1,
                       static_cast<unsigned long long>(info.run.strain_steps),
                       static_cast<unsigned long long>(info.run.relaxation_steps),
                       us,
                       cpu_us,
                       err,
                       errp);
      }
    }
    path.trial(trials.back());
    path.commit();
    d_exx = trials.back()[0][0] - eps[0][0];
    eps   = trials.back();
    std::fprintf(stderr,
                 "[trial_cost] %s %zu: step %u/%u, %zu trials, eps_yy %.3e\n",
                 scene.c_str(),
                 prepared.size(),
                 s + 1,
                 steps,
                 trials.size(),
                 -eps[1][1]);
  }
  const Tally &a = tally[0];
  for (std::size_t k = 0; k < methods.size(); ++k)
  {
    const Tally &y = tally[k];
    const double n = static_cast<double>(std::max<std::size_t>(y.trials, 1));
    std::printf(
        "scene=%s spheres=%zu method=%s trials=%zu trial_us=%.1f trial_cpu_us=%.1f "
        "steps_per_trial=%.1f strain_steps=%.1f relax_steps=%.1f "
        "err_mean=%.3g err_max=%.3g errp_mean=%.3g errp_max=%.3g "
        "unconverged=%zu steps_ratio=%.3f us_ratio=%.3f cpu_ratio=%.3f p0=%.4g\n",
        scene.c_str(),
        prepared.size(),
        y.trials == 0 ? "-" : methods[k].spec.c_str(),
        y.trials,
        y.us / n,
        y.cpu_us / n,
        y.steps / n,
        y.strain_steps / n,
        y.relax_steps / n,
        y.err_sum / n,
        y.err_max,
        y.errp_sum / n,
        y.errp_max,
        y.unconverged,
        y.steps / std::max(a.steps, 1.0),
        y.us / std::max(a.us, 1e-300),
        y.cpu_us / std::max(a.cpu_us, 1e-300),
        p0);
  }
  std::fflush(stdout);
}

} // namespace

int main(int argc, char **argv)
{
  if (unsat_fe2::print_version_if_asked("trial_cost", argc, argv))
    return 0;
  try
  {
    if (argc < 2)
      throw std::invalid_argument(
          "usage: trial_cost PRM [--spheres LIST] [--scenes dry,wet] [--methods LIST] "
          "[--pressure PA] [--suction PA] [--increment E] [--steps N] "
          "[--iterations N] [--reference METHOD] [--trials-out FILE]");
    std::vector<std::string> spheres = {"150", "500", "1000"};
    std::vector<std::string> scenes  = {"dry", "wet"};
    std::vector<std::string> specs   = {"damping", "fire"};
    double pressure = 20e3, suction = 20e3, increment = 1e-3;
    std::string reference = "damping:tol=1e-6:inertial=2.5e-4";
    unsigned steps = 6, iterations = 6;
    std::string trials_file;
    for (int i = 2; i + 1 < argc; i += 2)
    {
      const std::string a = argv[i], v = argv[i + 1];
      if (a == "--spheres")
        spheres = split(v, ',');
      else if (a == "--scenes")
        scenes = split(v, ',');
      else if (a == "--methods")
        specs = split(v, ',');
      else if (a == "--pressure")
        pressure = std::stod(v);
      else if (a == "--suction")
        suction = std::stod(v);
      else if (a == "--increment")
        increment = std::stod(v);
      else if (a == "--steps")
        steps = std::stoul(v);
      else if (a == "--reference")
        reference = v;
      else if (a == "--iterations")
        iterations = std::stoul(v);
      else if (a == "--trials-out")
        trials_file = v;
      else
        throw std::invalid_argument("trial_cost: unknown option " + a);
    }
    if (!(pressure > 0.0 && suction > 0.0 && increment > 0.0 && increment < 0.05 &&
          steps > 0 && iterations > 0 && !specs.empty()))
      throw std::invalid_argument(
          "trial_cost: --pressure, --suction > 0, --increment in "
          "(0, 0.05), --steps, --iterations > 0, at least one method");
    dealii::ParameterHandler prm;
    coupling::declare_micro_parameters(prm);
    coupling::declare_coupling_parameters(prm);
    coupling::declare_bridge_parameters(prm);
    prm.parse_input(argv[1], "", true);
    const coupling::DemControl base = coupling::parse_coupling_parameters(prm);
    std::vector<Method> methods;
    for (const std::string &s : specs)
      methods.push_back(parse_method(s, base));
    const Method ref = parse_method(reference, base);
    FILE *trials_out = nullptr;
    if (!trials_file.empty())
    {
      trials_out = std::fopen(trials_file.c_str(), "w");
      if (!trials_out)
        throw std::invalid_argument("trial_cost: cannot write " + trials_file);
      std::fprintf(
          trials_out,
          "# scene spheres method step trial strain_steps relax_steps us cpu_us err "
          "err_p\n# units: text - text - - - - us us - -\n");
    }
    std::fprintf(stderr,
                 "[trial_cost] %s: pressure %.4g Pa, increment %.3g, %u steps, "
                 "tolerance %.3g, reference %s\n",
                 argv[1],
                 pressure,
                 increment,
                 steps,
                 base.unbalanced_tolerance,
                 reference.c_str());
    for (const std::string &n : spheres)
    {
      prm.enter_subsection("Micro");
      prm.set("Number of spheres", n);
      prm.leave_subsection();
      const coupling::MicroParameters mp = coupling::parse_micro_parameters(prm);
      const micro::DryCell dry           = coupling::make_dry_template(mp);
      for (const std::string &scene : scenes)
      {
        if (scene == "dry")
        {
          micro::DryCell c = dry;
          coupling::prepare_cell(c, coupling::isotropic_stress(pressure), base);
          run_scene<micro::DryScene>(
              "dry", c, 0.0, methods, increment, steps, iterations, ref, trials_out);
        }
        else if (scene == "wet")
        {
          coupling::BridgeParameters b = coupling::parse_bridge_parameters(prm);
          b.enabled                    = true;
          b.suction                    = suction;
          double r_min = 1e300, r_max = 0.0;
          for (const double r : dry.packing().radius)
          {
            r_min = std::min(r_min, r);
            r_max = std::max(r_max, r);
          }
          const micro::capillary::PendularBridge::Params bp =
              coupling::make_pendular_params(b, r_min, r_max);
          micro::WetCell c(dry.packing(),
                           {std::get<0>(dry.pair_params()), bp},
                           dry.body_params(),
                           dry.parameters());
          coupling::prepare_cell(c, coupling::isotropic_stress(pressure), base);
          run_scene<micro::WetScene>(
              "wet", c, suction, methods, increment, steps, iterations, ref, trials_out);
        }
        else
          throw std::invalid_argument("trial_cost: scene must be dry or wet, got " +
                                      scene);
      }
    }
    if (trials_out)
      std::fclose(trials_out);
    return 0;
  }
  catch (const std::exception &e)
  {
    std::cerr << "trial_cost: " << e.what() << "\n";
    return 1;
  }
}
