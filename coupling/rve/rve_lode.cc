#include "coupling/rve/rve_lode.h"

#include "coupling/rve/rve_wet.h"
#include "macro/lode_criteria.h"

#include <cmath>
#include <limits>

namespace coupling
{
namespace
{
/// {friction_angle_deg, ...} of the row of the largest `angle` [rad] (NaN rows
/// skipped).
template <typename Angle>
Json entry(const std::vector<micro::Invariants> &inv, Angle angle)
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
  Json e;
  e["friction_angle_deg"] = json_number(ok ? phi_best * 180.0 / M_PI : nan);
  e["stress_ratio_tc"] =
      json_number(ok ? macro::triaxial_compression_ratio(phi_best) : nan);
  e["p"]         = json_number(inv[best].p);
  e["q"]         = json_number(inv[best].q);
  e["theta_deg"] = json_number(inv[best].lode * 180.0 / M_PI);
  e["row"]       = best;
  return e;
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

void add_lode_limit_states(Json &summary, const std::vector<StressSeries> &series)
{
  if (series.empty() || series.front().stress.empty())
    return;
  Json all = Json::object();
  for (const StressSeries &m : series)
  {
    std::vector<micro::Invariants> inv;
    for (const micro::Mat3 &s : m.stress)
      inv.push_back(micro::invariants(s));
    Json j;
    j["none"] =
        entry(inv,
              [](const micro::Invariants &i)
              {
                const double eta = i.p > 0 ? i.q / i.p : std::nan("");
                return eta < 3 ? std::asin(3.0 * eta / (6.0 + eta)) : std::nan("");
              });
    for (const macro::LodeCriterion c : macro::lode_criteria)
      j[macro::lode_criterion_name(c)] =
          entry(inv,
                [c](const micro::Invariants &i)
                { return macro::mobilised_friction_angle(c, i.p, i.q, i.lode); });
    all[m.name] = j;
  }
  summary["lode_limit_states"] = all;
}
} // namespace coupling
