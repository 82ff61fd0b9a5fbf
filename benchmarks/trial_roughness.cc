// How smooth is a DEM point's stress as a function of the strain it is given?
// (The question behind the FE² footing's Newton stall, docs/fe2.md.)
//
// One DEM point of a .prm's subsections `Micro` and `Coupling` (e.g.
// examples/footing/footing_fe2.prm: the footing's own cells and trial
// control) is prepared to an isotropic pressure and loaded in plane strain
// (eps_zz = 0, eps_yy compressed by `increment` per step, eps_xx found by a
// fixed-point iteration that holds sigma_xx at the initial pressure within
// 0.5 %, as a macro point near a footing sees it), and committed step by
// step. At each committed state the next step's trial increment d_eps is
// replayed scaled by (1 + delta), delta = 1e-9 ... 1e-2, exactly as Newton
// iterations replay a step's increment from the committed cell. Reported per
// state: the mobilised in-plane friction sin(phi_m) = (s1 - s3) / (s1 + s3),
// the stress change of the step |d_sigma| and, per delta,
//   R(delta) = |sigma(d_eps (1 + delta)) - sigma(d_eps)| / (delta |d_sigma|)
// (Frobenius norms, compression positive in the table). A smooth response
// gives R ~ 1 (the stress moves in proportion to the increment's change); a
// response rough at scale delta gives R >> 1: the stress jumps by a finite
// amount however small the change, the floor R delta |d_sigma| / |sigma| is
// then the relative stress noise an FE² Newton iteration cannot get below.
//
// Usage: trial_roughness PRM [--pressure PA] [--increment E] [--steps N]
//                            [--spheres N] [--tolerance T]
// (prints a table on stdout; progress on stderr). Not a test: a measurement,
// quoted in docs/fe2.md.
#include <array>
#include <chrono>
#include <cmath>
#include <coupling/app/cli.h>
#include <coupling/calibration/mohr_coulomb_fit.h>
#include <coupling/point/dem_material_point.h>
#include <coupling/point/dem_parameters.h>
#include <coupling/point/tensor_convert.h>
#include <cstdio>
#include <cstdlib>
#include <deal.II/base/parameter_handler.h>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unsat_fe2_version.h>
#include <vector>

namespace
{
double norm(const macro::Stress3 &s)
{
  return std::sqrt(s * s);
}

} // namespace

