// A synthetic material point for the macro Newton/stage tests: linear
// elasticity whose trial response (stress and tangent) a test function then
// changes, e.g. to add deterministic noise or to impose a closed-form load
// curve. State, commit/revert and save/load are the elastic point's. PushTop:
// the prescribed displacement of those tests' top face (1 mm down at lambda = 1).
#pragma once

#include <deal.II/base/function.h>
#include <functional>
#include <macro/materials/linear_elastic.h>
#include <macro/problem.h>
#include <memory>
#include <vector>

namespace macro_test
{
class ModifiedElastic : public macro::MaterialPoint
{
 public:
  /// `modify(strain, response)` edits the elastic response of a trial.
  using Modify = std::function<void(const macro::Strain3 &, macro::MaterialResponse &)>;

  ModifiedElastic(const double youngs_modulus, const double poisson_ratio, Modify modify)
      : elastic_(youngs_modulus, poisson_ratio)
      , modify_(std::move(modify))
  {
  }
  macro::MaterialResponse trial(const macro::Strain3 &e) override
  {
    macro::MaterialResponse r = elastic_.trial(e);
    modify_(e, r);
    return r;
  }
  void commit() override { elastic_.commit(); }
  void revert() override { elastic_.revert(); }
  macro::MaterialState state() const override { return elastic_.state(); }
  void save(std::vector<double> &d) const override { elastic_.save(d); }
  void load(const std::vector<double> &d) override { elastic_.load(d); }
  std::unique_ptr<macro::MaterialPoint> clone() const override
  {
    return std::make_unique<ModifiedElastic>(*this);
  }

 private:
  macro::LinearElastic elastic_;
  Modify modify_;
};

/// Displacement (0, -1 mm) of a 2D boundary (scaled by the stage's lambda).
class PushTop : public dealii::Function<2>
{
 public:
  PushTop()
      : dealii::Function<2>(2)
  {
  }
  double value(const dealii::Point<2> &, const unsigned int c) const override
  {
    return c == 1 ? -1e-3 : 0.0;
  }
};

/// The boundary of the one-element tests: base (id 2) fixed, top (id 3)
/// pushed down by PushTop, sides free.
inline void fix_base_push_top(macro::ProblemSettings<2> &s)
{
  s.dirichlet.push_back({2, dealii::ComponentMask(), nullptr});
  s.dirichlet.push_back({3,
                         dealii::ComponentMask(std::vector<bool>{false, true}),
                         std::make_shared<PushTop>()});
}
} // namespace macro_test
