// A material point that fails on one rank only (issue 19): every rank must
// cut the step, or stop the stage, together, with no deadlock and with the
// same diagnostic. Run at 1 and 2 ranks by ctest (TIMEOUT 120 s in
// tests/CMakeLists.txt: a rank that went on alone into the next collective
// would hang there until ctest kills it).
// Setting: a plane-strain Q1 strip 4 m x 1 m of 4 x 1 cells (p4est gives 2
// cells to each of 2 ranks), base fixed, top pushed down 1 mm at lambda = 1
// (eps_yy = -1e-3), sides free, linear elastic (E = 10 MPa, nu = 0.3). Only
// the points of the right-most cell (x > 3 m) are fragile, so at 2 ranks the
// failing points live on one rank (asserted: exactly one rank holds them).
// Cases, quantities and references (from the construction):
//  1. Transient: a fragile point refuses a trial whose strain is more than
//     3e-4 from its committed strain (a DEM cell that cannot follow a large
//     increment); steps of 0.5 (5e-4) are refused, a cut step of 0.25 passes.
//     Newton and IMPL-EX: the stage reaches lambda = 1 with >= 1 cut, the
//     same steps, cuts and load factors on every rank, and the mean vertical
//     stress of all points at the end equals the elastic strip's (from a run
//     without fragile points) to 1e-9 relative (linear elasticity: path
//     independent).
//  2. Persistent: a fragile point fails at |eps_yy| > 6e-4. Newton, IMPL-EX
//     and explicit dynamics stop below lambda = 0.6 + one step with
//     reached_end = false (LimitMode::non_convergence), the same message on
//     every rank, which names the failing point ("of cell", its position,
//     and the point's reason "the cell tore").
#include "unit/macro_modified_elastic.h"

#include <cmath>
#include <deal.II/base/mpi.h>
#include <gtest/gtest.h>
#include <macro/materials/linear_elastic.h>
#include <macro/mesh.h>
#include <macro/problem.h>
#include <string>

namespace
{
using namespace dealii;

/// Linear elastic; a fragile point fails a trial (ok = false) by the rule
/// of the case: `increment` > 0: strain farther than that from the committed
/// strain; `limit` > 0: |eps_yy| beyond it.
class Fragile : public macro::MaterialPoint
{
 public:
  Fragile(const bool fragile, const double increment, const double limit)
      : elastic_(10e6, 0.3)
      , fragile_(fragile)
      , increment_(increment)
      , limit_(limit)
  {
  }
  macro::MaterialResponse trial(const macro::Strain3 &e) override
  {
    trial_                    = e;
    macro::MaterialResponse r = elastic_.trial(e);
    if (fragile_ && ((increment_ > 0.0 && (e - committed_).norm() > increment_) ||
                     (limit_ > 0.0 && std::abs(e[1][1]) > limit_)))
      r.ok = false;
    return r;
  }
  std::string last_trial_problem() const override { return "the cell tore"; }
  void commit() override
  {
    committed_ = trial_;
    elastic_.commit();
  }
  void revert() override
  {
    trial_ = committed_;
    elastic_.revert();
  }
  macro::MaterialState state() const override { return elastic_.state(); }
  void save(std::vector<double> &d) const override { elastic_.save(d); }
  void load(const std::vector<double> &d) override { elastic_.load(d); }
  std::unique_ptr<macro::MaterialPoint> clone() const override
  {
    return std::make_unique<Fragile>(*this);
  }