int main(int argc, char **argv)
{
  if (unsat_fe2::print_version_if_asked("trial_roughness", argc, argv))
    return 0;
  const char *usage =
      "usage: trial_roughness PRM [--pressure PA] [--increment E] [--steps N]\n"
      "                           [--spheres N] [--tolerance T]\n"
      "  PRM          a .prm with subsections Micro and Coupling (others ignored),\n"
      "               e.g. examples/footing/footing_fe2.prm\n"
      "  --pressure   isotropic pressure of the prepared cell [Pa] (> 0, default 20e3)\n"
      "  --increment  compression of eps_yy per step (0 < E < 0.05, default 1e-3)\n"
      "  --steps      committed steps (> 0, default 20)\n"
      "  --spheres    replaces Micro/Number of spheres (0: the file's)\n"
      "  --tolerance  replaces Coupling/Unbalanced force tolerance (<= 0: the file's)\n"
      "Prints a table on stdout (columns in its header), progress on stderr.\n";
  try
  {
    const auto cl = coupling::parse_command_line(
        argc, argv, {"--pressure", "--increment", "--steps", "--spheres", "--tolerance"});
    if (cl.help)
    {
      std::cout << usage;
      return 0;
    }
    if (cl.positional.size() != 1 || !cl.output_dir.empty() || !cl.restart_dir.empty() ||
        !cl.sets.empty() || cl.check_only)
      throw coupling::InputError(std::string("trial_roughness: expected one parameter "
                                             "file and the options below\n") +
                                 usage);
    double pressure = 20e3, increment = 1e-3, tolerance = -1.0;
    unsigned int steps = 20, spheres = 0;
    for (const auto &[a, v] : cl.extra)
    {
      double x = 0.0;
      try
      {
        std::size_t used = 0;
        x                = std::stod(v, &used);
        if (used != v.size() || !std::isfinite(x))
          throw std::invalid_argument(v);
      }
      catch (const std::exception &)
      {
        throw coupling::InputError("trial_roughness: " + a + " \"" + v +
                                   "\" is not a number");
      }
      const bool whole = x >= 0.0 && x == std::floor(x) && x < 4e9;
      if ((a == "--steps" || a == "--spheres") && !whole)
        throw coupling::InputError("trial_roughness: " + a + " \"" + v +
                                   "\" is not a whole number >= 0");
      if (a == "--pressure")
        pressure = x;
      else if (a == "--increment")
        increment = x;
      else if (a == "--steps")
        steps = static_cast<unsigned int>(x);
      else if (a == "--spheres")
        spheres = static_cast<unsigned int>(x);
      else
        tolerance = x;
    }
    if (!(pressure > 0.0 && increment > 0.0 && increment < 0.05 && steps > 0))
      throw coupling::InputError("trial_roughness: allowed: --pressure > 0, --increment "
                                 "in (0, 0.05), --steps > 0");
    dealii::ParameterHandler prm;
    coupling::declare_micro_parameters(prm);
    coupling::declare_coupling_parameters(prm);
    coupling::read_parameters(prm, cl.positional[0], cl, true);
    if (spheres > 0)
      coupling::set_entry(
          prm, "Micro/Number of spheres", std::to_string(spheres), "--spheres");
    if (tolerance > 0.0)
    {
      std::ostringstream t;
      t << std::setprecision(17) << tolerance;
      coupling::set_entry(
          prm, "Coupling/Unbalanced force tolerance", t.str(), "--tolerance");
    }
    const coupling::MicroParameters mp = coupling::parse_micro_parameters(prm);
    const coupling::DemControl control = coupling::parse_coupling_parameters(prm);
    micro::DryCell cell                = coupling::make_dry_template(mp);
    const auto t0                      = std::chrono::steady_clock::now();
    coupling::prepare_cell(cell, coupling::isotropic_stress(pressure), control);
    coupling::DryMaterialPoint point(cell, control);
    const double target = point.committed_stress()[0][0]; // tension positive
    std::fprintf(stderr,
                 "[trial_roughness] %zu spheres at %.4g Pa, unbalanced tolerance %.3g, "
                 "increment %.3g\n",
                 mp.packing.n_spheres,
                 pressure,
                 control.unbalanced_tolerance,
                 increment);

    const std::vector<double> deltas = {1e-9, 1e-7, 1e-5, 1e-3, 1e-2};
    std::printf("# step eps_yy sin_phi_m |d_sigma|/p trial_steps");
    for (const double d : deltas)
      std::printf(" R(%.0e)", d);
    std::printf(
        "  err_used err_affine err_num |C_alg|/p\n# (R: |sigma(d_eps (1+delta)) - "
        "sigma(d_eps)| / (delta |d_sigma|); err_X: |C_X e - C_alg e| / |C_alg e| "
        "over e = xx, yy, xy; C_alg the step's algorithmic tangent; used: affine x "
        "Tangent scale)\n");

    macro::Strain3 eps; // committed strain (tension positive)
    double d_exx = 0.0; // lateral increment of the last step
    const double c_lat =
        0.5 * point.tangent(coupling::TangentType::micromechanical)[0][0][0][0];
    for (unsigned int s = 0; s < steps; ++s)
    {
      macro::Strain3 trial = eps;
      trial[1][1] -= increment;
      trial[0][0] += d_exx;
      macro::MaterialResponse r;
      for (unsigned int it = 0; it < 30; ++it)
      {
        r                = point.trial(trial);
        const double res = r.stress[0][0] - target;
        if (std::abs(res) <= 5e-3 * std::abs(target))
          break;
        trial[0][0] -= res / c_lat;
      }
      const macro::Strain3 d_eps   = trial - eps;
      const macro::Stress3 sigma_n = point.committed_stress();
      // the roughness of this step's trial, replayed from the committed cell
      const macro::Stress3 base   = point.trial(trial).stress;
      const std::uint64_t n_steps = point.last_trial().total_steps();
      const double ds             = norm(base - sigma_n);
      std::vector<double> rough;
      std::array<double, 4> tangent_errors{};
      for (const double d : deltas)
      {
        const macro::Stress3 sd = point.trial(eps + (1.0 + d) * d_eps).stress;
        rough.push_back(norm(sd - base) / (d * std::max(ds, 1e-300)));
      }
      // Algorithmic tangent of the step (the Jacobian Newton needs: the
      // increment replayed from the committed cell) in the in-plane
      // directions xx, yy, xy, by forward differences h = 1e-2 |d_eps|,
      // against the tangents a trial returns (micromechanical of the trial
      // cell x Tangent scale, as used, and x 1; numerical continuation tangent
      // of the trial cell).
      const double h = 1e-2 * std::sqrt(d_eps * d_eps);
      const std::array<std::pair<unsigned, unsigned>, 3> dirs = {
          {{0, 0}, {1, 1}, {0, 1}}};
      double err_mm = 0.0, err_num = 0.0, err_half = 0.0, size = 0.0;
      point.trial(trial);
      const macro::Tangent3 c_mm  = point.tangent(coupling::TangentType::micromechanical);
      const macro::Tangent3 c_num = point.tangent(coupling::TangentType::numerical);
      for (const auto &[i, j] : dirs)
      {
        macro::Strain3 e;
        e[i][j] = 1.0; // symmetric: e_xy = e_yx = 1 for the shear direction
        const macro::Stress3 alg = (point.trial(trial + h * e).stress - base) / h;
        size += alg * alg;
        auto err = [&](const macro::Tangent3 &c)
        {
          const macro::Stress3 d = c * e - alg;
          return d * d;
        };
        err_mm += err(c_mm);
        err_half += err((1.0 / control.tangent_scale) * c_mm);
        err_num += err(c_num);
      }
      tangent_errors = {std::sqrt(err_mm / size),
                        std::sqrt(err_half / size),
                        std::sqrt(err_num / size),
                        std::sqrt(size)};
      point.trial(trial); // the state committed is the base trial
      point.commit();
      eps   = trial;
      d_exx = d_eps[0][0];
      const auto [centre, radius] =
          coupling::inplane_circle(coupling::to_micro_stress(base));
      std::printf("%u %.4e %.4f %.4e %llu",
                  s + 1,
                  -eps[1][1],
                  radius / centre,
                  ds / pressure,
                  static_cast<unsigned long long>(n_steps));
      for (const double x : rough)
        std::printf(" %.3g", x);
      std::printf("  %.3g %.3g %.3g %.3g\n",
                  tangent_errors[0],
                  tangent_errors[1],
                  tangent_errors[2],
                  tangent_errors[3] / pressure);
      std::fflush(stdout);
      const double el =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::fprintf(stderr,
                   "[trial_roughness] step %u/%u  elapsed %.1f s  ETA %.1f s\n",
                   s + 1,
                   steps,
                   el,
                   el / (s + 1) * (steps - s - 1));
    }
    return 0;
  }
  catch (const coupling::InputError &e)
  {
    std::cerr << e.what() << "\n";
    return 2;
  }
  catch (const std::exception &e)
  {
    std::cerr << coupling::error_line("trial_roughness", e.what()) << "\n";
    return 1;
  }
}
