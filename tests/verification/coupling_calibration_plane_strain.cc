// The two Mohr-Coulomb calibrations of the continuum surrogate (rve's
// calibration path, Coupling/Calibration test): triaxial, q = M (p + c cot phi)
// through the peaks (p, q); plane strain, t = s sin phi + c cos phi through the
// in-plane peaks (s, t).
//
// 1. Both fits recover phi and c of exact Mohr-Coulomb limit states to
//    round-off (the envelope formulas of docs/physics.md §1 and their inverses).
// 2. The same triaxial limit states (sigma_2 = sigma_3) give the same phi and c
//    through either fit: the in-plane circle of a triaxial state is its
//    largest Mohr circle, so a Mohr-Coulomb material has one phi for both.
// 3. A dense DEM cell is stronger in plane strain than in triaxial compression
//    (laboratory sands: Lade & Duncan 1973, Cornforth 1964; DEM: Thornton
//    2000, Geotechnique 50(1)): phi_ps - phi_tx from 1 to 12 degrees. A plane
//    strain path that held sigma_zz instead of eps_zz = 0 is the triaxial test
//    and gives exactly phi_tx (the cells are deterministic), so this fails.
//    The residual envelope (the mean state of the last 10 % of each path) is
//    frictional too (phi_r > 15 deg in both tests), and each test has a
//    secant stiffness with E > 0 and -1 < nu < 0.5.
// 4. secant_stiffness recovers E and nu of exact elastic-perfectly plastic
//    rows of both tests (Hooke's law, to round-off).
#include "unit/coupling_dem_fixture.h"

#include <algorithm>
#include <cmath>
#include <coupling/calibration/dry_calibration.h>
#include <gtest/gtest.h>
#include <stdexcept>
#include <vector>

namespace
{
constexpr double deg = M_PI / 180.0;

/// Triaxial compression limit state at confining sigma_3: q = M (p + c cot phi)
/// with p = sigma_3 + q/3 solved for q.
std::pair<double, double> triaxial_limit(double sigma3, double phi_deg, double c)
{
  const double sp = std::sin(phi_deg * deg);
  const double M  = 6.0 * sp / (3.0 - sp);
  const double a  = c / std::tan(phi_deg * deg);
  const double q  = M * (sigma3 + a) / (1.0 - M / 3.0);
  return {sigma3 + q / 3.0, q};
}
} // namespace

TEST(CalibrationFit, PlaneStrainRecoversPhiAndCohesion)
{
  const double phi = 37.5, c = 2.5e3;
  std::vector<double> s, t;
  for (double sm : {10e3, 25e3, 60e3, 90e3})
  {
    s.push_back(sm);
    t.push_back(sm * std::sin(phi * deg) + c * std::cos(phi * deg));
  }
  const coupling::MohrCoulombFit f = coupling::fit_mohr_coulomb_plane(s, t);
  EXPECT_NEAR(f.friction_angle, phi, 1e-10);
  EXPECT_NEAR(f.cohesion, c, 1e-7);
  EXPECT_LT(f.rms_residual, 1e-8);
}

TEST(CalibrationFit, TriaxialRecoversPhiAndCohesion)
{
  const double phi = 31.0, c = 1.2e3;
  std::vector<double> p, q;
  for (double s3 : {20e3, 40e3, 80e3})
  {
    const auto [pk, qk] = triaxial_limit(s3, phi, c);
    p.push_back(pk);
    q.push_back(qk);
  }
  const coupling::MohrCoulombFit f = coupling::fit_mohr_coulomb(p, q);
  EXPECT_NEAR(f.friction_angle, phi, 1e-10);
  EXPECT_NEAR(f.cohesion, c, 1e-7);
}

TEST(CalibrationFit, BothFitsAgreeOnTriaxialStates)
{
  const double phi = 33.0, c = 800.0;
  std::vector<double> p, q, s, t;
  for (double s3 : {15e3, 45e3, 100e3})
  {
    const auto [pk, qk] = triaxial_limit(s3, phi, c);
    p.push_back(pk);
    q.push_back(qk);
    const double s1 = s3 + qk; // sigma_1 = sigma_3 + q in triaxial compression
    s.push_back(0.5 * (s1 + s3));
    t.push_back(0.5 * (s1 - s3));
  }
  const auto ft = coupling::fit_mohr_coulomb(p, q);
  const auto fp = coupling::fit_mohr_coulomb_plane(s, t);
  EXPECT_NEAR(fp.friction_angle, ft.friction_angle, 1e-9);
  EXPECT_NEAR(fp.cohesion, ft.cohesion, 1e-6);
}

