// Explicit dynamics names the point that could not be evaluated (issue 17:
// the FE² slope stopped at gravity factor 2.8 with "a point could not be
// evaluated" and nothing else). One plane-strain Q1 element (1 m x 1 m, base
// fixed, top pushed down 1 mm in 2 load steps of 20 time steps each, sides
// free) of a linear elastic material (E = 10 MPa, nu = 0.3) whose trial
// throws once the vertical strain is beyond 7.5e-4 in magnitude (a stand-in for
// a DEM cell that cannot follow its strain: "the cell is too small for the
// search range"). Quantities and references (from the construction): the
// first load step (|eps_yy| <= 5e-4) ends; the second fails inside its time
// steps, and the stage's message names the point ("point q of cell 0_0: at
// (x, y) m"), the reason (the exception's message), the load factors of the
// step (from 0.5 to 1) and the displacement growth within it (from the
// committed 5e-4 m). A failure without an exception takes its reason from
// MaterialPoint::last_trial_problem(). The failed step is not kept: after the
// stage the displacement (max |u| = 5e-4 m) and the point's stress are those
// of the converged step, and StageResult holds how far the failed step ran
// (a load factor in (0.5, 1], a displacement beyond the 7.5e-4 m at which the
// point failed).
#include "unit/macro_modified_elastic.h"

#include <cmath>
#include <deal.II/base/function.h>
#include <gtest/gtest.h>
#include <macro/mesh.h>
#include <macro/problem.h>
#include <stdexcept>
#include <string>

namespace
{
using namespace dealii;

/// Elastic, but a trial beyond |eps_yy| = 7.5e-4 fails: by an exception, or
/// with ok = false and a reason of its own.
class Brittle : public macro_test::ModifiedElastic
{
 public:
  explicit Brittle(const bool throws)
      : ModifiedElastic(10e6,
                        0.3,
                        [throws](const macro::Strain3 &e, macro::MaterialResponse &r)
                        {
                          if (std::abs(e[1][1]) <= 7.5e-4)
                            return;
                          if (throws)
                            throw std::runtime_error("strain beyond 7.5e-4");
                          r.ok = false;
                        })
  {
  }
  std::string last_trial_problem() const override { return "the cell tore"; }
  std::unique_ptr<macro::MaterialPoint> clone() const override
  {
    return std::make_unique<Brittle>(*this);
  }
};

std::string failure_message(const bool throws)
{
  macro::ProblemSettings<2> s;
  s.solver.fe_degree                   = 1;
  s.solver.strategy                    = macro::SolutionStrategy::explicit_dynamics;
  s.solver.explicit_dynamics.substeps  = 20;
  s.solver.explicit_dynamics.tolerance = 0.0;
  macro_test::fix_base_push_top(s);
  macro::Problem<2> problem(MPI_COMM_WORLD, s);
  macro::make_box_domain<2>(problem.triangulation(), 1.0, 1.0, 1.0, 1, 1, 1, 0);
  problem.setup([&](const Point<2> &, double)
                { return std::make_unique<Brittle>(throws); });
  macro::LoadStage stage;
  stage.dirichlet            = [](double l) { return l; };
  stage.control.initial_step = 0.5;
  stage.control.max_step     = 0.5;
  stage.control.min_step     = 0.5;
  stage.limit                = macro::LimitMode::non_convergence; // report, not throw
  double stress_yy           = 0.0; // of the first point after the converged step
  auto first_point_stress    = [&]()
  {
    for (const auto &cell : problem.dof_handler().active_cell_iterators())
      return problem.point_data(cell)[0]->point->state().effective_stress[1][1];
    return 0.0;
  };
  const macro::StageResult r = problem.run_stage(
      stage, [&](const macro::StepInfo &) { stress_yy = first_point_stress(); });
  EXPECT_EQ(r.steps, 1u) << r.message;
  EXPECT_FALSE(r.reached_end);
  // the failed step is not kept: the displacement and the points are the
  // converged step's, and how far the step ran is in the result
  EXPECT_NEAR(problem.solution().linfty_norm(), 5e-4, 1e-12);
  EXPECT_EQ(first_point_stress(), stress_yy);
  EXPECT_LT(stress_yy, 0.0);
  EXPECT_GT(r.failed_attempt_load_factor, 0.5);
  EXPECT_LE(r.failed_attempt_load_factor, 1.0);
  EXPECT_GT(r.failed_attempt_displacement, 7.5e-4 - 1e-12);
  return r.message;
}
} // namespace

TEST(MacroExplicitPointFailure, NamesThePointTheReasonAndTheGrowth)
{
  for (const bool throws : {true, false})
  {
    const std::string m = failure_message(throws);
    std::printf("%s\n", m.c_str());
    EXPECT_NE(m.find("a point could not be evaluated at load factor 1"),
              std::string::npos);
    EXPECT_NE(m.find("of the step from 0.5"), std::string::npos);
    EXPECT_NE(m.find("of cell 0_0: at ("), std::string::npos);
    EXPECT_NE(m.find(throws ? ") m: strain beyond 7.5e-4" : ") m: the cell tore"),
              std::string::npos);
    EXPECT_NE(m.find("went from 0.0005 m to"), std::string::npos);
  }
}
