#include "micro/capillary/bridge_table.h"

#include "micro/capillary/young_laplace.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace micro::capillary
{
namespace
{
constexpr double pi = 3.14159265358979323846;
}

int BridgeTableSpec::n_sstar() const
{
  const double decades = std::log10(sstar_max / sstar_min);
  return std::max(4, int(std::ceil(decades * sstar_per_decade - 1e-9)) + 1);
}

void BridgeTableSpec::validate() const
{
  auto fail = [](const std::string &what)
  { throw std::invalid_argument("bridge table: " + what); };
  if (!(theta >= 0 && theta < 0.5 * pi))
    fail("contact angle = " + std::to_string(theta * 180 / pi) +
         " deg must be in [0, 90)");
  if (!(ratio_max > 1 && ratio_max <= 100))
    fail("largest radius ratio = " + std::to_string(ratio_max) + " must be in (1, 100]");
  if (!(sstar_min > 0 && sstar_max > sstar_min && sstar_max <= 1e8))
    fail("s* range [" + std::to_string(sstar_min) + ", " + std::to_string(sstar_max) +
         "] must satisfy 0 < min < max <= 1e8");
  if (n_ratio < 4 || n_ratio > 1000)
    fail("ratio nodes = " + std::to_string(n_ratio) + " must be in [4, 1000]");
  if (sstar_per_decade < 1 || sstar_per_decade > 1000)
    fail("s* nodes per decade = " + std::to_string(sstar_per_decade) +
         " must be in [1, 1000]");
  if (rupture_refine < 1 || rupture_refine > 64)
    fail("rupture refinement = " + std::to_string(rupture_refine) +
         " must be in [1, 64]");
  if (n_gap < 4 || n_gap > 10000)
    fail("gap nodes = " + std::to_string(n_gap) + " must be in [4, 10000]");
}

double BridgeTable::ratio_node(int i) const
{
  return std::exp(std::log(spec_.ratio_max) * i / (nr_ - 1));
}
double BridgeTable::sstar_node(int j) const
{
  return spec_.sstar_min *
         std::pow(spec_.sstar_max / spec_.sstar_min, double(j) / (ns_ - 1));
}
double BridgeTable::w_node(int k) const
{
  return double(k) / (nw_ - 1);
}

BridgeTable BridgeTable::build(const BridgeTableSpec &spec)
{
  spec.validate();
  const int nr = spec.n_ratio, ns = spec.n_sstar(), nw = spec.n_gap,
            m   = spec.rupture_refine;
  const int nrf = (nr - 1) * m + 1, nsf = (ns - 1) * m + 1;
  std::vector<double> rupture(std::size_t(nrf) * nsf, 1.0),
      force(std::size_t(nr) * ns * nw), fields(std::size_t(nr) * ns * nw * n_fields);
  BridgeTable t(spec, rupture, force, fields);
  auto pair = [&](double ratio, double sstar)
  {
    BridgeSpec b;
    b.r1      = 1.0;
    b.r2      = ratio;
    b.gamma   = 1.0;
    b.suction = sstar;
    b.theta   = spec.theta;
    return b;
  };
  // Rupture gaps on the refined grid, each search started from its neighbour.
  double hint_row = -1;
  for (int i = 0; i < nrf; ++i)
  {
    double hint = hint_row;
    for (int j = 0; j < nsf; ++j)
    {
      const auto b          = pair(std::exp(std::log(spec.ratio_max) * i / (nrf - 1)),
                          spec.sstar_min * std::pow(spec.sstar_max / spec.sstar_min,
                                                    double(j) / (nsf - 1)));
      const BridgeProfile p = hint > 0 ? YoungLaplaceBridge::rupture_near(b, hint)
                                       : YoungLaplaceBridge(b).rupture_profile();
      t.rupture_[std::size_t(i) * nsf + j] = p.gap;
      hint                                 = p.delta1;
      if (j == 0)
        hint_row = p.delta1;
    }
  }
  // Force and geometry on the coarse grid, in w = sqrt(1 - D/D_rupt).
  for (int i = 0; i < nr; ++i)
    for (int j = 0; j < ns; ++j)
    {
      const YoungLaplaceBridge yl(pair(t.ratio_node(i), t.sstar_node(j)));
      const std::size_t node = std::size_t(i) * ns + j;
      for (int k = 0; k < nw; ++k)
      {
        const double w        = t.w_node(k);
        const BridgeProfile p = k == 0 ? yl.rupture_profile()
                                       : yl.solve(yl.rupture_gap() * (1 - w * w)).profile;
        if (!p.valid)
          throw std::logic_error("bridge table: exact solver failed at a node");
        const std::size_t at = node * nw + k;
        t.force_[at]         = p.force / (2 * pi);
        double *f            = &t.fields_[at * n_fields];
        f[0]                 = p.volume;
        f[1]                 = p.delta1;
        f[2]                 = p.delta2;
        f[3]                 = p.area_lg;
        f[4]                 = p.nn_axial;
        f[5]                 = p.nn_transverse;
        f[6]                 = p.neck_radius;
      }
    }
  for (std::size_t i = 0; i < t.rupture_.size(); ++i)
    t.log_rupture_[i] = std::log(t.rupture_[i]);
  for (std::size_t i = 0; i < t.fields_.size(); ++i)
    t.log_fields_[i] = std::log(t.fields_[i]);
  return t;
}

BridgeTable::BridgeTable(const BridgeTableSpec &spec,
                         std::vector<double> rupture,
                         std::vector<double> force,
                         std::vector<double> fields)
    : spec_(spec)
    , nr_(spec.n_ratio)
    , ns_(spec.n_sstar())
    , nw_(spec.n_gap)
    , m_(spec.rupture_refine)
    , nrf_((spec.n_ratio - 1) * spec.rupture_refine + 1)
    , nsf_((spec.n_sstar() - 1) * spec.rupture_refine + 1)
    , rupture_(std::move(rupture))
    , force_(std::move(force))
    , fields_(std::move(fields))
{
  spec_.validate();
  const std::size_t n2 = std::size_t(nrf_) * nsf_, n3 = std::size_t(nr_) * ns_ * nw_;
  if (rupture_.size() != n2 || force_.size() != n3 || fields_.size() != n3 * n_fields)
  {
    std::ostringstream os;
    os << "bridge table: array sizes (" << rupture_.size() << ", " << force_.size()
       << ", " << fields_.size() << ") do not match the resolution (" << n2 << ", " << n3
       << ", " << n3 * n_fields << ")";
    throw std::invalid_argument(os.str());
  }
  log_rupture_.resize(n2);
  for (std::size_t i = 0; i < n2; ++i)
  {
    if (!(rupture_[i] > 0))
      throw std::invalid_argument("bridge table: rupture gap entry " + std::to_string(i) +
                                  " is not positive");
    log_rupture_[i] = std::log(rupture_[i]);
  }
  // a table read from a file may hold anything: a NaN would reach every force
  for (std::size_t i = 0; i < n3; ++i)
    if (!std::isfinite(force_[i]))
      throw std::invalid_argument("bridge table: force entry " + std::to_string(i) +
                                  " is not finite");
  log_fields_.resize(fields_.size());
  for (std::size_t i = 0; i < fields_.size(); ++i)
  {
    if (std::isnan(fields_[i]))
      throw std::invalid_argument("bridge table: field entry " + std::to_string(i) +
                                  " is NaN");
    log_fields_[i] = std::log(fields_[i]);
  }
  inv_log_ratio_ = (nr_ - 1) / std::log(spec_.ratio_max);
  inv_log_sstar_ = (ns_ - 1) / std::log(spec_.sstar_max / spec_.sstar_min);
  log_sstar_min_ = std::log(spec_.sstar_min);
}

BridgeTable::Stencil BridgeTable::stencil(double x, int n)
{
  // Local cubic Lagrange through 4 nodes around x (in node units).
  Stencil s;
  s.start        = std::clamp(int(x) - 1, 0, n - 4);
  const double t = x - s.start;
  const double a = t - 1, b = t - 2, c = t - 3;
  s.w[0] = -a * b * c * (1.0 / 6);
  s.w[1] = t * b * c * 0.5;
  s.w[2] = -t * a * c * 0.5;
  s.w[3] = t * a * b * (1.0 / 6);
  return s;
}

double BridgeTable::x_ratio(double ratio) const
{
  if (!(ratio >= 1 - 1e-12 && ratio <= spec_.ratio_max * (1 + 1e-12)))
  {
    std::ostringstream os;
    os << "bridge table: radius ratio R2/R1 = " << ratio << " outside the table [1, "
       << spec_.ratio_max << "] (raise the table's largest radius ratio)";
    throw std::out_of_range(os.str());
  }
  return std::clamp(std::log(ratio) * inv_log_ratio_, 0.0, double(nr_ - 1));
}

double BridgeTable::x_sstar(double sstar) const
{
  if (!(sstar >= spec_.sstar_min * (1 - 1e-12) && sstar <= spec_.sstar_max * (1 + 1e-12)))
  {
    std::ostringstream os;
    os << "bridge table: s* = s R1 / gamma = " << sstar << " outside the table ["
       << spec_.sstar_min << ", " << spec_.sstar_max << "] (R1 the smaller radius)";
    throw std::out_of_range(os.str());
  }
  return std::clamp(
      (std::log(sstar) - log_sstar_min_) * inv_log_sstar_, 0.0, double(ns_ - 1));
}

double BridgeTable::rupture_gap(double ratio, double sstar) const
{
  return rupture_at(x_ratio(ratio), x_sstar(sstar));
}

double BridgeTable::rupture_at(double xr, double xs) const
{
  // log D_rupt is smooth in (log ratio, log s*); D_rupt itself spans decades.
  const Stencil a = stencil(xr * m_, nrf_), b = stencil(xs * m_, nsf_);
  double d = 0;
  for (int i = 0; i < 4; ++i)
  {
    const double *row = &log_rupture_[std::size_t(a.start + i) * nsf_ + b.start];
    d += a.w[i] * (b.w[0] * row[0] + b.w[1] * row[1] + b.w[2] * row[2] + b.w[3] * row[3]);
  }
  return std::exp(d);
}

double BridgeTable::force(double ratio, double sstar, double gap) const
{
  return force(coefficients(ratio, sstar), gap);
}

BridgeTable::PairCoefficients BridgeTable::coefficients(double ratio, double sstar) const
{
  PairCoefficients c;
  c.x_ratio     = x_ratio(ratio);
  c.x_sstar     = x_sstar(sstar);
  c.rupture_gap = rupture_at(c.x_ratio, c.x_sstar);
  return c;
}

double BridgeTable::force(const PairCoefficients &p, double gap) const
{
  if (gap > p.rupture_gap)
    return 0.0;
  const Stencil a = stencil(p.x_ratio, nr_), b = stencil(p.x_sstar, ns_);
  const double w  = std::sqrt(1 - std::max(gap, 0.0) / p.rupture_gap);
  const Stencil c = stencil(w * (nw_ - 1), nw_);
  double f        = 0;
  for (int i = 0; i < 4; ++i)
  {
    double fi = 0;
    for (int j = 0; j < 4; ++j)
    {
      const double *v =
          &force_[(std::size_t(a.start + i) * ns_ + b.start + j) * nw_ + c.start];
      fi += b.w[j] * (c.w[0] * v[0] + c.w[1] * v[1] + c.w[2] * v[2] + c.w[3] * v[3]);
    }
    f += a.w[i] * fi;
  }
  return f;
}

double
BridgeTable::pair_curve(double ratio, double sstar, std::vector<double> &curve) const
{
  const double xr = x_ratio(ratio), xs = x_sstar(sstar);
  const Stencil a = stencil(xr, nr_), b = stencil(xs, ns_);
  curve.assign(nw_, 0.0);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
    {
      const double wt = a.w[i] * b.w[j];
      const double *v = &force_[(std::size_t(a.start + i) * ns_ + b.start + j) * nw_];
      for (int k = 0; k < nw_; ++k)
        curve[k] += wt * v[k];
    }
  return rupture_at(xr, xs);
}

BridgeValues BridgeTable::evaluate(double ratio, double sstar, double gap) const
{
  BridgeValues out;
  const double xr = x_ratio(ratio), xs = x_sstar(sstar);
  const Stencil a = stencil(xr, nr_), b = stencil(xs, ns_);
  out.rupture_gap = rupture_at(xr, xs);
  if (gap > out.rupture_gap)
    return out;
  out.exists               = true;
  const double w           = std::sqrt(1 - std::max(gap, 0.0) / out.rupture_gap);
  const Stencil c          = stencil(w * (nw_ - 1), nw_);
  double acc[n_fields + 1] = {};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k)
      {
        const std::size_t at =
            (std::size_t(a.start + i) * ns_ + b.start + j) * nw_ + c.start + k;
        const double wt = a.w[i] * b.w[j] * c.w[k];
        acc[0] += wt * force_[at];
        for (int f = 0; f < n_fields; ++f)
          acc[1 + f] += wt * log_fields_[at * n_fields + f];
      }
  // Geometry is interpolated in logarithms: the volume, for one, falls like
  // s*^-2 at high suction.
  out.force         = acc[0];
  out.volume        = std::exp(acc[1]);
  out.delta1        = std::exp(acc[2]);
  out.delta2        = std::exp(acc[3]);
  out.area_lg       = std::exp(acc[4]);
  out.nn_axial      = std::exp(acc[5]);
  out.nn_transverse = std::exp(acc[6]);
  out.neck_radius   = std::exp(acc[7]);
  return out;
}

BridgeValues BridgeTable::evaluate(
    double r1, double r2, double suction, double gamma, double gap) const
{
  if (!(r1 > 0 && r2 > 0 && gamma > 0 && suction >= 0))
    throw std::invalid_argument("bridge table: radii and surface tension must be > 0 and "
                                "suction >= 0");
  const bool swap = r2 < r1;
  const double ra = swap ? r2 : r1, rb = swap ? r1 : r2;
  BridgeValues v = evaluate(rb / ra, suction * ra / gamma, gap / ra);
  if (swap)
    std::swap(v.delta1, v.delta2);
  v.force *= 2 * pi * gamma * ra;
  v.volume *= ra * ra * ra;
  v.area_lg *= ra * ra;
  v.nn_axial *= ra * ra;
  v.nn_transverse *= ra * ra;
  v.neck_radius *= ra;
  v.rupture_gap *= ra;
  return v;
}

} // namespace micro::capillary
