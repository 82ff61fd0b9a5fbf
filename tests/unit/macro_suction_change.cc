// Unit tests of a suction that changes during a run (issue #24, macro part):
// MohrCoulombPoint::set_suction (the trial suction is undone by revert() and
// kept by commit(); the effective stress is kept, the total stress follows
// p_s), the retention curve S_r(s) and unit weight gamma(s) of
// MaterialParameters, and the suction fields of LoadingParameters over a
// suction stage. References are values computed by hand from the inputs.
#include <deal.II/base/parameter_handler.h>
#include <gtest/gtest.h>
#include <macro/materials/material_parameters.h>
#include <macro/materials/mohr_coulomb.h>
#include <macro/parameters.h>
#include <stdexcept>
#include <string>

namespace
{
macro::MohrCoulombParameters soil()
{
  macro::MohrCoulombParameters p;
  p.youngs_modulus  = 20e6;
  p.poisson_ratio   = 0.3;
  p.friction_angle  = 30.0 * M_PI / 180.0;
  p.dilatancy_angle = p.friction_angle;
  return p;
}

// p_s(s) = s / 2 (the table of examples/slope/slope_wetting_linear.prm)
const macro::SuctionStress half = macro::SuctionStress::parse("0:0, 200e3:100e3");
} // namespace

// At zero strain and no initial stress, sigma' = -p_s(s0) I (tension
// positive). set_suction(s1) keeps sigma' and gives sigma = sigma' + p_s(s1) I,
// i.e. sigma_xx = -p_s(s0) + p_s(s1) = -50 + 20 = -30 kPa for s 100 -> 40 kPa.
TEST(SuctionChange, TrialSuctionIsUndoneByRevertAndKeptByCommit)
{
  macro::MohrCoulombPoint mp(soil(), 100e3, half(100e3));
  mp.set_suction_curve(half);
  const macro::Strain3 zero;
  EXPECT_NEAR(mp.trial(zero).stress[0][0], 0.0, 1e-9);

  ASSERT_TRUE(mp.set_suction(40e3));
  EXPECT_NEAR(mp.trial(zero).stress[0][0], -30e3, 1e-6);
  EXPECT_NEAR(mp.trial(zero).stress[1][1], -30e3, 1e-6); // any number of trials
  mp.revert();
  EXPECT_NEAR(mp.trial(zero).stress[0][0], 0.0, 1e-9); // back to s = 100 kPa
  EXPECT_DOUBLE_EQ(mp.state().suction, 100e3);

  ASSERT_TRUE(mp.set_suction(40e3));
  mp.trial(zero);
  mp.commit();
  EXPECT_DOUBLE_EQ(mp.state().suction, 40e3);
  EXPECT_DOUBLE_EQ(mp.state().suction_stress, 20e3);
  EXPECT_NEAR(mp.state().effective_stress[0][0], -50e3, 1e-6); // sigma' kept
  EXPECT_NEAR(mp.trial(zero).stress[0][0], -30e3, 1e-6);       // committed

  // a checkpoint keeps the committed suction
  std::vector<double> saved;
  mp.save(saved);
  macro::MohrCoulombPoint other(soil(), 100e3, half(100e3));
  other.load(saved);
  EXPECT_DOUBLE_EQ(other.state().suction, 40e3);
  EXPECT_NEAR(other.trial(zero).stress[0][0], -30e3, 1e-6);
}

TEST(SuctionChange, NegativeSuctionAndNoCurve)
{
  macro::MohrCoulombPoint mp(soil(), 10e3, half(10e3));
  EXPECT_FALSE(mp.set_suction(5e3)); // no curve: it cannot follow
  mp.set_suction_curve(half);
  EXPECT_THROW(mp.set_suction(-1.0), std::invalid_argument);
}

// S_r table "0:1, 10e3:0.6, 100e3:0.2": S_r(55 kPa) = 0.6 - 0.4 * 45/90 = 0.4;
// gamma = 9.81 (0.6 * 2650 + 0.4 * 0.4 * 1000) = 17167.5 N/m^3.
TEST(SuctionChange, RetentionCurveAndUnitWeight)
{
  dealii::ParameterHandler prm;
  macro::MaterialParameters::declare_parameters(prm);
  prm.enter_subsection("Material");
  prm.set("Degree of saturation table", "0:1, 10e3:0.6, 100e3:0.2");
  prm.leave_subsection();
  macro::MaterialParameters m;
  m.parse_parameters(prm);
  EXPECT_DOUBLE_EQ(m.degree_of_saturation_at(0.0), 1.0);
  EXPECT_DOUBLE_EQ(m.degree_of_saturation_at(55e3), 0.4);
  EXPECT_DOUBLE_EQ(m.degree_of_saturation_at(1e6), 0.2); // constant beyond
  EXPECT_NEAR(m.unit_weight_at(55e3, 9.81), 9.81 * (0.6 * 2650 + 0.4 * 0.4 * 1000), 1e-9);

  prm.enter_subsection("Material");
  prm.set("Degree of saturation table", "0:1, 10e3:1.2");
  prm.leave_subsection();
  try
  {
    m.parse_parameters(prm);
    FAIL() << "S_r = 1.2 accepted";
  }
  catch (const std::invalid_argument &e)
  {
    EXPECT_NE(std::string(e.what()).find("Material/Degree of saturation table"),
              std::string::npos);
    EXPECT_NE(std::string(e.what()).find("0 <= S_r <= 1"), std::string::npos);
  }
}

