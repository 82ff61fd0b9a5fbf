// Single-point drained triaxial paths of the Mohr-Coulomb material point
// (macro/materials/mohr_coulomb.h): axial strain imposed, the lateral total
// stress held at the confinement by Newton iterations on the radial strain
// (eps_xx = eps_yy) with the consistent tangent. References (compression positive,
// sigma_3 the total confinement, p_s the suction stress, so the effective
// confinement is sigma_3 + p_s):
// * peak in triaxial compression (axial stress the major one), from
//   (S1 - S3) = (S1 + S3) sin phi + 2 c cos phi with S3 = sigma_3 + p_s:
//     q_TC = 2 ((sigma_3 + p_s) sin phi + c cos phi) / (1 - sin phi);
// * peak in triaxial extension (axial stress the minor one, S1 = S2 = lateral):
//     q_TE = 2 ((sigma_3 + p_s) sin phi + c cos phi) / (1 + sin phi);
// * suction raises the strength exactly as an apparent cohesion
//   c_app = p_s tan phi (docs/physics.md §4): q_TC(c, p_s) = q_TC(c + p_s tan phi, 0);
// * elastic slope dq/d eps_a = E (lateral stress constant);
// * dilatancy on the plateau (perfect plasticity, elastic strains constant):
//     d eps_v / d eps_a = -2 sin psi / (1 - sin psi) in compression (TC edge),
//     d eps_v / d eps_a = -2 sin psi / (1 + sin psi) in extension (TE edge)
//   (eps_a > 0 axial shortening in TC, < 0 in TE; eps_v > 0 contraction);
// * Newton with the consistent tangent converges in a few iterations.
// Tolerances: 1e-9 relative on stresses (round-off of the return mapping and
// the 1e-12 Newton tolerance), 1e-6 on the elastic slope and the dilatancy
// ratio (from finite strain differences over one step, exact for piecewise
// linear response up to round-off).
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <macro/materials/mohr_coulomb.h>
#include <vector>

using namespace macro;

namespace
{
constexpr double pi = 3.14159265358979323846;

struct TriaxialPoint
{
  double eps_a; ///< axial strain, compression positive [-]
  double eps_v; ///< volumetric strain, compression positive [-]
  double q;     ///< sigma_a - sigma_r (compression positive) [Pa]
  int newton;   ///< Newton iterations of the step
};

// Drained triaxial path: axial (zz) strain from 0 to `eps_a_end` (compression
// positive) in `n` steps, lateral total stresses (xx, yy) held at
// `confinement` (compression positive) [Pa]. The point starts from the
// isotropic total stress -confinement I (tension positive).
std::vector<TriaxialPoint> triaxial(MohrCoulombPoint &mp,
                                    const double confinement,
                                    const double eps_a_end,
                                    const int n)
{
  Stress3 s0;
  for (unsigned int i = 0; i < 3; ++i)
    s0[i][i] = -confinement;
  mp.set_initial_stress(s0);
  std::vector<TriaxialPoint> out;
  Strain3 e; // tension positive
  for (int k = 1; k <= n; ++k)
  {
    e[2][2] = -eps_a_end * k / n;
    MaterialResponse r;
    int it = 0;
    for (; it < 30; ++it)
    {
      r = mp.trial(e);
      // residual of the lateral stress (tension positive target -confinement);
      // axisymmetric: eps_xx = eps_yy = eps_r is the one unknown (on an edge of
      // the perfectly plastic surface the split of the lateral strains is not
      // unique, so the 2x2 lateral Newton system is singular there)
      const double res = 0.5 * (r.stress[0][0] + r.stress[1][1]) + confinement;
      if (std::abs(res) <= 1e-12 * (confinement + 1e3) && it > 0)
        break;
      const double k = 0.5 * (r.tangent[0][0][0][0] + r.tangent[0][0][1][1] +
                              r.tangent[1][1][0][0] + r.tangent[1][1][1][1]);
      e[0][0] -= res / k;
      e[1][1] = e[0][0];
    }
    mp.commit();
    out.push_back({-e[2][2],
                   -(e[0][0] + e[1][1] + e[2][2]),
                   -(r.stress[2][2] - r.stress[0][0]),
                   it});
  }
  return out;
}

MohrCoulombParameters params(const double phi_deg, const double psi_deg, const double c)
{
  MohrCoulombParameters p;
  p.youngs_modulus  = 30e6;
  p.poisson_ratio   = 0.25;
  p.friction_angle  = phi_deg * pi / 180.0;
  p.dilatancy_angle = psi_deg * pi / 180.0;
  p.cohesion        = c;
  return p;
}

double q_tc(const double s3, const double ps, const MohrCoulombParameters &p)
{
  const double sf = std::sin(p.friction_angle), cf = std::cos(p.friction_angle);
  return 2.0 * ((s3 + ps) * sf + p.cohesion * cf) / (1.0 - sf);
}

double q_te(const double s3, const double ps, const MohrCoulombParameters &p)
{
  const double sf = std::sin(p.friction_angle), cf = std::cos(p.friction_angle);
  return 2.0 * ((s3 + ps) * sf + p.cohesion * cf) / (1.0 + sf);
}
} // namespace

