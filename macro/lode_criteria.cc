#include <cmath>
#include <limits>
#include <macro/lode_criteria.h>
#include <stdexcept>
#include <string>

namespace macro
{
namespace
{
constexpr double pi = 3.14159265358979323846;

/// sin(phi) of Lade-Duncan from k = I1^3/I3 >= 27: the root in [0, 1) of
/// (3 - s)^3 = k (1 - s)^2 (1 + s). The right side minus the left grows
/// monotonically from 27 - k at s = 0 to infinity at s -> 1 (bisection).
double lade_duncan_sin(const double k)
{
  auto f = [k](double s)
  { return std::pow(3.0 - s, 3) - k * (1 - s) * (1 - s) * (1 + s); };
  if (!(k > 27.0))
    return 0.0;
  double lo = 0.0, hi = 1.0; // f(lo) = 27 - k < 0 < f(hi) = 8
  for (int it = 0; it < 200 && hi - lo > 1e-16; ++it)
  {
    const double mid         = 0.5 * (lo + hi);
    (f(mid) < 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}
} // namespace

const char *lode_criterion_name(const LodeCriterion c)
{
  switch (c)
  {
    case LodeCriterion::mohr_coulomb:
      return "mohr_coulomb";
    case LodeCriterion::matsuoka_nakai:
      return "matsuoka_nakai";
    case LodeCriterion::lade_duncan:
      return "lade_duncan";
  }
  return "unknown";
}

std::array<double, 3>
principal_stresses(const double p, const double q, const double theta)
{
  std::array<double, 3> s;
  for (int k = 0; k < 3; ++k)
    s[k] = p + 2.0 / 3.0 * q * std::cos(theta - 2.0 * pi * k / 3.0);
  return s;
}

double mobilised_friction_angle(const LodeCriterion c,
                                const double p,
                                const double q,
                                const double theta)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!(q > 0.0))
    return p > 0.0 ? 0.0 : nan;
  const auto [s1, s2, s3] = principal_stresses(p, q, theta);
  double sin_phi          = nan;
  switch (c)
  {
    case LodeCriterion::mohr_coulomb:
      if (s1 + s3 > 0.0)
        sin_phi = (s1 - s3) / (s1 + s3);
      break;
    case LodeCriterion::matsuoka_nakai:
      if (s3 > 0.0)
      {
        const double i1 = s1 + s2 + s3, i2 = s1 * s2 + s2 * s3 + s3 * s1,
                     i3 = s1 * s2 * s3;
        const double k  = i1 * i2 / i3; // >= 9
        sin_phi         = std::sqrt(std::max(0.0, (k - 9.0) / (k - 1.0)));
      }
      break;
    case LodeCriterion::lade_duncan:
      if (s3 > 0.0)
        sin_phi = lade_duncan_sin(std::pow(s1 + s2 + s3, 3) / (s1 * s2 * s3));
      break;
  }
  return std::isfinite(sin_phi) ? std::asin(std::min(1.0, sin_phi)) : nan;
}

double triaxial_compression_ratio(const double friction_angle)
{
  const double s = std::sin(friction_angle);
  return 6.0 * s / (3.0 - s);
}

double criterion_stress_ratio(const LodeCriterion c,
                              const double theta,
                              const double friction_angle)
{
  if (!(friction_angle > 0.0 && friction_angle < 0.5 * pi))
    throw std::invalid_argument("criterion_stress_ratio: friction angle " +
                                std::to_string(friction_angle * 180.0 / pi) +
                                " deg is not allowed (0 < phi < 90 deg)");
  if (!(theta >= 0.0 && theta <= pi / 3.0 + 1e-12))
    throw std::invalid_argument("criterion_stress_ratio: Lode angle " +
                                std::to_string(theta * 180.0 / pi) +
                                " deg is not allowed (0 <= theta <= 60 deg)");
  // the mobilised angle grows monotonically with eta = q/p at fixed theta, up
  // to eta_max where S3 = 0: 1 + (2/3) eta cos(theta - 4 pi/3) = 0
  const double eta_max = -1.5 / std::cos(theta - 4.0 * pi / 3.0);
  double lo = 0.0, hi = eta_max;
  for (int it = 0; it < 200 && hi - lo > 1e-15 * eta_max; ++it)
  {
    const double mid = 0.5 * (lo + hi);
    const double phi = mobilised_friction_angle(c, 1.0, mid, theta);
    (std::isfinite(phi) && phi < friction_angle ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}
} // namespace macro
