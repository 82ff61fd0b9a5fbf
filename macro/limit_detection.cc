#include "macro/limit_detection.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace macro
{
std::string to_string(const LimitKind kind)
{
  switch (kind)
  {
    case LimitKind::peak:
      return "peak";
    case LimitKind::plateau:
      return "plateau";
    case LimitKind::collapse:
      return "collapse";
    case LimitKind::none:
      break;
  }
  return "none";
}

namespace
{
/// Mean of q over the rows whose x lies within `window` of the last x, when
/// that span covers the whole window and every q lies within +-tolerance of
/// the mean; otherwise a negative value.
double levelled_mean(const std::vector<double> &x,
                     const std::vector<double> &q,
                     const double window,
                     const double tolerance)
{
  if (window <= 0.0 || x.size() < 3 || x.back() - x.front() < window)
    return -1.0;
  const double from = x.back() - window;
  std::size_t k     = x.size() - 1;
  while (k > 0 && x[k - 1] >= from)
    --k;
  if (k > 0)
    --k; // the window starts at or before `from`
  const std::size_t n = x.size() - k;
  if (n < 3)
    return -1.0;
  double mean = 0.0;
  for (std::size_t i = k; i < x.size(); ++i)
    mean += q[i];
  mean /= n;
  if (!(mean > 0.0))
    return -1.0;
  for (std::size_t i = k; i < x.size(); ++i)
    if (std::abs(q[i] - mean) > tolerance * mean)
      return -1.0;
  return mean;
}
} // namespace

LimitFinding find_footing_limit(const std::vector<double> &x,
                                const std::vector<double> &q,
                                const LimitCriteria &c,
                                const std::vector<double> &out_of_balance)
{
  if (x.size() != q.size())
    throw std::invalid_argument("find_footing_limit: abscissae and loads differ in size");
  if (!out_of_balance.empty() && out_of_balance.size() != q.size())
    throw std::invalid_argument(
        "find_footing_limit: out-of-balance and loads differ in size");
  LimitFinding f;
  if (x.empty())
  {
    f.description = "no limit reached: the curve is empty";
    return f;
  }
  f.end               = x.back();
  const auto peak_it  = std::max_element(q.begin(), q.end());
  const std::size_t p = peak_it - q.begin();
  const double q_max  = *peak_it;
  auto error          = [&](const std::size_t k)
  { return out_of_balance.empty() ? 0.0 : std::max(0.0, out_of_balance[k]); };
  // a row after the peak has fallen when it lies more than the drop, plus
  // the out-of-balance of the two steps, below the peak: a fall within the
  // equilibrium error of an unconverged step is not a peak
  double q_min_after = q_max, q_low = q_max;
  for (std::size_t k = p + 1; k < q.size(); ++k)
  {
    q_low = std::min(q_low, q[k]);
    if (q[k] < (1.0 - c.drop - std::max(error(p), error(k))) * q_max)
      q_min_after = std::min(q_min_after, q[k]);
  }
  std::ostringstream os;
  if (q_max > 0.0 && q_min_after < q_max)
  {
    f.kind  = LimitKind::peak;
    f.value = q_max;
    f.at    = x[p];
    const std::vector<double> xa(x.begin() + p, x.end()), qa(q.begin() + p, q.end());
    const double r = levelled_mean(xa, qa, c.window, c.plateau_tolerance);
    f.residual     = r > 0.0 ? r : 0.0;
    os << "peak " << q_max << " at " << x[p] << ", falling to " << q_min_after
       << " (more than " << 100 * c.drop << " % below the peak"
       << (out_of_balance.empty() ? "" : ", plus the steps' out-of-balance") << ")";
    if (f.residual > 0.0)
      os << "; residual plateau " << f.residual << " over the last " << c.window;
    f.description = os.str();
    return f;
  }
  const double mean = levelled_mean(x, q, c.window, c.plateau_tolerance);
  if (mean > 0.0)
  {
    f.kind  = LimitKind::plateau;
    f.value = mean;
    f.at    = x.back();
    os << "plateau " << mean << ": within +-" << 100 * c.plateau_tolerance
       << " % of its mean over the last " << c.window << " (to " << x.back() << ")";
    f.description = os.str();
    return f;
  }
  os << "no limit reached at " << x.back() << " (largest load " << q_max << " at "
     << x[p];
  if (q_low < (1.0 - c.drop) * q_max)
    os << "; the fall to " << q_low << " lies within the steps' out-of-balance";
  os << ")";
  f.description = os.str();
  return f;
}

LimitFinding find_collapse(const std::vector<double> &lambda,
                           const std::vector<double> &u,
                           const LimitCriteria &c)
{
  if (lambda.size() != u.size())
    throw std::invalid_argument(
        "find_collapse: load factors and displacements differ in size");
  LimitFinding f;
  std::ostringstream os;
  if (lambda.size() < 2)
  {
    f.description = "no limit reached: fewer than two steps";
    return f;
  }
  f.end     = lambda.back();
  auto rate = [&](const std::size_t k)
  { return (u[k] - u[k - 1]) / std::max(lambda[k] - lambda[k - 1], 1e-300); };
  // the first step starts from the unloaded state (u = 0 at lambda = 0)
  const double first = u[0] / std::max(lambda[0], 1e-300);
  const double r0    = first > 0.0 ? first : rate(1);
  for (std::size_t k = 1; k < lambda.size(); ++k)
    if (r0 > 0.0 && rate(k) > c.collapse_ratio * r0)
    {
      f.kind  = LimitKind::collapse;
      f.value = f.at = lambda[k - 1];
      os << "collapse: the displacement rate grew to " << rate(k) / r0
         << " times its initial value between load factors " << lambda[k - 1] << " and "
         << lambda[k];
      f.description = os.str();
      return f;
    }
  os << "no limit reached at load factor " << lambda.back()
     << " (displacement rate at most " << c.collapse_ratio << " times its initial value)";
  f.description = os.str();
  return f;
}
} // namespace macro
