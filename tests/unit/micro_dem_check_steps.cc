// The check steps of Cell::run_until, relax_fire and step_and_check (the
// step before each stop test) are measured at the stress level and taken
// again, fully measured, from a copy of the state only when the test holds
// (micro/cell_impl.h, check_step). Whatever a caller can read afterwards
// must be what the old loop gave: step(every) (its last step fully
// measured) and the stop test, repeated. Reference: that loop, written out
// here with step(n); for FIRE (no public per-step FIRE update) the same
// relaxation stopped by its step budget, whose last step is fully measured
// at once, and relax_fire checking after every step. Quantity: the whole
// exported state (micro::CellState: spheres, pair states, cell, clock, time
// step, the measure, the per-effect stresses, the accumulators). Tolerance:
// none, == on every number (the retake replays the same operations).
// Scene: the wet cell (table bridges at 10 kPa): its accumulators are what
// a stress-level step does not make; bridges form, stretch and break.
#include "micro/capillary/wet.h"
#include "verification/micro_capillary_helpers.h"
#include "verification/micro_dem_helpers.h"

#include <gtest/gtest.h>

using namespace micro;

namespace
{
PendularBridge::Params bridges()
{
  PendularBridge::Params b;
  b.suction         = 10e3; // [Pa]
  b.surface_tension = 0.0728;
  b.contact_angle   = 0.0;
  b.model           = capillary::BridgeModel::table;
  b.table           = dem_test::bridge_table(0.0);
  return b;
}

/// A wet cell just sheared and compressed (out of balance, bridges forming
/// and breaking), its boundary then fixed (L = 0).
WetCell sheared_wet_cell()
{
  const Packing p = dem_test::small_packing(150, 5);
  WetCell cell(p,
               {dem_test::contact(), bridges()},
               {dem_test::damping()},
               dem_test::cell_parameters());
  Mat3 L;
  L << 0.2, 1.0, 0.1, 0.05, -0.3, 0.2, 0.1, -0.1, 0.1;
  cell.set_control(BoundaryControl::strain_rate(L * (2e-4 / cell.time_step())));
  cell.step(300);
  cell.set_control(BoundaryControl::strain_rate(Mat3::Zero()));
  return cell;
}

void expect_same(const Mat3 &a, const Mat3 &b, const std::string &what)
{
  for (int k = 0; k < 9; ++k)
    EXPECT_EQ(a(k), b(k)) << what << " " << k;
}

template <typename T>
void expect_same(const std::vector<T> &a,
                 const std::vector<T> &b,
                 const std::string &what)
{
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t k = 0; k < a.size(); ++k)
    EXPECT_EQ(a[k], b[k]) << what << " " << k;
}

void expect_same(const std::vector<Vec3> &a, const std::vector<Vec3> &b, const char *what)
{
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t k = 0; k < a.size(); ++k)
    for (int c = 0; c < 3; ++c)
      EXPECT_EQ(a[k][c], b[k][c]) << what << " " << k;
}

void expect_same_state(const WetCell &x, const WetCell &y)
{
  const CellState a = x.export_state(), b = y.export_state();
  expect_same(a.id, b.id, "id");
  expect_same(a.position, b.position, "position");
  expect_same(a.velocity, b.velocity, "velocity");
  expect_same(a.spin, b.spin, "spin");
  expect_same(a.build_position, b.build_position, "build position");
  expect_same(a.pair_i, b.pair_i, "pair i");
  expect_same(a.pair_j, b.pair_j, "pair j");
  expect_same(a.pair_state, b.pair_state, "pair state");
  expect_same(a.h, b.h, "h");
  expect_same(a.velocity_gradient, b.velocity_gradient, "L");
  expect_same(a.strain, b.strain, "strain");
  expect_same(a.servo_stiffness, b.servo_stiffness, "K");
  EXPECT_EQ(a.time_step, b.time_step);
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.rebuilds, b.rebuilds);
  EXPECT_EQ(a.need_rebuild, b.need_rebuild);
  const CellMeasure &m = a.measure, &n = b.measure;
  expect_same(m.stress, n.stress, "measured stress");
  expect_same(m.strain, n.strain, "measured strain");
  EXPECT_EQ(m.porosity, n.porosity);
  EXPECT_EQ(m.coordination, n.coordination);
  EXPECT_EQ(m.contacts, n.contacts);
  EXPECT_EQ(m.interactions, n.interactions);
  EXPECT_EQ(m.unbalanced, n.unbalanced);
  EXPECT_EQ(m.kinetic_energy, n.kinetic_energy);
  EXPECT_EQ(m.inertial_number, n.inertial_number);
  EXPECT_EQ(m.time, n.time);
  EXPECT_EQ(m.step, n.step);
  ASSERT_EQ(a.effect_stress.size(), b.effect_stress.size());
  for (std::size_t e = 0; e < a.effect_stress.size(); ++e)
    expect_same(a.effect_stress[e], b.effect_stress[e], "effect stress");
  expect_same(a.accumulators, b.accumulators, "accumulators");
}

