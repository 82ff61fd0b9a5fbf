// Cost-weighted repartitioning (macro::Problem::repartition, the mechanism of
// fe2's Coupling/Repartition every; docs/fe2.md §Parallel) on the
// elastoplastic footing of macro_ranks_agree (Mohr-Coulomb with suction
// stress, FE_Q(2), 112 cells). Artificial cost model, for this test only: a
// cell weighs 20 near the footing (centre x < 2 m) and 1 elsewhere (the
// fe2 driver uses the measured DEM time instead; measured times are noisy, so
// the algorithm is checked on fixed weights).
//  (a) Balance: after repartition() the weight per rank is within one cell's
//      weight (20) of the mean (p4est cuts the space-filling curve into
//      contiguous pieces: one cell is the granularity); on 2 ranks the
//      partition by cell count is unbalanced for these weights (checked, so
//      the test can fail) and cells move; every cell is owned exactly once and
//      every point still exists.
//  (b) Same result: three settlement steps with a repartitioning after each
//      (weights alternating between "footing heavy" and "far field heavy", so
//      cells move every time and the plastic point states, the displacement and
//      the dof numbering change hands) give the footing reactions of the run
//      without repartitioning to 1e-8 relative (Newton tolerance 1e-10; a
//      different partition changes the order of MUMPS's and the assembly's
//      floating-point sums, nothing else), and the same number of Newton
//      iterations. Run at 1 and 2 ranks by ctest.
//  (c) The same with explicit dynamics (below).
#include "macro/materials/mohr_coulomb.h"
#include "macro/mesh.h"
#include "macro/problem.h"

#include <cmath>
#include <gtest/gtest.h>

namespace
{
using namespace dealii;

macro::ProblemSettings<2> settings()
{
  macro::ProblemSettings<2> s;
  s.solver.fe_degree        = 2;
  s.solver.newton_tolerance = 1e-10;
  s.footing.half_width      = 1.0;
  ComponentMask mx(2, false), all(2, true);
  mx.set(0, true);
  s.dirichlet = {{0, mx, nullptr}, {1, mx, nullptr}, {2, all, nullptr}};
  return s;
}

macro::MaterialFactory<2> factory()
{
  macro::MohrCoulombParameters mc;
  mc.youngs_modulus  = 2.0e7;
  mc.poisson_ratio   = 0.3;
  mc.friction_angle  = 20.0 * M_PI / 180.0;
  mc.dilatancy_angle = 10.0 * M_PI / 180.0;
  return [mc](const Point<2> &, double)
  { return std::make_unique<macro::MohrCoulombPoint>(mc, 20e3, 20e3); };
}

void build(macro::Problem<2> &problem)
{
  macro::make_footing_domain<2>(
      problem.triangulation(), 10.0, 6.0, 0.0, 1.0, 4, 10, 8, 1, 0);
  problem.setup(factory());
}

using Cell = Triangulation<2>::cell_iterator;

unsigned int weight(const Cell &cell, const bool footing_heavy)
{
  return (cell->center()[0] < 2.0) == footing_heavy ? 20u : 1u;
}

/// Summed weight of this rank's cells, and its owned cells / points.
double rank_weight(macro::Problem<2> &p,
                   const bool heavy,
                   unsigned int &cells,
                   unsigned int &points)
{
  double w = 0.0;
  cells = points = 0;
  for (const auto &cell : p.triangulation().active_cell_iterators())
    if (cell->is_locally_owned())
    {
      w += weight(cell, heavy);
      ++cells;
      for (const auto &d : p.point_data(cell))
        points += d->point ? 1 : 0;
    }
  return w;
}
} // namespace

TEST(MacroRepartition, WeightsBalancedToOneCell)
{
  const MPI_Comm comm        = MPI_COMM_WORLD;
  const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(comm);
  macro::Problem<2> problem(comm, settings());
  build(problem);
  const unsigned int n_cells = problem.triangulation().n_global_active_cells();
  const unsigned int n_q     = problem.n_quadrature_points();
  unsigned int cells = 0, points = 0;
  const double w0     = rank_weight(problem, true, cells, points);
  const double total  = Utilities::MPI::sum(w0, comm);
  const double mean   = total / n_ranks;
  const double before = Utilities::MPI::max(w0, comm);
  const unsigned int moved =
      problem.repartition([](const Cell &c) { return weight(c, true); }, factory());
  const double w1    = rank_weight(problem, true, cells, points);
  const double after = Utilities::MPI::max(w1, comm);
  if (Utilities::MPI::this_mpi_process(comm) == 0)
    std::printf("ranks %u: weight max/mean %.3f before, %.3f after, %u cells moved\n",
                n_ranks,
                before / mean,
                after / mean,
                moved);
  EXPECT_EQ(Utilities::MPI::sum(cells, comm), n_cells);
  EXPECT_EQ(Utilities::MPI::sum(points, comm), n_q);
  EXPECT_EQ(Utilities::MPI::sum(w1, comm), total);
  EXPECT_LE(after, mean + 20.0) << "balanced to within one cell's weight";
  EXPECT_EQ(problem.partition_version(), 1u);
  if (n_ranks == 2)
  {
    EXPECT_GT(before, mean + 20.0) << "the count partition must be unbalanced here";
    EXPECT_GT(moved, 0u);
    EXPECT_GT(Utilities::MPI::min(cells, comm), 0u);
  }
  else
    EXPECT_EQ(moved, 0u);
}

