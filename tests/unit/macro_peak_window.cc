// Peak load over a settlement window (StepControl::peak_window, `Loading/Peak
// window`). One plane-strain Q1 element (1 m x 1 m) under a rough footing
// over its whole top, base fixed: every dof is prescribed, the vertical strain
// is e = settlement / 1 m and the footing pressure is the point's stress
// sigma(e) itself, so the load curve is known in closed form:
//   sigma = E e                                    for e <= e_p = 1 cm,
//   sigma = sigma_p (1 + r (e - e_p)) (1 + a sin(2 pi (e - e_p) / w))   after,
// with sigma_p = E e_p = 100 kPa, noise a = 5 %, w = 3.7 mm, settlement steps
// of 0.5 mm. Quantity: where the stage stops and which peak it reports.
// References (from the construction):
// - softening plateau (r = -0.5 /m, i.e. -0.5 %/cm): the largest sampled
//   pressure lies on the first crest (e - e_p < w); with a 1 cm window the
//   stage stops at the first step at least 1 cm past that sample (and less
//   than 1 cm + one step), reporting that sample as the peak;
// - the consecutive-step rate test (window 0, the previous behaviour) stops
//   at the first two falling steps after the first crest, before the second
//   crest (e - e_p < 2 w): it is fooled by the noise;
// - rising curve (r = +10 /m: +10 % over a 1 cm window, twice the noise
//   amplitude): no stop, the stage reaches its end (6 cm).
#include "unit/macro_modified_elastic.h"

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <macro/mesh.h>
#include <macro/problem.h>
#include <vector>

namespace
{
using namespace dealii;

constexpr double E = 10e6, e_p = 0.01, sigma_p = E * e_p, a = 0.05, w = 3.7e-3;

/// sigma_yy (compression positive) a closed-form function of the vertical
/// compression e = -eps_yy; a small elastic stiffness elsewhere.
std::unique_ptr<macro::MaterialPoint> curve(const double rate)
{
  return std::make_unique<macro_test::ModifiedElastic>(
      1e3,
      0.0,
      [rate](const macro::Strain3 &eps, macro::MaterialResponse &r)
      {
        const double e        = -eps[1][1];
        const double s        = e <= e_p ? E * e
                                         : sigma_p * (1.0 + rate * (e - e_p)) *
                                        (1.0 + a * std::sin(2.0 * M_PI * (e - e_p) / w));
        r.stress[1][1]        = -s;
        r.tangent[1][1][1][1] = E;
      });
}

struct Outcome
{
  macro::StageResult result;
  std::vector<double> settlement, pressure; ///< per accepted step
  double last_settlement() const { return settlement.back(); }
  /// settlement of the largest pressure of the callbacks
  double peak_settlement() const
  {
    return settlement[std::max_element(pressure.begin(), pressure.end()) -
                      pressure.begin()];
  }
  double peak_pressure() const
  {
    return *std::max_element(pressure.begin(), pressure.end());
  }
};

Outcome run(const double rate, const double window)
{
  macro::ProblemSettings<2> s;
  s.solver.fe_degree            = 1;
  s.solver.newton_tolerance     = 1e-10;
  s.solver.newton_abs_tolerance = 1e-9;
  s.footing.half_width          = 1.0;
  s.footing.rough               = true;
  s.dirichlet.push_back({2, ComponentMask(), nullptr}); // base fixed
  macro::Problem<2> problem(MPI_COMM_WORLD, s);
  macro::make_box_domain<2>(problem.triangulation(), 1.0, 1.0, 1.0, 1, 1, 1, 0);
  problem.setup([&](const Point<2> &, double) { return curve(rate); });
  macro::LoadStage stage;
  stage.name                  = "footing";
  stage.settlement            = [](double l) { return 0.06 * l; }; // to 6 cm
  stage.limit                 = macro::LimitMode::peak_load;
  stage.control.initial_step  = 0.5e-3 / 0.06; // 0.5 mm steps
  stage.control.max_step      = stage.control.initial_step;
  stage.control.min_step      = 0.1 * stage.control.initial_step;
  stage.control.plateau_ratio = 0.005;
  stage.control.peak_window   = window;
  stage.control.max_steps     = 1000;
  Outcome o;
  o.result = problem.run_stage(stage,
                               [&](const macro::StepInfo &i)
                               {
                                 o.settlement.push_back(i.settlement);
                                 o.pressure.push_back(i.pressure);
                               });
  return o;
}
} // namespace

TEST(MacroPeakWindow, StopsOneWindowPastTheLargestPressure)
{
  const double step = 0.5e-3, window = 0.01;
  const Outcome o = run(-0.5, window);
  ASSERT_TRUE(o.result.limit_detected) << o.result.message;
  EXPECT_FALSE(o.result.reached_end);
  // the sampled peak is on the first crest, 5 % above sigma_p
  EXPECT_GT(o.peak_settlement(), e_p);
  EXPECT_LT(o.peak_settlement(), e_p + w);
  EXPECT_GT(o.peak_pressure(), 1.04 * sigma_p);
  // reported as the stage's peak
  EXPECT_DOUBLE_EQ(o.result.peak_pressure, o.peak_pressure());
  // stops one window after it, not earlier and not a step later
  const double past = o.last_settlement() - o.peak_settlement();
  EXPECT_GE(past, window - 1e-12);
  EXPECT_LT(past, window + step - 1e-12);
  EXPECT_NE(o.result.message.find("no larger reaction"), std::string::npos)
      << o.result.message;
}

TEST(MacroPeakWindow, TheConsecutiveStepTestIsFooledByTheNoise)
{
  const Outcome o = run(-0.5, 0.0);
  ASSERT_TRUE(o.result.limit_detected) << o.result.message;
  EXPECT_LT(o.last_settlement(), e_p + 2 * w); // before the second crest
}

TEST(MacroPeakWindow, ARisingNoisyCurveRunsToItsEnd)
{
  const Outcome o = run(10.0, 0.01);
  EXPECT_TRUE(o.result.reached_end) << o.result.message;
  EXPECT_FALSE(o.result.limit_detected);
  EXPECT_NEAR(o.last_settlement(), 0.06, 1e-12);
}
