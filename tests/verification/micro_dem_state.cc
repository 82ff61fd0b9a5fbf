// Exact state export/import of micro::Cell (CellState, docs/design.md "copy,
// export/import its state as arrays"):
// - a sheared cell exported mid-run and imported into a cell built fresh
//   from the initial packing continues BIT FOR BIT like the original: after
//   N more steps, positions, velocities, spins, the pair list with every
//   effect's state, the stress and all measures are identical (== on
//   doubles, no tolerance), also across neighbour rebuilds and a cell re-map
//   (asserted to happen during the continuation), for the dry scene and the
//   wet scene (table bridges: alive flags, rupture gaps, accumulators);
// - import validates: wrong sizes, ids that are no permutation, pairs out
//   of range / unordered / twice, non-finite values, a state of another
//   scene, other density or time step, a bad bridge flag: each a
//   std::invalid_argument naming it, and the cell unchanged.
#include "micro/capillary/wet.h"
#include "verification/micro_capillary_helpers.h"
#include "verification/micro_dem_helpers.h"

#include <gtest/gtest.h>
#include <random>

using namespace micro;

namespace
{
void expect_same(const CellState &a, const CellState &b)
{
  EXPECT_EQ(a.id, b.id);
  ASSERT_EQ(a.position.size(), b.position.size());
  for (std::size_t k = 0; k < a.position.size(); ++k)
  {
    ASSERT_EQ(a.position[k], b.position[k]) << "sphere record " << k;
    ASSERT_EQ(a.velocity[k], b.velocity[k]) << "sphere record " << k;
    ASSERT_EQ(a.spin[k], b.spin[k]) << "sphere record " << k;
    ASSERT_EQ(a.build_position[k], b.build_position[k]) << "sphere record " << k;
  }
  EXPECT_EQ(a.radius, b.radius);
  EXPECT_EQ(a.pair_i, b.pair_i);
  EXPECT_EQ(a.pair_j, b.pair_j);
  EXPECT_EQ(a.pair_image, b.pair_image);
  EXPECT_EQ(a.pair_state, b.pair_state);
  EXPECT_EQ(a.h, b.h);
  EXPECT_EQ(a.deformation_gradient, b.deformation_gradient);
  EXPECT_EQ(a.build_h_inv, b.build_h_inv);
  EXPECT_EQ(a.velocity_gradient, b.velocity_gradient);
  EXPECT_EQ(a.strain, b.strain);
  EXPECT_EQ(a.servo_stiffness, b.servo_stiffness);
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.rebuilds, b.rebuilds);
  EXPECT_EQ(a.remaps, b.remaps);
  EXPECT_EQ(a.need_rebuild, b.need_rebuild);
  EXPECT_EQ(a.measure.stress, b.measure.stress);
  EXPECT_EQ(a.measure.inv.p, b.measure.inv.p);
  EXPECT_EQ(a.measure.unbalanced, b.measure.unbalanced);
  EXPECT_EQ(a.measure.kinetic_energy, b.measure.kinetic_energy);
  EXPECT_EQ(a.measure.contacts, b.measure.contacts);
  ASSERT_EQ(a.effect_stress.size(), b.effect_stress.size());
  for (std::size_t k = 0; k < a.effect_stress.size(); ++k)
    EXPECT_EQ(a.effect_stress[k], b.effect_stress[k]);
  EXPECT_EQ(a.accumulators, b.accumulators);
}

/// Table bridges at 10 kPa (s* = 45..92 for the test packings' radii).
PendularBridge::Params bridges()
{
  using namespace micro::capillary;
  PendularBridge::Params bp;
  bp.suction = 10e3;
  bp.table   = dem_test::bridge_table(0.0);
  return bp;
}

/// Simple shear L_xy at `rate` [1/s] with yy and zz held at `p` by the servo.
BoundaryControl shear(double rate, double p, double max_rate)
{
  BoundaryControl c;
  c.velocity_gradient(0, 1) = rate;
  for (int k = 1; k < 3; ++k)
  {
    c.stress_controlled[k][k] = true;
    c.target_stress(k, k)     = p;
  }
  c.max_strain_rate = max_rate;
  return c;
}

