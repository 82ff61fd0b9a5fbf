// The effect interface (micro/effects.h) as a capillary effect uses it: a
// test effect with range() beyond contact, a per-pair State, an Accumulator.
// Checks (identities of the contract, exact):
// - the state forms at contact and survives neighbour rebuilds and re-sorts
//   while the gap stays below range(); it is reset to State{} beyond it;
// - the effect's own Love-Weber stress is (1/V) f (x) l of its force, an
//   attraction giving a negative (tensile) normal stress;
// - the accumulator is summed over pairs on measured steps;
// - composing an effect with an empty State costs no pair memory;
// - the stress share hook: the effective / suction split of the stress.
#include "micro/dry.h"

#include <gtest/gtest.h>

using namespace micro;

namespace
{
const double F0 = 1e-3; // [N] constant attraction of a "bridge"

struct StickyBridge
{
  struct Params
  {
    double rupture_gap = 0.2e-3; // [m]
    void validate() const {}
  };
  struct State
  {
    bool exists = false;
    int age     = 0; // steps since formation
  };
  struct Accumulator
  {
    int bridges        = 0;
    double force_total = 0;
  };
  static double range(const Params &p, double) { return p.rupture_gap; }
  static void apply(const Params &p, const PairGeometry &g, State &s, Vec3 &force)
  {
    if (g.gap <= 0.0)
      s.exists = true;
    if (g.gap >= p.rupture_gap)
      s.exists = false;
    if (!s.exists)
      return;
    ++s.age;
    force -= F0 * g.normal; // attraction: force on sphere 2 towards sphere 1
  }
  static void accumulate(
      const Params &, const PairGeometry &, const State &s, const Vec3 &f, Accumulator &a)
  {
    if (s.exists)
    {
      ++a.bridges;
      a.force_total += f.norm();
    }
  }
  // state and accumulator as numbers (required by the contract)
  static constexpr std::size_t state_size = 2;
  static void save_state(const State &s, double *out)
  {
    out[0] = s.exists;
    out[1] = s.age;
  }
  static void load_state(const Params &, const PairGeometry &, const double *in, State &s)
  {
    s.exists = in[0] != 0.0;
    s.age    = static_cast<int>(in[1]);
  }
  static constexpr std::size_t accumulator_size = 2;
  static void save_accumulator(const Accumulator &a, double *out)
  {
    out[0] = a.bridges;
    out[1] = a.force_total;
  }
  static void load_accumulator(const double *in, Accumulator &a)
  {
    a.bridges     = static_cast<int>(in[0]);
    a.force_total = in[1];
  }
};
struct Empty
{
  struct Params
  {
    void validate() const {}
  };
  struct State
  {
  };
  static double range(const Params &, double) { return 0.0; }
  static void apply(const Params &, const PairGeometry &, State &, Vec3 &) {}
};
using WetLike =
    Cell<Scene<PairModel<LinearContact, StickyBridge>, BodyModel<LocalDamping>>>;
// the same bridge declared a capillary (suction) share of the stress
struct SuctionBridge : StickyBridge
{
  static constexpr StressShare stress_share = StressShare::suction;
};
using SuctionLike =
    Cell<Scene<PairModel<LinearContact, SuctionBridge>, BodyModel<LocalDamping>>>;
} // namespace

TEST(Effects, StateSurvivesRebuildsWithinRangeAndResetsBeyond)
{
  const double r = 1e-3;
  Packing p;
  p.h        = Mat3::Identity() * 20e-3;
  p.radius   = {r, r, r};
  p.position = {
      Vec3(10e-3, 10e-3, 10e-3), Vec3(12.1e-3, 10e-3, 10e-3), Vec3(3e-3, 3e-3, 3e-3)};
  CellParameters cp;
  cp.density = 1e9; // heavy spheres: the imposed velocities dominate
  cp.skin    = 0.05e-3;
  LinearContact::Params c;
  LocalDamping::Params d;
  d.coefficient = 0.0;
  WetLike cell(p, {c, StickyBridge::Params{}}, {d}, cp);
  const double v = 1e-3; // approach, then separate [m/s]
  auto state     = [&]() -> const StickyBridge::State &
  {
    for (const auto &e : cell.pairs())
      if (cell.id(e.i) == 0 && cell.id(e.j) == 1)
        return std::get<1>(e.state);
    static const StickyBridge::State none{};
    return none;
  };
  // approach until contact
  int steps = 0;
  while (!state().exists && steps < 1000000)
  {
    cell.set_velocity(1, Vec3(-v, 0, 0), Vec3::Zero());
    cell.step(1);
    ++steps;
  }
  ASSERT_TRUE(state().exists);
  const auto rebuilds0 = cell.rebuilds();
  // separate: the bridge persists (age grows by one per step) until the
  // gap passes the rupture gap, across several rebuilds of the list
  int age_prev = state().age;
  double gap   = -1;
  while (state().exists && steps < 2000000)
  {
    cell.set_velocity(1, Vec3(v, 0, 0), Vec3::Zero());
    cell.step(1);
    ++steps;
    if (state().exists)
    {
      EXPECT_EQ(state().age, age_prev + 1);
      age_prev = state().age;
    }
    for (const auto &e : cell.pairs())
      if (cell.id(e.i) == 0 && cell.id(e.j) == 1)
        gap = cell.geometry(e).gap;
  }
  EXPECT_GE(cell.rebuilds(), rebuilds0 + 2) << "the test must cross rebuilds";
  EXPECT_FALSE(state().exists);
  EXPECT_EQ(state().age, 0) << "state reset to State{} beyond range";
  EXPECT_GE(gap, 0.2e-3 - 2 * v * cell.time_step());
  EXPECT_LT(gap, 0.2e-3 + 2 * v * cell.time_step());
}

