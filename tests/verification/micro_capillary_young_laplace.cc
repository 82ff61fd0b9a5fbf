// Exact Young-Laplace bridge (micro/capillary/young_laplace.h) against
// references that do not use its code path:
// - the catenoid at s = 0 (closed form, docs/physics.md §2), 1e-10;
// - direct RK4 integration of the arc-length ODE, 1e-9;
// - F = dOmega/dD at fixed suction by finite differences, 1e-7;
// - the vanishing-volume limit F -> 4 pi gamma cos(theta) R1 R2 / (R1 + R2)
//   with the approach values quoted in docs/physics.md §2 (0.95 at sR/gamma = 100,
//   0.998 at 1e5, equal spheres, theta = 0), +-0.005 / +-0.001;
// - symmetry R1 <-> R2 and D_rupt = max D(delta1), 1e-9.
#include "micro/capillary/young_laplace.h"

#include <cmath>
#include <gtest/gtest.h>
#include <random>

using namespace micro::capillary;

namespace
{
constexpr double pi = 3.14159265358979323846;

BridgeSpec spec(double r1, double r2, double sstar, double theta_deg)
{
  BridgeSpec s;
  s.r1      = r1;
  s.r2      = r2;
  s.gamma   = 0.0728;
  s.suction = sstar * s.gamma / std::min(r1, r2);
  s.theta   = theta_deg * pi / 180;
  return s;
}

double rel(double a, double b)
{
  return std::abs(a - b) / std::max(std::abs(b), 1e-300);
}
} // namespace

// GK15 is exact for polynomials of degree <= 22 on one panel; the adaptive
// rule reaches 1e-12 on a sharp peak (closed form by atan).
TEST(Quadrature, KronrodExactAndAdaptive)
{
  auto poly = [](double x, double *o) { o[0] = std::pow(x, 22); };
  EXPECT_NEAR(integrate_gk15<1>(poly, -1.0, 1.0, 1.0)[0], 2.0 / 23.0, 1e-15);
  const double eps = 1e-3;
  auto peak        = [eps](double x, double *o) { o[0] = 1.0 / (x * x + eps * eps); };
  const double ref = 2 * std::atan(1.0 / eps) / eps;
  EXPECT_LT(rel(integrate_gk15<1>(peak, -1.0, 1.0, 1e-13)[0], ref), 1e-12);
}

// s = 0: y = c cosh(x / c) with c = R1 sin(d1) sin(d1 + theta) (closed-form
// gap, volume of revolution, area, force). theta = 0 with R2 != R1
// (sin d2 = sqrt(c / R2)) and theta = 25 deg with equal spheres (d2 = d1).
TEST(YoungLaplace, CatenoidClosedForm)
{
  struct Case
  {
    double r2, theta_deg;
  };
  for (const Case cs : {Case{2.0e-3, 0.0}, Case{1.0e-3, 25.0}})
  {
    const auto sp = spec(1e-3, cs.r2, 0.0, cs.theta_deg);
    const YoungLaplaceBridge b(sp);
    for (double d1 : {0.2, 0.45, 0.7, 0.9})
    {
      const double th = sp.theta, r1 = sp.r1, r2 = sp.r2;
      const double c  = r1 * std::sin(d1) * std::sin(d1 + th);
      const double d2 = cs.theta_deg == 0.0 ? std::asin(std::sqrt(c / r2)) : d1;
      const double a1 = d1 + th - pi / 2, a2 = pi / 2 - d2 - th;
      const double x1 = c * std::asinh(std::tan(a1)), x2 = c * std::asinh(std::tan(a2));
      auto prim         = [c](double x) { return x / 2 + c / 4 * std::sinh(2 * x / c); };
      const double vrev = pi * c * c * (prim(x2) - prim(x1));
      const double area = 2 * pi * c * (prim(x2) - prim(x1));
      const double gap  = (x2 - x1) - r1 * (1 - std::cos(d1)) - r2 * (1 - std::cos(d2));
      const auto p      = b.profile(d1);
      ASSERT_TRUE(p.valid);
      EXPECT_LT(rel(p.delta2, d2), 1e-12);
      EXPECT_LT(rel(p.force, 2 * pi * sp.gamma * c), 1e-14);
      EXPECT_LT(std::abs(p.gap - gap), 1e-10 * r1);
      EXPECT_LT(rel(p.volume_rev, vrev), 1e-10);
      EXPECT_LT(rel(p.area_lg, area), 1e-10);
      EXPECT_LT(rel(p.neck_radius, c), 1e-12);
      // Solving at the catenoid's gap returns the same profile when it lies on
      // the stable branch.
      if (d1 > b.rupture_delta1() && gap > 0)
      {
        const auto s = b.solve(gap);
        ASSERT_TRUE(s.exists);
        EXPECT_LT(rel(s.profile.delta1, d1), 1e-9);
        EXPECT_LT(rel(s.profile.force, 2 * pi * sp.gamma * c), 1e-9);
      }
    }
  }
}