 private:
  macro::LinearElastic elastic_;
  bool fragile_;
  double increment_, limit_;
  macro::Strain3 committed_, trial_;
};

struct Outcome
{
  macro::StageResult result;
  std::vector<double> load_factors;
  double reaction           = 0.0; // mean -sigma_yy of all points [Pa]
  unsigned int fragile_here = 0;   // fragile points on this rank
};

Outcome run(const macro::SolutionStrategy strategy,
            const bool with_fragile,
            const double increment,
            const double limit)
{
  macro::ProblemSettings<2> s;
  s.solver.fe_degree = 1;
  s.solver.strategy  = strategy;
  if (strategy == macro::SolutionStrategy::explicit_dynamics)
  {
    s.solver.explicit_dynamics.substeps  = 20;
    s.solver.explicit_dynamics.tolerance = 0.0;
  }
  macro_test::fix_base_push_top(s);
  macro::Problem<2> problem(MPI_COMM_WORLD, s);
  macro::make_box_domain<2>(problem.triangulation(), 4.0, 1.0, 1.0, 4, 1, 1, 0);
  Outcome o;
  problem.setup(
      [&](const Point<2> &x, double)
      {
        const bool fragile = with_fragile && x[0] > 3.0;
        o.fragile_here += fragile ? 1 : 0;
        return std::make_unique<Fragile>(fragile, increment, limit);
      });
  macro::LoadStage stage;
  stage.dirichlet            = [](double l) { return l; };
  stage.control.initial_step = 0.5;
  stage.control.max_step     = 0.5;
  stage.control.min_step     = 0.1;
  stage.control.growth       = 1.0;
  stage.limit                = macro::LimitMode::non_convergence; // report, not throw
  o.result                   = problem.run_stage(
      stage, [&](const macro::StepInfo &i) { o.load_factors.push_back(i.load_factor); });
  // the mean vertical stress of all points (compression negative here)
  double sum = 0.0, n = 0.0;
  for (const auto &cell : problem.dof_handler().active_cell_iterators())
    if (cell->is_locally_owned())
      for (const auto &d : problem.point_data(cell))
      {
        sum += d->point->state().effective_stress[1][1];
        n += 1.0;
      }
  o.reaction =
      -Utilities::MPI::sum(sum, MPI_COMM_WORLD) / Utilities::MPI::sum(n, MPI_COMM_WORLD);
  return o;
}

const MPI_Comm world = MPI_COMM_WORLD;

/// Every rank holds the same value (exact).
template <class T>
void same_on_all_ranks(const T v, const char *what)
{
  EXPECT_EQ(Utilities::MPI::min(v, world), Utilities::MPI::max(v, world)) << what;
}

void fragile_on_one_rank(const Outcome &o)
{
  const unsigned int ranks_with =
      Utilities::MPI::sum(o.fragile_here > 0 ? 1u : 0u, world);
  EXPECT_EQ(ranks_with, 1u) << "the fragile points are not on exactly one rank";
}

void same_message(const std::string &m)
{
  const auto all = Utilities::MPI::all_gather(world, m);
  for (const auto &x : all)
    EXPECT_EQ(x, all[0]);
}
} // namespace

TEST(MacroOneRankFailure, TransientFailureCutsTheStepOnEveryRank)
{
  for (const auto strategy :
       {macro::SolutionStrategy::newton, macro::SolutionStrategy::impl_ex})
  {
    const Outcome ref = run(strategy, false, 3e-4, 0.0);
    const Outcome o   = run(strategy, true, 3e-4, 0.0);
    fragile_on_one_rank(o);
    EXPECT_TRUE(o.result.reached_end) << o.result.message;
    EXPECT_GE(o.result.cuts, 1u);
    EXPECT_EQ(ref.result.cuts, 0u);
    same_on_all_ranks(o.result.cuts, "cuts");
    same_on_all_ranks(o.result.steps, "steps");
    same_on_all_ranks(o.load_factors.size(), "converged steps");
    for (const double l : o.load_factors)
      same_on_all_ranks(l, "load factor");
    EXPECT_GT(ref.reaction, 0.0);
    EXPECT_NEAR(o.reaction, ref.reaction, 1e-9 * ref.reaction);
    std::printf("strategy %d: %u steps, %u cuts, mean -sigma_yy %.9g Pa (elastic %.9g)\n",
                int(strategy),
                o.result.steps,
                o.result.cuts,
                o.reaction,
                ref.reaction);
  }
}

TEST(MacroOneRankFailure, PersistentFailureStopsEveryRankWithTheSameDiagnostic)
{
  for (const auto strategy : {macro::SolutionStrategy::newton,
                              macro::SolutionStrategy::impl_ex,
                              macro::SolutionStrategy::explicit_dynamics})
  {
    const Outcome o = run(strategy, true, 0.0, 6e-4);
    fragile_on_one_rank(o);
    EXPECT_FALSE(o.result.reached_end);
    same_on_all_ranks(o.result.steps, "steps");
    same_on_all_ranks(o.result.cuts, "cuts");
    const double last = o.load_factors.empty() ? 0.0 : o.load_factors.back();
    EXPECT_LE(last, 0.6 + 1e-12);
    same_on_all_ranks(last, "last load factor");
    same_message(o.result.message);
    const std::string &m = o.result.message;
    std::printf("strategy %d: stopped after %u steps at %g: %s\n",
                int(strategy),
                o.result.steps,
                last,
                m.c_str());
    EXPECT_NE(m.find("of cell"), std::string::npos) << m;
    EXPECT_NE(m.find("the cell tore"), std::string::npos) << m;
    EXPECT_NE(m.find(") m"), std::string::npos) << m;
  }
}
