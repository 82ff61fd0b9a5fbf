// A wet DEM point (200 spheres, D50 1 mm, pendular bridges at s = 100 kPa,
// approx model) pulled apart until every capillary bridge has ruptured and
// every contact has opened: an isotropic extension of 20 % per axis (gaps grow
// by ~200 um between 1 mm neighbours, far beyond the rupture gap of the bridges at
// s* = s R / gamma ~ 690, a few um; checked: 0 bridges after the trial).
// Quantities and references: before the extension the cell carries bridges
// and S_r > 0 (checked, so the test can fail if the bridges were absent);
// after it the stress is exactly 0 (no pair force, empty Love-Weber sum), the
// tangent is the finite, positive definite isotropic floor, a warning names
// the cause and is counted, the committed state reports S_r = 0, 0 bridges
// and 0 contacts with every MaterialState value finite (no NaN/Inf from a
// division by an empty bridge set); a further extension of the empty cell is
// still finite and below 1e-3 of the prepared stress (a bridge may re-form
// between spheres still moving); and a point reverted from the extension gives its
// committed stress back under a tiny compression (within 5 %). The strain rate bound is
// raised (inertial number 0.05) to keep the test short: the extension is not meant to be
// quasi-static.
#include "unit/coupling_dem_fixture.h"

#include <algorithm>
#include <cmath>
#include <coupling/point/dem_material_point.h>
#include <gtest/gtest.h>

namespace
{
coupling::DemControl fast_control()
{
  coupling::DemControl c = coupling_test::control();
  c.max_inertial_number  = 0.1;
  c.max_relaxation_steps = 2000;
  return c;
}

/// The test cell at s = 100 kPa, prepared to 50 kPa total stress, made once.
const micro::WetCell &wet_cell()
{
  static const micro::WetCell w = []
  {
    micro::capillary::PendularBridge::Params bp;
    bp.suction          = 100e3;
    bp.model            = micro::capillary::BridgeModel::approx;
    micro::DryCell copy = coupling_test::prepared_cell();
    micro::WetCell c(copy.packing(),
                     {std::get<0>(copy.pair_params()), bp},
                     copy.body_params(),
                     copy.parameters());
    coupling::prepare_cell(c, coupling::isotropic_stress(50e3), fast_control());
    return c;
  }();
  return w;
}

double field(const coupling::WetMaterialPoint &p, const char *name)
{
  std::vector<double> f;
  p.output_fields(f);
  const auto &n = coupling::dem_point_field_names();
  return f[std::find(n.begin(), n.end(), name) - n.begin()];
}

void expect_finite_state(const macro::MaterialState &s)
{
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      EXPECT_TRUE(std::isfinite(s.effective_stress[i][j]));
  EXPECT_TRUE(std::isfinite(s.suction_stress));
  EXPECT_TRUE(std::isfinite(s.utilisation));
}
} // namespace

TEST(CouplingDemWetLostBridges, EveryBridgeAndContactGone)
{
  coupling::WetMaterialPoint p(wet_cell(), fast_control(), 100e3);
  ASSERT_GT(field(p, "dem_bridges"), 0.0) << "the wet cell has no bridges to lose";
  ASSERT_GT(field(p, "dem_Sr"), 0.0);
  EXPECT_GT(p.state().suction_stress, 0.0);

  const macro::Strain3 ext = 2e-1 * dealii::unit_symmetric_tensor<3>();
  const auto r             = p.trial(ext);
  EXPECT_TRUE(r.ok);
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
    {
      EXPECT_TRUE(std::isfinite(r.stress[i][j]));
      for (unsigned int k = 0; k < 3; ++k)
        for (unsigned int l = 0; l < 3; ++l)
          EXPECT_TRUE(std::isfinite(r.tangent[i][j][k][l]));
    }
  EXPECT_EQ(p.last_trial().contacts, 0u);
  EXPECT_EQ(r.stress.norm(), 0.0) << "no pair force left";
  EXPECT_NE(p.last_trial().warning.find("no contacts"), std::string::npos)
      << p.last_trial().warning;
  EXPECT_GE(p.warnings(), 1u);
  EXPECT_TRUE(p.last_trial().floor_tangent);
  macro::Strain3 v = dealii::unit_symmetric_tensor<3>(), g;
  g[0][1]          = 1.0;
  EXPECT_GT(v * (r.tangent * v), 0.0);
  EXPECT_GT(g * (r.tangent * g), 0.0);

  p.commit();
  EXPECT_EQ(field(p, "dem_bridges"), 0.0);
  EXPECT_EQ(field(p, "dem_Sr"), 0.0);
  EXPECT_EQ(field(p, "dem_contacts"), 0.0);
  for (const char *n : {"dem_schi_p", "dem_B_p", "dem_M_p", "dem_porosity"})
    EXPECT_TRUE(std::isfinite(field(p, n))) << n;
  expect_finite_state(p.state());
  std::printf("after the extension: %g bridges, S_r %g, %zu contacts, p_s %g Pa, "
              "warning '%s'\n",
              field(p, "dem_bridges"),
              field(p, "dem_Sr"),
              p.last_trial().contacts,
              p.state().suction_stress,
              p.last_trial().warning.c_str());

  const auto r2 = p.trial(2.0 * ext);
  EXPECT_TRUE(r2.ok);
  // spheres still moving apart may touch and re-form a bridge: finite and
  // small against the prepared 50 kPa, not exactly 0 (0.38 Pa measured)
  EXPECT_TRUE(std::isfinite(r2.stress.norm()));
  EXPECT_LT(r2.stress.norm(), 1e-3 * 50e3);
  EXPECT_TRUE(std::isfinite(r2.tangent.norm()));
  expect_finite_state(p.state());

  coupling::WetMaterialPoint q(wet_cell(), fast_control(), 100e3);
  q.trial(ext);
  q.revert();
  const auto back = q.trial(-1e-6 * dealii::unit_symmetric_tensor<3>());
  EXPECT_TRUE(back.ok);
  EXPECT_LT((back.stress - q.committed_stress()).norm(),
            0.05 * q.committed_stress().norm());
}
