// Newton acceptance at a noise floor (SolverSettings::newton_noise_tolerance,
// `Macro/Newton noise tolerance`). One plane-strain Q1 element (1 m x 1 m,
// base fixed, top pushed down 1 mm in 2 steps, sides free) of a linear
// elastic material (E = 10 MPa, nu = 0.3) whose stress carries a
// deterministic "relaxation noise" of amplitude 100 Pa: sigma + 100 sin(1e7
// eps_xx) I, with the elastic tangent (a stand-in for DEM points relaxed to a
// finite unbalanced-force tolerance: their stress is not a smooth function of
// the strain). Quantity: whether the stage reaches its end and how the steps
// are flagged. References (from the construction): with the Newton tolerance
// 1e-8 alone the residual cannot fall below the noise (~1e-2 of |f_int| +
// |f_ext|), so the stage does not reach its end; with a noise tolerance of
// 0.2 (above that floor) every step is accepted after >= 2 iterations and
// reports at_noise_floor; with a noise tolerance of 1e-4 (below the floor)
// the stage fails again: the floor acceptance never loosens more than its
// stated tolerance. Without the noise (amplitude 0) Newton converges at the
// Newton tolerance and no step is flagged.
// Best iterate (SolverSettings::newton_patience): with the stagnation rule
// reduced to "the residual rose" (ratio 1) and a patience of 2 iterations,
// every step ends at its best iterate: the accepted residual_ratio equals the
// smallest |r|/scale the step printed (from iteration 1 on; 6 printed digits),
// lies below the noise tolerance, and is below the last iterate's residual in
// at least one step (so the solution did go back); with the noise tolerance
// below the floor the stage still fails.
#include "unit/macro_modified_elastic.h"

#include <algorithm>
#include <cmath>
#include <deal.II/base/function.h>
#include <gtest/gtest.h>
#include <macro/mesh.h>
#include <macro/problem.h>
#include <sstream>
#include <string>
#include <vector>

namespace
{
using namespace dealii;

/// sigma + amplitude sin(1e7 eps_xx) I with the elastic tangent.
std::unique_ptr<macro::MaterialPoint> noisy(const double amplitude)
{
  return std::make_unique<macro_test::ModifiedElastic>(
      10e6,
      0.3,
      [amplitude](const macro::Strain3 &e, macro::MaterialResponse &r)
      { r.stress += amplitude * std::sin(1e7 * e[0][0]) * unit_symmetric_tensor<3>(); });
}

struct Outcome
{
  bool reached_end   = false;
  unsigned int steps = 0, flagged = 0, min_iterations = 1000;
  std::vector<double> residual_ratio; ///< per accepted step
};

Outcome run(const double amplitude,
            const double noise_tolerance,
            const double stagnation_ratio = 0.5,
            const unsigned int patience   = 0,
            const bool verbose            = false)
{
  macro::ProblemSettings<2> s;
  s.solver.fe_degree               = 1;
  s.solver.newton_tolerance        = 1e-8;
  s.solver.newton_abs_tolerance    = 1e-12;
  s.solver.newton_noise_tolerance  = noise_tolerance;
  s.solver.newton_stagnation_ratio = stagnation_ratio;
  s.solver.newton_patience         = patience;
  s.solver.verbose                 = verbose;
  s.solver.max_newton_iterations   = 10;
  s.solver.line_search             = false;
  // base (id 2) fixed, top (id 3) pushed down; sides free
  macro_test::fix_base_push_top(s);
  macro::Problem<2> problem(MPI_COMM_WORLD, s);
  macro::make_box_domain<2>(problem.triangulation(), 1.0, 1.0, 1.0, 1, 1, 1, 0);
  problem.setup([&](const Point<2> &, double) { return noisy(amplitude); });
  macro::LoadStage stage;
  stage.dirichlet            = [](double l) { return l; };
  stage.control.initial_step = 0.5;
  stage.control.max_step     = 0.5;
  stage.control.min_step     = 0.1;
  stage.limit                = macro::LimitMode::non_convergence; // report, not throw
  Outcome o;
  const macro::StageResult r =
      problem.run_stage(stage,
                        [&](const macro::StepInfo &i)
                        {
                          o.flagged += i.at_noise_floor ? 1 : 0;
                          o.residual_ratio.push_back(i.residual_ratio);
                          o.min_iterations =
                              std::min(o.min_iterations, i.newton_iterations);
                        });
  o.reached_end = r.reached_end;
  o.steps       = r.steps;
  return o;
}
} // namespace

