// The largest time step a cell accepts is stable (issue 19). Guards against a
// cell that accepts a time step (given, or safety x critical) at which the
// explicit integration grows without bound and runs on silently: the
// tangential springs with a large stiffness ratio ks/kn (allowed up to 10)
// make the rotation of touching spheres the stiffest mode, which the
// translational limit min sqrt(m/kn) does not see.
// Setting: a 100-sphere dense packing (D50 1 mm, ratio 2, 50 kPa), undamped,
// sticking contacts (friction 1e6: Coulomb sliding would cap a growing
// tangential force and hide the instability), ks/kn = 0.5, 2 and 10.
// Reference: the limits the cell documents, recomputed here: dt_n = min
// sqrt(m/kn) and dt_t = min sqrt(2 m / (7 ks)) (two touching equal spheres
// slipping and spinning together oscillate at omega^2 = 7 ks/m; sqrt(2)/omega
// is the margin sqrt(m/kn) keeps on the normal mode, omega^2 = 2 kn/m).
// Asserted: (1) 1.001 x min(dt_n, dt_t) is refused with std::invalid_argument
// naming the time step and the limit (and the stiffness ratio when dt_t
// governs), and so is the default safety 0.2 at ks/kn = 10 (0.2 dt_n > dt_t =
// 0.169 dt_n); (2) at 0.999 x the limit the run is stable: kinetic + elastic
// energy stays below 2 x its start over 10^4 steps. Tolerance: a stable
// leapfrog oscillator's measured energy (half-step velocities) differs from
// its conserved shadow energy by at most 1 / (1 - (omega dt / 2)^2) <= 2 for
// omega dt <= sqrt(2); an unstable mode grows by 4 .. 10^16 within 4000
// steps (measured before the tangential limit existed, Dec 19 2026: ks/kn =
// 10 at the default safety 0.2 x dt_n grew by 4.3 in 4000 steps, at 0.25 x
// dt_n by 7e13 in 100; the packing's own thresholds are ~0.95, 0.45 and 0.18
// dt_n for ks/kn = 0.5, 2, 10).
#include "verification/micro_dem_helpers.h"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <string>

using namespace micro;

namespace
{
LinearContact::Params sticking(double ratio)
{
  LinearContact::Params c = dem_test::contact();
  c.friction              = 1e6;
  c.stiffness_ratio       = ratio;
  return c;
}

struct Limits
{
  double normal, tangential;
};

Limits limits(const Packing &p, const LinearContact::Params &c, double density)
{
  double r_max = 0;
  for (const double r : p.radius)
    r_max = std::max(r_max, r);
  Limits l{1e300, 1e300};
  for (const double r : p.radius)
  {
    const double m  = density * 4.0 / 3.0 * M_PI * r * r * r;
    const double kn = LinearContact::stiffness(c, r, r_max);
    l.normal        = std::min(l.normal, std::sqrt(m / kn));
    l.tangential =
        std::min(l.tangential, std::sqrt(2 * m / (7 * c.stiffness_ratio * kn)));
  }
  return l;
}

std::string refusal(const Packing &p, const LinearContact::Params &c, CellParameters cp)
{
  try
  {
    DryCell cell(p, {c}, {LocalDamping::Params{0.0}}, cp);
  }
  catch (const std::invalid_argument &e)
  {
    return e.what();
  }
  return "";
}
} // namespace

TEST(TimeStepLimit, LargestAcceptedStepIsStable)
{
  const Packing p = dem_test::small_packing(100, 7);
  for (const double ratio : {0.5, 2.0, 10.0})
  {
    SCOPED_TRACE("ks/kn " + std::to_string(ratio));
    const LinearContact::Params c = sticking(ratio);
    CellParameters cp             = dem_test::cell_parameters();
    const Limits l                = limits(p, c, cp.density);
    const double limit            = std::min(l.normal, l.tangential);

    cp.time_step        = 1.001 * limit;
    const std::string m = refusal(p, c, cp);
    EXPECT_NE(m.find("above the stability limit"), std::string::npos) << m;
    if (l.tangential < l.normal)
    {
      EXPECT_NE(m.find("stiffness ratio"), std::string::npos) << m;
    }

    cp.time_step = 0.999 * limit;
    DryCell cell(p, {c}, {LocalDamping::Params{0.0}}, cp);
    EXPECT_EQ(cell.time_step(), cp.time_step);
    const double e0 = cell.kinetic_energy() + cell.pair_energy();
    double e_max    = e0;
    for (int b = 0; b < 100; ++b)
    {
      cell.step(100);
      const double e = cell.kinetic_energy() + cell.pair_energy();
      ASSERT_TRUE(std::isfinite(e));
      e_max = std::max(e_max, e);
    }
    EXPECT_LT(e_max, 2.0 * e0);
    std::printf("ks/kn %4.1f: dt_t/dt_n %.3f, at 0.999 x the limit the energy peaks at "
                "%.4f x its start in 10^4 steps\n",
                ratio,
                l.tangential / l.normal,
                e_max / e0);
  }
}

TEST(TimeStepLimit, DefaultSafetyRefusedAtStiffnessRatioTen)
{
  const Packing p               = dem_test::small_packing(100, 7);
  const LinearContact::Params c = sticking(10.0);
  CellParameters cp             = dem_test::cell_parameters();
  const Limits l                = limits(p, c, cp.density);
  ASSERT_GT(cp.safety * l.normal, l.tangential); // 0.2 dt_n above dt_t
  const std::string m = refusal(p, c, cp);
  EXPECT_NE(m.find("tangential springs"), std::string::npos) << m;
  EXPECT_NE(m.find("stiffness ratio ks/kn = 10"), std::string::npos) << m;
  // a safety below dt_t / dt_n is accepted
  cp.safety = 0.95 * l.tangential / l.normal;
  EXPECT_EQ(refusal(p, c, cp), "");
}
