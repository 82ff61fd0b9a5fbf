// 10^6 steps with bounded energy drift (issue 19). Guards against a slow
// secular energy gain or loss of the integrator over long runs (a rebuild,
// re-map or contact opening/closing that injects energy, an accumulating
// round-off in positions or springs) that the 2 x 10^4-step check of
// verification/micro_dem_conservation is too short to see.
// Setting: a 30-sphere dense packing (D50 1 mm, ratio 2, 50 kPa), frictionless,
// undamped, fixed cell, random velocities (1 mm/s) and spins (1 rad/s):
// contacts open and close throughout. dt = 0.05 sqrt(m/k).
// Quantity: kinetic + elastic energy, averaged over each block of 10^4
// steps. Reference: the first block. Tolerance: 3e-3 relative, for every
// block up to 10^6 steps and for the drift of a least-squares line through
// the block means over the whole run: leapfrog conserves a shadow energy
// within O((omega dt)^2) ~ 3e-3 of the true one with no secular drift
// (Hairer, Lubich & Wanner 2003, ch. IX). Measured (Dec 19 2026): blocks
// within 9.6e-4 of the first, least-squares drift 1.5e-3 over the run (the
// means wander as contacts open and close). Also linear momentum to 1e-11 of sum m |v| at
// the end.
#include "micro/dry.h"
#include "verification/micro_dem_helpers.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <gtest/gtest.h>
#include <random>
#include <vector>

using namespace micro;

TEST(LongRun, EnergyBoundedOverAMillionSteps)
{
  DryCell cell  = dem_test::conservative_cell(30, 11, 3);
  const Vec3 P0 = cell.momentum();
  double mv     = 0.0;
  for (const auto &s : cell.spheres())
    mv += s.v.norm() / s.inv_mass;
  const int block = 10000, blocks = 100;
  double e_first = 0.0, worst = 0.0;
  std::vector<double> means;
  for (int b = 0; b < blocks; ++b)
  {
    double e = 0.0;
    for (int k = 0; k < block; ++k)
    {
      cell.step(1);
      e += cell.kinetic_energy() + cell.pair_energy();
    }
    e /= block;
    means.push_back(e);
    ASSERT_TRUE(std::isfinite(e)) << "block " << b;
    if (std::getenv("ENERGY_TRACE"))
      std::printf("block %d %.10g\n", b, e);
    if (b == 0)
      e_first = e;
    else
      worst = std::max(worst, std::abs(e - e_first) / e_first);
  }
  std::printf(
      "%d steps, %llu rebuilds: largest block-mean energy change %.3g of %.4g J\n",
      block * blocks,
      static_cast<unsigned long long>(cell.rebuilds()),
      worst,
      e_first);
  // least-squares slope of the block means, times the run's length
  const double n = means.size(), xm = 0.5 * (n - 1);
  double sxy = 0.0, sxx = 0.0, ym = 0.0;
  for (const double e : means)
    ym += e / n;
  for (std::size_t b = 0; b < means.size(); ++b)
  {
    sxy += (b - xm) * (means[b] - ym);
    sxx += (b - xm) * (b - xm);
  }
  const double drift = std::abs(sxy / sxx * (n - 1)) / e_first;
  std::printf("least-squares drift over the run %.3g\n", drift);
  EXPECT_LT(worst, 3e-3);
  EXPECT_LT(drift, 3e-3);
  EXPECT_GT(cell.rebuilds(), 0u) << "no contact changes: a weak test";
  EXPECT_LT((cell.momentum() - P0).norm(), 1e-11 * mv);
}
