// Two-sphere contact mechanics of the dry scene (micro/contact.h) against
// closed forms of the linear spring-dashpot-free contact (docs/physics.md §1):
// - normal impact, no damping: contact duration pi sqrt(m*/kn) (half period of
//   the reduced-mass oscillator) and restitution coefficient 1;
// - sliding: once the tangential spring saturates, |f_t| = mu f_n exactly;
// - objectivity: a rigid rotation of a loaded pair rotates its force and
//   leaves the magnitudes unchanged.
#include "micro/dry.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace micro;

namespace
{
Packing two_spheres(double r, double side, const Vec3 &x1, const Vec3 &x2)
{
  Packing p;
  p.h        = Mat3::Identity() * side;
  p.radius   = {r, r};
  p.position = {x1, x2};
  return p;
}
} // namespace

// Reference: linear spring, reduced mass m* = m/2 for equal spheres, the
// overlap is a half sine of period 2 pi sqrt(m*/kn); energy is conserved so
// the rebound speed equals the impact speed. Tolerances: duration to 1e-4
// relative (contact start/end interpolated within a step of dt = 1e-3 of the
// critical step), restitution to 1e-6 (leapfrog on a piecewise-linear force).
TEST(TwoSphereImpact, DurationAndRestitution)
{
  const double r = 1e-3, side = 20e-3, rho = 2500.0, E = 1e8, v0 = 0.01;
  Packing p = two_spheres(r, side, Vec3(8e-3, 10e-3, 10e-3), Vec3(10.2e-3, 10e-3, 10e-3));
  p.velocity = {Vec3(0, 0, 0), Vec3(-v0, 0, 0)};
  CellParameters cp;
  cp.density = rho;
  cp.safety  = 1e-3;
  cp.skin    = 0.5e-3;
  LinearContact::Params c;
  c.youngs_modulus = E;
  c.friction       = 0.5;
  LocalDamping::Params d;
  d.coefficient = 0.0;
  DryCell cell(p, {c}, {d}, cp);
  const double m     = rho * 4.0 / 3.0 * M_PI * r * r * r;
  const double kn    = 2.0 * E * r * r / (2 * r);
  const double t_ref = M_PI * std::sqrt(0.5 * m / kn);
  const double dt    = cell.time_step();
  double t_start = -1, t_end = -1, prev_gap = 1;
  for (int k = 0; k < 10000000 && t_end < 0; ++k)
  {
    const double t0 = cell.time();
    const auto g    = cell.geometry(cell.pairs().at(0));
    if (prev_gap > 0 && g.gap <= 0)
      t_start = t0 - dt * g.gap / (g.gap - prev_gap);
    if (prev_gap <= 0 && g.gap > 0 && t_start >= 0)
      t_end = t0 - dt * g.gap / (g.gap - prev_gap);
    prev_gap = g.gap;
    cell.step(1);
  }
  ASSERT_GT(t_end, 0.0);
  EXPECT_NEAR((t_end - t_start) / t_ref, 1.0, 1e-4);
  cell.step(10);
  // equal masses: the velocities are exchanged, separation speed = v0
  const Packing after = cell.packing();
  const double e      = (after.velocity[1] - after.velocity[0]).x() / v0;
  EXPECT_NEAR(e, 1.0, 1e-6);
  EXPECT_NEAR(after.velocity[0].x(), -v0, 1e-6 * v0);
  EXPECT_NEAR(after.velocity[1].x(), 0.0, 1e-6 * v0);
}

// Reference: Coulomb's law. A pair with a fixed overlap is sheared at a
// constant tangential relative velocity: the tangential force grows as
// ks vt t (stick, checked to 1e-12 relative) until it saturates, after which
// it stays at exactly mu f_n (to 1e-12 relative) and opposes the motion.
TEST(Sliding, CoulombForce)
{
  LinearContact::Params c;
  c.youngs_modulus  = 1e8;
  c.friction        = 0.3;
  c.stiffness_ratio = 0.4;
  const double r = 1e-3, overlap = 1e-6, vt = 1e-3, dt = 1e-7;
  const double kn = 2.0 * c.youngs_modulus * r * r / (2 * r), ks = 0.4 * kn;
  PairGeometry g;
  g.distance = 2 * r - overlap;
  g.normal   = Vec3(1, 0, 0);
  g.branch   = g.normal * g.distance;
  g.r1 = g.r2 = r;
  g.gap       = -overlap;
  g.a1 = g.a2 = r - 0.5 * overlap;
  g.w1 = g.w2 = Vec3::Zero();
  g.v_rel     = Vec3(0, vt, 0);
  g.dt        = dt;
  LinearContact::State s;
  const double fn = kn * overlap;
  bool slid       = false;
  for (int k = 1; k <= 20000; ++k)
  {
    Vec3 f = Vec3::Zero();
    LinearContact::apply(c, g, s, f);
    EXPECT_NEAR(f.x(), fn, 1e-12 * fn);
    const double stick = ks * vt * dt * k;
    if (stick < c.friction * fn)
      EXPECT_NEAR(-f.y(), stick, 1e-12 * stick);
    else
    {
      slid = true;
      EXPECT_NEAR(-f.y(), c.friction * fn, 1e-12 * fn);
    }
  }
  EXPECT_TRUE(slid);
}

// Identity: rotate a loaded pair rigidly (positions and the tangential
// spring's plane): the force must rotate with it; magnitudes to 1e-9.
TEST(Contact, ObjectiveUnderRigidRotation)
{
  LinearContact::Params c;
  c.youngs_modulus  = 1e8;
  c.friction        = 10.0; // stick
  c.stiffness_ratio = 0.5;
  const double r = 1e-3, dt = 1e-7, omega = 50.0; // [rad/s] rigid spin of the pair
  LinearContact::State s;
  s.spring = Vec3(0, 2e-7, 0);
  // pair along x, overlap 1e-6, rotating about z at omega: positions rotate,
  // both spheres spin at omega, v_rel at the contact point is zero.
  double fnorm0 = -1, ftan0 = -1;
  for (int k = 0; k < 20000; ++k)
  {
    const double a = omega * dt * k;
    PairGeometry g;
    g.distance = 2 * r - 1e-6;
    g.normal   = Vec3(std::cos(a), std::sin(a), 0);
    g.branch   = g.normal * g.distance;
    g.r1 = g.r2 = r;
    g.gap       = g.distance - 2 * r;
    g.a1 = g.a2 = r + 0.5 * g.gap;
    g.w1 = g.w2 = Vec3(0, 0, omega);
    g.v_rel     = Vec3::Zero();
    g.dt        = dt;
    Vec3 f      = Vec3::Zero();
    LinearContact::apply(c, g, s, f);
    const double fn = f.dot(g.normal);
    const double ft = (f - fn * g.normal).norm();
    if (k == 0)
    {
      fnorm0 = fn;
      ftan0  = ft;
      // the spring lies along e_y, perpendicular to n = e_x
      EXPECT_NEAR(f.y() / ft, -1.0, 1e-12);
    }
    EXPECT_NEAR(fn, fnorm0, 1e-9 * fnorm0);
    EXPECT_NEAR(ft, ftan0, 1e-9 * ftan0);
    if (k == 19999)
    {
      // after rotation by a, the tangential force points along -e_theta
      const Vec3 et(-std::sin(a), std::cos(a), 0);
      EXPECT_NEAR((f - fn * g.normal).dot(et) / ft, -1.0, 1e-6);
    }
  }
}
