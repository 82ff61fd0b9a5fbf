// Failure detection from a run's curve (macro/limit_detection.h), on curves of
// known shape: the limit is stated by construction, so every answer has an
// exact reference. Guards against reporting a capacity for a curve that is
// still rising (the bound the FE² footing used to print as its "limit") and
// against calling noise a peak.
#include "macro/limit_detection.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace macro;

namespace
{
std::vector<double> grid(const double a, const double b, const unsigned n)
{
  std::vector<double> x(n);
  for (unsigned i = 0; i < n; ++i)
    x[i] = a + (b - a) * (i + 1) / n;
  return x;
}
} // namespace

TEST(LimitDetection, RisingCurveHasNoLimit)
{
  const auto s = grid(0.0, 0.06, 30);
  std::vector<double> q;
  for (const double x : s)
    q.push_back(1e5 + 2.5e6 * x); // linear hardening: 4 % rise over 1 cm
  LimitCriteria c;
  c.window             = 0.01;
  c.plateau_tolerance  = 0.01;
  const LimitFinding f = find_footing_limit(s, q, c);
  EXPECT_EQ(f.kind, LimitKind::none);
  EXPECT_DOUBLE_EQ(f.end, 0.06);
  EXPECT_NE(f.description.find("no limit reached at 0.06"), std::string::npos)
      << f.description;
}

TEST(LimitDetection, AsymptoteIsAPlateauAtItsLevel)
{
  // q = q_u (1 - exp(-s / s0)): within 0.1 % of q_u from s = 7 s0 on
  const double qu = 3.5e5, s0 = 0.01;
  const auto s = grid(0.0, 0.25, 100);
  std::vector<double> q;
  for (const double x : s)
    q.push_back(qu * (1.0 - std::exp(-x / s0)));
  LimitCriteria c;
  c.window             = 0.05;
  c.plateau_tolerance  = 0.005;
  const LimitFinding f = find_footing_limit(s, q, c);
  ASSERT_EQ(f.kind, LimitKind::plateau) << f.description;
  EXPECT_NEAR(f.value / qu, 1.0, 1e-6); // the tail mean: exp(-20) below q_u
  EXPECT_DOUBLE_EQ(f.at, 0.25);
  // the same curve cut at 3 s0 is still rising by more than the tolerance
  const std::vector<double> s3(s.begin(), s.begin() + 12), q3(q.begin(), q.begin() + 12);
  EXPECT_EQ(find_footing_limit(s3, q3, c).kind, LimitKind::none);
}

TEST(LimitDetection, PeakThenResidualPlateau)
{
  // linear rise to 4.5e5 at 4 cm, linear fall to 3.9e5 at 8 cm, flat after
  const auto s = grid(0.0, 0.25, 125);
  std::vector<double> q;
  for (const double x : s)
    q.push_back(x < 0.04   ? 4.5e5 * x / 0.04
                : x < 0.08 ? 4.5e5 - 0.6e5 * (x - 0.04) / 0.04
                           : 3.9e5);
  LimitCriteria c;
  c.window             = 0.05;
  const LimitFinding f = find_footing_limit(s, q, c);
  ASSERT_EQ(f.kind, LimitKind::peak) << f.description;
  EXPECT_NEAR(f.value, 4.5e5, 1e-9 * 4.5e5);
  EXPECT_NEAR(f.at, 0.04, 1e-12);
  EXPECT_NEAR(f.residual, 3.9e5, 1e-9 * 3.9e5);
}

TEST(LimitDetection, NoiseBelowTheDropToleranceIsNoPeak)
{
  // a rising curve (0.8 % per step) with one value 1.5 % low, 0.7 % below
  // the largest before it: not a peak at a 2 % drop tolerance
  const auto s = grid(0.0, 0.05, 50);
  std::vector<double> q;
  for (const double x : s)
    q.push_back((1e5 + 1e6 * x) * (std::abs(x - 0.03) < 1e-9 ? 0.985 : 1.0));
  LimitCriteria c;
  c.drop   = 0.02;
  c.window = 0.01;
  EXPECT_EQ(find_footing_limit(s, q, c).kind, LimitKind::none);
  // a 3 % fall after the largest value is a peak
  q.back()             = 0.97 * q[q.size() - 2];
  const LimitFinding f = find_footing_limit(s, q, c);
  EXPECT_EQ(f.kind, LimitKind::peak);
  EXPECT_DOUBLE_EQ(f.at, s[s.size() - 2]);
}

TEST(LimitDetection, AFallWithinTheOutOfBalanceIsNoPeak)
{
  // The same rising curve ending in a 3 % fall: a peak for converged steps,
  // but not when the two steps are each 3.5 % out of balance (pure IMPL-EX
  // on the DEM footing scatters like this: a 3 % "peak" at 2.9 cm on Dec 22).
  // The fall must exceed drop + max(e_peak, e_fallen) = 2 + 3.5 = 5.5 %.
  const auto s = grid(0.0, 0.05, 50);
  std::vector<double> q;
  for (const double x : s)
    q.push_back(1e5 + 1e6 * x);
  q.back() = 0.97 * q[q.size() - 2];
  LimitCriteria c;
  c.drop = 0.02;
  std::vector<double> e(q.size(), 1e-3);
  EXPECT_EQ(find_footing_limit(s, q, c, e).kind, LimitKind::peak);
  e.assign(q.size(), 0.035);
  const LimitFinding f = find_footing_limit(s, q, c, e);
  EXPECT_EQ(f.kind, LimitKind::none);
  EXPECT_NE(f.description.find("within the steps' out-of-balance"), std::string::npos)
      << f.description;
  // a 6 % fall is more than 5.5 %: a peak again
  q.back() = 0.94 * q[q.size() - 2];
  EXPECT_EQ(find_footing_limit(s, q, c, e).kind, LimitKind::peak);
  EXPECT_THROW(find_footing_limit(s, q, c, std::vector<double>(3, 0.0)),
               std::invalid_argument);
}

TEST(LimitDetection, SlopeCollapseWhereTheDisplacementRunsAway)
{
  // u = a lambda / (1 - lambda / lc): the rate a / (1 - lambda / lc)^2 is 50
  // times its initial value at lambda = lc (1 - 1/sqrt 50) = 0.8586 lc
  const double lc = 2.0, a = 1e-3;
  std::vector<double> l, u;
  for (double x = 0.02; x < 1.99; x += 0.02)
  {
    l.push_back(x);
    u.push_back(a * x / (1.0 - x / lc));
  }
  LimitCriteria c;
  c.collapse_ratio     = 50.0;
  const LimitFinding f = find_collapse(l, u, c);
  ASSERT_EQ(f.kind, LimitKind::collapse) << f.description;
  EXPECT_GT(f.value, 0.8586 * lc - 0.04);
  EXPECT_LT(f.value, 0.8586 * lc + 0.02);
  // an elastic slope (u linear in lambda) never collapses
  for (std::size_t k = 0; k < l.size(); ++k)
    u[k] = a * l[k];
  EXPECT_EQ(find_collapse(l, u, c).kind, LimitKind::none);
}

TEST(LimitDetection, UnequalSizesAreRefused)
{
  EXPECT_THROW(find_footing_limit({0.1, 0.2}, {1.0}, LimitCriteria()),
               std::invalid_argument);
  EXPECT_THROW(find_collapse({0.1}, {1.0, 2.0}, LimitCriteria()), std::invalid_argument);
}
