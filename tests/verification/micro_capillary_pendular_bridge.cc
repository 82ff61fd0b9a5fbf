// The PendularBridge effect (micro/capillary/pendular_bridge.h):
// - bridge life on a wetting path, for the three models: no bridge before
//   touch, forms on touch, holds to just below D_rupt (force of the model at
//   that gap), breaks just beyond, does not re-form on approach without
//   contact, re-forms on the next touch;
// - a wet periodic cell at rest: the Love-Weber stress of all forces equals
//   sigma_c - (s chi + B + M + clamp) (docs/physics.md §3; clamp = the overlap part
//   of the gap-0 bridges, stated in pendular_bridge.h): round-off (1e-10)
//   with the exact model, and the table's residual reported and bounded
//   (1e-3, its interpolation accuracy); bridge counts; menisci overlap check.
#include "micro/capillary/wet.h"
#include "verification/micro_capillary_helpers.h"
#include "verification/micro_dem_helpers.h"

#include <cmath>
#include <gtest/gtest.h>
#include <iostream>
#include <map>

using namespace micro;
using namespace micro::capillary;

namespace
{
constexpr double pi = 3.14159265358979323846;

PairGeometry pair_at(double r1, double r2, double gap)
{
  PairGeometry g{};
  g.r1       = r1;
  g.r2       = r2;
  g.normal   = Vec3(0, 0, 1);
  g.distance = r1 + r2 + gap;
  g.branch   = g.distance * g.normal;
  g.gap      = gap;
  return g;
}

double attraction_at(const PendularBridge::Params &p,
                     PendularBridge::State &s,
                     double r1,
                     double r2,
                     double gap)
{
  Vec3 f = Vec3::Zero();
  PendularBridge::apply(p, pair_at(r1, r2, gap), s, f);
  EXPECT_EQ(f.x(), 0.0);
  EXPECT_EQ(f.y(), 0.0);
  return -f.z(); // force on sphere 2 is -F n
}
} // namespace

TEST(PendularBridge, BridgeLifeOnWettingPath)
{
  const double r1 = 0.5e-3, r2 = 0.8e-3, suction = 20e3;
  for (BridgeModel m : {BridgeModel::exact, BridgeModel::table, BridgeModel::approx})
  {
    SCOPED_TRACE(int(m));
    const auto p = dem_test::pendular_params(m, suction);
    PendularBridge::State s;
    // Approach from afar: nothing until touch.
    EXPECT_EQ(attraction_at(p, s, r1, r2, 1e-6), 0.0);
    EXPECT_FALSE(s.exists);
    // Touch: forms, with the model's contact force.
    const double f0 = attraction_at(p, s, r1, r2, -1e-8);
    EXPECT_TRUE(s.exists);
    EXPECT_GT(f0, 0.0);
    const double dr = s.rupture_gap;
    if (m != BridgeModel::approx)
    {
      const YoungLaplaceBridge yl(BridgeSpec{r1, r2, suction, 0.0728, 0.0});
      EXPECT_NEAR(dr, yl.rupture_gap(), 1e-5 * yl.rupture_gap());
      EXPECT_NEAR(f0, yl.solve(0.0).profile.force, 1e-3 * f0);
      // Pull-off to just below rupture: still attracting, with the exact force.
      const double near = attraction_at(p, s, r1, r2, dr * (1 - 1e-6));
      EXPECT_TRUE(s.exists);
      EXPECT_NEAR(near, yl.solve(dr * (1 - 1e-6)).profile.force, 2e-3 * near);
    }
    else
    {
      EXPECT_NEAR(dr, Willett::rupture_gap(r1, r2, 0.0, s.volume0), 1e-15);
      EXPECT_GT(attraction_at(p, s, r1, r2, dr * (1 - 1e-6)), 0.0);
    }
    // Just beyond: breaks.
    EXPECT_EQ(attraction_at(p, s, r1, r2, dr * (1 + 1e-6)), 0.0);
    EXPECT_FALSE(s.exists);
    // Approach again without contact: no bridge.
    for (double x : {0.9, 0.5, 0.1, 1e-3})
      EXPECT_EQ(attraction_at(p, s, r1, r2, x * dr), 0.0);
    EXPECT_FALSE(s.exists);
    // Touch again: re-forms.
    EXPECT_NEAR(attraction_at(p, s, r1, r2, 0.0), f0, 1e-12 * f0);
    EXPECT_TRUE(s.exists);
    // A state restored from `exists` alone (checkpoint) gives the same force.
    const double fa = attraction_at(p, s, r1, r2, 0.3 * dr);
    PendularBridge::State restored;
    restored.exists = true;
    PendularBridge::reattach(p, pair_at(r1, r2, 0.3 * dr), restored);
    EXPECT_EQ(attraction_at(p, restored, r1, r2, 0.3 * dr), fa);
  }
}

