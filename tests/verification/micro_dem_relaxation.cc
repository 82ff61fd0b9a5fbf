// FIRE relaxation (Cell::relax_fire, micro/relaxation.h) against the
// damped relaxation (Cell::run_until with local damping alone).
//
// A 150-sphere packing brought to 50 kPa by the stress servo and relaxed is
// sheared by an increment (eps_xy = 1e-3, eps_yy = -5e-4, at the rate of
// inertial number 1e-3, as coupling::impose_and_relax) and relaxed under
// L = 0 to an unbalanced force ratio of 1e-5 both ways from the same state.
//   Frictionless (mu = 0): the static state is a local minimum of the elastic
//   energy; both relaxations start in the same basin and must reach the same
//   minimum: |sigma_fire - sigma_damp|_F <= 1e-3 |sigma_imp - sigma_damp|_F
//   (sigma_imp: the stress at the end of the imposition, so the bound is a
//   fraction of what the relaxation does; the damped relaxation stopped
//   after 25 steps violates it, checked). Observed: 9e-6.
//   Frictional (mu = 0.5): the state depends on the path (sliding during the
//   imposition and the relaxation), so there is no unique equilibrium to
//   compare with. Reference: the quasi-static limit, the same increment 4x
//   slower, damped to 1e-7. Both relaxations must end nearer to it than the
//   unrelaxed cell (observed on this cell: damped 0.15, FIRE 0.22, unrelaxed
//   0.36 of the step's stress change; on the footing cells FIRE is the nearer
//   one, benchmarks/trial_cost.cc and docs/performance.md).
// Both need the unbalanced ratio below the tolerance at the end, and FIRE must
// get there in fewer steps (what it is for; step counts are deterministic).
// Determinism: two FIRE relaxations of copies agree bit for bit, with a fixed
// and with an adaptive time step, and the cell's time step is restored.
// Bad use (a moving or servoed boundary, a time step factor out of range or
// beyond the critical time step) throws.
#include "verification/micro_dem_helpers.h"

#include <cmath>
#include <gtest/gtest.h>
#include <micro/dry.h>

using namespace micro;

namespace
{
constexpr double tolerance = 1e-5;

struct Sheared
{
  DryCell cell;
  Mat3 start;   ///< relaxed stress before the increment [Pa]
  Mat3 imposed; ///< stress at the end of the imposition [Pa]
};

bool relaxed(const CellMeasure &m)
{
  return m.unbalanced < tolerance;
}

/// The packing at 50 kPa, relaxed under a fixed boundary.
DryCell prepared_cell(const double friction)
{
  static const Packing packing = dem_test::small_packing(150, 11);
  LinearContact::Params c      = dem_test::contact();
  c.friction                   = friction;
  DryCell cell(packing, {c}, {dem_test::damping()}, dem_test::cell_parameters());
  // to 50 kPa under the stress servo (the packing's springs are not kept)
  cell.set_control(BoundaryControl::isotropic(50e3, 1e-4 / cell.time_step()));
  cell.run_until([](const CellMeasure &m)
                 { return m.unbalanced < 1e-4 && std::abs(m.inv.p - 50e3) < 500.0; },
                 25,
                 400000);
  cell.set_control(BoundaryControl::strain_rate(Mat3::Zero()));
  cell.run_until(relaxed, 25, 400000);
  EXPECT_LT(cell.measure().unbalanced, tolerance);
  EXPECT_GT(cell.measure().inv.p, 20e3);
  return cell;
}

/// `prepared` sheared by eps_xy = 1e-3, eps_yy = -5e-4 at the rate of
/// inertial number I (as coupling::impose_and_relax: |D| = I / (d sqrt(rho /
/// p))), under L = 0 right after the imposition.
Sheared sheared(const DryCell &prepared, const double inertial)
{
  DryCell cell     = prepared;
  const Mat3 start = cell.measure().stress;
  Mat3 d_eps       = Mat3::Zero();
  d_eps(0, 1) = d_eps(1, 0) = 1e-3;
  d_eps(1, 1)               = -5e-4;
  const double rate =
      inertial / (cell.mean_diameter() *
                  std::sqrt(cell.parameters().density / cell.measure().inv.p));
  const auto n =
      static_cast<std::uint64_t>(std::ceil(d_eps.norm() / (rate * cell.time_step())));
  cell.set_control(
      BoundaryControl::strain_rate(d_eps / (static_cast<double>(n) * cell.time_step())));
  cell.step(n);
  cell.set_control(BoundaryControl::strain_rate(Mat3::Zero()));
  return {cell, start, cell.measure().stress};
}
} // namespace

TEST(FireRelaxation, FrictionlessSameEnergyMinimum)
{
  const Sheared s = sheared(prepared_cell(0.0), 1e-3);
  DryCell damped = s.cell, fire = s.cell, early = s.cell;
  const std::uint64_t n_damp = damped.run_until(relaxed, 25, 400000);
  const std::uint64_t n_fire = fire.relax_fire(relaxed, 25, 400000, FireParameters{});
  early.run_until([](const CellMeasure &) { return true; }, 25, 25);
  ASSERT_LT(damped.measure().unbalanced, tolerance);
  ASSERT_LT(fire.measure().unbalanced, tolerance);
  const Mat3 &ref        = damped.measure().stress;
  const double relaxing  = (s.imposed - ref).norm();
  const double err_fire  = (fire.measure().stress - ref).norm();
  const double err_early = (early.measure().stress - ref).norm();
  std::printf("frictionless: p %.4g Pa, the relaxation moves the stress by %.4g Pa; "
              "FIRE - damped %.4g Pa (%.3g of it), damped stopped after 25 steps "
              "%.4g Pa (%.3g); steps damped %llu, FIRE %llu\n",
              damped.measure().inv.p,
              relaxing,
              err_fire,
              err_fire / relaxing,
              err_early,
              err_early / relaxing,
              static_cast<unsigned long long>(n_damp),
              static_cast<unsigned long long>(n_fire));
  ASSERT_GT(relaxing, 1e-3 * ref.norm()) << "the relaxation must do something";
  EXPECT_LE(err_fire, 1e-3 * relaxing);
  EXPECT_GT(err_early, 1e-3 * relaxing) << "the bound must reject an early stop";
  EXPECT_LT(n_fire, n_damp);
}

