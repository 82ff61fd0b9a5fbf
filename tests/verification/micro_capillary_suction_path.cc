// Suction paths of a wet cell (micro/capillary/suction.h, set_suction):
// - ConstantSuctionIsBitForBit: a wet cell under the isotropic servo whose
//   suction is set to its own value every 100 steps runs bit for bit as the
//   cell that never calls set_suction (positions, velocities, pair states,
//   accumulators, stress: exact equality). Reference: the fixed-suction run.
// - SinglePairFollowsTheModel: two spheres (0.5 / 0.7 mm) with a bridge,
//   suction changed between steps; the bridge force read from the
//   Love-Weber stress of the bridge forces (-F L n(x)n / V) equals the model
//   evaluated directly at the new suction and the pair's gap: table ->
//   BridgeTable::evaluate (the 3D interpolation, not the per-pair curve the
//   cell uses; relative 1e-9, both are the same cubic interpolation up to
//   round-off), exact -> a fresh YoungLaplaceBridge at the new suction
//   (1e-9), approx -> Willett at the table's contact volume at the new
//   suction (1e-9). At a contact and at a distance; drying beyond the new
//   rupture gap breaks the bridge at the next step, wetting back does not
//   re-form it (a bridge forms only at contact); out-of-table suction is an
//   std::out_of_range naming the s* ranges, the cell unchanged.
// - CycleAtConstantStressIsBounded: 60 spheres (D50 1 mm) held at 200 Pa
//   total isotropic stress, suction 100 kPa -> 500 Pa -> 100 kPa (8 levels
//   each way), each level relaxed by the servo (1 %, unbalanced < 0.02).
//   Asserted: every state finite, the held stress within 1 %, S_r in
//   (0, 0.1) (pendular), |eps_v| < 5 %, S_r rising on wetting and falling on
//   drying, S_r(500 Pa) > 1000 S_r(100 kPa) (volume ~ s^-2). This dense cell
//   hardly moves: its two branches agree to ~1e-6 (printed, not asserted; a
//   bridge population changes only when grains move).
// - DryingWettingCycleShowsHysteresis: the cell with bridges formed at 2 kPa,
//   dilated by 1 % (contacts open, bridges stay at a distance), then at L = 0
//   200 steps at each of 2, 5, 10, 20, 50, 100 kPa and back. Drying breaks
//   the distant bridges beyond D_rupt(s), wetting re-forms none of them (only
//   at new contacts), so the cycle ends with fewer bridges and a S_r more
//   than 5 % below its start at 2 kPa (reference: the start of the cycle;
//   measured 130 -> 111 bridges, S_r -15 %); S_r finite in (0, 0.1).
#include "micro/capillary/suction.h"
#include "micro/capillary/wet.h"
#include "verification/micro_capillary_helpers.h"
#include "verification/micro_dem_helpers.h"

#include <cmath>
#include <gtest/gtest.h>
#include <iostream>

using namespace micro;
using namespace micro::capillary;

namespace
{

const PendularBridge::Params &bridge_params(const WetCell &c)
{
  return std::get<1>(c.pair_params());
}
} // namespace

TEST(SuctionPath, ConstantSuctionIsBitForBit)
{
  const Packing packing = dem_test::small_packing(60);
  WetCell a =
      dem_test::wet_cell(packing, dem_test::pendular_params(BridgeModel::table, 20e3));
  a.set_control(BoundaryControl::isotropic(20e3, 1e-4 / a.time_step()));
  WetCell b           = a;
  std::size_t changed = 0;
  for (int k = 0; k < 30; ++k)
  {
    a.step(100);
    b.step(100);
    changed += set_suction(b, 20e3).bridges;
  }
  a.step(100);
  b.step(100);
  const CellState sa = a.export_state(), sb = b.export_state();
  EXPECT_EQ(sa.position, sb.position);
  EXPECT_EQ(sa.velocity, sb.velocity);
  EXPECT_EQ(sa.h, sb.h);
  EXPECT_EQ(sa.pair_state, sb.pair_state);
  EXPECT_EQ(sa.accumulators, sb.accumulators);
  EXPECT_EQ(a.measure().stress, b.measure().stress);
  std::cout << changed << " bridge re-formations, "
            << a.accumulator<PendularBridge>().bridges << " bridges at the end\n";
  EXPECT_GT(a.accumulator<PendularBridge>().bridges, 50u);
}

