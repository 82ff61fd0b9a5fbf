// Very high suction, 1 and 10 MPa (issue 19): tiny, stiff pendular bridges
// (s* = s R / gamma ~ 4.5e3 .. 9e4, meniscus radius gamma / s = 73 and 7 nm).
// Guards against a blow-up or a loss of consistency of the wet cell when the
// bridges are small against the grains: a force above the bridge model's
// maximum, a stress decomposition that breaks down, a time step made unstable
// by the bridges' steep force curve, an energy gain.
// Setting: the 200-sphere packing of the tests (D50 1 mm, ratio 2, 50 kPa),
// table model (a table over s* in [1e3, 1e5], built here in 0.2 s), damping
// 0.2, fixed cell, 2000 steps, per suction. Asserted, with references:
// - finite stress; the time step equals the dry cell's (bridges add no
//   stiffness) and the bridges' own stiffness |dF/dD| at contact (difference
//   over 1e-3 D_rupt) stays below kn, so the contact governs the step
//   (measured 0.03 and 0.31 kn: it grows like s, ~F(0) s / (2 gamma));
// - every bridge force <= (1 + 1e-3) 2 pi gamma cos(theta) R_D, R_D = 2 R1 R2
//   / (R1 + R2): the exact bridge's force is below that bound and tends to it
//   as s* grows (docs/capillary.md: 0.998 at s* = 1e5); 1e-3 is the test
//   table's asserted force accuracy (verification/micro_capillary_bridge_table);
//   and the largest bridge force at contact matches the exact Young-Laplace
//   bridge of its pair within 1e-3;
// - the identity sigma_cap = -(s chi + B + M + clamp) holds within 1e-3 (the
//   table's accuracy, as in verification/micro_capillary_pendular_bridge);
// - scaling with suction: the capillary stress per bridge is nearly
//   independent of s (F -> 2 pi gamma R_D: the ratio 10 MPa / 1 MPa lies in
//   [1, 1.02], from F(0) / (2 pi gamma R_D) = 1 - O(s*^-1/2) in [0.99, 1] at
//   these s*), while the liquid volume per bridge falls like s^-2 (pendular
//   limit, docs/capillary.md): ratio 1 MPa / 10 MPa in [80, 120] (the
//   O(s*^-1/2) corrections and the distant bridges that exist at 1 MPa only);
// - energy bounded: the kinetic energy never exceeds the initial elastic
//   energy plus, for every listed pair, 2 pi gamma R_D x 0.1 R_min (the most
//   an attraction <= that bound can do before the overlap reaches the 10 %
//   the cell accepts; contacts store, damping and rupture dissipate).
#include "micro/capillary/wet.h"
#include "verification/micro_dem_helpers.h"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>

using namespace micro;
using namespace micro::capillary;