TEST(MohrCoulombTriaxial, CompressionPeakElasticSlopeAndDilatancy)
{
  for (const double psi : {0.0, 10.0, 30.0})
    for (const double s3 : {10e3, 50e3, 200e3})
    {
      const MohrCoulombParameters p = params(30.0, psi, 5e3);
      const double ps               = 12e3;
      MohrCoulombPoint mp(p, 40e3, ps);
      const auto path  = triaxial(mp, s3, 0.02, 200);
      const double ref = q_tc(s3, ps, p);
      // elastic slope from the first step
      EXPECT_NEAR(path[0].q / path[0].eps_a / p.youngs_modulus, 1.0, 1e-6);
      // plateau
      const auto &last = path.back();
      EXPECT_NEAR(last.q / ref, 1.0, 1e-9) << "psi " << psi << " s3 " << s3;
      for (const auto &pt : path)
        EXPECT_LE(pt.q, ref * (1.0 + 1e-9));
      const auto &prev  = path[path.size() - 2];
      const double sp   = std::sin(p.dilatancy_angle);
      const double dvda = (last.eps_v - prev.eps_v) / (last.eps_a - prev.eps_a);
      EXPECT_NEAR(dvda, -2.0 * sp / (1.0 - sp), 1e-6) << "psi " << psi;
      EXPECT_EQ(mp.last_region(), MohrCoulombRegion::edge_tc);
      EXPECT_TRUE(mp.state().at_failure);
      EXPECT_NEAR(mp.state().utilisation, 1.0, 1e-9);
      int max_newton = 0;
      for (const auto &pt : path)
        max_newton = std::max(max_newton, pt.newton);
      EXPECT_LE(max_newton, 4);
      if (psi == 10.0 && s3 == 50e3)
        std::printf("TC s3 = %g kPa, p_s = %g kPa: q_peak = %.9g Pa, analytic %.9g Pa, "
                    "dev/da = %.9g (analytic %.9g), max Newton iterations %d\n",
                    s3 / 1e3,
                    ps / 1e3,
                    last.q,
                    ref,
                    dvda,
                    -2.0 * sp / (1.0 - sp),
                    max_newton);
    }
}

TEST(MohrCoulombTriaxial, ExtensionPeakAndDilatancy)
{
  for (const double psi : {0.0, 20.0})
  {
    const MohrCoulombParameters p = params(35.0, psi, 2e3);
    const double s3 = 100e3, ps = 5e3;
    MohrCoulombPoint mp(p, 10e3, ps);
    const auto path  = triaxial(mp, s3, -0.02, 200); // axial extension
    const double ref = q_te(s3, ps, p);
    const auto &last = path.back(), &prev = path[path.size() - 2];
    EXPECT_NEAR(-last.q / ref, 1.0, 1e-9);
    const double sp   = std::sin(p.dilatancy_angle);
    const double dvda = (last.eps_v - prev.eps_v) / (last.eps_a - prev.eps_a);
    // axial lengthening (eps_a decreasing) with dilation: eps_v decreasing too
    EXPECT_NEAR(dvda, 2.0 * sp / (1.0 + sp), 1e-6);
    EXPECT_EQ(mp.last_region(), MohrCoulombRegion::edge_te);
  }
}