TEST(Effects, PerEffectStressAndAccumulator)
{
  const double r = 1e-3, gap = 0.1e-3;
  Packing p;
  p.h        = Mat3::Identity() * 20e-3;
  p.radius   = {r, r};
  p.position = {Vec3(10e-3, 10e-3, 10e-3), Vec3(10e-3, 10e-3 + 2 * r + gap, 10e-3)};
  CellParameters cp;
  cp.skin = 0.05e-3;
  WetLike cell(
      p, {LinearContact::Params{}, StickyBridge::Params{}}, {LocalDamping::Params{}}, cp);
  // no bridge yet: it forms only at contact
  cell.measure_step();
  EXPECT_EQ(cell.accumulator<StickyBridge>().bridges, 0);
  EXPECT_EQ(cell.effect_stress<StickyBridge>().norm(), 0.0);
  // force a bridge by touching once, then measure at a gap
  Packing q         = p;
  q.position[1].y() = 10e-3 + 2 * r - 1e-7;
  WetLike c2(
      q, {LinearContact::Params{}, StickyBridge::Params{}}, {LocalDamping::Params{}}, cp);
  const auto g = c2.geometry(c2.pairs().at(0)); // at the force time
  c2.measure_step();
  ASSERT_EQ(c2.accumulator<StickyBridge>().bridges, 1);
  EXPECT_DOUBLE_EQ(c2.accumulator<StickyBridge>().force_total, F0);
  // sigma_yy of the attraction alone: (1/V) (-F0) |l| (V of the force time)
  const Mat3 s = c2.effect_stress<StickyBridge>();
  EXPECT_LT(s(1, 1), 0.0);
  EXPECT_NEAR(s(1, 1) * 8e-6 / (-F0 * g.distance), 1.0, 1e-12);
  // total = sum of the effects
  EXPECT_LT((c2.measure().stress - c2.effect_stress<LinearContact>() -
             c2.effect_stress<StickyBridge>())
                .norm(),
            1e-12 * c2.measure().stress.norm());
}

TEST(Effects, StressShareSplitsTheStress)
{
  // the hook (micro/effects.h, stress_share): omitted = effective
  static_assert(WetLike::Pair::shares[1] == StressShare::effective);
  static_assert(!WetLike::Pair::has_suction_share);
  static_assert(SuctionLike::Pair::shares[1] == StressShare::suction);
  static_assert(SuctionLike::Pair::has_suction_share);
  static_assert(SuctionLike::Pair::share_count(StressShare::effective) == 1);
  static_assert(SuctionLike::Pair::first_of_share(StressShare::suction) == 1);
  const double r = 1e-3;
  Packing q;
  q.h        = Mat3::Identity() * 20e-3;
  q.radius   = {r, r};
  q.position = {Vec3(10e-3, 10e-3, 10e-3), Vec3(10e-3, 10e-3 + 2 * r - 1e-7, 10e-3)};
  CellParameters cp;
  cp.skin = 0.05e-3;
  SuctionLike c(q,
                {LinearContact::Params{}, SuctionBridge::Params{}},
                {LocalDamping::Params{}},
                cp);
  c.measure_step();
  ASSERT_EQ(c.accumulator<SuctionBridge>().bridges, 1);
  // a share of one effect is that effect's stress, bit for bit
  EXPECT_TRUE(c.share_stress(StressShare::effective) == c.effect_stress<LinearContact>());
  EXPECT_TRUE(c.share_stress(StressShare::suction) == c.effect_stress<SuctionBridge>());
  // the default share: the bridge's forces join the contacts'
  WetLike w(
      q, {LinearContact::Params{}, StickyBridge::Params{}}, {LocalDamping::Params{}}, cp);
  w.measure_step();
  EXPECT_TRUE(w.share_stress(StressShare::effective) ==
              Mat3(w.effect_stress<LinearContact>() + w.effect_stress<StickyBridge>()));
  EXPECT_TRUE(w.share_stress(StressShare::suction) == Mat3::Zero());
  // the servo on the contact stress holds the effective share
  BoundaryControl bc = BoundaryControl::isotropic(1e3, 1.0);
  bc.servo_stress    = ServoStress::contact;
  EXPECT_NO_THROW(c.set_control(bc));
  using BridgeOnly = Cell<Scene<PairModel<SuctionBridge>, BodyModel<LocalDamping>>>;
  cp.time_step     = c.time_step(); // no stiffness of its own
  BridgeOnly b(q, {SuctionBridge::Params{}}, {LocalDamping::Params{}}, cp);
  EXPECT_THROW(b.set_control(bc), std::invalid_argument);
}

TEST(Effects, EmptyStateCostsNoPairMemory)
{
  using A = Cell<Scene<PairModel<LinearContact>, BodyModel<LocalDamping>>>;
  using B = Cell<Scene<PairModel<LinearContact, Empty>, BodyModel<LocalDamping>>>;
  EXPECT_EQ(sizeof(A::PairEntry), sizeof(B::PairEntry));
  EXPECT_EQ(sizeof(A::PairEntry), 40u);
}
