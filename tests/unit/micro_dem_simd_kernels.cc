// The vectorised kernels (micro/simd_kernels.h: LinearContact pair forces,
// alone or with the capillary bridges of the wet scene evaluated lane by
// lane, integration with LocalDamping) against the generic scalar loops of
// the cell: the same packing sheared and compressed by a velocity gradient
// with all 9 components, once with each path, both contact stiffness modes
// (kn from E and radii, constant kn), and the wet scene (table bridges at
// 10 kPa suction: bridges form, stretch to a distance and break).
// The same under the stress servo on all 9 components (servo steps measured
// at the stress level: stresses per effect, servo stiffness, counts), and
// the measures of run_until's check steps (measured at the stress level:
// unbalanced force ratio, kinetic energy, counts, stress).
// Reference: the scalar loops (the code every physics test verified before
// the kernels existed). Tolerance: none, bit for bit (==) on every position,
// velocity, spin, tangential spring and stress component, since the kernels
// perform the same operations in the same order. (This needs a build without
// fused multiply-add contraction of the scalar loop: the default build, and
// -DUNSAT_NATIVE=ON, which adds -ffp-contract=off.)
#include "micro/capillary/wet.h"
#include "micro/simd_kernels.h"
#include "verification/micro_capillary_helpers.h"
#include "verification/micro_dem_helpers.h"

#include <gtest/gtest.h>

using namespace micro;

namespace
{
struct Trace
{
  std::vector<double> x, v, w, spring, stress, bridge, checks;
  std::size_t pairs = 0, touching = 0, sliding = 0, bridges = 0, distant = 0;
  std::uint64_t rebuilds = 0;
};

PendularBridge::Params bridges()
{
  PendularBridge::Params b;
  b.suction         = 10e3; // [Pa]; s* = s R / gamma ~ 40..100 here
  b.surface_tension = 0.0728;
  b.contact_angle   = 0.0;
  b.model           = capillary::BridgeModel::table;
  b.table           = dem_test::bridge_table(0.0);
  return b;
}

DryCell make(const Packing &p, const LinearContact::Params &c, DryCell *)
{
  return DryCell(p, {c}, {dem_test::damping()}, dem_test::cell_parameters());
}
WetCell make(const Packing &p, const LinearContact::Params &c, WetCell *)
{
  return WetCell(p, {c, bridges()}, {dem_test::damping()}, dem_test::cell_parameters());
}

/// How the cell is driven: a prescribed velocity gradient (all steps but the
/// last of each step(n) unmeasured), or the stress servo on all 9 components
/// (every servo step measured at the stress level: Cell::step_impl<true,
/// false>, the kernels with PairSums) holding the total or the contact stress.
struct Drive
{
  bool servo              = false;
  ServoStress held        = ServoStress::total;
  unsigned servo_interval = 1;
};

template <typename CellT>
Trace run(const Packing &p, const LinearContact::Params &c, bool kernel, Drive drive = {})
{
  simd::set_enabled(kernel);
  CellT cell = make(p, c, static_cast<CellT *>(nullptr));
  if (!drive.servo)
  {
    Mat3 L;
    L << 0.2, 1.0, 0.1, 0.05, -0.3, 0.2, 0.1, -0.1, 0.1;
    cell.set_control(BoundaryControl::strain_rate(L * (2e-4 / cell.time_step())));
  }
  else
  {
    // every component servoed towards a target off the packing's stress, so
    // each stress and stiffness component of every servo step sets a
    // component of L (targets reachable: the servo is not at its rate cap)
    const Mat3 s0   = cell.measure_step().stress;
    const double p0 = s0.trace() / 3.0;
    Mat3 d;
    d << 1.0, 0.3, -0.2, 0.25, -1.0, 0.25, -0.15, 0.2, 0.5;
    BoundaryControl b;
    for (auto &row : b.stress_controlled)
      row.fill(true);
    b.target_stress   = s0 + 0.1 * p0 * d;
    b.max_strain_rate = 2e-4 / cell.time_step();
    b.gain            = 0.05;
    b.servo_interval  = drive.servo_interval;
    b.servo_stress    = drive.held;
    cell.set_control(b);
  }
  Trace t;
  for (int k = 0; k < 12; ++k)
  {
    cell.step(50); // 49 steps with the kernel (if on), one fully measured scalar step
    for (int i = 0; i < 9; ++i)
    {
      t.stress.push_back(cell.measure().stress(i));
      t.stress.push_back(cell.velocity_gradient()(i));
    }
    if constexpr (std::is_same_v<CellT, WetCell>)
    {
      const auto &a = cell.template accumulator<PendularBridge>();
      t.bridges += a.bridges;
      t.distant += a.distant_bridges;
    }
  }
  // The check steps of run_until (measured at the stress level: with the
  // kernels when on; the last one, the budget's end, fully measured): every
  // number of the measure a stop test may read, so that a test decides the
  // same as on a fully measured scalar step (micro/cell_impl.h, check_step)
  cell.run_until(
      [&t](const CellMeasure &m)
      {
        for (const double q : {m.unbalanced,
                               m.kinetic_energy,
                               static_cast<double>(m.contacts),
                               static_cast<double>(m.interactions),
                               m.coordination,
                               m.porosity,
                               m.inertial_number,
                               m.time,
                               static_cast<double>(m.step)})
          t.checks.push_back(q);
        for (int i = 0; i < 9; ++i)
          t.checks.push_back(m.stress(i));
        return false;
      },
      10,
      100);
  simd::set_enabled(true);
  for (const Sphere &s : cell.spheres())
    for (int k = 0; k < 3; ++k)
    {
      t.x.push_back(s.x[k]);
      t.v.push_back(s.v[k]);
      t.w.push_back(s.w[k]);
    }
  const LinearContact::Params &cp = cell.template params<LinearContact>();
  for (const auto &e : cell.pairs())
  {
    if constexpr (std::is_same_v<CellT, WetCell>)
    {
      const auto &b = std::get<1>(e.state);
      t.bridge.push_back(b.exists ? 1.0 : 0.0);
      t.bridge.push_back(b.rupture_gap);
    }
    const Vec3 &u = std::get<0>(e.state).spring;
    for (int k = 0; k < 3; ++k)
      t.spring.push_back(u[k]);
    const PairGeometry g = cell.geometry(e);
    if (g.gap < 0.0)
    {
      ++t.touching;
      const double kn = LinearContact::stiffness(cp, g.r1, g.r2);
      // a spring at the Coulomb limit is a sliding contact
      if (cp.stiffness_ratio * kn * u.norm() >= (1.0 - 1e-9) * cp.friction * kn * -g.gap)
        ++t.sliding;
    }
  }
  t.pairs    = cell.pairs().size();
  t.rebuilds = cell.rebuilds();
  return t;
}

void expect_same(const std::vector<double> &a,
                 const std::vector<double> &b,
                 const char *what)
{
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t k = 0; k < a.size(); ++k)
    EXPECT_EQ(a[k], b[k]) << what << " " << k;
}

