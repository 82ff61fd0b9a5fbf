// One FE² element under homogeneous strain: a single Q1 plane-strain element
// whose boundary follows u = lambda E x (all dofs prescribed, so every Gauss
// point sees eps = lambda sym(E) with eps_zz = 0, checked to 1e-15) with a
// DEM cell at each of its 4 Gauss points, three load steps. Quantity: the
// committed total stress of every Gauss point after each step. Reference: a
// standalone DryMaterialPoint per Gauss point (the same prepared cell and
// control) driven through trial(eps)/commit() with the strain the FE computed
// at that point: the same code path, so equal to 1e-12 relative (observed:
// bit for bit). Fed the analytic strain instead, the round-off of the FE
// strain (1e-11 Pa in the stress after step 1) grows ~100x per step through
// the DEM's chaotic response (docs/fe2.md). A wrong sign, a missing commit or
// a reverted trial changes the stress at 1e-3 or more.
#include "unit/coupling_dem_fixture.h"

#include <coupling/point/dem_material_point.h>
#include <deal.II/base/function.h>
#include <deal.II/fe/fe_values.h>
#include <gtest/gtest.h>
#include <macro/mesh.h>
#include <macro/problem.h>

namespace
{
using namespace dealii;

// u = E x (tension positive), E with compression and shear
const double Egrad[2][2] = {{-2e-5, 1.5e-5}, {0.5e-5, -4e-5}};

class Affine : public Function<2>
{
 public:
  Affine()
      : Function<2>(2)
  {
  }
  double value(const Point<2> &p, const unsigned int c) const override
  {
    return Egrad[c][0] * p[0] + Egrad[c][1] * p[1];
  }
};
} // namespace

TEST(CouplingFe2Element, StressEqualsStandaloneCell)
{
  const micro::DryCell &cell     = coupling_test::prepared_cell();
  const coupling::DemControl ctl = coupling_test::control();

  macro::ProblemSettings<2> s;
  s.solver.fe_degree        = 1;
  s.solver.newton_tolerance = 1e-10;
  for (unsigned int id = 0; id < 4; ++id)
    s.dirichlet.push_back({static_cast<types::boundary_id>(id),
                           ComponentMask(),
                           std::make_shared<Affine>()});
  macro::Problem<2> problem(MPI_COMM_WORLD, s);
  macro::make_box_domain<2>(problem.triangulation(), 1.0, 1.0, 1.0, 1, 1, 1, 0);
  problem.setup([&](const Point<2> &, double)
                { return std::make_unique<coupling::DryMaterialPoint>(cell, ctl); });

  macro::LoadStage stage;
  stage.dirichlet            = [](double l) { return l; };
  stage.control.initial_step = 1.0 / 3.0;
  stage.control.max_step     = 1.0 / 3.0;
  stage.control.growth       = 1.0;

  // one standalone point per Gauss point, driven with the strain the FE
  // computed there (sym grad u_h, plane strain)
  std::vector<coupling::DryMaterialPoint> reference(
      4, coupling::DryMaterialPoint(cell, ctl));
  const coupling::DryMaterialPoint initial(cell, ctl);
  FEValues<2> fv(problem.dof_handler().get_fe(), problem.quadrature(), update_gradients);
  const FEValuesExtractors::Vector u(0);
  std::vector<SymmetricTensor<2, 2>> eps_h(4);
  const auto r = problem.run_stage(
      stage,
      [&](const macro::StepInfo &i)
      {
        double err = 0.0, ref_norm = 0.0, moved = 0.0, eps_err = 0.0;
        for (const auto &c : problem.dof_handler().active_cell_iterators())
          if (c->is_locally_owned())
          {
            fv.reinit(c);
            fv[u].get_function_symmetric_gradients(problem.solution(), eps_h);
            const auto data = problem.point_data(c);
            ASSERT_EQ(data.size(), 4u);
            for (unsigned int q = 0; q < 4; ++q)
            {
              macro::Strain3 eps;
              for (unsigned int a = 0; a < 2; ++a)
                for (unsigned int b = a; b < 2; ++b)
                  eps[a][b] = eps_h[q][a][b];
              // the FE strain is the imposed homogeneous one (round-off)
              eps_err = std::max(eps_err,
                                 std::abs(eps[0][0] - i.load_factor * Egrad[0][0]) +
                                     std::abs(eps[1][1] - i.load_factor * Egrad[1][1]));
              reference[q].trial(eps);
              reference[q].commit();
              const macro::Stress3 ref = reference[q].committed_stress();
              const auto *p =
                  dynamic_cast<const coupling::DryMaterialPoint *>(data[q]->point.get());
              ASSERT_NE(p, nullptr);
              err      = std::max(err, (p->committed_stress() - ref).norm());
              ref_norm = std::max(ref_norm, ref.norm());
              moved    = std::max(moved, (ref - initial.committed_stress()).norm());
            }
          }
        EXPECT_LT(eps_err, 1e-15);
        EXPECT_LE(err, 1e-12 * ref_norm) << "step " << i.step;
        // the path moved the stress away from the initial state
        EXPECT_GT(moved, 1e-3 * ref_norm);
        std::printf(
            "step %u  lambda %.3f  |sigma| %.6g Pa  max |FE2 - standalone| %.3g Pa\n",
            i.step,
            i.load_factor,
            ref_norm,
            err);
      });
  EXPECT_TRUE(r.reached_end);
  EXPECT_EQ(r.steps, 3u);
}