// Rows of an isotropic linear elastic, perfectly plastic test along y from
// the isotropic state sigma0 (compression positive): elastic until the
// deviator sigma_yy - sigma_xx reaches `cap`, then flat. Plane strain
// (sigma_xx held, eps_zz = 0): d sigma_yy = E/(1 - nu^2) eps_yy, d sigma_zz =
// nu d sigma_yy; triaxial (sigma_xx = sigma_zz held): d sigma_yy = E eps_yy,
// eps_xx = eps_zz = -nu eps_yy (Hooke's law).
static void elastic_plastic_rows(const coupling::CalibrationTest test,
                                 const double E,
                                 const double nu,
                                 std::vector<micro::Mat3> &strain,
                                 std::vector<micro::Mat3> &stress)
{
  const double sigma0 = 40e3, cap = 60e3;
  const bool plane   = test == coupling::CalibrationTest::plane_strain;
  const double slope = plane ? E / (1.0 - nu * nu) : E;
  for (int k = 0; k <= 200; ++k)
  {
    const double ey = 1e-4 * k;
    const double ee = std::min(ey, cap / slope); // elastic part of eps_yy
    micro::Mat3 e = micro::Mat3::Zero(), s = sigma0 * micro::Mat3::Identity();
    e(1, 1) = ey;
    e(0, 0) = -nu / (plane ? 1.0 - nu : 1.0) * ee; // elastic part only
    s(1, 1) += slope * ee;
    if (plane)
      s(2, 2) += nu * slope * ee;
    else
      e(2, 2) = e(0, 0);
    strain.push_back(e);
    stress.push_back(s);
  }
}

// secant_stiffness returns E and nu of exact elastic-perfectly plastic rows
// (half the peak lies in the elastic range): to round-off in both tests; and
// refuses rows whose deviator never rises.
TEST(CalibrationFit, SecantStiffnessOfElasticRows)
{
  for (const auto test :
       {coupling::CalibrationTest::plane_strain, coupling::CalibrationTest::triaxial})
  {
    std::vector<micro::Mat3> strain, stress;
    elastic_plastic_rows(test, 30e6, 0.25, strain, stress);
    const coupling::SecantStiffness e = coupling::secant_stiffness(strain, stress, test);
    EXPECT_NEAR(e.youngs_modulus, 30e6, 1e-6) << coupling::calibration_test_name(test);
    EXPECT_NEAR(e.poisson_ratio, 0.25, 1e-12) << coupling::calibration_test_name(test);
  }
  std::vector<micro::Mat3> strain(3, micro::Mat3::Zero()),
      stress(3, 1e4 * micro::Mat3::Identity());
  EXPECT_THROW(
      coupling::secant_stiffness(strain, stress, coupling::CalibrationTest::plane_strain),
      std::invalid_argument);
  strain.pop_back();
  EXPECT_THROW(
      coupling::secant_stiffness(strain, stress, coupling::CalibrationTest::triaxial),
      std::invalid_argument);
}

TEST(CalibrationFit, PlaneStrainRejectsBadInput)
{
  EXPECT_THROW(coupling::fit_mohr_coulomb_plane({1e3}, {1e3}), std::invalid_argument);
  EXPECT_THROW(coupling::fit_mohr_coulomb_plane({1e3, 1e3}, {5e2, 6e2}),
               std::invalid_argument);
  // t growing faster than s: sin(phi) > 1
  EXPECT_THROW(coupling::fit_mohr_coulomb_plane({1e3, 2e3}, {0.0, 2e3}),
               std::invalid_argument);
  EXPECT_EQ(coupling::calibration_test("plane strain"),
            coupling::CalibrationTest::plane_strain);
  EXPECT_THROW(coupling::calibration_test("biaxial"), std::invalid_argument);
}

TEST(CalibrationDem, PlaneStrainIsStrongerThanTriaxial)
{
  const micro::DryCell cell = coupling_test::template_cell();
  const std::vector<double> pressures{25e3, 50e3};
  const double inertial = 5e-4, strain = 0.06;
  const auto tx = coupling::calibrate_dry(
      cell, pressures, inertial, strain, coupling::CalibrationTest::triaxial);
  const auto ps = coupling::calibrate_dry(
      cell, pressures, inertial, strain, coupling::CalibrationTest::plane_strain);
  std::printf("peak phi triaxial %.3f deg (c %.1f Pa), plane strain %.3f deg (c %.1f "
              "Pa); residual (last 10 %% of the path) %.3f / %.3f deg\n",
              tx.peak.friction_angle,
              tx.peak.cohesion,
              ps.peak.friction_angle,
              ps.peak.cohesion,
              tx.residual.friction_angle,
              ps.residual.friction_angle);
  EXPECT_GT(tx.peak.friction_angle, 15.0);
  EXPECT_GT(ps.peak.friction_angle, tx.peak.friction_angle + 1.0);
  EXPECT_LT(ps.peak.friction_angle, tx.peak.friction_angle + 12.0);
  // the residual envelope is a frictional one (this fast, not dense test cell
  // barely softens: its two-point fits may put it above the peak fit)
  EXPECT_GT(ps.residual.friction_angle, 15.0);
  EXPECT_GT(tx.residual.friction_angle, 15.0);
  // one secant stiffness per test, in the range of elasticity
  for (const auto *c : {&tx, &ps})
  {
    ASSERT_EQ(c->stiffness.size(), pressures.size());
    for (const coupling::SecantStiffness &e : c->stiffness)
    {
      std::printf("E_50 %.4g MPa, nu_50 %.3f\n", e.youngs_modulus / 1e6, e.poisson_ratio);
      EXPECT_GT(e.youngs_modulus, 0.0);
      EXPECT_GT(e.poisson_ratio, -1.0);
      EXPECT_LT(e.poisson_ratio, 0.5);
    }
  }
}