TEST(SuctionPath, SinglePairFollowsTheModel)
{
  const double r1 = 0.5e-3, r2 = 0.7e-3, gamma = 0.0728;
  for (BridgeModel m : {BridgeModel::table, BridgeModel::exact, BridgeModel::approx})
  {
    SCOPED_TRACE(int(m));
    Packing pk;
    pk.h        = 20e-3 * Mat3::Identity();
    pk.position = {Vec3(10e-3, 10e-3, 10e-3), Vec3(10e-3 + r1 + r2 - 1e-7, 10e-3, 10e-3)};
    pk.radius   = {r1, r2};
    WetCell cell = dem_test::wet_cell(pk, dem_test::pendular_params(m, 10e3));
    cell.measure_step(); // forms the bridge at contact
    ASSERT_EQ(cell.accumulator<PendularBridge>().bridges, 1u);

    // the bridge force of the next step, from the stress of the bridge forces
    auto measured = [&](double &gap)
    {
      const auto &e        = cell.pairs().front();
      const PairGeometry g = cell.geometry(e);
      gap                  = g.gap;
      const double V       = cell.cell().volume();
      cell.measure_step();
      const Mat3 s = cell.effect_stress<PendularBridge>();
      return -(g.normal.transpose() * s * g.normal)(0, 0) * V / g.distance;
    };
    auto reference = [&](double s, double gap)
    {
      const double D = std::max(gap, 0.0); // the clamp
      if (m == BridgeModel::table)
        return dem_test::bridge_table(0.0)->evaluate(r1, r2, s, gamma, D).force;
      BridgeSpec b;
      b.r1      = r1;
      b.r2      = r2;
      b.suction = s;
      b.gamma   = gamma;
      b.theta   = 0;
      if (m == BridgeModel::exact)
        return YoungLaplaceBridge(b).solve(D).profile.force;
      const double v0 =
          dem_test::bridge_table(0.0)->evaluate(r1, r2, s, gamma, 0.0).volume;
      return Willett::force(r1, r2, gamma, 0.0, v0, D);
    };
    auto check = [&](double s)
    {
      double gap     = 0;
      const double f = measured(gap);
      const double r = reference(s, gap);
      std::cout << "model " << int(m) << " s " << s << " Pa gap " << gap << " m: F " << f
                << " N, model " << r << " N\n";
      EXPECT_NEAR(f, r, 1e-9 * std::abs(r));
      return f;
    };
    // at contact: a suction step each way
    const double f10 = check(10e3);
    set_suction(cell, 2e3);
    const double f2 = check(2e3);
    set_suction(cell, 50e3);
    const double f50 = check(50e3);
    if (m != BridgeModel::approx) // Willett's force at contact, 2 pi R gamma, has no V
    {
      EXPECT_NE(f2, f10);
      EXPECT_NE(f50, f10);
    }

    // at a distance: move sphere 2 away to gap D with
    // D_rupt(50 kPa) < D < D_rupt(2 kPa), the bridge formed at contact kept
    set_suction(cell, 2e3);
    PendularBridge::State probe;
    PairGeometry g0 = cell.geometry(cell.pairs().front());
    PendularBridge::form(dem_test::pendular_params(m, 2e3), g0, probe);
    const double dr_wet = probe.rupture_gap;
    PendularBridge::form(dem_test::pendular_params(m, 50e3), g0, probe);
    const double dr_dry = probe.rupture_gap;
    ASSERT_LT(dr_dry, dr_wet);
    const double D = 0.5 * (dr_dry + dr_wet);
    CellState st   = cell.export_state();
    for (auto &v : st.velocity)
      v.setZero();
    const std::size_t k2 = st.id[0] == 1 ? 0 : 1;
    st.position[k2]      = st.position[1 - k2] + Vec3(r1 + r2 + D, 0, 0);
    cell.import_state(st);
    check(2e3); // distant bridge at 2 kPa
    set_suction(cell, 10e3);
    PendularBridge::form(dem_test::pendular_params(m, 10e3), g0, probe);
    if (D < probe.rupture_gap)
      check(10e3);           // and at 10 kPa, if it still holds
    set_suction(cell, 50e3); // drying: beyond the rupture gap of 50 kPa
    cell.measure_step();
    EXPECT_EQ(cell.accumulator<PendularBridge>().bridges, 0u);
    set_suction(cell, 2e3); // wetting back: no bridge without contact
    cell.measure_step();
    EXPECT_EQ(cell.accumulator<PendularBridge>().bridges, 0u);
    EXPECT_EQ(cell.effect_stress<PendularBridge>().norm(), 0.0);

    // out of the table: an error naming the ranges, the cell unchanged
    if (m != BridgeModel::exact)
    {
      const CellState before = cell.export_state();
      try
      {
        set_suction(cell, 1.0);
        ADD_FAILURE() << "no error for s* below the table";
      }
      catch (const std::out_of_range &e)
      {
        std::cout << "  " << e.what() << "\n";
        EXPECT_NE(std::string(e.what()).find("bridge table covers s* in [1, 1000]"),
                  std::string::npos);
      }
      EXPECT_EQ(bridge_params(cell).suction, 2e3);
      EXPECT_EQ(cell.export_state().pair_state, before.pair_state);
    }
  }
}

