// The wall box (micro/walls.h): rigid frictionless walls as a body effect.
// - one sphere pressed between two walls by an overlap u on each side: each
//   wall force is kn u with kn = E r (the documented wall stiffness), to
//   round-off; the wall stress is that force over the wall area;
// - a generated packing under the isotropic wall-stress servo reaches the
//   target on every axis (1 %) and static equilibrium;
// - at equilibrium, the wall stress equals the Love-Weber stress of all the
//   forces including the wall contacts over the box volume (a conservation
//   identity: the sum over spheres of (resultant force) (x) x vanishes),
//   within 2 % while the unbalanced force ratio is below 1e-3 (the residual is
//   of the order of the unbalanced forces; 1e-4 measured);
// - core_porosity on a simple cubic lattice of touching spheres (diameter a,
//   pitch a) whose core spans whole lattice cells equals 1 - pi/6 (the
//   lattice's porosity, exact) to 2e-3 at a sample spacing a/40 (the sampling
//   error is ~(spacing/r)^2 = 2.5e-3 at most, measured < 1e-3), and the core
//   of a box with an empty layer along its walls excludes that layer.
#include "micro/walls.h"
#include "verification/micro_dem_helpers.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace micro;

TEST(Walls, SpherePressedBetweenTwoWalls)
{
  const double r = 1e-3, u = 1e-6, E = 1e8;
  Packing p;
  p.h = 10.0 * r * Mat3::Identity();
  p.position.push_back(Vec3::Constant(5.0 * r));
  p.radius.push_back(r);
  Walls::Params w;
  w.enabled               = true;
  w.modulus               = E;
  w.lo                    = Vec3(5.0 * r - (r - u), 2.0 * r, 2.0 * r);
  w.hi                    = Vec3(5.0 * r + (r - u), 8.0 * r, 8.0 * r);
  w.max_length            = Vec3::Constant(9.0 * r);
  LinearContact::Params c = dem_test::contact();
  DryWallCell cell(p, {c}, {w, dem_test::damping()}, dem_test::cell_parameters());
  cell.step(1);
  const Walls::Params &s = std::get<Walls::Params>(cell.body_params());
  EXPECT_NEAR(s.force_lo[0], E * r * u, 1e-12 * E * r * u);
  EXPECT_NEAR(s.force_hi[0], E * r * u, 1e-12 * E * r * u);
  EXPECT_EQ(s.force_lo[1], 0.0);
  EXPECT_EQ(s.contacts, 2u);
  const double area = 36.0 * r * r;
  EXPECT_NEAR(s.stress(0), E * r * u / area, 1e-12 * E * r * u / area);
  // symmetric: no net force, the sphere stays put
  EXPECT_NEAR(cell.spheres()[0].x[0], 5.0 * r, 1e-15);
}

TEST(Walls, IsotropicServoReachesTargetAndStressIdentity)
{
  const Packing periodic = dem_test::small_packing(300);
  const WallBox box      = make_wall_box(periodic, 1.3, 4e-3);
  Walls::Params w        = box.walls;
  const double target    = 20e3;
  w.modulus              = dem_test::contact().youngs_modulus;
  for (int k = 0; k < 3; ++k)
  {
    w.stress_controlled[k] = true;
    w.target_stress[k]     = target;
  }
  DryWallCell cell(box.packing,
                   {dem_test::contact()},
                   {w, dem_test::damping()},
                   dem_test::cell_parameters());
  std::get<Walls::Params>(cell.body_params()).max_strain_rate = 1e-4 / cell.time_step();
  const Vec3 ref                                              = w.lengths();
  WallMeasure m;
  std::uint64_t n = 0;
  for (; n < 400000; n += 200)
  {
    cell.step(200);
    m          = wall_measure(cell, ref);
    double err = 0;
    for (int k = 0; k < 3; ++k)
      err = std::max(err, std::abs(m.stress(k, k) - target) / target);
    if (err < 0.01 && cell.measure().unbalanced < 1e-3)
      break;
  }
  ASSERT_LT(n, 400000u) << "servo did not converge";
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(m.stress(k, k), target, 0.01 * target);
  EXPECT_GT(m.wall_contacts, 0u);
  EXPECT_LT(m.identity_residual, 0.02)
      << "wall " << m.stress.diagonal().transpose() << " LW "
      << (m.internal + m.boundary).diagonal().transpose();
  std::printf("steps %llu, identity residual %.3g, porosity %.3f\n",
              static_cast<unsigned long long>(n),
              m.identity_residual,
              m.porosity);
}

TEST(Walls, CorePorosityOfASimpleCubicLattice)
{
  const double a = 1e-4;
  const int m    = 6;
  Packing p;
  p.h = m * a * Mat3::Identity();
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j)
      for (int k = 0; k < m; ++k)
      {
        p.position.push_back(a * Vec3(i + 0.5, j + 0.5, k + 0.5));
        p.radius.push_back(0.5 * a);
      }
  const Vec3 lo = Vec3::Zero(), hi = Vec3::Constant(m * a);
  const double exact = 1.0 - M_PI / 6.0;
  // core = the inner 4 x 4 x 4 lattice cells; and the whole box (inset 0)
  EXPECT_NEAR(core_porosity(p, lo, hi, a, a / 40), exact, 2e-3);
  EXPECT_NEAR(core_porosity(p, lo, hi, 0.0, a / 40), exact, 2e-3);
  // an empty layer of width a along every wall: the box is looser, its core is not
  const Vec3 lo2 = lo - Vec3::Constant(a), hi2 = hi + Vec3::Constant(a);
  const double box = 1.0 - (1.0 - exact) * std::pow(m / (m + 2.0), 3);
  EXPECT_NEAR(core_porosity(p, lo2, hi2, 0.0, a / 40), box, 2e-3);
  EXPECT_NEAR(core_porosity(p, lo2, hi2, 2 * a, a / 40), exact, 2e-3);
  EXPECT_THROW(core_porosity(p, lo, hi, 3 * a, a / 40), std::invalid_argument);
  EXPECT_THROW(core_porosity(p, lo, hi, a, 0.0), std::invalid_argument);
}
