// Bridges loaded and unloaded through the rupture gap gain no energy (issue
// 19). Guards against a bridge life that makes a closed path a source of
// energy: a bridge that forms at a distance on approach (it would pull the
// spheres together for free), persists beyond D_rupt, re-forms without
// contact, a wrong sign of the attraction or of the overlap clamp.
// Physics (pendular_bridge.h): a bridge forms on touch, attracts with F(D)
// up to D_rupt, breaks there and does not re-form before the next touch; the
// clamp holds F(0) in overlap. Over a closed loop (apart -> overlap ->
// beyond D_rupt -> back) the work of the bridge force on the pair is
//   W = -int_0^D_rupt F dD < 0 (the clamp's +F(0) d in and -F(0) d out cancel).
// (1) Quasi-static pair, the three models, 20 kPa, R 0.5 and 0.8 mm (s* =
// 137, in the test table): W by the midpoint rule along the path (steps h).
// Reference: int_0^D_rupt F dD by Simpson in w = sqrt(1 - D/D_rupt) (smooth
// there) with the exact solver (exact, table) or Willett's formula (approx).
// Tolerance: 2 F(0) h (the two force jumps at formation and rupture fall
// anywhere in a step) + 1e-3 |W_ref| for the table (its asserted force
// accuracy, verification/micro_capillary_bridge_table) + 1e-6 |W_ref| (the
// Simpson sum). And W < 0 strictly.
// (2) Dynamic pair in a periodic cell (table model, frictionless, undamped):
// sphere 2 is shot at sphere 1, bounces and flies off beyond D_rupt. The
// kinetic energy (apart: exact) after, minus before, must equal W_ref: no
// gain. Tolerance: 2 (F(0) + F(D_rupt)) v dt (the two jumps) + kn (v dt)^2
// (the leapfrog's contact entry and exit) + 1e-3 |W_ref| (the table).
#include "micro/capillary/wet.h"
#include "verification/micro_capillary_helpers.h"
#include "verification/micro_dem_helpers.h"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>

using namespace micro;
using namespace micro::capillary;

namespace
{
constexpr double r1 = 0.5e-3, r2 = 0.8e-3, suction = 20e3, gamma_w = 0.0728;

PendularBridge::Params params(BridgeModel m)
{
  PendularBridge::Params p;
  p.suction         = suction;
  p.surface_tension = gamma_w;
  p.model           = m;
  if (m != BridgeModel::exact)
    p.table = dem_test::bridge_table(0.0);
  p.validate();
  return p;
}

PairGeometry pair_at(double gap)
{
  PairGeometry g{};
  g.r1       = r1;
  g.r2       = r2;
  g.normal   = Vec3(1, 0, 0);
  g.distance = r1 + r2 + gap;
  g.branch   = g.distance * g.normal;
  g.gap      = gap;
  return g;
}

/// int_0^rupture F(D) dD with D = rupture (1 - w^2): Simpson in w.
template <typename F>
double hysteresis(const F &force, double rupture)
{
  const int n = 400;
  double sum  = 0;
  for (int k = 1; k <= n; ++k) // the w = 0 end contributes 0 (factor w)
  {
    const double w = double(k) / n;
    const double c = (k == n) ? 1 : (k % 2 ? 4 : 2);
    sum += c * force(rupture * (1 - w * w)) * 2 * rupture * w;
  }
  return sum / (3.0 * n);
}

double exact_hysteresis()
{
  const YoungLaplaceBridge b(BridgeSpec{r1, r2, suction, gamma_w, 0.0});
  return hysteresis([&](double d) { return b.solve(d).profile.force; }, b.rupture_gap());
}
} // namespace