TEST(MacroNewtonNoiseFloor, AcceptsAStagnatingResidualOnlyBelowItsTolerance)
{
  const Outcome smooth = run(0.0, 0.0);
  EXPECT_TRUE(smooth.reached_end);
  EXPECT_EQ(smooth.flagged, 0u);

  const Outcome strict = run(100.0, 0.0);
  EXPECT_FALSE(strict.reached_end);

  const Outcome floor = run(100.0, 0.2);
  EXPECT_TRUE(floor.reached_end);
  EXPECT_EQ(floor.flagged, floor.steps);
  EXPECT_GE(floor.min_iterations, 2u);

  const Outcome tight = run(100.0, 1e-4);
  EXPECT_FALSE(tight.reached_end);
  std::printf("smooth: %u steps; noisy: strict end %d, floor 0.2: %u steps all flagged, "
              "floor 1e-4: end %d\n",
              smooth.steps,
              strict.reached_end ? 1 : 0,
              floor.steps,
              tight.reached_end ? 1 : 0);
}

// Per attempted step (a "newton 0" line starts one), the |r|/scale of its
// iterations 1, 2, ... as printed by SolverSettings::verbose.
std::vector<std::vector<double>> printed_ratios(const std::string &log)
{
  std::vector<std::vector<double>> steps;
  std::istringstream in(log);
  std::string line;
  while (std::getline(in, line))
  {
    std::istringstream w(line);
    std::string word, bar, scale;
    unsigned int it = 0;
    double r = 0.0, sc = 0.0;
    if (!(w >> word >> it >> bar >> r >> scale >> sc) || word != "newton")
      continue;
    if (it == 0)
      steps.emplace_back();
    else if (!steps.empty())
      steps.back().push_back(r / sc);
  }
  return steps;
}

TEST(MacroNewtonNoiseFloor, AcceptsTheBestIterateWhenPatienceRunsOut)
{
  testing::internal::CaptureStdout();
  const Outcome best    = run(100.0, 0.2, 1.0, 2, true);
  const std::string log = testing::internal::GetCapturedStdout();
  ASSERT_TRUE(best.reached_end);
  EXPECT_EQ(best.flagged, best.steps);
  const auto printed = printed_ratios(log);
  ASSERT_EQ(printed.size(), best.steps) << log; // no cut: one attempt per step
  unsigned int went_back = 0;
  for (unsigned int k = 0; k < best.steps; ++k)
  {
    ASSERT_FALSE(printed[k].empty());
    const double smallest = *std::min_element(printed[k].begin(), printed[k].end());
    EXPECT_NEAR(best.residual_ratio[k], smallest, 2e-5 * smallest) << "step " << k;
    EXPECT_LE(best.residual_ratio[k], 0.2);
    went_back += best.residual_ratio[k] < printed[k].back() * (1 - 1e-5) ? 1 : 0;
  }
  EXPECT_GE(went_back, 1u) << log;

  const Outcome tight = run(100.0, 1e-4, 1.0, 2);
  EXPECT_FALSE(tight.reached_end);

  const Outcome smooth = run(0.0, 0.2, 1.0, 2);
  ASSERT_TRUE(smooth.reached_end);
  EXPECT_EQ(smooth.flagged, 0u);
  for (const double r : smooth.residual_ratio)
    EXPECT_LE(r, 1e-8);
  std::printf(
      "best iterate: %u steps, went back in %u, residual ratios", best.steps, went_back);
  for (const double r : best.residual_ratio)
    std::printf(" %.3g", r);
  std::printf("\n");
}