TEST(PendularBridge, RangeCoversEveryRupture)
{
  const auto p      = dem_test::pendular_params(BridgeModel::table, 5e3);
  const double rmax = 1e-3, range = PendularBridge::range(p, rmax);
  for (double ratio : {1.0, 1.2, 1.7, 2.0})
  {
    PendularBridge::State s;
    PendularBridge::form(p, pair_at(rmax / ratio, rmax, -1e-9), s);
    EXPECT_LT(s.rupture_gap, range);
  }
}

TEST(PendularBridge, BadParameters)
{
  auto p    = dem_test::pendular_params(BridgeModel::table, 1e3);
  auto q    = p;
  q.suction = -1;
  EXPECT_THROW(q.validate(), std::invalid_argument);
  q                 = p;
  q.surface_tension = 0;
  EXPECT_THROW(q.validate(), std::invalid_argument);
  q               = p;
  q.contact_angle = pi / 2;
  EXPECT_THROW(q.validate(), std::invalid_argument);
  q               = p;
  q.contact_angle = 0.3; // table is for 0
  EXPECT_THROW(q.validate(), std::invalid_argument);
  q       = p;
  q.table = nullptr;
  EXPECT_THROW(q.validate(), std::invalid_argument);
  // A pair outside the table (s* = s R / gamma > 1000) is an error on formation.
  PendularBridge::State s;
  EXPECT_THROW(PendularBridge::form(p, pair_at(0.1, 0.1, 0), s), std::out_of_range);
}

// A small dense packing made wet and relaxed at zero strain rate: the
// Love-Weber stress of all forces against the decomposition.
TEST(PendularBridge, WetCellStressIdentity)
{
  const Packing packing = dem_test::small_packing(60);
  for (BridgeModel m : {BridgeModel::exact, BridgeModel::table})
  {
    const double suction = 10e3; // s* = s R / gamma ~ 40..100 for R = 0.33..0.67 mm
    auto bp              = dem_test::pendular_params(m, suction);
    WetCell cell         = dem_test::wet_cell(packing, bp);
    cell.step(200);
    cell.measure_step();
    const Mat3 total = cell.measure().stress;
    const Mat3 sc    = cell.effect_stress<LinearContact>();
    const Mat3 scap  = cell.effect_stress<PendularBridge>();
    EXPECT_LT((total - sc - scap).norm(), 1e-12 * total.norm());
    const double V = cell.cell().volume();
    const auto cs =
        capillary_stress(cell.accumulator<PendularBridge>(), V, V - cell.solid_volume());
    const double res = identity_residual(scap, cs);
    std::cout << (m == BridgeModel::exact ? "exact" : "table") << ": " << cs.bridges
              << " bridges (" << cs.contact_bridges << " at contact), S_r "
              << cs.saturation << ", p_cap " << scap.trace() / 3 << " Pa, p(s chi) "
              << cs.s_chi.trace() / 3 << ", p(B) " << cs.B.trace() / 3 << ", p(M) "
              << cs.M.trace() / 3 << ", p(clamp) " << cs.clamp.trace() / 3
              << ", identity residual " << res << "\n";
    ASSERT_GT(cs.bridges, 50u);
    EXPECT_EQ(cs.bridges, cs.contact_bridges + cs.distant_bridges);
    EXPECT_LT(res, m == BridgeModel::exact ? 1e-10 : 1e-3);
    // The total stress a boundary carries is sigma_c - s chi - B - M - clamp.
    const Mat3 decomposed = sc - cs.s_chi - cs.B - cs.M - cs.clamp;
    EXPECT_LT((total - decomposed).norm(),
              (m == BridgeModel::exact ? 1e-10 : 1e-3) * scap.norm() +
                  1e-12 * total.norm());
    // Capillary stress is tensile (negative mean) and the suction term compresses.
    EXPECT_LT(scap.trace(), 0.0);
    EXPECT_GT(cs.s_chi.trace(), 0.0);
    EXPECT_GT(cs.saturation, 0.0);
    EXPECT_LT(cs.saturation, 0.2);
    // Overlapping menisci at this suction (small bridges): counted, not asserted
    // to be absent (their detection is checked below on a hand-made case).
    std::cout << "  overlapping menisci: " << overlapping_menisci(cell).size() << "\n";
  }
}

