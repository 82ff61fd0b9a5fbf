// DemMaterialPoint on a 200-sphere cell prepared to isotropic 50 kPa
// (unit/coupling_dem_fixture.h). Checks:
// * trial/commit/revert (identities): two trials from the same committed
//   state give the same stress and tangent bit for bit; revert then trial
//   gives it again; a trial never depends on earlier trials; a clone gives
//   the same results bit for bit;
// * sign convention: an isotropic contraction (negative trace, tension
//   positive) makes the mean stress more negative (more compressive) than the
//   initial -50 kPa, an extension less;
// * state(): dry cell, effective stress = total stress exactly, suction
//   stress 0; utilisation of the isotropic state small (q/p of the prepared
//   cell < 2 % -> utilisation < 0.05 with phi = 30 deg);
// * save/load: exact restart (micro::CellState): strain, stress, positions
//   and velocities equal (==), and the next trial's stress and tangent too;
//   malformed records are errors naming the problem (docs/coupling.md §save).
#include "unit/coupling_dem_fixture.h"

#include <gtest/gtest.h>

using namespace coupling;

namespace
{
macro::Strain3 path_strain(double scale)
{
  macro::Strain3 e;
  e[0][0] = -1.0e-4 * scale;
  e[1][1] = 0.3e-4 * scale;
  e[0][1] = 0.2e-4 * scale;
  e[1][2] = -0.1e-4 * scale;
  return e;
}
void expect_identical(const macro::MaterialResponse &a, const macro::MaterialResponse &b)
{
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
    {
      EXPECT_EQ(a.stress[i][j], b.stress[i][j]);
      for (unsigned int k = 0; k < 3; ++k)
        for (unsigned int l = 0; l < 3; ++l)
          EXPECT_EQ(a.tangent[i][j][k][l], b.tangent[i][j][k][l]);
    }
  EXPECT_EQ(a.ok, b.ok);
}
} // namespace

TEST(DemPoint, TwoTrialsFromTheSameStateAreBitForBitEqual)
{
  for (TangentType t :
       {TangentType::micromechanical, TangentType::numerical, TangentType::secant})
  {
    DemControl ctl = coupling_test::control();
    ctl.tangent    = t;
    DryMaterialPoint p(coupling_test::prepared_cell(), ctl);
    const auto a = p.trial(path_strain(1.0));
    EXPECT_GT(p.last_trial().run.strain_steps, 0u);
    const auto b = p.trial(path_strain(1.0));
    expect_identical(a, b);
    p.trial(path_strain(-2.0)); // another trial in between changes nothing
    p.revert();
    const auto c = p.trial(path_strain(1.0));
    expect_identical(a, c);
    auto q       = p.clone();
    const auto d = q->trial(path_strain(1.0));
    expect_identical(a, d);
  }
}

TEST(DemPoint, FireTrialsAreBitForBitAndReachEquilibrium)
{
  // Coupling/Relaxation = fire: the same identities as the damped trials,
  // the tolerance reached, fewer relaxation steps on this increment
  DemControl ctl  = coupling_test::control();
  ctl.relaxation  = RelaxationMethod::fire;
  DemControl damp = coupling_test::control();
  DryMaterialPoint p(coupling_test::prepared_cell(), ctl);
  DryMaterialPoint q(coupling_test::prepared_cell(), damp);
  const auto a = p.trial(path_strain(3.0));
  EXPECT_TRUE(p.last_trial().run.converged);
  EXPECT_LT(p.last_trial().run.unbalanced, ctl.unbalanced_tolerance);
  const std::uint64_t fire_steps = p.last_trial().run.relaxation_steps;
  p.trial(path_strain(-2.0));
  const auto b = p.trial(path_strain(3.0));
  expect_identical(a, b);
  q.trial(path_strain(3.0));
  EXPECT_EQ(q.last_trial().run.strain_steps, p.last_trial().run.strain_steps);
  EXPECT_LT(fire_steps, q.last_trial().run.relaxation_steps);
}