// Quadrature in alpha against RK4 in arc length (20000 steps): gap, volume,
// area and both n(x)n entries, and the first integral at the far end.
TEST(YoungLaplace, QuadratureMatchesOdeIntegration)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 12; ++i)
  {
    const double ratio = 1 + 3 * u(rng), sstar = std::pow(10.0, -1 + 4 * u(rng));
    const auto sp = spec(1e-3, ratio * 1e-3, sstar, 40 * u(rng));
    const YoungLaplaceBridge b(sp);
    const auto s = b.solve(u(rng) * b.rupture_gap());
    ASSERT_TRUE(s.exists);
    const auto &q = s.profile;
    const auto o  = b.profile_ode(q.delta1);
    SCOPED_TRACE("ratio " + std::to_string(ratio) + " s* " + std::to_string(sstar));
    EXPECT_LT(rel(o.force, q.force), 1e-9);
    EXPECT_LT(std::abs(o.gap - q.gap), 1e-9 * sp.r1);
    EXPECT_LT(rel(o.volume, q.volume), 1e-9);
    EXPECT_LT(rel(o.area_lg, q.area_lg), 1e-9);
    EXPECT_LT(rel(o.nn_axial, q.nn_axial), 1e-9);
    EXPECT_LT(rel(o.nn_transverse, q.nn_transverse), 1e-9);
  }
}

// F = dOmega/dD at fixed s, Omega = gamma A_lg - gamma cos(theta) A_sl + s V:
// Richardson-extrapolated central differences (h = 1e-3 D_rupt).
TEST(YoungLaplace, ForceIsDerivativeOfGrandPotential)
{
  for (double sstar : {0.0, 1.0, 100.0})
    for (double theta : {0.0, 30.0})
      for (double ratio : {1.0, 2.5})
      {
        const auto sp = spec(1e-3, ratio * 1e-3, sstar, theta);
        const YoungLaplaceBridge b(sp);
        for (double frac : {0.2, 0.7})
        {
          const double d = frac * b.rupture_gap(), h = 1e-3 * b.rupture_gap();
          auto omega = [&](double g) { return b.grand_potential(b.solve(g).profile); };
          const double d1 = (omega(d + h) - omega(d - h)) / (2 * h);
          const double d2 = (omega(d + 2 * h) - omega(d - 2 * h)) / (4 * h);
          const double fd = (4 * d1 - d2) / 3;
          EXPECT_LT(rel(fd, b.solve(d).profile.force), 1e-7)
              << "s* " << sstar << " theta " << theta << " ratio " << ratio << " D/Dr "
              << frac;
        }
      }
}

// Vanishing bridge at contact (D = 0, s -> infinity).
TEST(YoungLaplace, VanishingVolumeLimit)
{
  auto ratio_at = [](double sstar, double r2, double th)
  {
    const auto sp = spec(1e-3, r2, sstar, th);
    const YoungLaplaceBridge b(sp);
    const double lim =
        4 * pi * sp.gamma * std::cos(sp.theta) * sp.r1 * sp.r2 / (sp.r1 + sp.r2);
    return b.solve(0.0).profile.force / lim;
  };
  EXPECT_NEAR(ratio_at(100, 1e-3, 0), 0.95, 0.005);
  EXPECT_NEAR(ratio_at(1e5, 1e-3, 0), 0.998, 0.001);
  double last = 0;
  for (double sstar : {1e1, 1e2, 1e3, 1e4, 1e5, 1e6})
  {
    const double r = ratio_at(sstar, 3e-3, 30);
    EXPECT_GT(r, last);
    EXPECT_LT(r, 1.0);
    last = r;
  }
  EXPECT_GT(last, 0.999);
}