// Three spheres: A (1 mm) touching B and C (0.3 mm), the axes A-B and A-C at
// angle phi. At low suction the caps on A are wide enough to intersect at
// phi = 30 deg (asserted from the filling angles), not at 90 deg.
TEST(PendularBridge, OverlappingMenisciDetected)
{
  for (double phi_deg : {30.0, 90.0})
  {
    const double ra = 1e-3, rb = 0.3e-3, d = ra + rb - 1e-8, phi = phi_deg * pi / 180;
    Packing pk;
    pk.h        = 20e-3 * Mat3::Identity();
    pk.position = {Vec3(10e-3, 10e-3, 10e-3),
                   Vec3(10e-3 + d, 10e-3, 10e-3),
                   Vec3(10e-3 + d * std::cos(phi), 10e-3 + d * std::sin(phi), 10e-3)};
    pk.radius   = {ra, rb, rb};
    WetCell cell =
        dem_test::wet_cell(pk, dem_test::pendular_params(BridgeModel::exact, 30.0));
    cell.measure_step();
    double delta_a = 0;
    for (const auto &e : cell.pairs())
    {
      BridgeGeometry g;
      if (PendularBridge::geometry(
              std::get<1>(cell.pair_params()), cell.geometry(e), std::get<1>(e.state), g))
        delta_a = cell.id(e.i) == 0 ? g.delta1 : g.delta2;
    }
    const auto o = overlapping_menisci(cell);
    std::cout << "phi " << phi_deg << " deg, delta on A " << delta_a
              << " rad: " << o.size() << " overlaps\n";
    if (phi_deg == 30.0)
    {
      ASSERT_GT(2 * delta_a, phi) << "test set-up: caps should intersect";
      ASSERT_EQ(o.size(), 1u);
      EXPECT_EQ(o[0].sphere, 0u);
    }
    else
    {
      ASSERT_LT(2 * delta_a, phi);
      EXPECT_TRUE(o.empty());
    }
  }
}