template <typename CellT = DryCell>
void compare(const LinearContact::Params &c, Drive drive = {})
{
  if (!simd::supported())
    GTEST_SKIP() << "no AVX2 on this CPU: only the scalar loop runs";
  const Packing p  = dem_test::small_packing(150, 5);
  const Trace vec  = run<CellT>(p, c, true, drive);
  const Trace scal = run<CellT>(p, c, false, drive);
  // the comparison means something: many pairs, contacts, sliding, rebuilds
  // (under the servo the cell creeps towards its target: few slide, the
  // list may not be rebuilt)
  EXPECT_GT(scal.pairs, 200u);
  EXPECT_GT(scal.touching, 100u);
  if (!drive.servo)
  {
    EXPECT_GT(scal.sliding, 0u);
    EXPECT_GT(scal.rebuilds, 1u);
  }
  EXPECT_EQ(vec.pairs, scal.pairs);
  EXPECT_EQ(vec.touching, scal.touching);
  EXPECT_EQ(vec.rebuilds, scal.rebuilds);
  expect_same(vec.x, scal.x, "position");
  expect_same(vec.v, scal.v, "velocity");
  expect_same(vec.w, scal.w, "spin");
  expect_same(vec.spring, scal.spring, "spring");
  expect_same(vec.stress, scal.stress, "stress");
  expect_same(vec.bridge, scal.bridge, "bridge state");
  expect_same(vec.checks, scal.checks, "check-step measure");
  EXPECT_EQ(scal.checks.size(), 10u * 18u);
  EXPECT_EQ(vec.bridges, scal.bridges);
  EXPECT_EQ(vec.distant, scal.distant);
  if constexpr (std::is_same_v<CellT, WetCell>)
  {
    // bridges at contact and at a distance were evaluated by the kernel
    EXPECT_GT(scal.bridges, 1000u);
    if (!drive.servo)
    {
      EXPECT_GT(scal.distant, 10u);
    }
  }
}
} // namespace

TEST(ContactKernel, SameAsScalarLoopStiffnessFromModulus)
{
  compare(dem_test::contact());
}

TEST(ContactKernel, SameAsScalarLoopConstantStiffness)
{
  LinearContact::Params c = dem_test::contact();
  c.normal_stiffness      = 5e4; // [N/m], about E d50 / 2 of the packing
  c.stiffness_ratio       = 2.0 / 7.0;
  compare(c);
}

TEST(ContactKernel, WetSceneSameAsScalarLoop)
{
  compare<WetCell>(dem_test::contact());
}

// Servo steps (measured at the stress level) run the kernels with the sums
// of simd::PairSums and the integration's resultant and kinetic sums; the
// servo sets L from the total (or contact) stress and the stiffness K of
// every step, so one rounding of one component of either shows in L and
// then in every position.
TEST(ContactKernel, ServoStepsSameAsScalarLoop)
{
  compare(dem_test::contact(), Drive{true});
}

TEST(ContactKernel, ServoStepsSameAsScalarLoopConstantStiffnessInterval3)
{
  LinearContact::Params c = dem_test::contact();
  c.normal_stiffness      = 5e4; // [N/m]
  c.stiffness_ratio       = 2.0 / 7.0;
  compare(c, Drive{true, ServoStress::total, 3});
}

TEST(ContactKernel, WetServoStepsSameAsScalarLoop)
{
  compare<WetCell>(dem_test::contact(), Drive{true});
}

TEST(ContactKernel, WetServoOnContactStressSameAsScalarLoop)
{
  compare<WetCell>(dem_test::contact(), Drive{true, ServoStress::contact});
}

TEST(ContactKernel, SwitchStaysOffWithoutSupport)
{
  simd::set_enabled(true);
  EXPECT_EQ(simd::enabled(), simd::supported());
  simd::set_enabled(false);
  EXPECT_FALSE(simd::enabled());
  simd::set_enabled(true);
}