namespace
{
constexpr double gamma_w = 0.0728, pi = 3.14159265358979323846;

std::shared_ptr<const BridgeTable> high_table()
{
  static std::shared_ptr<const BridgeTable> t = []
  {
    BridgeTableSpec s;
    s.theta            = 0.0;
    s.ratio_max        = 2.0;
    s.sstar_min        = 1e3;
    s.sstar_max        = 1e5;
    s.n_ratio          = 4;
    s.sstar_per_decade = 4;
    s.n_gap            = 16;
    return std::make_shared<const BridgeTable>(BridgeTable::build(s));
  }();
  return t;
}

struct Outcome
{
  double sr, p_cap, residual, f_ratio_max, k_ratio_max, ke_max, bound, dt, f_table,
      f_exact;
  std::size_t bridges;
};

Outcome run(const Packing &pk, double suction)
{
  PendularBridge::Params bp;
  bp.suction         = suction;
  bp.surface_tension = gamma_w;
  bp.model           = BridgeModel::table;
  bp.table           = high_table();
  WetCell cell(
      pk, {dem_test::contact(), bp}, {dem_test::damping()}, dem_test::cell_parameters());
  Outcome r{};
  r.dt            = cell.time_step();
  const double e0 = cell.pair_energy() + cell.kinetic_energy();
  cell.measure_step();
  double w_max = 0;
  for (const auto &e : cell.pairs())
  {
    const auto g = cell.geometry(e);
    w_max +=
        2 * pi * gamma_w * 2 * g.r1 * g.r2 / (g.r1 + g.r2) * 0.1 * std::min(g.r1, g.r2);
  }
  r.bound = e0 + w_max;
  for (int b = 0; b < 40; ++b)
  {
    cell.step(50);
    r.ke_max = std::max(r.ke_max, cell.kinetic_energy());
  }
  cell.measure_step();
  const auto &p = std::get<1>(cell.pair_params());
  for (const auto &e : cell.pairs())
  {
    const auto &s = std::get<1>(e.state);
    if (!s.exists)
      continue;
    const auto g      = cell.geometry(e);
    const double fmax = 2 * pi * gamma_w * 2 * g.r1 * g.r2 / (g.r1 + g.r2);
    const double f    = PendularBridge::attraction(p, g, s);
    EXPECT_TRUE(std::isfinite(f));
    if (f / fmax > r.f_ratio_max && g.gap <= 0)
    {
      const YoungLaplaceBridge yl(BridgeSpec{g.r1, g.r2, p.suction, gamma_w, 0.0});
      r.f_table = f;
      r.f_exact = yl.solve(0.0).profile.force;
    }
    r.f_ratio_max   = std::max(r.f_ratio_max, f / fmax);
    PairGeometry g0 = g, g1 = g;
    g0.gap = 0;
    g1.gap = 1e-3 * s.rupture_gap;
    const double kb =
        (PendularBridge::attraction(p, g0, s) - PendularBridge::attraction(p, g1, s)) /
        g1.gap;
    r.k_ratio_max = std::max(
        r.k_ratio_max, kb / LinearContact::stiffness(dem_test::contact(), g.r1, g.r2));
  }
  const double V = cell.cell().volume();
  const auto cs =
      capillary_stress(cell.accumulator<PendularBridge>(), V, V - cell.solid_volume());
  const Mat3 scap = cell.effect_stress<PendularBridge>();
  EXPECT_TRUE(cell.measure().stress.allFinite());
  r.sr       = cs.saturation;
  r.p_cap    = scap.trace() / 3;
  r.residual = identity_residual(scap, cs);
  r.bridges  = cs.bridges;
  return r;
}
} // namespace

TEST(HighSuction, WetCellStaysConsistentAtOneAndTenMegapascal)
{
  const Packing pk = dem_test::small_packing(200);
  DryCell dry(
      pk, {dem_test::contact()}, {dem_test::damping()}, dem_test::cell_parameters());
  Outcome o[2];
  for (int k = 0; k < 2; ++k)
  {
    const double s = k == 0 ? 1e6 : 1e7;
    SCOPED_TRACE(s);
    const Outcome &r = o[k] = run(pk, s);
    EXPECT_EQ(r.dt, dry.time_step());
    EXPECT_LT(r.k_ratio_max, 1.0);
    EXPECT_LE(r.f_ratio_max, 1.0 + 1e-3);
    EXPECT_NEAR(r.f_exact, r.f_table, 1e-3 * r.f_exact);
    EXPECT_LT(r.residual, 1e-3);
    EXPECT_LT(r.ke_max, r.bound);
    EXPECT_GT(r.bridges, 200u);
    EXPECT_LT(r.p_cap, 0.0);
    std::printf("s %g: bridges %zu Sr %.4g p_cap %.5g res %.3g Fmax ratio %.6f kb/kn "
                "%.4g ke_max %.3g bound %.3g dt %.4g\n",
                s,
                r.bridges,
                r.sr,
                r.p_cap,
                r.residual,
                r.f_ratio_max,
                r.k_ratio_max,
                r.ke_max,
                r.bound,
                r.dt);
  }
  const double stress_ratio = (o[1].p_cap / o[1].bridges) / (o[0].p_cap / o[0].bridges);
  const double volume_ratio = (o[0].sr / o[0].bridges) / (o[1].sr / o[1].bridges);
  EXPECT_GE(stress_ratio, 1.0);
  EXPECT_LE(stress_ratio, 1.02);
  EXPECT_GT(volume_ratio, 80.0);
  EXPECT_LT(volume_ratio, 120.0);
  std::printf(
      "per bridge, 10 MPa over 1 MPa: capillary stress x %.4f, liquid volume / %.2f\n",
      stress_ratio,
      volume_ratio);
}