// Contacts vs bridges: CellMeasure::contacts (and the coordination number)
// count the pairs in mechanical contact (overlap) only, not distant bridges;
// interactions = contacts + distant bridges. Reference: the overlapping
// pairs counted from the geometry at the force time of the measured step.
TEST(PendularBridge, ContactsCountOverlapsNotDistantBridges)
{
  const Packing packing = dem_test::small_packing(60);
  WetCell cell =
      dem_test::wet_cell(packing, dem_test::pendular_params(BridgeModel::table, 10e3));
  // dilate slowly: contacts open, bridges stay at a distance
  cell.set_control(
      BoundaryControl::strain_rate(1e-5 / cell.time_step() * Mat3::Identity()));
  cell.step(300);
  std::size_t overlapping = 0;
  for (const auto &p : cell.pairs())
    overlapping += cell.geometry(p).gap < 0.0;
  const CellMeasure &m = cell.measure_step();
  const auto &acc      = cell.accumulator<PendularBridge>();
  std::cout << m.contacts << " contacts, " << acc.distant_bridges << " distant bridges, "
            << m.interactions << " interactions\n";
  ASSERT_GT(acc.distant_bridges, 5u);
  EXPECT_EQ(m.contacts, overlapping);
  EXPECT_EQ(m.interactions, m.contacts + acc.distant_bridges);
  EXPECT_EQ(m.coordination, 2.0 * static_cast<double>(overlapping) / cell.size());
}

// Two levels of measured steps: under a servo, Cell::step(n) measures the
// servo steps at the stress level (no bridge tensors) and only the last one
// fully. The run is the same, bit for bit, as one whose every step is fully
// measured (measure_step), and the last step's accumulator is the same.
TEST(PendularBridge, StressLevelServoStepsChangeNothing)
{
  const Packing packing = dem_test::small_packing(60);
  WetCell a =
      dem_test::wet_cell(packing, dem_test::pendular_params(BridgeModel::table, 10e3));
  a.set_control(BoundaryControl::isotropic(60e3, 1e-4 / a.time_step()));
  WetCell b = a;
  a.step(100);
  for (int k = 0; k < 100; ++k)
    b.measure_step();
  const CellState sa = a.export_state(), sb = b.export_state();
  EXPECT_EQ(sa.position, sb.position);
  EXPECT_EQ(sa.velocity_gradient, sb.velocity_gradient);
  EXPECT_EQ(sa.pair_state, sb.pair_state);
  EXPECT_EQ(a.measure().stress, b.measure().stress);
  EXPECT_EQ(sa.accumulators, sb.accumulators);
  EXPECT_GT(a.accumulator<PendularBridge>().bridges, 50u);
}

// Servo on the total or the contact stress (BoundaryControl::servo_stress):
// a wet cell (s = 100 kPa, capillary mean stress ~ -150 Pa) consolidated
// isotropically to 4 kPa reaches the target in each normal component of the
// chosen stress (1 %), while the other one differs from it by more than 2.5 %
// (~ 150/4000; so the test tells the two modes apart).
TEST(PendularBridge, ServoHoldsTheChosenStress)
{
  const Packing packing = dem_test::small_packing(60);
  const double target   = 4e3;
  for (ServoStress which : {ServoStress::total, ServoStress::contact})
  {
    WetCell cell =
        dem_test::wet_cell(packing, dem_test::pendular_params(BridgeModel::table, 100e3));
    BoundaryControl c = BoundaryControl::isotropic(target, 1e-4 / cell.time_step());
    c.servo_stress    = which;
    cell.set_control(c);
    auto held = [&]
    {
      return which == ServoStress::contact ? cell.effect_stress<LinearContact>()
                                           : cell.measure().stress;
    };
    auto error = [&](const Mat3 &s)
    {
      double e = 0;
      for (int k = 0; k < 3; ++k)
        e = std::max(e, std::abs(s(k, k) - target) / target);
      return e;
    };
    const std::uint64_t steps = cell.run_until(
        [&](const CellMeasure &m) { return error(held()) < 0.01 && m.unbalanced < 0.02; },
        100,
        300000);
    const Mat3 other = which == ServoStress::contact
                           ? cell.measure().stress
                           : cell.effect_stress<LinearContact>();
    std::cout << (which == ServoStress::contact ? "contact" : "total") << ": " << steps
              << " steps, held error " << error(held()) << ", other stress error "
              << error(other) << ", p_cap "
              << cell.effect_stress<PendularBridge>().trace() / 3 << " Pa\n";
    EXPECT_LT(error(held()), 0.01);
    EXPECT_GT(error(other), 0.025);
  }
}
