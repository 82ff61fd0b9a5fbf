// A packing that starts with overlaps of a few % of the radius relaxes without
// an energy blow-up (issue 19). Guards against a contact law or integrator
// that turns a deep initial overlap into more kinetic energy than the overlap
// stored (spheres shot out of an overlap, a force that does not derive from
// the stored energy 1/2 kn d^2, a time step too long for the compressed
// network), and against a relaxation that never settles.
// Setting: the 100-sphere packing of the tests (D50 1 mm, ratio 2, 50 kPa)
// with every radius grown by 2.5 %: the contacts overlap by up to several % of the
// smaller radius (asserted in [3 %, 10 %): deep, but inside what the cell
// accepts), fixed cell, friction 0.5, local damping 0.2, dt = 0.2
// sqrt(m/kn), 20000 steps.
// Quantity and reference: the kinetic energy at every 10th step against the
// elastic energy stored at the start, E0 = sum 1/2 kn d^2 (no initial
// motion). Energy balance: KE + E_el <= E0 (damping and sliding dissipate),
// so KE <= E0 x 1.05: the measured kinetic energy of leapfrog's half-step
// velocities exceeds the conserved one by at most 1 / (1 - (omega dt /
// 2)^2), 1.02 at omega dt = 0.2 sqrt(2) x 1.3 (the packing's highest mode,
// stability/micro_dem_time_step_limit); also KE + E_el <= 1.05 E0 at every
// check. Relaxed: at the end the unbalanced force ratio is below 0.02 (the
// generation tolerance of the packing) and the kinetic energy below 1e-3 E0.
// Conservative variant (the sharp check: damping hides a force 1.5 x too
// strong, measured): the same overlapping packing frictionless, undamped,
// dt = 0.05 sqrt(m/kn), 20000 steps: KE + E_el stays within 1/2 omega dt of
// E0 at every 10th step. That bound is the first-order offset of leapfrog's
// measured energy (kinetic energy of the half-step velocities against the
// potential at the full step: |dE| <= dt |F.v| / 2 <= omega dt E / 2), with
// omega = 2 / (0.95 sqrt(m/kn)) the highest mode of this packing
// (instability at 0.95 sqrt(m/kn), stability/micro_dem_time_step_limit):
// 0.053. The overlap energy must turn into motion (asserted: KE > 10 % E0).
#include "verification/micro_dem_helpers.h"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>

using namespace micro;

namespace
{
Packing overlapping()
{
  Packing p = dem_test::small_packing(100);
  for (double &r : p.radius)
    r *= 1.025;
  p.velocity.assign(p.size(), Vec3::Zero()); // start at rest: E0 is all the energy
  p.spin.assign(p.size(), Vec3::Zero());
  return p;
}
} // namespace

TEST(InitialOverlaps, RelaxWithoutEnergyBlowUp)
{
  const Packing p = overlapping();
  DryCell cell(
      p, {dem_test::contact()}, {dem_test::damping()}, dem_test::cell_parameters());
  double deepest = 0;
  for (const auto &e : cell.pairs())
  {
    const PairGeometry g = cell.geometry(e);
    deepest              = std::max(deepest, -g.gap / std::min(g.r1, g.r2));
  }
  ASSERT_GT(deepest, 0.03) << "set-up: overlaps of a few % of the radius";
  ASSERT_LT(deepest, 0.10);
  const double e0 = cell.pair_energy();
  ASSERT_EQ(cell.kinetic_energy(), 0.0);
  double ke_max = 0, total_max = 0;
  for (int k = 0; k < 2000; ++k)
  {
    cell.step(10);
    const double ke = cell.kinetic_energy();
    ASSERT_TRUE(std::isfinite(ke)) << "step " << 10 * (k + 1);
    ke_max    = std::max(ke_max, ke);
    total_max = std::max(total_max, ke + cell.pair_energy());
  }
  const CellMeasure &m = cell.measure();
  EXPECT_LE(ke_max, 1.05 * e0);
  EXPECT_LE(total_max, 1.05 * e0);
  EXPECT_LT(m.unbalanced, 0.02);
  EXPECT_LT(m.kinetic_energy, 1e-3 * e0);
  EXPECT_TRUE(m.stress.allFinite());
  std::printf("deepest overlap %.3f R_min, stored %.4g J; kinetic energy peaked at %.3g "
              "E0, KE + E_el at %.4f E0; after 20000 steps KE %.2g E0, unbalanced %.3g, "
              "p %.4g kPa\n",
              deepest,
              e0,
              ke_max / e0,
              total_max / e0,
              m.kinetic_energy / e0,
              m.unbalanced,
              m.inv.p / 1e3);
}

TEST(InitialOverlaps, ConservativeCellKeepsTheStoredEnergy)
{
  LinearContact::Params c = dem_test::contact();
  c.friction              = 0.0;
  CellParameters cp       = dem_test::cell_parameters();
  cp.safety               = 0.05;
  DryCell cell(overlapping(), {c}, {LocalDamping::Params{0.0}}, cp);
  const double e0 = cell.pair_energy();
  double worst = 0, ke_max = 0;
  for (int k = 0; k < 2000; ++k)
  {
    cell.step(10);
    const double ke = cell.kinetic_energy();
    ASSERT_TRUE(std::isfinite(ke));
    ke_max = std::max(ke_max, ke);
    worst  = std::max(worst, std::abs(ke + cell.pair_energy() - e0) / e0);
  }
  const double omega_dt = 2.0 / 0.95 * cp.safety;
  EXPECT_LT(worst, 0.5 * omega_dt);
  EXPECT_GT(ke_max, 0.1 * e0);
  std::printf("undamped, frictionless: KE up to %.3f E0, KE + E_el within %.2g of E0\n",
              ke_max / e0,
              worst);
}
