// Unit tests of the friction softening of the Mohr-Coulomb point
// (macro/materials/mohr_coulomb.h: tan(phi) linear in the accumulated plastic
// strain kappa from tan(phi) to tan(phi_r) at kappa_r, the strength of a step
// being that of its committed kappa). References: the softening law as
// stated in the header, evaluated here from the point's own kappa; the yield
// condition (the mobilised angle of a cohesionless plastic state equals the
// angle of the step); first-order convergence of the lagged (explicit)
// softening under step halving; save/load and strength reduction identities.
#include <algorithm>
#include <array>
#include <cmath>
#include <deal.II/base/tensor.h>
#include <gtest/gtest.h>
#include <macro/materials/material_parameters.h>
#include <macro/materials/mohr_coulomb.h>
#include <vector>

using namespace macro;

namespace
{
constexpr double pi      = 3.14159265358979323846;
constexpr double phi_p   = 38.0 * pi / 180.0;
constexpr double phi_r   = 34.0 * pi / 180.0;
constexpr double kappa_r = 0.02;

MohrCoulombParameters softening_params()
{
  MohrCoulombParameters p;
  p.youngs_modulus           = 30e6;
  p.poisson_ratio            = 0.3;
  p.friction_angle           = phi_p;
  p.dilatancy_angle          = phi_p; // associated: psi follows phi
  p.cohesion                 = 0.0;
  p.residual_friction_angle  = phi_r;
  p.softening_plastic_strain = kappa_r;
  return p;
}

// The softening law of the header, written out independently [rad].
double law(const double kappa)
{
  const double w = std::max(0.0, 1.0 - kappa / kappa_r);
  return std::atan(std::tan(phi_r) + w * (std::tan(phi_p) - std::tan(phi_r)));
}

// Mobilised friction angle of a cohesionless effective stress (tension
// positive): asin((s1 - s3) / -(s1 + s3)) over the ordered principal values.
double mobilised(const Stress3 &s)
{
  const auto e = dealii::eigenvalues(s); // descending
  return std::asin((e[0] - e[2]) / -(e[0] + e[2]));
}

Stress3 isotropic(const double v)
{
  return v * dealii::unit_symmetric_tensor<3>();
}

// Isochoric plane shear (tension positive): eps_xx = -t, eps_yy = +t.
Strain3 shear(const double t)
{
  Strain3 e;
  e[0][0] = -t;
  e[1][1] = t;
  return e;
}

struct PathPoint
{
  double strain, kappa, phi_used, phi_mobilised;
  bool plastic;
};

// Drive a point from -100 kPa isotropic by `n` equal steps to shear(total),
// committing each; record per step the angle it used (before the commit),
// the mobilised angle and kappa after it.
std::vector<PathPoint> run_path(const double total, const unsigned int n)
{
  MohrCoulombPoint mp(softening_params());
  mp.set_initial_stress(isotropic(-100e3));
  std::vector<PathPoint> path;
  for (unsigned int k = 1; k <= n; ++k)
  {
    const double t           = total * k / n;
    const double phi_used    = mp.parameters().friction_angle;
    const MaterialResponse r = mp.trial(shear(t));
    EXPECT_TRUE(r.ok);
    const bool plastic = mp.last_region() != MohrCoulombRegion::elastic;
    mp.commit();
    const MaterialState st = mp.state();
    path.push_back(
        {t, st.plastic_multiplier, phi_used, mobilised(st.effective_stress), plastic});
  }
  return path;
}
} // namespace

// Every plastic step ends on the surface of the angle of its committed kappa
// (the law evaluated at the kappa before the step, to 1e-12 rad), the
// mobilised angle never rises once yielding began, and past kappa_r the
// point carries exactly the residual angle.
TEST(MohrCoulombSoftening, PlasticStatesLieOnTheLaggedSurface)
{
  const auto path     = run_path(0.05, 200);
  double kappa_before = 0.0, last_phi = pi;
  unsigned int plastic_steps = 0;
  for (const PathPoint &p : path)
  {
    EXPECT_NEAR(p.phi_used, law(kappa_before), 1e-12) << "strain " << p.strain;
    if (p.plastic)
    {
      ++plastic_steps;
      EXPECT_NEAR(p.phi_mobilised, p.phi_used, 1e-9) << "strain " << p.strain;
      EXPECT_LE(p.phi_mobilised, last_phi + 1e-12) << "strain " << p.strain;
      last_phi = p.phi_mobilised;
      EXPECT_GT(p.kappa, kappa_before);
    }
    else
      EXPECT_DOUBLE_EQ(p.kappa, kappa_before);
    kappa_before = p.kappa;
  }
  EXPECT_GT(plastic_steps, 150u);
  ASSERT_GT(path.back().kappa, 1.5 * kappa_r); // the path goes well past kappa_r
  EXPECT_NEAR(path.back().phi_mobilised, phi_r, 1e-9);
  // the first plastic step is on the peak surface
  const auto first = std::find_if(
      path.begin(), path.end(), [](const PathPoint &p) { return p.plastic; });
  ASSERT_NE(first, path.end());
  EXPECT_NEAR(first->phi_mobilised, phi_p, 1e-9);
}