namespace
{
/// The footing reactions of three settlement steps, with or without a
/// repartitioning after each (weights alternating, so that cells move every
/// time); `s` picks the solution strategy.
std::vector<double> three_steps(const macro::ProblemSettings<2> &s,
                                const bool repartition,
                                std::vector<unsigned int> &its,
                                unsigned int &moved)
{
  const MPI_Comm comm = MPI_COMM_WORLD;
  macro::Problem<2> problem(comm, s);
  build(problem);
  macro::LoadStage stage;
  stage.settlement           = [](double l) { return 0.015 * l; };
  stage.control.initial_step = stage.control.max_step = 1.0 / 3.0;
  stage.control.growth                                = 1.0;
  stage.control.max_new_failure_share                 = 1.0;
  std::vector<double> r;
  moved = 0;
  problem.run_stage(stage,
                    [&](const macro::StepInfo &i)
                    {
                      r.push_back(i.reaction);
                      its.push_back(i.newton_iterations);
                      if (repartition)
                      {
                        const bool heavy = i.step % 2 == 1;
                        moved += problem.repartition([heavy](const Cell &c)
                                                     { return weight(c, heavy); },
                                                     factory());
                      }
                    });
  return r;
}
} // namespace

// (c) Explicit dynamics through a repartitioning: the nodal velocity and the
// stage's lumped mass move with the cells. Three load steps of 40 time steps
// with no hold (the nodes still move at each step's end, so a velocity reset
// to rest, as before Dec 25, 2026, moves the next reaction by percents) give
// the reactions of the run without repartitioning to 1e-8 relative (round-off
// of the other partition's sums only).
TEST(MacroRepartition, ExplicitSameResultAsWithout)
{
  auto s                                   = settings();
  s.solver.strategy                        = macro::SolutionStrategy::explicit_dynamics;
  s.solver.explicit_dynamics.substeps      = 40;
  s.solver.explicit_dynamics.tolerance     = 0.0;
  s.solver.explicit_dynamics.hold_substeps = 0;
  std::vector<unsigned int> its_a, its_b;
  unsigned int moved_a = 0, moved_b = 0;
  const auto a = three_steps(s, false, its_a, moved_a);
  const auto b = three_steps(s, true, its_b, moved_b);
  ASSERT_EQ(a.size(), 3u);
  ASSERT_EQ(b.size(), a.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k)
  {
    EXPECT_NEAR(b[k], a[k], 1e-8 * std::abs(a[k])) << "step " << k + 1;
    worst = std::max(worst, std::abs(b[k] - a[k]) / std::abs(a[k]));
  }
  if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::printf("explicit: reactions with/without repartitioning: max rel. difference "
                "%.3g, %u cells moved\n",
                worst,
                moved_b);
  if (Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD) == 2)
  {
    EXPECT_GT(moved_b, 0u) << "the test must move cells";
  }
}

TEST(MacroRepartition, SameResultAsWithout)
{
  const MPI_Comm comm = MPI_COMM_WORLD;
  const auto run =
      [&](const bool repartition, std::vector<unsigned int> &its, unsigned int &moved)
  { return three_steps(settings(), repartition, its, moved); };
  std::vector<unsigned int> its_a, its_b;
  unsigned int moved_a = 0, moved_b = 0;
  const auto a = run(false, its_a, moved_a);
  const auto b = run(true, its_b, moved_b);
  ASSERT_EQ(a.size(), 3u);
  ASSERT_EQ(b.size(), a.size());
  EXPECT_EQ(its_a, its_b);
  double worst = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k)
  {
    EXPECT_NEAR(b[k], a[k], 1e-8 * std::abs(a[k])) << "step " << k + 1;
    worst = std::max(worst, std::abs(b[k] - a[k]) / std::abs(a[k]));
  }
  if (Utilities::MPI::this_mpi_process(comm) == 0)
    std::printf("reactions with/without repartitioning: max rel. difference %.3g, %u "
                "cells moved\n",
                worst,
                moved_b);
  if (Utilities::MPI::n_mpi_processes(comm) == 2)
  {
    EXPECT_GT(moved_b, 0u) << "the test must move cells";
  }
}