// Suction stress p_s raises the total-stress strength exactly as an apparent
// cohesion p_s tan(phi) (docs/physics.md §4), at every confinement.
TEST(MohrCoulombTriaxial, SuctionStressIsApparentCohesion)
{
  const double phi = 28.0, c = 3e3, ps = 25e3;
  for (const double s3 : {0.0, 20e3, 100e3})
  {
    MohrCoulombParameters wet_p = params(phi, 0.0, c);
    MohrCoulombParameters dry_p = params(phi, 0.0, c + ps * std::tan(phi * pi / 180.0));
    MohrCoulombPoint wet(wet_p, 50e3, ps), dry(dry_p, 0.0, 0.0);
    const double qw = triaxial(wet, s3, 0.02, 100).back().q;
    const double qd = triaxial(dry, s3, 0.02, 100).back().q;
    EXPECT_NEAR(qw / qd, 1.0, 1e-9) << "s3 " << s3;
    // and both equal the analytic peak with p_s
    EXPECT_NEAR(qw / q_tc(s3, ps, wet_p), 1.0, 1e-9);
    if (s3 == 20e3)
      std::printf(
          "apparent cohesion: q_peak with p_s = %.9g Pa, dry with c + p_s tan phi "
          "= %.9g Pa\n",
          qw,
          qd);
  }
}

// Strength reduction F: the peak equals the analytic one with tan(phi)/F and
// c/F (the suction term p_s tan(phi) is reduced with it), and
// set_strength_reduction(1) restores the original strength.
TEST(MohrCoulombTriaxial, StrengthReduction)
{
  const MohrCoulombParameters p = params(33.0, 5.0, 8e3);
  const double s3 = 40e3, ps = 10e3;
  for (const double F : {1.0, 1.3, 2.0})
  {
    MohrCoulombPoint mp(p, 20e3, ps);
    mp.set_strength_reduction(F);
    MohrCoulombParameters r = p;
    r.friction_angle        = std::atan(std::tan(p.friction_angle) / F);
    r.cohesion              = p.cohesion / F;
    const double q          = triaxial(mp, s3, 0.02, 50).back().q;
    EXPECT_NEAR(q / q_tc(s3, ps, r), 1.0, 1e-9) << "F " << F;
    mp.set_strength_reduction(1.0);
    EXPECT_EQ(mp.parameters().friction_angle, p.friction_angle);
    EXPECT_EQ(mp.parameters().dilatancy_angle, p.dilatancy_angle);
  }
}

// Plane-strain biaxial compression (eps_zz = 0, sigma_xx held at the
// confinement, eps_yy imposed): the out-of-plane stress stays intermediate, so
// the limit is on the main plane with the same peak as triaxial compression,
// q = 2 ((sigma_3 + p_s) sin phi + c cos phi)/(1 - sin phi), the out-of-plane
// stress freezes on the plateau (the flow vector has no intermediate
// component), and d eps_v / d eps_a = -2 sin psi / (1 - sin psi).
TEST(MohrCoulombTriaxial, PlaneStrainBiaxial)
{
  for (const double psi : {0.0, 15.0})
  {
    const MohrCoulombParameters p = params(30.0, psi, 4e3);
    const double s3 = 60e3, ps = 8e3;
    MohrCoulombPoint mp(p, 15e3, ps);
    Stress3 s0;
    for (unsigned int i = 0; i < 3; ++i)
      s0[i][i] = -s3;
    mp.set_initial_stress(s0);
    Strain3 e;
    double q = 0, q_prev = 0, szz = 0, szz_prev = 0, ev = 0, ev_prev = 0, ea = 0,
           ea_prev = 0;
    for (int k = 1; k <= 100; ++k)
    {
      e[1][1] = -0.02 * k / 100;
      MaterialResponse r;
      for (int it = 0; it < 30; ++it)
      {
        r                = mp.trial(e);
        const double res = r.stress[0][0] + s3;
        if (std::abs(res) <= 1e-12 * s3 && it > 0)
          break;
        e[0][0] -= res / r.tangent[0][0][0][0];
      }
      EXPECT_EQ(mp.last_region() == MohrCoulombRegion::elastic ||
                    mp.last_region() == MohrCoulombRegion::main_plane,
                true);
      mp.commit();
      q_prev   = q;
      szz_prev = szz;
      ev_prev  = ev;
      ea_prev  = ea;
      q        = -(r.stress[1][1] - r.stress[0][0]);
      szz      = -r.stress[2][2];
      ev       = -(e[0][0] + e[1][1]);
      ea       = -e[1][1];
      EXPECT_LT(szz, -r.stress[1][1]);
      EXPECT_GT(szz, s3);
    }
    EXPECT_NEAR(q / q_tc(s3, ps, p), 1.0, 1e-9);
    EXPECT_NEAR(szz / szz_prev, 1.0, 1e-12);
    EXPECT_NEAR(q / q_prev, 1.0, 1e-12);
    const double sp = std::sin(p.dilatancy_angle);
    EXPECT_NEAR((ev - ev_prev) / (ea - ea_prev), -2.0 * sp / (1.0 - sp), 1e-6);
  }
}