// The lag is a first-order error: halving the step halves the difference of
// the mobilised angle at a strain inside the softening range (ratio of
// successive differences 2 within 25 %, Richardson).
TEST(MohrCoulombSoftening, LaggedSofteningConvergesToFirstOrder)
{
  const double total = 0.012; // mid-softening for this point (checked below)
  std::array<double, 4> phi{};
  for (unsigned int i = 0; i < phi.size(); ++i)
  {
    const auto path = run_path(total, 25u << i);
    phi[i]          = path.back().phi_mobilised;
    EXPECT_GT(path.back().kappa, 0.2 * kappa_r);
    EXPECT_LT(path.back().kappa, 0.8 * kappa_r);
  }
  const double d0 = phi[0] - phi[1], d1 = phi[1] - phi[2], d2 = phi[2] - phi[3];
  ASSERT_GT(std::abs(d1), 1e-6); // a lag that matters
  EXPECT_NEAR(d0 / d1, 2.0, 0.5);
  EXPECT_NEAR(d1 / d2, 2.0, 0.5);
}

// A saved and reloaded point continues on the same softened surface (the
// next trial's stress to 1e-9 relative), and a strength reduction F acts on
// the softened angle: tan(phi_used) = tan(phi(kappa)) / F.
TEST(MohrCoulombSoftening, SaveLoadAndStrengthReductionKeepTheSoftenedSurface)
{
  MohrCoulombPoint a(softening_params());
  a.set_initial_stress(isotropic(-100e3));
  for (unsigned int k = 1; k <= 40; ++k)
  {
    a.trial(shear(2e-4 * k));
    a.commit();
  }
  const double kappa = a.state().plastic_multiplier;
  ASSERT_GT(kappa, 0.0);
  ASSERT_LT(kappa, kappa_r);
  EXPECT_NEAR(a.parameters().friction_angle, law(kappa), 1e-12);

  std::vector<double> data;
  a.save(data);
  MohrCoulombPoint b(softening_params());
  b.load(data);
  EXPECT_NEAR(b.parameters().friction_angle, law(kappa), 1e-12);
  const Stress3 sa = a.trial(shear(2e-4 * 41)).stress;
  const Stress3 sb = b.trial(shear(2e-4 * 41)).stress;
  EXPECT_LE((sa - sb).norm(), 1e-9 * sa.norm());

  const double F = 1.3;
  b.set_strength_reduction(F);
  EXPECT_NEAR(std::tan(b.parameters().friction_angle), std::tan(law(kappa)) / F, 1e-12);
  EXPECT_LE(b.parameters().dilatancy_angle, b.parameters().friction_angle);
}

// Without softening entries the point is the perfectly plastic one: the same
// path gives a constant mobilised angle once yielding.
TEST(MohrCoulombSoftening, NoSofteningKeepsThePeakAngle)
{
  MohrCoulombParameters p    = softening_params();
  p.residual_friction_angle  = 0.0;
  p.softening_plastic_strain = 0.0;
  MohrCoulombPoint mp(p);
  mp.set_initial_stress(isotropic(-100e3));
  for (unsigned int k = 1; k <= 200; ++k)
  {
    mp.trial(shear(0.05 * k / 200));
    mp.commit();
  }
  EXPECT_NEAR(mobilised(mp.state().effective_stress), phi_p, 1e-9);
  EXPECT_DOUBLE_EQ(mp.parameters().friction_angle, phi_p);
}

// Bad softening entries are refused, naming the entry and the range.
TEST(MohrCoulombSoftening, BadEntriesAreRefused)
{
  auto message = [](MaterialParameters m)
  {
    try
    {
      m.validate();
    }
    catch (const std::invalid_argument &e)
    {
      return std::string(e.what());
    }
    return std::string();
  };
  MaterialParameters m;
  m.friction_angle           = 38.0;
  m.dilatancy_angle          = 38.0;
  m.residual_friction_angle  = 40.0; // above the peak
  m.softening_plastic_strain = 0.02;
  EXPECT_NE(message(m).find("Material/Residual friction angle = 40"), std::string::npos)
      << message(m);
  m.residual_friction_angle  = 34.0;
  m.softening_plastic_strain = 0.0; // residual angle without a softening strain
  EXPECT_NE(message(m).find("Material/Softening plastic strain"), std::string::npos)
      << message(m);
  m.softening_plastic_strain = 0.02;
  EXPECT_EQ(message(m), "");
  MohrCoulombParameters p   = softening_params();
  p.residual_friction_angle = 0.5 * pi; // above phi
  EXPECT_THROW(MohrCoulombPoint{p}, std::invalid_argument);
}