/// A threshold on the unbalanced force ratio that a relaxation of
/// step(every) loops from `start` first crosses at a check k >= 2 (not the
/// first two): the first check whose ratio is above all earlier ones (after
/// the fast shear of sheared_wet_cell the ratio rises for a while as the
/// cell rings), the threshold just below it. Returns {threshold, k};
/// threshold < 0 if none within 40 checks.
std::pair<double, std::size_t> threshold_crossed_late(const WetCell &start,
                                                      std::uint64_t every)
{
  WetCell c      = start;
  double highest = 0.0;
  for (std::size_t k = 0; k < 40; ++k)
  {
    c.step(every);
    const double u = c.measure().unbalanced;
    if (k >= 2 && u * (1.0 - 1e-12) > highest)
      return {u * (1.0 - 1e-12), k};
    highest = std::max(highest, u);
  }
  return {-1.0, 0};
}
} // namespace

TEST(CheckSteps, RunUntilSameAsStepLoop)
{
  const WetCell start   = sheared_wet_cell();
  const std::uint64_t e = 25;
  const auto found      = threshold_crossed_late(start, e);
  const double tol      = found.first;
  const std::size_t k   = found.second;
  ASSERT_GT(tol, 0.0);
  auto stop = [tol](const CellMeasure &m) { return m.unbalanced > tol; };

  WetCell ref             = start; // the old run_until
  std::uint64_t ref_steps = 0;
  for (;;)
  {
    ref.step(e);
    ref_steps += e;
    if (stop(ref.measure()))
      break;
  }
  WetCell cell              = start;
  const std::uint64_t steps = cell.run_until(stop, e, 100000);
  EXPECT_EQ(steps, ref_steps);
  EXPECT_EQ(steps, (k + 1) * e); // the test stopped where intended (a retake)
  expect_same_state(cell, ref);
  // something to compare: bridges in the accumulators of the last step
  EXPECT_GT(cell.accumulator<PendularBridge>().bridges, 50u);

  // the budget spent before the test holds: the last step fully measured
  WetCell short_run = start, short_ref = start;
  EXPECT_EQ(short_run.run_until(stop, e, 2 * e), 2 * e);
  short_ref.step(e);
  short_ref.step(e);
  expect_same_state(short_run, short_ref);
}

TEST(CheckSteps, ServoRunUntilSameAsStepLoop)
{
  WetCell start   = sheared_wet_cell();
  const Mat3 s0   = start.measure_step().stress;
  const double p0 = s0.trace() / 3.0;
  BoundaryControl b;
  for (int i = 0; i < 3; ++i)
    b.stress_controlled[i][i] = true;
  b.target_stress   = s0 + 0.05 * p0 * Mat3::Identity();
  b.max_strain_rate = 2e-4 / start.time_step();
  b.gain            = 0.05;
  b.servo_interval  = 3;
  start.set_control(b);
  // stop at the 6th check of 10 steps (a retake under the servo: L is set
  // again from the retaken step's stress and K)
  int calls    = 0;
  auto stop6   = [&calls](const CellMeasure &) { return ++calls == 6; };
  WetCell cell = start;
  EXPECT_EQ(cell.run_until(stop6, 10, 1000), 60u);
  EXPECT_EQ(calls, 6); // the test is not called again for the retake
  WetCell ref = start;
  for (int i = 0; i < 6; ++i)
    ref.step(10);
  expect_same_state(cell, ref);
}

TEST(CheckSteps, FireSameAsBudgetEnd)
{
  const WetCell start = sheared_wet_cell();
  const FireParameters fp{};
  const std::uint64_t target = start.measure().step + 100;
  auto at_target  = [target](const CellMeasure &m) { return m.step >= target; };
  auto never      = [](const CellMeasure &) { return false; };
  WetCell stopped = start, budget = start, every_step = start;
  EXPECT_EQ(stopped.relax_fire(at_target, 25, 100000, fp), 100u); // retake at 100
  EXPECT_EQ(budget.relax_fire(never, 25, 100, fp), 100u);         // full at once
  EXPECT_EQ(every_step.relax_fire(at_target, 1, 100000, fp), 100u);
  expect_same_state(stopped, budget);
  expect_same_state(every_step, budget);
  EXPECT_GT(budget.accumulator<PendularBridge>().bridges, 50u);
}

TEST(CheckSteps, StepAndCheckSameAsStep)
{
  const WetCell start = sheared_wet_cell();
  auto yes            = [](const CellMeasure &) { return true; };
  auto no             = [](const CellMeasure &) { return false; };
  WetCell ref = start, held = start, full = start, going_on = start;
  ref.step(40);
  EXPECT_TRUE(held.step_and_check(40, yes, false)); // retaken: fully measured
  EXPECT_FALSE(full.step_and_check(40, no, true));  // fully measured at once
  expect_same_state(held, ref);
  expect_same_state(full, ref);
  // not stopped, not full: the same motion; the accumulators are left from
  // the last fully measured step, and a later fully measured step (a
  // relaxation's last) gives them again
  EXPECT_FALSE(going_on.step_and_check(40, no, false));
  EXPECT_EQ(going_on.export_state().position[0][0], ref.export_state().position[0][0]);
  ref.step(25);
  going_on.run_until(no, 25, 25);
  expect_same_state(going_on, ref);
}