namespace
{
struct Level
{
  double s, sr, ev, ps;
  std::size_t bridges, distant;
};

/// The 60-sphere cell held at `target` total isotropic stress, prepared at
/// suctions[0], then relaxed at each suction in turn (servo error < 1 %,
/// unbalanced < 0.02); the state at each level.
std::vector<Level>
run_levels(const std::vector<double> &suctions, double target, double ky = 1)
{
  const Packing packing = dem_test::small_packing(60);
  WetCell cell          = dem_test::wet_cell(
      packing, dem_test::pendular_params(BridgeModel::table, suctions.front()));
  BoundaryControl bc     = BoundaryControl::isotropic(target, 1e-4 / cell.time_step());
  bc.target_stress(1, 1) = ky * target;
  cell.set_control(bc);
  auto error = [&]
  {
    double e = 0;
    for (int k = 0; k < 3; ++k)
      e = std::max(
          e, std::abs(cell.measure().stress(k, k) - bc.target_stress(k, k)) / target);
    return e;
  };
  std::vector<Level> out;
  for (const double s : suctions)
  {
    set_suction(cell, s);
    cell.run_until([&](const CellMeasure &m)
                   { return error() < 0.01 && m.unbalanced < 0.02; },
                   100,
                   2000000);
    const auto cs = capillary_stress(cell.accumulator<PendularBridge>(),
                                     cell.cell().volume(),
                                     cell.cell().volume() - cell.solid_volume());
    const Mat3 sc = cell.effect_stress<LinearContact>();
    Level st{s,
             cs.saturation,
             cell.measure().strain.trace(),
             (sc - cell.measure().stress).trace() / 3,
             cs.bridges,
             cs.distant_bridges};
    EXPECT_TRUE(cell.measure().stress.allFinite());
    EXPECT_TRUE(sc.allFinite());
    EXPECT_LT(error(), 0.01);
    EXPECT_GT(st.sr, 0.0);
    EXPECT_LT(st.sr, 0.1);
    EXPECT_LT(std::abs(st.ev), 0.05);
    std::cout << "s " << s << " Pa: S_r " << st.sr << " bridges " << st.bridges << " ("
              << st.distant << " distant) p_s " << st.ps << " Pa eps_v " << st.ev << "\n";
    out.push_back(st);
  }
  return out;
}
} // namespace

TEST(SuctionPath, CycleAtConstantStressIsBounded)
{
  const std::vector<double> wet = {100e3, 50e3, 20e3, 10e3, 5e3, 2e3, 1e3, 500};
  std::vector<double> path      = wet;
  for (std::size_t k = wet.size() - 1; k-- > 0;)
    path.push_back(wet[k]);
  const auto c        = run_levels(path, 200);
  const std::size_t n = wet.size();
  for (std::size_t i = 0; i + 1 < n; ++i)
  {
    EXPECT_LT(c[i].sr, c[i + 1].sr);         // wetting: S_r rises
    EXPECT_GT(c[n - 1 + i].sr, c[n + i].sr); // drying: S_r falls
  }
  EXPECT_GT(c[n - 1].sr, 1000 * c[0].sr);
  for (std::size_t i = 0; i < n; ++i)
  {
    const Level &w = c[i], &d = c[path.size() - 1 - i];
    std::cout << "s " << w.s << ": S_r wetting " << w.sr << " drying " << d.sr << " ("
              << 100 * (d.sr / w.sr - 1) << " %), p_s " << w.ps << " / " << d.ps
              << " Pa, bridges " << w.bridges << " / " << d.bridges << "\n";
  }
}

// A drying-wetting cycle of a dilated wet cell (the pendular mechanism of
// the hysteresis; see the top of the file).
TEST(SuctionPath, DryingWettingCycleShowsHysteresis)
{
  const Packing packing = dem_test::small_packing(60);
  WetCell cell =
      dem_test::wet_cell(packing, dem_test::pendular_params(BridgeModel::table, 2e3));
  const std::uint64_t n = 2000; // eps_v = -1 % in n steps: contacts open
  cell.set_control(
      BoundaryControl::strain_rate(0.01 / 3 / (n * cell.time_step()) * Mat3::Identity()));
  cell.step(n);
  cell.set_control(BoundaryControl{});
  const std::vector<double> dry = {2e3, 5e3, 10e3, 20e3, 50e3, 100e3};
  std::vector<double> path      = dry;
  for (std::size_t k = dry.size() - 1; k-- > 0;)
    path.push_back(dry[k]);
  std::vector<Level> c;
  for (double s : path)
  {
    set_suction(cell, s);
    cell.step(200);
    const auto cs = capillary_stress(cell.accumulator<PendularBridge>(),
                                     cell.cell().volume(),
                                     cell.cell().volume() - cell.solid_volume());
    EXPECT_TRUE(cell.measure().stress.allFinite());
    EXPECT_GT(cs.saturation, 0.0);
    EXPECT_LT(cs.saturation, 0.1);
    c.push_back({s, cs.saturation, 0, 0, cs.bridges, cs.distant_bridges});
    std::cout << "s " << s << " Pa: S_r " << cs.saturation << " bridges " << cs.bridges
              << " (" << cs.distant_bridges << " distant), contacts "
              << cell.measure().contacts << "\n";
  }
  // drying breaks the distant bridges beyond D_rupt(s); wetting forms
  // bridges at new contacts only
  EXPECT_LT(c.back().bridges, c.front().bridges);
  EXPECT_LT(c.back().sr, 0.95 * c.front().sr);
  for (std::size_t i = 0; i + 1 < dry.size(); ++i)
    std::cout << "s " << c[i].s << ": S_r drying " << c[i].sr << " wetting "
              << c[path.size() - 1 - i].sr << "\n";
}
