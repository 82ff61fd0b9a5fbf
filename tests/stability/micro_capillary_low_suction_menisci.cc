// Low suction at the end of the pendular regime (issue 19): 250 Pa (s* = s
// R / gamma ~ 1.1 .. 2.3, the table's lower end; wide bridges) against 10 kPa, on the 200-sphere packing
// of the tests (D50 1 mm, ratio 2, 50 kPa), table model (the test table, s*
// in [1, 1000]), damping 0.2, fixed cell, 2000 steps. Guards against a wet
// cell that breaks down silently where the pendular assumption ends: wetted
// caps that intersect on a sphere (the liquid of two bridges is counted
// twice) must be detected and reported, and the cell must stay bounded.
// Asserted:
// - overlapping menisci are reported (micro::capillary::overlapping_menisci,
//   the count of the rve history and the Python decomposition): more than 0
//   at 250 Pa, at least as many as at 10 kPa (wider caps: the filling angles
//   grow as s falls), and every reported triple names a sphere and two
//   distinct bridged neighbours;
// - finite stress; the identity sigma_cap = -(s chi + B + M + clamp) within
//   1e-3 (the table's accuracy; the identity is per bridge, so it holds even
//   where caps overlap); S_r in (0, 1);
// - every bridge force <= (1 + 1e-3) 2 pi gamma cos(theta) R_D (the bridge
//   model's maximum, as in micro_capillary_high_suction);
// - energy bounded: kinetic energy below the initial elastic energy plus 2 pi
//   gamma R_D (D_rupt + 0.1 R_min) per listed pair (the most an attraction
//   below that bound can do from its rupture gap to the deepest overlap the
//   cell accepts).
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
constexpr double gamma_w = 0.0728, pi = 3.14159265358979323846;

struct Outcome
{
  std::size_t overlaps = 0, bridges = 0, bad_triples = 0;
  double sr = 0, residual = 0, f_ratio_max = 0, ke_max = 0, bound = 0;
};

Outcome run(const Packing &pk, double suction)
{
  PendularBridge::Params bp;
  bp.suction         = suction;
  bp.surface_tension = gamma_w;
  bp.model           = BridgeModel::table;
  bp.table           = dem_test::bridge_table(0.0);
  WetCell cell(
      pk, {dem_test::contact(), bp}, {dem_test::damping()}, dem_test::cell_parameters());
  const auto &p = std::get<1>(cell.pair_params());
  Outcome r;
  double w_max = 0;
  for (const auto &e : cell.pairs())
  {
    const auto g = cell.geometry(e);
    PendularBridge::State s;
    PendularBridge::form(p, g, s);
    w_max += 2 * pi * gamma_w * 2 * g.r1 * g.r2 / (g.r1 + g.r2) *
             (s.rupture_gap + 0.1 * std::min(g.r1, g.r2));
  }
  r.bound = cell.pair_energy() + cell.kinetic_energy() + w_max;
  for (int b = 0; b < 40; ++b)
  {
    cell.step(50);
    r.ke_max = std::max(r.ke_max, cell.kinetic_energy());
  }
  cell.measure_step();
  EXPECT_TRUE(cell.measure().stress.allFinite());
  for (const auto &e : cell.pairs())
  {
    const auto &s = std::get<1>(e.state);
    if (!s.exists)
      continue;
    const auto g      = cell.geometry(e);
    const double fmax = 2 * pi * gamma_w * 2 * g.r1 * g.r2 / (g.r1 + g.r2);
    r.f_ratio_max = std::max(r.f_ratio_max, PendularBridge::attraction(p, g, s) / fmax);
  }
  const auto o = overlapping_menisci(cell);
  r.overlaps   = o.size();
  for (const auto &t : o)
    if (t.sphere >= cell.size() || t.neighbour_a == t.neighbour_b ||
        t.neighbour_a == t.sphere || t.neighbour_b == t.sphere)
      ++r.bad_triples;
  const double V = cell.cell().volume();
  const auto cs =
      capillary_stress(cell.accumulator<PendularBridge>(), V, V - cell.solid_volume());
  const Mat3 scap = cell.effect_stress<PendularBridge>();
  r.sr            = cs.saturation;
  r.residual      = identity_residual(scap, cs);
  r.bridges       = cs.bridges;
  return r;
}
} // namespace

TEST(LowSuction, OverlappingMenisciReportedAndCellBounded)
{
  const Packing pk = dem_test::small_packing(200);
  Outcome o[2];
  for (int k = 0; k < 2; ++k)
  {
    const double s = k == 0 ? 250.0 : 10e3;
    SCOPED_TRACE(s);
    const Outcome &r = o[k] = run(pk, s);
    EXPECT_EQ(r.bad_triples, 0u);
    EXPECT_LT(r.residual, 1e-3);
    EXPECT_GT(r.sr, 0.0);
    EXPECT_LT(r.sr, 1.0);
    EXPECT_LE(r.f_ratio_max, 1.0 + 1e-3);
    EXPECT_LT(r.ke_max, r.bound);
    EXPECT_GT(r.bridges, 200u);
    std::printf("s %5.0f Pa: %zu bridges, %zu overlapping menisci, S_r %.4g, identity "
                "residual %.2g, largest F / (2 pi gamma R_D) %.4f, KE max %.3g J "
                "(bound %.3g J)\n",
                s,
                r.bridges,
                r.overlaps,
                r.sr,
                r.residual,
                r.f_ratio_max,
                r.ke_max,
                r.bound);
  }
  EXPECT_GT(o[0].overlaps, 0u) << "no overlapping menisci at 250 Pa: a weak test";
  EXPECT_GE(o[0].overlaps, o[1].overlaps);
}
