// A wet DEM point that follows a suction change (DemMaterialPoint::set_suction,
// issue #24): the 200-sphere packing of coupling_dem_fixture.h (D50 1 mm) wet
// at s = 2 kPa (table model, s* = s R / gamma = 9-18), at zero strain.
// Quantities and references:
//  1. The trial path stays restorable: after set_suction + trial + revert the
//     next trial equals the trial before the change bit for bit; set_suction
//     to the committed suction changes nothing (bit for bit).
//  1b. The change is seen at zero strain increment: the trial after
//     set_suction differs from the one before (the cell is relaxed at the
//     new suction; a stale measure would return the old stress).
//  2. Continuity: 2 -> 1.9 kPa at fixed strain moves the committed effective
//     (contact) stress by less than the relaxation tolerance of the point
//     (DemControl::unbalanced_tolerance, 1e-4) times its mean stress (5 Pa
//     at 50 kPa; measured 0.04 Pa), while the suction stress p_s of the
//     committed state changes (measured 159.09 -> 158.64 Pa): the total stress
//     follows p_s at a continuous effective stress, as the continuum's
//     Bishop point does (macro/materials/mohr_coulomb.h).
//  3. The committed suction is the new one, and a checkpoint record of it
//     loads into a point made from the 2 kPa cell with the same next trial
//     (bit for bit).
//  4. A dry point cannot follow (set_suction returns false).
//  5. The point's own degree of saturation (degree_of_saturation(), which the
//     unit weight follows) is its committed cell's S_r = V_l / V_voids of the
//     wet record (PointRecord::degree_of_saturation, exact) and in (0, 1);
//     after set_suction(1.9 kPa) it is the S_r of the cell re-formed at that
//     suction (not the committed one: the bridges' volume depends on s), it is
//     kept by commit() (the record agrees) and undone by revert(); a dry point
//     has none (negative: Material's S_r applies).
#include "unit/coupling_dem_fixture.h"

#include <gtest/gtest.h>
#include <micro/capillary/bridge_table.h>

using namespace coupling;
using coupling_test::control;
using coupling_test::prepared_cell;

namespace
{
constexpr double s0 = 2e3, s1 = 1.9e3; // [Pa]

const micro::WetCell &wet_cell()
{
  static const micro::WetCell c = []
  {
    micro::capillary::BridgeTableSpec spec;
    spec.ratio_max        = 2.5;
    spec.sstar_min        = 1.0;
    spec.sstar_max        = 100.0;
    spec.n_ratio          = 4;
    spec.sstar_per_decade = 4;
    spec.n_gap            = 16;
    micro::capillary::PendularBridge::Params p;
    p.suction = s0;
    p.model   = micro::capillary::BridgeModel::table;
    p.table   = std::make_shared<const micro::capillary::BridgeTable>(
        micro::capillary::BridgeTable::build(spec));
    const micro::DryCell &d = prepared_cell();
    micro::WetCell cell(
        d.packing(), {std::get<0>(d.pair_params()), p}, d.body_params(), d.parameters());
    prepare_cell(cell, isotropic_stress(50e3), control());
    return cell;
  }();
  return c;
}

bool same(const macro::Stress3 &a, const macro::Stress3 &b)
{
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      if (a[i][j] != b[i][j])
        return false;
  return true;
}
} // namespace

TEST(DemSuctionChange, TrialPathStaysRestorable)
{
  WetMaterialPoint p(wet_cell(), control(), s0);
  const macro::Strain3 zero;
  const macro::Stress3 before = p.trial(zero).stress;
  p.revert();
  ASSERT_TRUE(p.set_suction(s1));
  const macro::Stress3 changed = p.trial(zero).stress;
  EXPECT_FALSE(same(changed, before)); // the bridges did change
  p.revert();
  EXPECT_TRUE(same(p.trial(zero).stress, before));
  p.revert();
  ASSERT_TRUE(p.set_suction(s0)); // the committed suction: nothing changes
  EXPECT_TRUE(same(p.trial(zero).stress, before));
  EXPECT_DOUBLE_EQ(p.state().suction, s0);
}

TEST(DemSuctionChange, EffectiveStressContinuousAndCommitted)
{
  WetMaterialPoint p(wet_cell(), control(), s0);
  const macro::Strain3 zero;
  p.trial(zero);
  p.commit();
  const macro::MaterialState a = p.state();
  ASSERT_TRUE(p.set_suction(s1));
  p.trial(zero);
  p.commit();
  const macro::MaterialState b = p.state();
  EXPECT_DOUBLE_EQ(b.suction, s1);
  const double mean = -trace(a.effective_stress) / 3.0; // compression positive
  const double jump = (b.effective_stress - a.effective_stress).norm();
  std::printf("effective stress %.1f Pa (mean), jump %.3g Pa over %g -> %g Pa suction; "
              "p_s %.3f -> %.3f Pa\n",
              mean,
              jump,
              s0,
              s1,
              a.suction_stress,
              b.suction_stress);
  EXPECT_GT(mean, 0.0);
  EXPECT_LT(jump, control().unbalanced_tolerance * mean);
  EXPECT_NE(a.suction_stress, b.suction_stress);

  // a checkpoint record at the new suction
  std::vector<double> record;
  p.save(record);
  WetMaterialPoint q(wet_cell(), control(), s0);
  q.load(record);
  EXPECT_DOUBLE_EQ(q.state().suction, s1);
  macro::Strain3 e;
  e[0][0] = -1e-5;
  EXPECT_TRUE(same(q.trial(e).stress, p.trial(e).stress));
}

TEST(DemSuctionChange, DryPointCannotFollow)
{
  DryMaterialPoint p(prepared_cell(), control());
  EXPECT_FALSE(p.set_suction(1e3));
}

TEST(DemSuctionChange, OwnDegreeOfSaturation)
{
  WetMaterialPoint p(wet_cell(), control(), s0);
  PointRecord rec;
  p.record(rec);
  const double sr0 = p.degree_of_saturation();
  std::printf("S_r %.6g at %g Pa\n", sr0, s0);
  EXPECT_EQ(sr0, rec.degree_of_saturation);
  EXPECT_GT(sr0, 0.0);
  EXPECT_LT(sr0, 1.0);
  ASSERT_TRUE(p.set_suction(s1));
  const double sr1 = p.degree_of_saturation();
  std::printf("S_r %.6g at %g Pa (re-formed cell)\n", sr1, s1);
  EXPECT_NE(sr1, sr0);
  p.revert();
  EXPECT_EQ(p.degree_of_saturation(), sr0);
  ASSERT_TRUE(p.set_suction(s1));
  p.trial(macro::Strain3());
  p.commit();
  p.record(rec);
  EXPECT_EQ(p.degree_of_saturation(), rec.degree_of_saturation);
  EXPECT_NE(p.degree_of_saturation(), sr0);

  DryMaterialPoint d(prepared_cell(), control());
  EXPECT_LT(d.degree_of_saturation(), 0.0);
}
