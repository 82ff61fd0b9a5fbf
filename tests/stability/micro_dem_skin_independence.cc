// Results independent of the Verlet skin (issue 19). The skin only decides
// how often the neighbour list is rebuilt and how many far pairs it carries;
// the forces, the tangential spring history and so the trajectory must not
// depend on it. Guards against a rebuild that drops or resets a contact's
// tangential spring, misses a pair that closes between rebuilds, or keeps a
// pair that should be gone.
// Setting: a 200-sphere dense frictional packing (D50 1 mm, ratio 2, 50 kPa)
// sheared at a constant velocity gradient (L_xy = 2 /s, 600 steps) with skins
// of 0.05, 0.1, 0.3 (the default: the reference) and 1.0 mean radii: 10, 5, 2
// and 1 rebuilds. Quantity: the stress tensor after the run (its shear part
// carries the tangential springs). Tolerance: 1e-10 relative (Frobenius). The
// pair lists hold the same contacts in another order, so the forces differ
// by summation round-off: 6e-16 after the first rebuild, grown smoothly by
// the contact network's sensitivity to 3e-13 .. 5e-12 at step 600 (measured,
// Dec 19 2026); a lost or reset spring or a missed pair jumps far above. The
// growth is exponential (4e-14 at 100 steps, 3e-11 at 1000, 0.1 at 3000:
// chaos, not a defect), so the comparison is made early.
#include "micro/dry.h"
#include "verification/micro_dem_helpers.h"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>

using namespace micro;

namespace
{
struct Outcome
{
  Mat3 stress;
  std::uint64_t rebuilds;
};

Outcome shear_with_skin(const Packing &p, const double skin_radii)
{
  CellParameters cp = dem_test::cell_parameters();
  double r_mean     = 0.0;
  for (const double r : p.radius)
    r_mean += r / p.size();
  cp.skin = skin_radii * r_mean;
  DryCell cell(p, {dem_test::contact()}, {dem_test::damping()}, cp);
  BoundaryControl c;
  c.velocity_gradient(0, 1) = 2.0;
  cell.set_control(c);
  cell.step(600);
  cell.measure_step();
  return {cell.measure().stress, cell.rebuilds()};
}
} // namespace

TEST(SkinIndependence, StressOfAShearedPackingDoesNotDependOnTheSkin)
{
  const Packing p   = dem_test::small_packing(200);
  const Outcome ref = shear_with_skin(p, 0.3);
  ASSERT_TRUE(ref.stress.allFinite());
  ASSERT_GT(ref.stress.norm(), 1e3); // a loaded network (50 kPa packing)
  for (const double skin : {0.05, 0.1, 1.0})
  {
    const Outcome o  = shear_with_skin(p, skin);
    const double rel = (o.stress - ref.stress).norm() / ref.stress.norm();
    EXPECT_LT(rel, 1e-10) << "skin " << skin << " mean radii: rebuilds " << o.rebuilds
                          << " (default skin: " << ref.rebuilds << ")";
    EXPECT_NE(o.rebuilds, ref.rebuilds) << "the skin changed nothing: no test";
    std::printf("skin %.2f r: %llu rebuilds (0.3 r: %llu), relative stress difference "
                "%.3g\n",
                skin,
                static_cast<unsigned long long>(o.rebuilds),
                static_cast<unsigned long long>(ref.rebuilds),
                rel);
  }
}
