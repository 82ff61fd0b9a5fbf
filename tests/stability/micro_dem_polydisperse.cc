// Polydispersity D_max/D_min = 10 (issue 19). Guards against a neighbour
// search tuned to one size (bins of the mean or the smallest diameter, a
// search range that misses the largest spheres' pairs, a skin that lets a
// small sphere cross a bin between rebuilds) and against a time step taken
// from the mean sphere instead of the lightest one.
// Setting: a generated 400-sphere packing with diameters uniform in
// [D_min, 10 D_min] (D50 1 mm) at 50 kPa, then sheared (L_xy = 5 /s) for
// 3000 steps with the default skin, the spheres moving and rebuilding.
// Quantities: (1) at the start and after the shear, the set of touching
// pairs (gap < 0) of the cell's neighbour list equals the brute-force set
// over all N(N-1)/2 pairs through the minimum image: exact (an identity);
// (2) dt <= Time step safety x critical_time_step() (the cell's own bound),
// and critical_time_step() is not above that of the same positions with
// every sphere shrunk to D_min: the lightest sphere governs the step;
// (3) the stress stays finite, the shear changes contacts and rebuilds the
// list. Measured (Dec 19 2026): D_max/D_min 9.86, 460 then 462 touching
// pairs, 10 rebuilds, dt = 0.2 x critical.
#include "micro/dry.h"
#include "verification/micro_dem_helpers.h"

#include <cmath>
#include <gtest/gtest.h>
#include <set>
#include <utility>

using namespace micro;

namespace
{
using PairSet = std::set<std::pair<std::uint32_t, std::uint32_t>>;

PairSet touching_from_list(const DryCell &c)
{
  PairSet s;
  for (const auto &p : c.pairs())
    if (c.geometry(p).gap < 0.0)
    {
      const std::uint32_t a = c.id(p.i), b = c.id(p.j);
      s.emplace(std::min(a, b), std::max(a, b));
    }
  return s;
}

PairSet touching_brute_force(const DryCell &c)
{
  PairSet s;
  const auto &sp = c.spheres();
  for (std::size_t i = 0; i < sp.size(); ++i)
    for (std::size_t j = i + 1; j < sp.size(); ++j)
    {
      const Vec3 d = c.cell().minimum_image(sp[j].x - sp[i].x);
      if (d.norm() < sp[i].radius + sp[j].radius)
      {
        const std::uint32_t a = c.id(i), b = c.id(j);
        s.emplace(std::min(a, b), std::max(a, b));
      }
    }
  return s;
}
} // namespace

TEST(Polydisperse, NeighbourSearchAndTimeStepAtSizeRatioTen)
{
  PackingParameters pp;
  pp.n_spheres              = 400;
  pp.d50                    = 1e-3;
  pp.size_ratio             = 10.0;
  pp.seed                   = 3;
  pp.pressure               = 50e3;
  pp.initial_solid_fraction = 0.2;
  pp.pressure_tolerance     = 0.02;
  pp.unbalanced_tolerance   = 0.02;
  const Packing p           = generate_packing(
      pp, dem_test::contact(), dem_test::damping(), dem_test::cell_parameters());
  double r_min = p.radius.front(), r_max = r_min;
  for (const double r : p.radius)
  {
    r_min = std::min(r_min, r);
    r_max = std::max(r_max, r);
  }
  ASSERT_GT(r_max / r_min, 7.0) << "the packing is not polydisperse enough";
  DryCell cell(
      p, {dem_test::contact()}, {dem_test::damping()}, dem_test::cell_parameters());
  const PairSet start = touching_brute_force(cell);
  ASSERT_GT(start.size(), p.size()); // a contact network
  EXPECT_EQ(touching_from_list(cell), start);

  // the time step: the cell's own bound, and the lightest sphere governs it
  EXPECT_LE(cell.time_step(),
            dem_test::cell_parameters().safety * cell.critical_time_step() * (1 + 1e-12));
  Packing mono = p;
  for (double &r : mono.radius)
    r = r_min;
  // the same positions with every sphere shrunk to r_min: no overlap, only
  // the per-sphere measure changes
  DryCell small(
      mono, {dem_test::contact()}, {dem_test::damping()}, dem_test::cell_parameters());
  EXPECT_LE(cell.critical_time_step(), small.critical_time_step() * (1 + 1e-12));

  BoundaryControl c;
  c.velocity_gradient(0, 1) = 5.0;
  cell.set_control(c);
  cell.step(3000);
  cell.measure_step();
  EXPECT_TRUE(cell.measure().stress.allFinite());
  EXPECT_GT(cell.rebuilds(), 1u) << "no rebuild: the search was not exercised";
  const PairSet end = touching_brute_force(cell);
  EXPECT_EQ(touching_from_list(cell), end);
  EXPECT_NE(end, start) << "the shear changed no contact: a weak test";
  std::printf("D_max/D_min %.2f: %zu touching pairs at the start, %zu after 3000 steps "
              "(%llu rebuilds), all in the neighbour list; dt %.3g s = %.3g x critical\n",
              r_max / r_min,
              start.size(),
              end.size(),
              static_cast<unsigned long long>(cell.rebuilds()),
              cell.time_step(),
              cell.time_step() / cell.critical_time_step());
}