TEST(FireRelaxation, FrictionalNearTheQuasiStaticLimit)
{
  const DryCell prepared = prepared_cell(0.5);
  // the quasi-static limit: 4x slower imposition, damped to 1e-7
  DryCell ref = sheared(prepared, 2.5e-4).cell;
  ref.run_until([](const CellMeasure &m) { return m.unbalanced < 1e-7; }, 25, 2000000);
  ASSERT_LT(ref.measure().unbalanced, 1e-7);
  const Sheared s   = sheared(prepared, 1e-3);
  const Mat3 &qs    = ref.measure().stress;
  const double step = (qs - s.start).norm();
  DryCell damped = s.cell, fire = s.cell;
  const std::uint64_t n_damp = damped.run_until(relaxed, 25, 400000);
  const std::uint64_t n_fire = fire.relax_fire(relaxed, 25, 400000, FireParameters{});
  ASSERT_LT(damped.measure().unbalanced, tolerance);
  ASSERT_LT(fire.measure().unbalanced, tolerance);
  const double err_damp  = (damped.measure().stress - qs).norm();
  const double err_fire  = (fire.measure().stress - qs).norm();
  const double err_early = (s.imposed - qs).norm();
  std::printf("frictional: p %.4g Pa, step |sigma_qs - sigma_0| %.4g Pa; from sigma_qs: "
              "damped %.4g Pa (%.3g of the step), FIRE %.4g Pa (%.3g), unrelaxed "
              "%.4g Pa (%.3g); steps damped %llu, FIRE %llu\n",
              qs.trace() / 3.0,
              step,
              err_damp,
              err_damp / step,
              err_fire,
              err_fire / step,
              err_early,
              err_early / step,
              static_cast<unsigned long long>(n_damp),
              static_cast<unsigned long long>(n_fire));
  // each relaxation brings the stress nearer to the limit than the
  // imposition left it (a relaxation that stops at once does not)
  EXPECT_LT(err_fire, err_early);
  EXPECT_LT(err_damp, err_early);
  EXPECT_LT(n_fire, n_damp);
}

TEST(FireRelaxation, DeterministicBitForBitAndTimeStepRestored)
{
  const Sheared s = sheared(prepared_cell(0.5), 1e-3);
  for (const double factor : {1.0, 2.0})
  {
    FireParameters fp;
    fp.max_time_step_factor = factor;
    DryCell a = s.cell, b = s.cell;
    const std::uint64_t na = a.relax_fire(relaxed, 25, 400000, fp);
    const std::uint64_t nb = b.relax_fire(relaxed, 25, 400000, fp);
    EXPECT_EQ(na, nb);
    EXPECT_EQ(a.time_step(), s.cell.time_step());
    for (int k = 0; k < 9; ++k)
      EXPECT_EQ(a.measure().stress(k), b.measure().stress(k));
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i)
      for (int k = 0; k < 3; ++k)
      {
        EXPECT_EQ(a.spheres()[i].x[k], b.spheres()[i].x[k]);
        EXPECT_EQ(a.spheres()[i].v[k], b.spheres()[i].v[k]);
        EXPECT_EQ(a.spheres()[i].w[k], b.spheres()[i].w[k]);
      }
    ASSERT_EQ(a.pairs().size(), b.pairs().size());
    for (std::size_t q = 0; q < a.pairs().size(); ++q)
      for (int k = 0; k < 3; ++k)
        EXPECT_EQ(std::get<0>(a.pairs()[q].state).spring[k],
                  std::get<0>(b.pairs()[q].state).spring[k]);
  }
}

TEST(FireRelaxation, RejectsAMovingBoundaryAndAnUnstableTimeStep)
{
  Sheared s      = sheared(prepared_cell(0.5), 1e-3);
  Mat3 L         = Mat3::Zero();
  L(0, 0)        = -1.0;
  DryCell moving = s.cell;
  moving.set_control(BoundaryControl::strain_rate(L));
  EXPECT_THROW(moving.relax_fire(relaxed, 25, 100, FireParameters{}),
               std::invalid_argument);
  DryCell servoed = s.cell;
  servoed.set_control(BoundaryControl::isotropic(50e3, 1.0));
  EXPECT_THROW(servoed.relax_fire(relaxed, 25, 100, FireParameters{}),
               std::invalid_argument);
  // the time step is 0.2 of the critical one: a factor 5 reaches it, 5.1 not
  // allowed by FireParameters::validate, and 6 x 0.2 > 1
  FireParameters fp;
  fp.max_time_step_factor = 5.1;
  EXPECT_THROW(s.cell.relax_fire(relaxed, 25, 100, fp), std::invalid_argument);
  fp.max_time_step_factor = 0.5;
  EXPECT_THROW(s.cell.relax_fire(relaxed, 25, 100, fp), std::invalid_argument);
  CellParameters cp = dem_test::cell_parameters();
  cp.safety         = 0.5;
  DryCell coarse(s.cell.packing(), s.cell.pair_params(), s.cell.body_params(), cp);
  fp.max_time_step_factor = 3.0; // 1.5 x critical
  EXPECT_THROW(coarse.relax_fire(relaxed, 25, 100, fp), std::invalid_argument);
}
