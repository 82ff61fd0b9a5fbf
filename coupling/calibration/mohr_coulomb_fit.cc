#include "coupling/calibration/mohr_coulomb_fit.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace coupling
{
using micro::Mat3;

double mobilised_friction_angle(const Mat3 &sigma)
{
  Eigen::SelfAdjointEigenSolver<Mat3> es(micro::sym(sigma));
  const double s3 = es.eigenvalues()[0], s1 = es.eigenvalues()[2];
  if (!(s1 + s3 > 0.0))
    return 0.0;
  return std::asin(std::clamp((s1 - s3) / (s1 + s3), -1.0, 1.0)) * 180.0 / M_PI;
}

std::pair<double, double> inplane_circle(const Mat3 &sigma)
{
  const double c = 0.5 * (sigma(0, 0) + sigma(1, 1));
  const double h = 0.5 * (sigma(0, 0) - sigma(1, 1));
  return {c, std::sqrt(h * h + sigma(0, 1) * sigma(0, 1))};
}

namespace
{
/// Least-squares line y = slope x + intercept with its rms residual (the
/// other fields of the result are left 0). `pair` names the points in the
/// error messages, e.g. "(p, q)".
MohrCoulombFit
fit_line(const std::vector<double> &x, const std::vector<double> &y, const char *pair)
{
  const std::size_t n = x.size();
  if (n < 2 || y.size() != n)
    throw std::invalid_argument(std::string("Mohr-Coulomb fit: needs at least 2 ") +
                                pair + " points");
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < n; ++k)
  {
    mx += x[k] / n;
    my += y[k] / n;
  }
  double sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < n; ++k)
  {
    sxx += (x[k] - mx) * (x[k] - mx);
    sxy += (x[k] - mx) * (y[k] - my);
  }
  if (!(sxx > 0.0))
    throw std::invalid_argument("Mohr-Coulomb fit: the pressures must differ");
  MohrCoulombFit f;
  f.slope     = sxy / sxx;
  f.intercept = my - f.slope * mx;
  double r2   = 0;
  for (std::size_t k = 0; k < n; ++k)
  {
    const double r = y[k] - (f.intercept + f.slope * x[k]);
    r2 += r * r;
  }
  f.rms_residual = std::sqrt(r2 / n);
  return f;
}
} // namespace

MohrCoulombFit fit_mohr_coulomb(const std::vector<double> &p,
                                const std::vector<double> &q)
{
  MohrCoulombFit f = fit_line(p, q, "(p, q)");
  const double M   = f.slope;
  const double sp  = 3.0 * M / (6.0 + M); // from M = 6 sin phi / (3 - sin phi)
  f.friction_angle = std::asin(std::clamp(sp, -1.0, 1.0)) * 180.0 / M_PI;
  // intercept = M c cot(phi)  ->  c = intercept tan(phi) / M
  f.cohesion =
      M > 0 ? f.intercept * std::tan(std::asin(std::clamp(sp, -1.0, 1.0))) / M : 0;
  return f;
}

MohrCoulombFit fit_mohr_coulomb_plane(const std::vector<double> &s,
                                      const std::vector<double> &t)
{
  MohrCoulombFit f = fit_line(s, t, "(s, t)"); // slope sin phi, intercept c cos phi
  if (!(f.slope >= 0.0 && f.slope < 1.0))
    throw std::invalid_argument(
        "Mohr-Coulomb fit: plane-strain slope sin(phi) = " + std::to_string(f.slope) +
        " outside [0, 1) (did the tests reach their peak? a "
        "larger target strain)");
  const double phi = std::asin(f.slope);
  f.friction_angle = phi * 180.0 / M_PI;
  f.cohesion       = f.intercept / std::cos(phi);
  return f;
}
} // namespace coupling
