// A DEM point whose cell loses all its contacts: an isotropic extension of
// 5e-3 (tension positive) of the 200-sphere cell at 50 kPa opens every
// contact (mean overlap ~1.4e-3 of a diameter). Expected: a finite stress
// equal to 0 (no pair force, Love-Weber sum empty: exact), a finite, positive
// definite tangent (the isotropic floor: Coupling/Tangent floor x the initial
// affine moduli), a warning naming the cause, ok = true, no NaN, no crash;
// every tangent type; and the point recovers: after reverting, an ordinary
// compression trial works. Also a very low confinement: the template brought
// to 1 kPa, then a uniaxial extension of 2e-3.
#include "unit/coupling_dem_fixture.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace coupling;

namespace
{
void expect_finite_and_floor(const macro::MaterialResponse &r, const DryMaterialPoint &p)
{
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
    {
      EXPECT_TRUE(std::isfinite(r.stress[i][j]));
      for (unsigned int k = 0; k < 3; ++k)
        for (unsigned int l = 0; l < 3; ++l)
          EXPECT_TRUE(std::isfinite(r.tangent[i][j][k][l]));
    }
  // positive definite: e:C:e > 0 for a volumetric and a deviatoric strain
  macro::Strain3 v = dealii::unit_symmetric_tensor<3>(), d;
  d[0][1]          = 1.0;
  EXPECT_GT(v * (r.tangent * v), 0.0);
  EXPECT_GT(d * (r.tangent * d), 0.0);
  EXPECT_TRUE(p.last_trial().floor_tangent);
  EXPECT_NE(p.last_trial().warning.find("no contacts"), std::string::npos)
      << p.last_trial().warning;
}
} // namespace

TEST(DemLostContacts, ExtendedCellGivesZeroStressFiniteTangentAndAWarning)
{
  for (TangentType t :
       {TangentType::micromechanical, TangentType::numerical, TangentType::secant})
  {
    DemControl ctl = coupling_test::control();
    ctl.tangent    = t;
    DryMaterialPoint p(coupling_test::prepared_cell(), ctl);
    const macro::Strain3 ext = 5e-3 * dealii::unit_symmetric_tensor<3>();
    const auto r             = p.trial(ext);
    EXPECT_TRUE(r.ok);
    EXPECT_EQ(p.last_trial().contacts, 0u);
    EXPECT_EQ(frobenius(r.stress), 0.0);
    expect_finite_and_floor(r, p);
    EXPECT_EQ(p.warnings(), 1u);
    // commit the empty cell, extend further: still finite
    p.commit();
    const auto r2 = p.trial(2.0 * ext);
    EXPECT_TRUE(r2.ok);
    expect_finite_and_floor(r2, p);
    EXPECT_EQ(p.state().utilisation, 1.0)
        << "no strength left: utilisation 1 by definition";
    // back to the prepared state and an ordinary trial
    DryMaterialPoint q(coupling_test::prepared_cell(), ctl);
    q.trial(ext);
    q.revert();
    const auto r3 = q.trial(-1e-4 * dealii::unit_symmetric_tensor<3>());
    EXPECT_TRUE(r3.ok);
    EXPECT_LT(dealii::trace(r3.stress), 0.0);
    EXPECT_FALSE(q.last_trial().floor_tangent);
  }
}

TEST(DemLostContacts, VeryLowConfinementExtension)
{
  const DemControl ctl = coupling_test::control();
  micro::DryCell cell  = coupling_test::prepared_cell();
  prepare_cell(cell, isotropic_stress(1e3), ctl);
  DryMaterialPoint p(cell, ctl);
  macro::Strain3 e;
  e[0][0]      = 2e-3;
  const auto r = p.trial(e);
  EXPECT_TRUE(r.ok);
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      EXPECT_TRUE(std::isfinite(r.stress[i][j]));
  EXPECT_LE(std::abs(r.stress[0][0]), 1e3) << "at most the confinement remains";
  std::printf("low confinement extension: %zu contacts left, sigma_xx = %.3g Pa, %llu "
              "steps, warning '%s'\n",
              p.last_trial().contacts,
              r.stress[0][0],
              static_cast<unsigned long long>(p.last_trial().total_steps()),
              p.last_trial().warning.c_str());
}

TEST(DemLostContacts, LastTangentWithContactsKeepsTheCommittedStiffness)
{
  // Coupling/Tangent without contacts = last: a committed cell without
  // contacts returns the isotropic part of the last committed tangent it had
  // with contacts (x Tangent scale), not the floor. Reference: that isotropic
  // part, computed here from the committed compressed cell, to 1e-12; it is
  // 1/Tangent floor = 1000x the floor's moduli for the prepared cell. It
  // survives a save/load of the point (record version 4).
  DemControl ctl               = coupling_test::control();
  ctl.contactless_last_tangent = true;
  ctl.tangent_update           = TangentUpdate::step;
  DryMaterialPoint p(coupling_test::prepared_cell(), ctl);
  const macro::Strain3 comp = -1e-4 * dealii::unit_symmetric_tensor<3>();
  ASSERT_TRUE(p.trial(comp).ok);
  p.commit();
  const macro::Tangent3 with_contacts = p.tangent(TangentType::micromechanical);
  const macro::Strain3 ext            = 5e-3 * dealii::unit_symmetric_tensor<3>();
  ASSERT_TRUE(p.trial(ext).ok);
  ASSERT_EQ(p.last_trial().contacts, 0u);
  p.commit();
  const auto r = p.trial(1.01 * ext); // the step tangent: of the committed, empty cell
  ASSERT_TRUE(r.ok);
  EXPECT_TRUE(p.last_trial().floor_tangent) << "flag: no contacts";
  macro::Strain3 v = dealii::unit_symmetric_tensor<3>(), d;
  d[0][1]          = 1.0;
  // isotropic part of the last tangent with contacts: v:C:v = 9 K,
  // d:C:d = 2 G d:d = 4 G (d has d_01 = d_10 = 1)
  double c_iijj = 0.0, c_ijij = 0.0;
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
    {
      c_iijj += with_contacts[i][i][j][j];
      c_ijij += with_contacts[i][j][i][j];
    }
  const double K = c_iijj / 9.0, G = (c_ijij - 3.0 * K) / 10.0;
  EXPECT_NEAR(v * (r.tangent * v), 9.0 * K, 1e-12 * 9.0 * K);
  EXPECT_NEAR(d * (r.tangent * d), 4.0 * G, 1e-12 * 4.0 * G);
  // the floor would be ~1e-3 of that
  ctl.contactless_last_tangent = false;
  DryMaterialPoint f(coupling_test::prepared_cell(), ctl);
  ASSERT_TRUE(f.trial(ext).ok);
  f.commit();
  const auto rf = f.trial(1.01 * ext);
  EXPECT_LT(v * (rf.tangent * v), 1e-2 * 9.0 * K);
  // save/load keeps the moduli
  std::vector<double> data;
  p.save(data);
  DemControl c2               = coupling_test::control();
  c2.contactless_last_tangent = true;
  c2.tangent_update           = TangentUpdate::step;
  DryMaterialPoint q2(coupling_test::prepared_cell(), c2);
  q2.load(data);
  const auto rq = q2.trial(1.01 * ext);
  EXPECT_NEAR(v * (rq.tangent * v), 9.0 * K, 1e-12 * 9.0 * K);
}