TEST(DemPoint, ReuseStartsFromTheNearerTrialOfTheStep)
{
  // Coupling/Reuse trials: a trial nearer to the previous trial's strain
  // than to the committed one continues from that trial's cell and imposes
  // the difference; after revert (or commit) it starts from the committed
  // cell again, bit for bit as without reuse
  DemControl ctl   = coupling_test::control();
  ctl.reuse_trials = true;
  DryMaterialPoint p(coupling_test::prepared_cell(), ctl);
  DryMaterialPoint plain(coupling_test::prepared_cell(), coupling_test::control());
  const auto a = p.trial(path_strain(1.0));
  EXPECT_FALSE(p.last_trial().reused);
  expect_identical(a, plain.trial(path_strain(1.0)));
  const std::uint64_t full = p.last_trial().run.strain_steps;
  p.trial(path_strain(1.1));
  EXPECT_TRUE(p.last_trial().reused);
  EXPECT_LT(p.last_trial().run.strain_steps, full);
  p.trial(path_strain(-1.0)); // nearer to the committed state: from it
  EXPECT_FALSE(p.last_trial().reused);
  p.revert();
  const auto c = p.trial(path_strain(1.0));
  EXPECT_FALSE(p.last_trial().reused);
  expect_identical(a, c);
}

TEST(DemPoint, CommitKeepsTheTrialAndRevertForgetsIt)
{
  DryMaterialPoint p(coupling_test::prepared_cell(), coupling_test::control());
  const macro::Stress3 s0 = p.committed_stress();
  const auto a            = p.trial(path_strain(1.0));
  p.revert();
  EXPECT_TRUE(p.committed_stress() == s0);
  p.trial(path_strain(1.0));
  p.commit();
  EXPECT_TRUE(p.committed_stress() == a.stress);
  EXPECT_TRUE(p.committed_strain() == path_strain(1.0));
  // The same total strain again: no increment, no DEM step, the committed stress.
  const auto b = p.trial(path_strain(1.0));
  EXPECT_EQ(p.last_trial().total_steps() - p.last_trial().tangent_steps, 0u);
  EXPECT_TRUE(b.stress == a.stress);
  // The secant ratio of that step lies in (0, 1]: the affine tangent is an
  // upper bound of the relaxed stiffness.
  EXPECT_GT(p.secant_ratio(), 0.0);
  EXPECT_LE(p.secant_ratio(), 1.0);
}

TEST(DemPoint, IsotropicContractionGivesMoreNegativeMeanStress)
{
  DryMaterialPoint p(coupling_test::prepared_cell(), coupling_test::control());
  const double m0 = dealii::trace(p.committed_stress()) / 3.0;
  EXPECT_NEAR(m0, -50e3, 0.01 * 50e3) << "prepared at 50 kPa compression";
  const macro::Strain3 c = -1e-4 * dealii::unit_symmetric_tensor<3>();
  const double mc        = dealii::trace(p.trial(c).stress) / 3.0;
  EXPECT_LT(mc, m0 - 0.01 * 50e3) << "contraction must add compression (tension +)";
  const double me = dealii::trace(p.trial(-c).stress) / 3.0;
  EXPECT_GT(me, m0 + 0.01 * 50e3) << "extension must relieve compression";
  EXPECT_LT(me, 0.0);
}

TEST(DemPoint, DryStateHasNoSuctionStressAndSmallUtilisation)
{
  DryMaterialPoint p(coupling_test::prepared_cell(), coupling_test::control());
  const macro::MaterialState s = p.state();
  EXPECT_TRUE(s.effective_stress == p.committed_stress());
  EXPECT_EQ(s.suction_stress, 0.0);
  EXPECT_EQ(s.suction, 0.0);
  const auto inv = micro::invariants(p.committed_cell().measure().stress);
  ASSERT_LT(inv.q / inv.p, 0.02);
  EXPECT_GE(s.utilisation, 0.0);
  EXPECT_LT(s.utilisation, 0.05);
  EXPECT_FALSE(s.at_failure);
}

