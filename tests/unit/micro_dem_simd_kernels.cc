// The vectorised kernels (micro/simd_kernels.h: LinearContact pair forces,
// alone or with the capillary bridges of the wet scene evaluated lane by
// lane, integration with LocalDamping) against the generic scalar loops of
// the cell: the same packing sheared and compressed by a velocity gradient
// with all 9 components, once with each path, both contact stiffness modes
// (kn from E and radii, constant kn), and the wet scene (table bridges at
// 10 kPa suction: bridges form, stretch to a distance and break).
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
  std::vector<double> x, v, w, spring, stress, bridge;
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

template <typename CellT>
Trace run(const Packing &p, const LinearContact::Params &c, bool kernel)
{
  simd::set_enabled(kernel);
  CellT cell = make(p, c, static_cast<CellT *>(nullptr));
  Mat3 L;
  L << 0.2, 1.0, 0.1, 0.05, -0.3, 0.2, 0.1, -0.1, 0.1;
  cell.set_control(BoundaryControl::strain_rate(L * (2e-4 / cell.time_step())));
  Trace t;
  for (int k = 0; k < 12; ++k)
  {
    cell.step(50); // 49 steps with the kernel (if on), one measured scalar step
    for (int i = 0; i < 9; ++i)
      t.stress.push_back(cell.measure().stress(i));
    if constexpr (std::is_same_v<CellT, WetCell>)
    {
      const auto &a = cell.template accumulator<PendularBridge>();
      t.bridges += a.bridges;
      t.distant += a.distant_bridges;
    }
  }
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
void compare(const LinearContact::Params &c)
{
  if (!simd::supported())
    GTEST_SKIP() << "no AVX2 on this CPU: only the scalar loop runs";
  const Packing p  = dem_test::small_packing(150, 5);
  const Trace vec  = run<CellT>(p, c, true);
  const Trace scal = run<CellT>(p, c, false);
  // the comparison means something: many pairs, contacts, sliding, rebuilds
  EXPECT_GT(scal.pairs, 200u);
  EXPECT_GT(scal.touching, 100u);
  EXPECT_GT(scal.sliding, 0u);
  EXPECT_GT(scal.rebuilds, 1u);
  EXPECT_EQ(vec.pairs, scal.pairs);
  EXPECT_EQ(vec.touching, scal.touching);
  EXPECT_EQ(vec.rebuilds, scal.rebuilds);
  expect_same(vec.x, scal.x, "position");
  expect_same(vec.v, scal.v, "velocity");
  expect_same(vec.w, scal.w, "spin");
  expect_same(vec.spring, scal.spring, "spring");
  expect_same(vec.stress, scal.stress, "stress");
  expect_same(vec.bridge, scal.bridge, "bridge state");
  EXPECT_EQ(vec.bridges, scal.bridges);
  EXPECT_EQ(vec.distant, scal.distant);
  if constexpr (std::is_same_v<CellT, WetCell>)
  {
    // bridges at contact and at a distance were evaluated by the kernel
    EXPECT_GT(scal.bridges, 1000u);
    EXPECT_GT(scal.distant, 10u);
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

TEST(ContactKernel, SwitchStaysOffWithoutSupport)
{
  simd::set_enabled(true);
  EXPECT_EQ(simd::enabled(), simd::supported());
  simd::set_enabled(false);
  EXPECT_FALSE(simd::enabled());
  simd::set_enabled(true);
}
