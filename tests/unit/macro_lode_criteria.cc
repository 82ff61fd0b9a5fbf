// Unit tests of the three Lode-angle criteria (macro/lode_criteria.h):
// Mohr-Coulomb, Matsuoka-Nakai, Lade-Duncan.
// References (closed forms, tolerances relative 1e-12 unless stated):
// - triaxial compression S1 = a S3, S2 = S3: every criterion gives the
//   Mohr-Coulomb angle sin phi = (a - 1)/(a + 1) (each is calibrated there);
// - Mohr-Coulomb q/p on the surface equals M(theta) of macro/lode.h (an
//   independent closed form, 1e-12);
// - Matsuoka-Nakai in triaxial extension (theta = 60 deg): q/p =
//   6 sin phi/(3 + sin phi), the Mohr-Coulomb extension corner (Matsuoka &
//   Nakai 1974: the surface passes through all six corners);
// - Lade-Duncan in triaxial extension S1 = S2 = b S3: (2b + 1)^3 / b^2 =
//   (3 - s)^3 / ((1 - s)^2 (1 + s)), s = sin phi_TC (Lade & Duncan 1975,
//   I1^3/I3 equal in compression and extension); for phi_TC = 30 deg the
//   extension angle asin((b - 1)/(b + 1)) is 33.6 deg (root of the cubic by
//   hand: b = 3.483, 0.05 deg);
// - at 0 < theta < 60 deg the smoother criteria need less friction to reach a
//   state: phi_MC > phi_MN > phi_LD (MC inside MN inside LD in the deviatoric
//   plane, all touching at compression).
#include <cmath>
#include <gtest/gtest.h>
#include <macro/lode.h>
#include <macro/lode_criteria.h>
#include <random>

using namespace macro;

namespace
{
constexpr double pi  = 3.14159265358979323846;
constexpr double deg = pi / 180.0;
} // namespace

TEST(LodeCriteria, TriaxialCompressionGivesTheMohrCoulombAngle)
{
  for (const double a : {1.5, 2.0, 3.0, 5.0, 10.0})
  {
    const double s3 = 7e3, s1 = a * s3;
    const double p = (s1 + 2 * s3) / 3, q = s1 - s3;
    const double ref = std::asin((a - 1) / (a + 1));
    for (LodeCriterion c : lode_criteria)
    {
      EXPECT_NEAR(mobilised_friction_angle(c, p, q, 0.0), ref, 1e-12)
          << lode_criterion_name(c);
      EXPECT_NEAR(triaxial_compression_ratio(mobilised_friction_angle(c, p, q, 0.0)),
                  q / p,
                  1e-12);
      EXPECT_NEAR(criterion_stress_ratio(c, 0.0, ref), q / p, 1e-12);
    }
  }
}

TEST(LodeCriteria, PrincipalStressesOfTheInvariants)
{
  // theta = 0: S1 = p + 2q/3, S2 = S3 = p - q/3; theta = 60: S1 = S2 = p + q/3
  auto s = principal_stresses(10.0, 3.0, 0.0);
  EXPECT_NEAR(s[0], 12.0, 1e-12);
  EXPECT_NEAR(s[1], 9.0, 1e-12);
  EXPECT_NEAR(s[2], 9.0, 1e-12);
  s = principal_stresses(10.0, 3.0, pi / 3);
  EXPECT_NEAR(s[0], 11.0, 1e-12);
  EXPECT_NEAR(s[1], 11.0, 1e-12);
  EXPECT_NEAR(s[2], 8.0, 1e-12);
}

TEST(LodeCriteria, MohrCoulombRatioIsTheClosedFormOfLodeH)
{
  for (const double phi : {10 * deg, 29 * deg, 45 * deg})
    for (int k = 0; k <= 12; ++k)
    {
      const double th = k * pi / 36;
      EXPECT_NEAR(criterion_stress_ratio(LodeCriterion::mohr_coulomb, th, phi),
                  mohr_coulomb_M(th, phi),
                  1e-12 * mohr_coulomb_M(th, phi));
    }
}