TEST(YoungLaplace, SymmetricInRadii)
{
  for (double theta : {0.0, 20.0})
  {
    const YoungLaplaceBridge a(spec(1e-3, 2.2e-3, 5.0, theta));
    auto sb = spec(1e-3, 2.2e-3, 5.0, theta);
    std::swap(sb.r1, sb.r2);
    const YoungLaplaceBridge b(sb);
    EXPECT_LT(rel(b.rupture_gap(), a.rupture_gap()), 1e-9);
    for (double frac : {0.0, 0.5, 0.95})
    {
      const auto p = a.solve(frac * a.rupture_gap()).profile;
      const auto q = b.solve(frac * a.rupture_gap()).profile;
      EXPECT_LT(rel(q.force, p.force), 1e-9);
      EXPECT_LT(rel(q.volume, p.volume), 1e-9);
      EXPECT_LT(rel(q.area_lg, p.area_lg), 1e-9);
      EXPECT_LT(rel(q.nn_axial, p.nn_axial), 1e-9);
      EXPECT_LT(rel(q.delta1, p.delta2), 1e-8);
      EXPECT_LT(rel(q.delta2, p.delta1), 1e-8);
    }
  }
}

// D_rupt is the maximum of D(delta1) on a dense independent scan, and the
// branch below rupture exists while above it does not.
TEST(YoungLaplace, RuptureIsMaximumOfGap)
{
  for (double sstar : {0.1, 10.0, 1000.0})
  {
    const auto sp = spec(1e-3, 1.7e-3, sstar, 15);
    const YoungLaplaceBridge b(sp);
    const double dr = b.rupture_delta1();
    double best     = -1;
    for (int i = -2000; i <= 2000; ++i)
    {
      const auto p = b.profile(dr * (1 + 0.5 * i / 2000.0));
      if (p.valid)
        best = std::max(best, p.gap);
    }
    EXPECT_GE(b.rupture_gap() * (1 + 1e-12), best);
    EXPECT_LT(rel(best, b.rupture_gap()), 1e-9);
    EXPECT_TRUE(b.solve(b.rupture_gap() * (1 - 1e-9)).exists);
    EXPECT_FALSE(b.solve(b.rupture_gap() * (1 + 1e-9)).exists);
    // The stable branch has the larger volume of the two profiles at a gap.
    const auto s = b.solve(0.5 * b.rupture_gap());
    EXPECT_GT(s.profile.delta1, dr);
  }
}

// Overlap is clamped to contact; beyond rupture there is no bridge.
TEST(YoungLaplace, OverlapClampAndNoBridge)
{
  const YoungLaplaceBridge b(spec(1e-3, 1e-3, 10, 0));
  const auto c = b.solve(0.0), o = b.solve(-1e-5);
  EXPECT_TRUE(o.exists);
  EXPECT_EQ(o.gap, 0.0);
  EXPECT_EQ(o.profile.force, c.profile.force);
  const auto none = b.solve(1.01 * b.rupture_gap());
  EXPECT_FALSE(none.exists);
  EXPECT_EQ(none.profile.force, 0.0);
  EXPECT_EQ(none.profile.volume, 0.0);
}

TEST(YoungLaplace, RejectsBadInput)
{
  auto expect_bad = [](BridgeSpec s, const std::string &word)
  {
    try
    {
      YoungLaplaceBridge b(s);
      ADD_FAILURE() << "accepted " << word;
    }
    catch (const std::invalid_argument &e)
    {
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
    }
  };
  auto s      = spec(1e-3, 1e-3, 1, 0);
  auto bad    = s;
  bad.suction = -1;
  expect_bad(bad, "suction");
  bad       = s;
  bad.gamma = 0;
  expect_bad(bad, "surface tension");
  bad       = s;
  bad.theta = pi / 2;
  expect_bad(bad, "contact angle");
  bad.theta = -0.1;
  expect_bad(bad, "contact angle");
  bad    = s;
  bad.r2 = -1e-3;
  expect_bad(bad, "r2");
}

// Low suction, sphere 1 the larger (ratio 4, s* = 0.05 on the small sphere):
// shooting from the large sphere tops out before contact; the solver answers
// with the swapped pair, so both orders give the same bridge.
TEST(YoungLaplace, LargerSphereFirstAtLowSuction)
{
  auto a = spec(1e-3, 4e-3, 0.05, 0);
  auto b = a;
  std::swap(b.r1, b.r2);
  const YoungLaplaceBridge ya(a), yb(b);
  EXPECT_LT(rel(yb.rupture_gap(), ya.rupture_gap()), 1e-9);
  for (double frac : {0.0, 0.6})
  {
    const auto p = ya.solve(frac * ya.rupture_gap());
    const auto q = yb.solve(frac * ya.rupture_gap());
    ASSERT_TRUE(p.exists && q.exists);
    EXPECT_LT(rel(q.profile.force, p.profile.force), 1e-12);
    EXPECT_LT(rel(q.profile.delta1, p.profile.delta2), 1e-12);
  }
}