TEST(DemPoint, SaveLoadRestartsExactly)
{
  DryMaterialPoint p(coupling_test::prepared_cell(), coupling_test::control());
  p.trial(path_strain(1.0));
  p.commit();
  std::vector<double> data;
  p.save(data);
  // The loading point starts from the prepared cell (another state).
  DryMaterialPoint q(coupling_test::prepared_cell(), coupling_test::control());
  q.load(data);
  EXPECT_TRUE(q.committed_strain() == p.committed_strain());
  EXPECT_EQ(q.secant_ratio(), p.secant_ratio());
  EXPECT_TRUE(q.committed_stress() == p.committed_stress());
  const micro::Packing a = p.committed_cell().packing();
  const micro::Packing b = q.committed_cell().packing();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k)
  {
    ASSERT_EQ(a.position[k], b.position[k]) << "sphere " << k;
    ASSERT_EQ(a.velocity[k], b.velocity[k]) << "sphere " << k;
  }
  // ... and continues bit for bit: the next trial, stress and tangent.
  const auto rp = p.trial(path_strain(2.0));
  const auto rq = q.trial(path_strain(2.0));
  EXPECT_TRUE(rp.stress == rq.stress);
  EXPECT_TRUE(rp.tangent == rq.tangent);
  EXPECT_EQ(p.last_trial().total_steps(), q.last_trial().total_steps());
  // Malformed records: each an invalid_argument, the point unchanged.
  auto rejects = [&](std::vector<double> bad, const std::string &what)
  {
    try
    {
      q.load(bad);
      ADD_FAILURE() << "accepted a record with " << what;
    }
    catch (const std::invalid_argument &e)
    {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  std::vector<double> bad = data;
  bad[0]                  = 1.0;
  rejects(bad, "wrong tag");
  bad = data;
  bad.pop_back();
  rejects(bad, "truncated");
  bad.push_back(data.back());
  bad.push_back(0.0);
  rejects(bad, "left over");
  bad    = data;
  bad[1] = 1.0;
  rejects(bad, "version");
  bad = data;
  // header of record version 4: tag, version, strain (6), stress (6), secant,
  // suction, past-peak flag, the last bulk and shear moduli with contacts;
  // then the cell state's counts (5), the spheres
  bad[19] = 199.5; // number of spheres
  rejects(bad, "number of spheres");
  bad     = data;
  bad[24] = data[24 + 14]; // id of the first sphere record := the second's
  rejects(bad, "permutation");
  q.revert();
  EXPECT_TRUE(q.committed_stress() == p.committed_stress()); // unchanged
}

TEST(DemPoint, FactoryBuildsPreparedAndRotatedPoints)
{
  // Points from the factory start at the (rounded) target of their position;
  // equal rounded targets share one preparation; rotated points differ from
  // each other but hold the same isotropic stress (tolerance: the
  // preparation tolerance, 1 %).
  const DemControl ctl = coupling_test::control();
  auto cells           = std::make_shared<PreparedCells<micro::DryScene>>(
      coupling_test::template_cell(), ctl);
  MicroParameters mp;
  auto target = [](const dealii::Point<2> &x)
  { return isotropic_stress(50e3 + 10.0 * x[1]); };
  auto factory = make_dry_point_factory<2>(cells, ctl, mp, target, 1e3);
  auto a       = factory(dealii::Point<2>(0.0, 1.0), 1.0);
  auto b       = factory(dealii::Point<2>(3.0, 2.0), 1.0);
  EXPECT_EQ(cells->preparations(), 1u) << "50010 and 50020 Pa round to 50 kPa";
  EXPECT_TRUE(dynamic_cast<DryMaterialPoint &>(*a).committed_stress() ==
              dynamic_cast<DryMaterialPoint &>(*b).committed_stress());
  mp.rotation    = RotationMode::random;
  auto rotated   = make_dry_point_factory<2>(cells, ctl, mp, target, 1e3);
  auto c         = rotated(dealii::Point<2>(0.0, 1.0), 1.0);
  auto d         = rotated(dealii::Point<2>(3.0, 2.0), 1.0);
  const auto &pc = dynamic_cast<DryMaterialPoint &>(*c);
  const auto &pd = dynamic_cast<DryMaterialPoint &>(*d);
  EXPECT_NEAR(dealii::trace(pc.committed_stress()) / 3.0, -50e3, 0.01 * 50e3);
  EXPECT_NEAR(dealii::trace(pd.committed_stress()) / 3.0, -50e3, 0.01 * 50e3);
  EXPECT_GT((pc.committed_cell().cell().h() - pd.committed_cell().cell().h()).norm(),
            1e-6);
  EXPECT_THROW(factory(dealii::Point<2>(0.0, 0.0), 0.0), std::invalid_argument);
}