TEST(LodeCriteria, MatsuokaNakaiPassesThroughTheExtensionCorner)
{
  for (const double phi : {10 * deg, 29 * deg, 45 * deg})
  {
    const double s = std::sin(phi);
    EXPECT_NEAR(criterion_stress_ratio(LodeCriterion::matsuoka_nakai, pi / 3, phi),
                6 * s / (3 + s),
                1e-12);
    // and the extension state of Mohr-Coulomb has the same mobilised angle
    const double b = (1 + s) / (1 - s), s3 = 1e4; // S1 = S2 = b S3
    const double p = (2 * b + 1) * s3 / 3, q = (b - 1) * s3;
    EXPECT_NEAR(mobilised_friction_angle(LodeCriterion::matsuoka_nakai, p, q, pi / 3),
                phi,
                1e-12);
  }
}

TEST(LodeCriteria, LadeDuncanExtensionFromTheCubic)
{
  for (const double phi : {10 * deg, 30 * deg, 45 * deg})
  {
    const double s   = std::sin(phi);
    const double eta = criterion_stress_ratio(LodeCriterion::lade_duncan, pi / 3, phi);
    const auto S     = principal_stresses(1.0, eta, pi / 3);
    const double b   = S[0] / S[2];
    EXPECT_NEAR(S[0], S[1], 1e-12);
    const double k_te = std::pow(2 * b + 1, 3) / (b * b);
    const double k_tc = std::pow(3 - s, 3) / ((1 - s) * (1 - s) * (1 + s));
    EXPECT_NEAR(k_te / k_tc, 1.0, 1e-12) << "phi " << phi / deg;
    EXPECT_GT(std::asin((b - 1) / (b + 1)), phi); // LD lies outside the MC corner
    if (std::abs(phi - 30 * deg) < 1e-12)
    {
      EXPECT_NEAR(std::asin((b - 1) / (b + 1)) / deg, 33.6, 0.05);
    }
  }
}

TEST(LodeCriteria, RoundTripAndOrderingBetweenTheCorners)
{
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int n = 0; n < 500; ++n)
  {
    const double phi = (5 + 50 * u(gen)) * deg;
    const double th = (1 + 58 * u(gen)) * deg, p = 1e3 + 1e5 * u(gen);
    double prev = 10.0;
    for (LodeCriterion c : lode_criteria)
    {
      const double eta = criterion_stress_ratio(c, th, phi);
      EXPECT_NEAR(mobilised_friction_angle(c, p, eta * p, th), phi, 1e-12);
      // one state: the angles fall MC > MN > LD
      const double q = mohr_coulomb_M(th, phi) * p;
      const double f = mobilised_friction_angle(c, p, q, th);
      EXPECT_LT(f, prev) << lode_criterion_name(c) << " theta " << th / deg;
      prev = f;
    }
  }
}

TEST(LodeCriteria, TensionAndBadInput)
{
  // theta = 0: S3 = p - q/3 < 0 for q = 4 p
  EXPECT_TRUE(
      std::isnan(mobilised_friction_angle(LodeCriterion::matsuoka_nakai, 1.0, 4.0, 0.0)));
  EXPECT_TRUE(
      std::isnan(mobilised_friction_angle(LodeCriterion::lade_duncan, 1.0, 4.0, 0.0)));
  EXPECT_TRUE(
      std::isnan(mobilised_friction_angle(LodeCriterion::mohr_coulomb, -1.0, 0.0, 0.0)));
  EXPECT_EQ(mobilised_friction_angle(LodeCriterion::lade_duncan, 1.0, 0.0, 0.3), 0.0);
  EXPECT_THROW(criterion_stress_ratio(LodeCriterion::mohr_coulomb, 0.0, 0.0),
               std::invalid_argument);
  EXPECT_THROW(criterion_stress_ratio(LodeCriterion::lade_duncan, 2.0, 0.5),
               std::invalid_argument);
}