// The three stages, by hand (rho_w g = 9810 Pa/m):
// uniform 100 -> 0 kPa: s(lambda = 0.25) = 75 kPa at every height;
// water table 20 -> 4 m: at lambda = 0.5 the table is at 12 m, s(y = -2) =
//   9810 * 10 = 98.1 kPa (cap 100 kPa), s(y = 0) = 100 kPa (capped);
// wetting front to 6 m with 10 kPa: at lambda = 0.5 the front is at 3 m:
//   s(y = -2.9) = 10 kPa, s(y = -3.1) = 100 kPa (the initial field).
TEST(SuctionChange, StageFields)
{
  macro::LoadingParameters ld;
  ld.type          = macro::LoadingType::suction_change;
  ld.gravity       = 9.81;
  ld.suction       = 100e3;
  ld.final_suction = 0.0;
  EXPECT_DOUBLE_EQ(ld.suction_change_at(-1.0, 0.25, 1000.0), 75e3);

  ld.suction_distribution    = macro::SuctionDistribution::hydrostatic;
  ld.suction_change          = macro::SuctionChange::water_table;
  ld.water_table_depth       = 20.0;
  ld.final_water_table_depth = 4.0;
  ld.suction_cap             = 100e3;
  EXPECT_NEAR(ld.suction_change_at(-2.0, 0.5, 1000.0), 98.1e3, 1e-6);
  EXPECT_DOUBLE_EQ(ld.suction_change_at(0.0, 0.5, 1000.0), 100e3);

  ld.suction_distribution = macro::SuctionDistribution::uniform;
  ld.suction_change       = macro::SuctionChange::wetting_front;
  ld.final_front_depth    = 6.0;
  ld.final_suction        = 10e3;
  EXPECT_DOUBLE_EQ(ld.suction_change_at(-2.9, 0.5, 1000.0), 10e3);
  EXPECT_DOUBLE_EQ(ld.suction_change_at(-3.1, 0.5, 1000.0), 100e3);
}

// Suction path = geometric (uniform change): s = s0^(1 - lambda) s1^lambda, by
// hand for 100 -> 2 kPa: s(0.5) = sqrt(100e3 * 2e3) = 14142.136 Pa, s(0.25) =
// 100e3 * 50^(-1/4) = 37606.031 Pa, the ends exact; equal steps are equal ratios.
TEST(SuctionChange, GeometricPath)
{
  macro::LoadingParameters ld;
  ld.type          = macro::LoadingType::suction_change;
  ld.suction       = 100e3;
  ld.final_suction = 2e3;
  ld.suction_path  = macro::SuctionPath::geometric;
  EXPECT_DOUBLE_EQ(ld.suction_change_at(-1.0, 0.0, 1000.0), 100e3);
  EXPECT_NEAR(ld.suction_change_at(-1.0, 0.5, 1000.0), 14142.136, 1e-3);
  EXPECT_NEAR(ld.suction_change_at(0.0, 0.25, 1000.0), 37606.031, 1e-3);
  EXPECT_DOUBLE_EQ(ld.suction_change_at(0.0, 1.0, 1000.0), 2e3);
  EXPECT_NEAR(
      ld.suction_change_at(0.0, 0.3, 1000.0) / ld.suction_change_at(0.0, 0.2, 1000.0),
      ld.suction_change_at(0.0, 0.9, 1000.0) / ld.suction_change_at(0.0, 0.8, 1000.0),
      1e-12);
}

// Bad input: geometric with a zero final suction, or with a water table, is
// an error naming the entries (parse_parameters).
TEST(SuctionChange, GeometricPathBadInput)
{
  auto parse = [](const std::string &entries)
  {
    dealii::ParameterHandler prm;
    macro::LoadingParameters::declare_parameters(prm);
    prm.parse_input_from_string("subsection Loading\n set Type = suction change\n" +
                                entries + "end\n");
    macro::LoadingParameters ld;
    ld.parse_parameters(prm);
  };
  EXPECT_NO_THROW(
      parse(" set Suction = 100e3\n set Final suction = 2e3\n set Suction path = "
            "geometric\n"));
  try
  {
    parse(
        " set Suction = 100e3\n set Final suction = 0\n set Suction path = geometric\n");
    FAIL() << "no error";
  }
  catch (const std::invalid_argument &e)
  {
    EXPECT_NE(std::string(e.what()).find("Loading/Final suction"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("> 0 Pa"), std::string::npos) << e.what();
  }
  EXPECT_THROW(
      parse(" set Suction distribution = hydrostatic\n set Suction change = water "
            "table\n set Suction path = geometric\n"),
      std::invalid_argument);
}