/// Run `original` and a copy imported into `fresh` for n steps each and
/// compare everything, then return the continuation's re-maps and rebuilds.
template <typename CellT>
std::pair<std::uint64_t, std::uint64_t>
continue_both(CellT &original, CellT &fresh, std::uint64_t n)
{
  const std::uint64_t remaps = original.remaps(), rebuilds = original.rebuilds();
  fresh.import_state(original.export_state());
  expect_same(original.export_state(), fresh.export_state());
  original.step(n);
  fresh.step(n);
  expect_same(original.export_state(), fresh.export_state());
  EXPECT_EQ(original.measure().stress, fresh.measure().stress);
  return {original.remaps() - remaps, original.rebuilds() - rebuilds};
}
} // namespace

// A dense sheared packing under mixed control: exported mid-run with springs
// and a servoed L, continued in a fresh cell through several rebuilds.
TEST(CellState, DenseShearContinuesBitForBit)
{
  const Packing pk = dem_test::small_packing(80);
  DryCell a(
      pk, {dem_test::contact()}, {dem_test::damping()}, dem_test::cell_parameters());
  const double rate = 2e-4 / a.time_step(); // 2e-4 shear strain per step
  a.set_control(shear(rate, 50e3, 10 * rate));
  a.step(150);
  DryCell b(
      pk, {dem_test::contact()}, {dem_test::damping()}, dem_test::cell_parameters());
  const auto [remaps, rebuilds] = continue_both(a, b, 400);
  EXPECT_GT(rebuilds, 2u);
  std::size_t springs = 0;
  for (const auto &p : a.pairs())
    springs += std::get<0>(p.state).spring.squaredNorm() > 0.0;
  EXPECT_GT(springs, 20u); // the imported springs mattered
  (void)remaps;
}

// A dilute gas of spheres with random velocities sheared fast: collisions,
// rebuilds and a re-map of the cell (skew > 0.75) during the continuation.
// The fresh cell is even built from another packing of the same count.
TEST(CellState, ContinuesThroughRebuildAndRemap)
{
  PackingParameters pp;
  pp.n_spheres              = 120;
  pp.initial_solid_fraction = 0.15;
  pp.seed                   = 3;
  Packing pk                = random_cloud(pp);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> nd(0.0, 1.0);
  pk.velocity.resize(pk.size());
  for (auto &v : pk.velocity)
    v = 0.05 * Vec3(nd(rng), nd(rng), nd(rng));
  DryCell a(
      pk, {dem_test::contact()}, {dem_test::damping()}, dem_test::cell_parameters());
  a.set_control(BoundaryControl::strain_rate(
      (Mat3() << 0, 2e-3 / a.time_step(), 0, 0, 0, 0, 0, 0, 0).finished()));
  a.step(200); // gamma = 0.4
  pp.seed = 4;
  DryCell b(random_cloud(pp),
            {dem_test::contact()},
            {dem_test::damping()},
            dem_test::cell_parameters());
  const auto [remaps, rebuilds] = continue_both(a, b, 300); // to gamma = 1.0
  EXPECT_GE(remaps, 1u);
  EXPECT_GT(rebuilds, 1u);
}

// The wet scene: bridge flags, rupture gaps and the capillary accumulators.
TEST(CellState, WetCellContinuesBitForBit)
{
  using namespace micro::capillary;
  const PendularBridge::Params bp = bridges();
  const Packing pk                = dem_test::small_packing(60);
  WetCell a(
      pk, {dem_test::contact(), bp}, {dem_test::damping()}, dem_test::cell_parameters());
  const double rate = 1e-4 / a.time_step();
  a.set_control(shear(rate, 50e3, 10 * rate));
  a.step(150);
  // a fresh cell with its own (empty) caches: handles are re-attached
  PendularBridge::Params bp2 = bp;
  bp2.curves                 = std::make_shared<TableCurveCache>();
  WetCell b(
      pk, {dem_test::contact(), bp2}, {dem_test::damping()}, dem_test::cell_parameters());
  continue_both(a, b, 300);
  const auto &acc = a.accumulator<PendularBridge>();
  EXPECT_GT(acc.bridges, 40u);
  EXPECT_GT(acc.distant_bridges, 0u);
}

