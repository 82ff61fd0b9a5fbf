#include "coupling/rve/bridge_command.h"

#include "coupling/app/cli.h"
#include "coupling/io/bridge_table_io.h"
#include "micro/capillary/bridge_table.h"
#include "micro/capillary/willett.h"
#include "micro/capillary/young_laplace.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>

namespace coupling
{
namespace
{
constexpr double pi = 3.14159265358979323846;

const char *usage =
    "usage: rve bridge --r1 R1 --r2 R2 --gap D --suction S --gamma G --theta DEG\n"
    "                  [--model exact|table|approx] [--table-cache DIR]\n"
    "  R1, R2 sphere radii [m] > 0; D surface gap [m] (< 0 overlap, clamped to 0);\n"
    "  S matric suction [Pa] >= 0; G surface tension [N/m] > 0; DEG contact angle\n"
    "  [deg] in [0, 90). Prints force [N] (attraction > 0), volume [m^3], delta1,\n"
    "  delta2 [deg], neck_radius [m], rupture_gap [m], area_lg [m^2].\n";

double number(const std::map<std::string, std::string> &v, const std::string &opt)
{
  const auto it = v.find(opt);
  if (it == v.end())
    throw InputError("rve bridge: missing option " + opt + "\n" + usage);
  std::size_t used = 0;
  double x         = 0;
  try
  {
    x = std::stod(it->second, &used);
  }
  catch (const std::exception &)
  {
    used = 0;
  }
  if (used != it->second.size() || !std::isfinite(x))
    throw InputError("rve bridge: " + opt + " \"" + it->second + "\" is not a number");
  return x;
}

void print(const BridgeResult &r)
{
  std::printf("force,volume,delta1,delta2,neck_radius,rupture_gap,area_lg\n");
  std::printf("%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g\n",
              r.force,
              r.volume,
              r.delta1 * 180 / pi,
              r.delta2 * 180 / pi,
              r.neck_radius,
              r.rupture_gap,
              r.area_lg);
}
} // namespace

BridgeResult solve_bridge(const micro::capillary::BridgeSpec &spec,
                          const double gap,
                          const std::string &model,
                          const std::string &table_cache)
{
  using micro::capillary::BridgeModel;
  const BridgeModel m = bridge_model(model, "model");
  spec.validate();
  BridgeResult r;
  if (m == BridgeModel::exact || m == BridgeModel::approx)
  {
    const micro::capillary::YoungLaplaceBridge b(spec);
    if (m == BridgeModel::exact)
    {
      const auto s  = b.solve(gap);
      const auto &p = s.profile;
      r.rupture_gap = s.rupture_gap;
      if (s.exists)
        r = {true,
             p.force,
             p.volume,
             p.delta1,
             p.delta2,
             p.neck_radius,
             s.rupture_gap,
             p.area_lg};
      return r;
    }
    const double v0 = b.solve(0.0).profile.volume;
    r.rupture_gap =
        micro::capillary::Willett::rupture_gap(spec.r1, spec.r2, spec.theta, v0);
    if (gap <= r.rupture_gap)
    {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      r                = {true,
                          micro::capillary::Willett::force(
               spec.r1, spec.r2, spec.gamma, spec.theta, v0, gap),
                          v0,
                          nan,
                          nan,
                          nan,
                          r.rupture_gap,
                          nan};
    }
    return r;
  }
  micro::capillary::BridgeTableSpec ts;
  ts.theta      = spec.theta;
  const auto t  = cached_bridge_table(table_cache, ts);
  const auto e  = t.evaluate(spec.r1, spec.r2, spec.suction, spec.gamma, gap);
  r.rupture_gap = e.rupture_gap;
  if (e.exists)
    r = {true,
         e.force,
         e.volume,
         e.delta1,
         e.delta2,
         e.neck_radius,
         e.rupture_gap,
         e.area_lg};
  return r;
}

int run_bridge_command(int argc, char **argv)
{
  try
  {
    const auto cl = parse_command_line(argc,
                                       argv,
                                       {"--r1",
                                        "--r2",
                                        "--gap",
                                        "--suction",
                                        "--gamma",
                                        "--theta",
                                        "--model",
                                        "--table-cache"});
    if (cl.help)
    {
      std::cout << usage;
      return 0;
    }
    if (cl.positional.size() != 1 || cl.positional[0] != "bridge")
      throw InputError(std::string("rve bridge: unexpected arguments\n") + usage);
    std::map<std::string, std::string> v;
    for (const auto &[k, x] : cl.extra)
      v[k] = x;
    micro::capillary::BridgeSpec spec;
    spec.r1                 = number(v, "--r1");
    spec.r2                 = number(v, "--r2");
    const double gap        = number(v, "--gap");
    spec.suction            = number(v, "--suction");
    spec.gamma              = number(v, "--gamma");
    const double theta_d    = number(v, "--theta");
    spec.theta              = theta_d * pi / 180;
    const std::string model = v.count("--model") ? v["--model"] : "exact";
    try
    {
      print(solve_bridge(
          spec, gap, model, v.count("--table-cache") ? v["--table-cache"] : ""));
    }
    catch (const std::invalid_argument &e)
    {
      throw InputError(std::string("rve bridge: ") + e.what());
    }
    catch (const std::out_of_range &e)
    {
      throw InputError(std::string("rve bridge: ") + e.what());
    }
    return 0;
  }
  catch (const InputError &e)
  {
    std::cerr << e.what() << "\n";
    return 2;
  }
  catch (const std::runtime_error &e)
  {
    std::cerr << "rve bridge: " << e.what() << "\n";
    return 2;
  }
}

} // namespace coupling
