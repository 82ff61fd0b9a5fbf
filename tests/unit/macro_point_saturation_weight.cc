// The unit weight of a point follows the point's own degree of saturation
// (MaterialPoint::degree_of_saturation, issue #24: a wet DEM cell's S_r), with
// Material's S_r as the fallback of points without one. One plane-strain Q1
// element (1 m x 1 m, base fixed, sides and top free) of a linear elastic
// material (E = 10 MPa, nu = 0.3) under its own weight, gravity 0 -> 1 by
// Newton (linear: one iteration). The body force is (0, -gamma):
// ProblemSettings::body_force with gamma(S_r = 0.2) of the fallback, and
// ProblemSettings::body_force_at_saturation with gamma(S_r) =
// g [(1 - n) rho_s + n S_r rho_w] (n = 0.4, rho_s = 2650, rho_w = 1000 kg/m^3,
// g = 9.81 m/s^2).
// Quantity: the largest displacement at gravity 1.
// Reference (linear elasticity: the displacement is proportional to the body
//   force): a point whose own S_r is 0.9 moves gamma(0.9) / gamma(0.2) =
//   1.16767 times as far as a point without one (tolerance 1e-9 relative); a
//   point without one (degree_of_saturation < 0) moves as far as with no
//   body_force_at_saturation set at all (bit for bit). The test fails if the
//   point's own S_r is ignored (the ratio would be 1).
#include "unit/macro_modified_elastic.h"

#include <cmath>
#include <gtest/gtest.h>
#include <macro/mesh.h>
#include <macro/problem.h>

namespace
{
using namespace dealii;

constexpr double g = 9.81, n = 0.4, rho_s = 2650.0, rho_w = 1000.0;
double gamma_at(const double sr)
{
  return g * ((1.0 - n) * rho_s + n * sr * rho_w);
}

/// Elastic, with its own degree of saturation (negative: none).
class WetElastic : public macro_test::ModifiedElastic
{
 public:
  explicit WetElastic(const double sr)
      : ModifiedElastic(
            10e6, 0.3, [](const macro::Strain3 &, macro::MaterialResponse &) {})
      , sr_(sr)
  {
  }
  double degree_of_saturation() const override { return sr_; }
  std::unique_ptr<macro::MaterialPoint> clone() const override
  {
    return std::make_unique<WetElastic>(*this);
  }

 private:
  double sr_;
};

/// The largest displacement at gravity 1 of points with own S_r `sr`.
double settlement(const double sr, const bool with_saturation_force)
{
  macro::ProblemSettings<2> s;
  s.solver.fe_degree = 1;
  s.dirichlet.push_back({2, ComponentMask(), nullptr}); // base fixed
  s.body_force = [](const Point<2> &)
  {
    Tensor<1, 2> b;
    b[1] = -gamma_at(0.2); // Material's S_r
    return b;
  };
  if (with_saturation_force)
    s.body_force_at_saturation = [](const Point<2> &, const double own)
    {
      Tensor<1, 2> b;
      b[1] = -gamma_at(own);
      return b;
    };
  macro::Problem<2> problem(MPI_COMM_WORLD, s);
  macro::make_box_domain<2>(problem.triangulation(), 1.0, 1.0, 1.0, 1, 1, 1, 0);
  problem.setup([&](const Point<2> &, double)
                { return std::make_unique<WetElastic>(sr); });
  macro::LoadStage stage;
  stage.gravity              = [](double l) { return l; };
  stage.control.initial_step = 1.0;
  stage.control.max_step     = 1.0;
  const macro::StageResult r = problem.run_stage(stage, nullptr);
  EXPECT_TRUE(r.reached_end) << r.message;
  return problem.solution().linfty_norm();
}
} // namespace

TEST(MacroPointSaturationWeight, OwnSaturationSetsTheUnitWeight)
{
  const double none  = settlement(-1.0, true);
  const double plain = settlement(-1.0, false);
  const double own   = settlement(0.9, true);
  std::printf("largest displacement: fallback %.6e m, own S_r 0.9 %.6e m, ratio %.6f "
              "(gamma ratio %.6f)\n",
              none,
              own,
              own / none,
              gamma_at(0.9) / gamma_at(0.2));
  ASSERT_GT(none, 0.0);
  EXPECT_EQ(none, plain); // no own S_r: Material's unit weight, bit for bit
  EXPECT_NEAR(own / none, gamma_at(0.9) / gamma_at(0.2), 1e-9);
  // and without the settings' function the point's own S_r is not used
  EXPECT_EQ(settlement(0.9, false), plain);
}
