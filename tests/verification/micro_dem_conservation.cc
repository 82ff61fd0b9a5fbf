// Conservation laws of the integrator on a generated contact network
// (frictionless, undamped, fixed cell, random velocities):
// - linear momentum: pair forces are equal and opposite, so sum m v is
//   constant to round-off (1e-12 of sum m |v|);
// - energy: kinetic + elastic energy has no secular drift. Leapfrog conserves
//   a shadow energy within O((omega dt)^2) of the true one (Hairer, Lubich &
//   Wanner 2003, ch. IX), with dt = 0.05 sqrt(m/k) here that is ~ 3e-3; the
//   drift bound is on the mean energy of the first and the last 1000 steps of
//   20000 (contacts open and close in between): |dE|/E < 1e-3.
#include "verification/micro_dem_helpers.h"

#include <cmath>
#include <gtest/gtest.h>
#include <random>

using namespace micro;

TEST(Conservation, MomentumAndEnergyWithoutDamping)
{
  DryCell cell  = dem_test::conservative_cell(300, 7, 5);
  const Vec3 P0 = cell.momentum();
  double mv     = 0.0;
  for (const auto &s : cell.spheres())
    mv += s.v.norm() / s.inv_mass;
  double e_first = 0.0, e_last = 0.0;
  const int n = 20000, w = 1000;
  for (int k = 0; k < n; ++k)
  {
    cell.step(1);
    if (k < w || k >= n - w)
    {
      // leapfrog: mean of the half-step kinetic energies around the positions
      const double ke0 = cell.kinetic_energy();
      const double e   = cell.pair_energy();
      (k < w ? e_first : e_last) += e + ke0;
    }
  }
  EXPECT_LT((cell.momentum() - P0).norm(), 1e-12 * mv);
  e_first /= w;
  e_last /= w;
  EXPECT_LT(std::abs(e_last - e_first) / e_first, 1e-3)
      << "first " << e_first << " J, last " << e_last << " J";
}
