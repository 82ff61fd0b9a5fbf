#include "coupling/rve/rve_lode.h"

#include "coupling/rve/rve_wet.h"
#include "macro/lode_criteria.h"

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace coupling
{
namespace
{
std::string number(const double v)
{
  if (!std::isfinite(v))
    return "null";
  std::ostringstream o;
  o << std::setprecision(10) << v;
  return o.str();
}

/// `"name": {...}` of the row of the largest `angle` [rad] (NaN rows skipped).
template <typename Angle>
void write_entry(std::ostream &o,
                 const char *name,
                 const std::vector<micro::Invariants> &inv,
                 Angle angle)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::size_t best = 0;
  double phi_best  = nan;
  for (std::size_t k = 0; k < inv.size(); ++k)
  {
    const double phi = angle(inv[k]);
    if (std::isfinite(phi) && !(phi <= phi_best))
    {
      phi_best = phi;
      best     = k;
    }
  }
  const bool ok = std::isfinite(phi_best);
  o << "\"" << name
    << "\": {\"friction_angle_deg\": " << number(ok ? phi_best * 180.0 / M_PI : nan)
    << ", \"stress_ratio_tc\": "
    << number(ok ? macro::triaxial_compression_ratio(phi_best) : nan)
    << ", \"p\": " << number(inv[best].p) << ", \"q\": " << number(inv[best].q)
    << ", \"theta_deg\": " << number(inv[best].lode * 180.0 / M_PI)
    << ", \"row\": " << best << "}";
}
} // namespace

micro::Mat3 wet_tensor(const std::vector<double> &wet, const std::string &name)
{
  static const char *k[3][3] = {
      {"xx", "xy", "xz"}, {"xy", "yy", "yz"}, {"xz", "yz", "zz"}};
  micro::Mat3 t;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      t(i, j) = wet.at(wet_history_column(name + "_" + k[i][j]));
  return t;
}

void write_lode_limit_states(std::ostream &o,
                             const std::vector<StressSeries> &series,
                             const std::string &indent)
{
  if (series.empty() || series.front().stress.empty())
    return;
  o << ",\n" << indent << "\"lode_limit_states\": {";
  for (std::size_t m = 0; m < series.size(); ++m)
  {
    std::vector<micro::Invariants> inv;
    for (const micro::Mat3 &s : series[m].stress)
      inv.push_back(micro::invariants(s));
    const std::string in = "\n" + indent + "    ";
    o << (m ? "," : "") << "\n" << indent << "  \"" << series[m].name << "\": {" << in;
    write_entry(o,
                "none",
                inv,
                [](const micro::Invariants &i)
                {
                  const double eta = i.p > 0 ? i.q / i.p : std::nan("");
                  return eta < 3 ? std::asin(3.0 * eta / (6.0 + eta)) : std::nan("");
                });
    for (const macro::LodeCriterion c : macro::lode_criteria)
    {
      o << "," << in;
      write_entry(o,
                  macro::lode_criterion_name(c),
                  inv,
                  [c](const micro::Invariants &i)
                  { return macro::mobilised_friction_angle(c, i.p, i.q, i.lode); });
    }
    o << "\n" << indent << "  }";
  }
  o << "\n" << indent << "}";
}
} // namespace coupling