TEST(RuptureLoop, QuasiStaticLoopDissipates)
{
  const double w_exact = exact_hysteresis();
  for (BridgeModel m : {BridgeModel::exact, BridgeModel::table, BridgeModel::approx})
  {
    SCOPED_TRACE(int(m));
    const auto p = params(m);
    PendularBridge::State s;
    PendularBridge::form(p, pair_at(0.0), s);
    const double d_rupt = s.rupture_gap,
                 f0     = PendularBridge::attraction(p, pair_at(0), s);
    s                   = PendularBridge::State{};
    // reference: the exact bridge, or Willett's formula at the contact volume
    double w_ref = w_exact, rel = 1e-6;
    if (m == BridgeModel::table)
      rel += 1e-3;
    if (m == BridgeModel::approx)
    {
      PendularBridge::State a;
      PendularBridge::form(p, pair_at(0), a);
      w_ref = hysteresis([&](double d)
                         { return Willett::force(r1, r2, gamma_w, 0.0, a.volume0, d); },
                         d_rupt);
    }
    // the loop: 0.5 D_rupt -> -0.01 r1 (overlap) -> 1.5 D_rupt -> 0.5 D_rupt
    const int n = m == BridgeModel::exact ? 20000 : 200000; // steps per leg
    double W = 0, gap = 0.5 * d_rupt, h_max = 0;
    bool formed = false, broke = false;
    auto leg = [&](double to)
    {
      const double h = (to - gap) / n;
      h_max          = std::max(h_max, std::abs(h));
      for (int k = 0; k < n; ++k)
      {
        Vec3 f = Vec3::Zero(); // on sphere 2; sphere 2 moves by +h along x
        PendularBridge::apply(p, pair_at(gap + 0.5 * h), s, f);
        formed = formed || s.exists;
        broke  = broke || (formed && !s.exists);
        W += f.x() * h;
        gap += h;
      }
    };
    leg(-0.01 * r1);
    leg(1.5 * d_rupt);
    leg(0.5 * d_rupt);
    EXPECT_TRUE(formed && broke) << "the loop did not pass formation and rupture";
    EXPECT_FALSE(s.exists) << "re-formed without contact";
    EXPECT_LT(W, 0.0) << "a closed loop gained energy";
    const double tol = 2 * f0 * h_max + rel * w_ref;
    EXPECT_NEAR(W, -w_ref, tol);
    std::printf("model %d: D_rupt %.4g m, loop work %.6g J, -int F dD %.6g J "
                "(exact bridge %.6g J), tolerance %.2g J\n",
                int(m),
                d_rupt,
                W,
                -w_ref,
                -w_exact,
                tol);
  }
}

TEST(RuptureLoop, BouncingPairLosesTheHysteresisEnergy)
{
  const double w_ref = exact_hysteresis();
  const double L = 20e-3, v = 0.2; // sphere 2 shot at sphere 1 [m/s]
  Packing pk;
  pk.h = L * Mat3::Identity();
  const Vec3 c(10e-3, 10e-3, 10e-3);
  pk.position              = {c, c + Vec3(r1 + r2 + 0.2e-3, 0, 0)};
  pk.radius                = {r1, r2};
  pk.velocity              = {Vec3::Zero(), Vec3(-v, 0, 0)};
  pk.spin                  = {Vec3::Zero(), Vec3::Zero()};
  LinearContact::Params cp = dem_test::contact();
  cp.friction              = 0.0;
  CellParameters prm       = dem_test::cell_parameters();
  prm.safety               = 0.02;
  WetCell cell(pk, {cp, params(BridgeModel::table)}, {LocalDamping::Params{0.0}}, prm);
  const double ke0 = cell.kinetic_energy();
  ASSERT_GT(ke0, 2 * w_ref) << "set-up: the pair must escape the bridge";
  auto gap = [&]
  {
    const auto &s = cell.spheres();
    return cell.cell().minimum_image(s[1].x - s[0].x).norm() - r1 - r2;
  };
  PendularBridge::State probe;
  const auto bp = params(BridgeModel::table);
  PendularBridge::form(bp, pair_at(0), probe);
  const double d_rupt = probe.rupture_gap;
  const double f0     = PendularBridge::attraction(bp, pair_at(0), probe);
  const double fr     = PendularBridge::attraction(bp, pair_at(d_rupt), probe);
  bool touched        = false;
  std::uint64_t steps = 0;
  while (steps < 2000000 && !(touched && gap() > 2 * d_rupt))
  {
    cell.step(10);
    steps += 10;
    touched = touched || gap() < 0;
  }
  ASSERT_TRUE(touched);
  ASSERT_GT(gap(), 2 * d_rupt) << "the pair did not separate";
  cell.measure_step();
  EXPECT_EQ(cell.accumulator<PendularBridge>().bridges, 0u);
  const double ke1 = cell.kinetic_energy(), dt = cell.time_step();
  const double kn  = LinearContact::stiffness(cp, r1, r2);
  const double tol = 2 * (f0 + fr) * v * dt + kn * (v * dt) * (v * dt) + 1e-3 * w_ref;
  EXPECT_LT(ke1, ke0) << "the bounce gained energy";
  EXPECT_NEAR(ke1 - ke0, -w_ref, tol);
  std::printf("bounce: KE %.6g -> %.6g J, change %.6g J, -int F dD %.6g J, tolerance "
              "%.2g J, %llu steps\n",
              ke0,
              ke1,
              ke1 - ke0,
              -w_ref,
              tol,
              static_cast<unsigned long long>(steps));
}