TEST(CellState, ImportRejectsBadStates)
{
  const Packing pk = dem_test::small_packing(60);
  DryCell a(
      pk, {dem_test::contact()}, {dem_test::damping()}, dem_test::cell_parameters());
  a.step(20);
  const CellState good = a.export_state();
  DryCell b(
      pk, {dem_test::contact()}, {dem_test::damping()}, dem_test::cell_parameters());
  const CellState before = b.export_state();
  auto rejects           = [&](const std::string &what, auto &&mutate)
  {
    CellState st = good;
    mutate(st);
    try
    {
      b.import_state(st);
      ADD_FAILURE() << "accepted a state with " << what;
    }
    catch (const std::invalid_argument &e)
    {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos)
          << "message '" << e.what() << "' does not name '" << what << "'";
    }
    expect_same(before, b.export_state()); // unchanged
  };
  rejects("radius has", [](CellState &s) { s.radius.pop_back(); });
  rejects("permutation", [](CellState &s) { s.id[1] = s.id[0]; });
  rejects("velocity of entry 3", [](CellState &s) { s.velocity[3][1] = NAN; });
  rejects("radius of sphere", [](CellState &s) { s.radius[2] = -1.0; });
  rejects("names a sphere beyond", [](CellState &s) { s.pair_j[0] = 60; });
  rejects("not ordered by id", [](CellState &s) { std::swap(s.pair_i[0], s.pair_j[0]); });
  rejects("listed twice",
          [](CellState &s)
          {
            s.pair_i.push_back(s.pair_i[0]);
            s.pair_j.push_back(s.pair_j[0]);
            s.pair_image.push_back(s.pair_image[0]);
            s.pair_state.insert(s.pair_state.end(), 3, 0.0);
          });
  rejects("pair state size", [](CellState &s) { s.pair_state_size = 6; });
  rejects("state of pair", [](CellState &s) { s.pair_state[4] = INFINITY; });
  rejects("cell matrix", [](CellState &s) { s.h(0, 0) = NAN; });
  rejects("det > 0", [](CellState &s) { s.h(0, 0) = -s.h(0, 0); });
  rejects("density", [](CellState &s) { s.density *= 2.0; });
  rejects("time step", [](CellState &s) { s.time_step *= 0.5; });
  rejects("effect stresses",
          [](CellState &s) { s.effect_stress.push_back(Mat3::Zero()); });
  rejects("servo gain", [](CellState &s) { s.control.gain = 2.0; });
  b.import_state(good); // and the good one is accepted
  expect_same(good, b.export_state());
}

TEST(CellState, ImportRejectsBadBridgeFlag)
{
  using namespace micro::capillary;
  const PendularBridge::Params bp = bridges();
  const Packing pk                = dem_test::small_packing(60);
  WetCell a(
      pk, {dem_test::contact(), bp}, {dem_test::damping()}, dem_test::cell_parameters());
  CellState st = a.export_state();
  ASSERT_EQ(st.pair_state_size, 6u); // spring (3), bridge (3)
  st.pair_state[3] = 0.5;
  EXPECT_THROW(
      {
        try
        {
          a.import_state(st);
        }
        catch (const std::invalid_argument &e)
        {
          EXPECT_NE(std::string(e.what()).find("bridge flag"), std::string::npos);
          throw;
        }
      },
      std::invalid_argument);
}

// Cell::rotate: a rigid rotation of a sheared cell with springs rotates the
// stress of the next measured step, sigma' = R sigma R^T (forces at the
// step's start: equivariant to round-off, 1e-10 relative), and rotates the
// springs (the contact stress would be off by ~ the tangential share if
// they were lost or left unrotated: checked to be > 1e-3 relative).
TEST(CellState, RotateRotatesStressAndSprings)
{
  const Packing pk = dem_test::small_packing(80);
  DryCell a(
      pk, {dem_test::contact()}, {dem_test::damping()}, dem_test::cell_parameters());
  const double rate = 2e-4 / a.time_step();
  a.set_control(shear(rate, 50e3, 10 * rate));
  a.step(150);
  a.set_control(BoundaryControl::strain_rate(Mat3::Zero()));
  const Mat3 R = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  DryCell b = a, c = a;
  b.rotate(R);
  CellState lost = c.export_state(); // what a rotation losing springs gives
  std::fill(lost.pair_state.begin(), lost.pair_state.end(), 0.0);
  c.import_state(lost);
  c.rotate(R);
  const Mat3 sa = R * a.measure_step().stress * R.transpose();
  const Mat3 sb = b.measure_step().stress;
  const Mat3 sc = c.measure_step().stress;
  EXPECT_LT((sa - sb).norm(), 1e-10 * sa.norm());
  EXPECT_GT((sa - sc).norm(), 1e-3 * sa.norm());
  EXPECT_THROW(b.rotate(2.0 * R), std::invalid_argument);
}
