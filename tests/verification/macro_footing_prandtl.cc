// Rigid strip footing on weightless Mohr-Coulomb soil (no surcharge), imposed
// settlement, associated flow. Reference: Prandtl (1920), q_u = c N_c with
// N_c = (N_q - 1) cot(phi), N_q = exp(pi tan phi) tan^2(45 deg + phi / 2)
// (docs/physics.md section 4). The cohesion is the apparent cohesion of a suction
// stress, c = p_s tan(phi) with c' = 0 (docs/physics.md section 4): the soil has no
// strength of its own. phi = 20 deg, B = 2 m, half domain 10 m x 6 m.
// Coarse mesh here (FE_Q(2), 4 cells under the half footing, 112 cells) with
// reduced 2x2 integration, which removes the locking of full 3x3 integration
// under plastic flow: the limit load within 5 % of c N_c (measured +2.8 %;
// full integration gives +13.8 % on this mesh and needs 1792 cells for
// +3.2 %, examples/footing/mesh_study.sh and docs/fe2.md show both).
// A second test with dilatancy psi = 5 deg < phi reports its limit load
// against the same value without asserting it. A third loads a cohesionless
// weightless soil under a surface surcharge q (ProblemSettings::surcharge,
// initial stress q vertically, K0 q horizontally): Prandtl-Reissner
// q_u = q N_q, exact for the associated weightless soil, rough or smooth.
#include "macro/materials/mohr_coulomb.h"
#include "macro/mesh.h"
#include "macro/problem.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <gtest/gtest.h>

namespace
{
using namespace dealii;
constexpr double deg = M_PI / 180.0;

struct Result
{
  double q_limit, steps, band;
};

Result footing(const double phi_deg,
               const double psi_deg,
               const double p_s,
               const bool rough,
               const double surcharge = 0.0)
{
  macro::ProblemSettings<2> s;
  s.solver.fe_degree           = 2;
  s.solver.reduced_integration = true;
  s.solver.verbose             = std::getenv("MACRO_VERBOSE") != nullptr;
  s.footing.half_width         = 1.0; // B = 2 m
  s.footing.rough              = rough;
  ComponentMask mx(2, false), all(2, true);
  mx.set(0, true);
  s.dirichlet = {{0, mx, nullptr}, {1, mx, nullptr}, {2, all, nullptr}};
  s.surcharge = surcharge;
  macro::Problem<2> problem(MPI_COMM_WORLD, s);
  macro::make_footing_domain<2>(
      problem.triangulation(),
      10.0,
      6.0,
      0.0,
      1.0,
      4,
      10,
      8,
      1,
      std::getenv("MACRO_REFINE") ? std::atoi(std::getenv("MACRO_REFINE")) : 0);
  macro::MohrCoulombParameters mc;
  mc.youngs_modulus  = 2.0e7;
  mc.poisson_ratio   = 0.3;
  mc.friction_angle  = phi_deg * deg;
  mc.dilatancy_angle = psi_deg * deg;
  mc.cohesion        = 0.0;
  problem.setup(
      [&](const Point<2> &, double)
      {
        auto pt = std::make_unique<macro::MohrCoulombPoint>(mc, p_s / 0.5, p_s);
        if (surcharge > 0.0)
        {
          const double k0 = 1.0 - std::sin(mc.friction_angle);
          macro::Stress3 s0;
          s0[1][1] = -surcharge;
          s0[0][0] = s0[2][2] = -k0 * surcharge;
          pt->set_initial_stress(s0);
        }
        return pt;
      });
  macro::LoadStage stage;
  stage.name                  = "footing";
  stage.settlement            = [](double l) { return 0.1 * l; }; // up to 0.1 m = 0.05 B
  stage.limit                 = macro::LimitMode::peak_load;
  stage.control.initial_step  = 0.02;
  stage.control.max_step      = 0.1;
  stage.control.min_step      = 1e-4;
  stage.control.plateau_ratio = 0.005;
  bool band                   = false;
  const auto r =
      problem.run_stage(stage,
                        [&](const macro::StepInfo &i)
                        {
                          band = band || i.band_to_surface;
                          if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
                            std::printf("  step %2u  settlement %.5f m  q %.1f Pa  "
                                        "newton %u  failed %.3f  band %d\n",
                                        i.step,
                                        i.settlement,
                                        i.pressure,
                                        i.newton_iterations,
                                        i.failed_share,
                                        i.band_to_surface);
                        });
  return {r.peak_pressure, double(r.steps), band ? 1.0 : 0.0};
}

double prandtl_nq(const double phi)
{
  return std::exp(M_PI * std::tan(phi)) * std::pow(std::tan(M_PI / 4 + phi / 2), 2);
}
double prandtl_nc(const double phi)
{
  return (prandtl_nq(phi) - 1.0) / std::tan(phi);
}
} // namespace

TEST(MacroFootingPrandtl, AssociatedCoarseMesh)
{
  const double phi = 20.0, p_s = 20.0e3; // [deg], [Pa]
  const double c   = p_s * std::tan(phi * deg);
  const double ref = c * prandtl_nc(phi * deg);
  const Result r   = footing(phi, phi, p_s, true);
  const double err = r.q_limit / ref - 1.0;
  std::printf("Prandtl: c = %.1f Pa, N_c = %.3f, c N_c = %.1f Pa; FE q_u = %.1f Pa, "
              "error %+.2f %%\n",
              c,
              prandtl_nc(phi * deg),
              ref,
              r.q_limit,
              100 * err);
  EXPECT_LT(std::abs(err), 0.05);
  EXPECT_EQ(r.band, 1.0) << "no failed band from the footing to the surface at the limit";
}

TEST(MacroFootingPrandtl, NonAssociatedReported)
{
  const double phi = 20.0, psi = 5.0, p_s = 20.0e3;
  const double c   = p_s * std::tan(phi * deg);
  const double ref = c * prandtl_nc(phi * deg);
  const Result r   = footing(phi, psi, p_s, true);
  std::printf("non-associated psi = %.0f deg: FE q_u = %.1f Pa = %.3f c N_c (reported, "
              "not asserted)\n",
              psi,
              r.q_limit,
              r.q_limit / ref);
  EXPECT_GT(r.q_limit, 0.0);
}

TEST(MacroFootingPrandtl, SurchargeNq)
{
  // q_u = q N_q (Prandtl-Reissner); the footing starts at q (the initial
  // vertical stress under it), so a surcharge that did not reach the free
  // surface would fail here (the soil beside the footing would carry nothing)
  const double phi = 20.0, q = 20.0e3; // [deg], [Pa]
  const double ref = q * prandtl_nq(phi * deg);
  const Result r   = footing(phi, phi, 0.0, true, q);
  const double err = r.q_limit / ref - 1.0;
  std::printf("Prandtl-Reissner: q = %.0f Pa, N_q = %.3f, q N_q = %.1f Pa; FE q_u = %.1f "
              "Pa, error %+.2f %%\n",
              q,
              prandtl_nq(phi * deg),
              ref,
              r.q_limit,
              100 * err);
  EXPECT_LT(std::abs(err), 0.05);
}
