// Simple shear to gamma = 5 with many cell re-maps (issue 19; extends
// micro_dem_large_shear, gamma 2.5, to twice the strain; 6 s at -O3). Guards against a
// re-map that is not an identity (a jump of the stress, a lost or duplicated contact, a
// tangential spring reset, a sphere mapped to the wrong image) and against a slow
// degradation of the cell (drift of the held stresses, a blow-up) over a long shear.
// Setting: the same 300-sphere packing, sigma_yy = sigma_zz = 50 kPa held by the
// servo, L_xy with 2.5e-5 shear per step (inertial number ~5e-3), 2 x 10^5
// steps. Checks, references and tolerances as in micro_dem_large_shear:
// - at least 4 re-maps (skew > 0.75 re-maps roughly every gamma ~ 1) and
//   gamma = 5 reached (1e-9);
// - no jump at a re-map: the stress change over the 50 steps around each
//   re-map is at most 3 x the largest change over any other 50 steps (re-maps
//   are exact identities, verification/micro_dem_periodic; the factor 3
//   allows a stress drop of an avalanche that happens to coincide);
// - the held components: mean error < 3 %, worst < 10 %, q/p in [0.2, 1.5]
//   after gamma = 0.3 (the bounds of micro_dem_large_shear, which states
//   their reasons);
// - the late half (gamma 2.5 .. 5) is not worse than the early half: its
//   mean held-stress error is below 2 x that of gamma 0.3 .. 2.5 (a
//   degradation with strain would grow it).
#include "verification/micro_dem_helpers.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace micro;

TEST(ShearToFive, RemapsStayStableToGammaFive)
{
  const Packing p = dem_test::small_packing(300);
  DryCell cell(
      p, {dem_test::contact()}, {dem_test::damping()}, dem_test::cell_parameters());
  BoundaryControl ctl;
  ctl.max_strain_rate = 1e-4 / cell.time_step();
  for (int k : {1, 2})
  {
    ctl.stress_controlled[k][k] = true;
    ctl.target_stress(k, k)     = 50e3;
  }
  const double per_step       = 2.5e-5; // shear strain per step (I ~ 5e-3)
  ctl.velocity_gradient(0, 1) = per_step / cell.time_step();
  cell.set_control(ctl);
  const int block       = 50;
  const int n           = static_cast<int>(5.0 / per_step) / block;
  Mat3 prev             = Mat3::Zero();
  double max_jump_remap = 0.0, max_jump_other = 0.0, worst_hold = 0.0, mean_hold = 0.0;
  int n_hold = 0, n_early = 0, n_late = 0;
  double early = 0, late = 0;
  double qp_min = 1e9, qp_max = 0.0;
  std::uint64_t remaps = 0;
  for (int b = 0; b < n; ++b)
  {
    cell.step(block);
    const CellMeasure &m = cell.measure();
    ASSERT_TRUE(m.stress.allFinite());
    const double gamma = -2.0 * m.strain(0, 1);
    if (b > 0 && gamma > 0.3)
    {
      const double jump = (m.stress - prev).norm();
      if (cell.remaps() != remaps)
        max_jump_remap = std::max(max_jump_remap, jump);
      else
        max_jump_other = std::max(max_jump_other, jump);
      worst_hold = std::max(worst_hold, std::abs(m.stress(1, 1) - 50e3) / 50e3);
      worst_hold = std::max(worst_hold, std::abs(m.stress(2, 2) - 50e3) / 50e3);
      mean_hold += 0.5 *
                   (std::abs(m.stress(1, 1) - 50e3) + std::abs(m.stress(2, 2) - 50e3)) /
                   50e3;
      ++n_hold;
      const double e =
          0.5 * (std::abs(m.stress(1, 1) - 50e3) + std::abs(m.stress(2, 2) - 50e3)) /
          50e3;
      (gamma < 2.5 ? early : late) += e;
      ++(gamma < 2.5 ? n_early : n_late);
      qp_min = std::min(qp_min, m.inv.q / m.inv.p);
      qp_max = std::max(qp_max, m.inv.q / m.inv.p);
    }
    remaps = cell.remaps();
    prev   = m.stress;
  }
  EXPECT_NEAR(-2.0 * cell.measure().strain(0, 1), 5.0, 1e-9);
  EXPECT_GE(cell.remaps(), 4u);
  EXPECT_LE(max_jump_remap, 3.0 * max_jump_other);
  EXPECT_LT(worst_hold, 0.10);
  EXPECT_LT(mean_hold / n_hold, 0.03);
  EXPECT_LT(late / n_late, 2.0 * early / n_early);
  EXPECT_GT(qp_min, 0.2);
  EXPECT_LT(qp_max, 1.5);
  std::printf(
      "remaps %llu, q/p in [%.3f, %.3f], worst held-stress error %.3f, mean %.4f "
      "(gamma < 2.5: %.4f, > 2.5: %.4f), largest 50-step stress change at a re-map "
      "%.4g Pa, elsewhere %.4g Pa\n",
      static_cast<unsigned long long>(cell.remaps()),
      qp_min,
      qp_max,
      worst_hold,
      mean_hold / n_hold,
      early / n_early,
      late / n_late,
      max_jump_remap,
      max_jump_other);
}
