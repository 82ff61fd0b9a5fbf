// Newton convergence with a DEM point: the smallest mixed-control problem an
// FE² step poses. One DemMaterialPoint (the 200-sphere cell at isotropic
// 50 kPa of coupling_dem_fixture.h, default Coupling control: unbalanced force
// tolerance 1e-4) under plane-strain biaxial loading: each load step adds
// eps_yy = -1e-4 (compression; tension positive), eps_zz = 0, shears 0, and
// Newton finds eps_xx such that sigma_xx stays at its initial value (a
// constant lateral total stress). Unknown eps_xx, residual r = sigma_xx -
// sigma_xx0, update d eps_xx = -r / C_xxxx with the point's tangent;
// converged when |r| <= 2e-3 |sigma_xx0| (100 Pa, twice the relaxation noise
// of tens of Pa measured in coupling_dem_tangent), at most 30 iterations.
// References (measured when written, Dec 12, shared 2-core machine): the
// affine (micromechanical) tangent is 2x too stiff in compression
// (docs/coupling.md), so its iteration is a fixed point with ratio about
// 1 - C_relaxed/C_affine and needs 3-4 iterations per step (observed 3 3 4);
// the affine tangent halved (Coupling/Tangent scale = 0.5, the fe2 footing's
// setting) and the numerical tangent of the committed cell computed once per
// step (Tangent update = step) must each converge in <= 2 iterations per
// step (observed 1 1 1 for both; the numerical one costs ~3x the DEM steps)
// and in fewer iterations in total than the affine one. So must the
// algorithmic tangent (Coupling/Tangent = algorithmic: forward differences of
// the increment replayed from the committed cell, the Jacobian of this
// scalar problem itself; 6 extra trials per iteration). Every step's
// iterations and DEM steps are printed (docs/notes/2026-12-18-why-the-footing-stalls.md
// quotes them).
#include "unit/coupling_dem_fixture.h"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <string>
#include <vector>

using namespace coupling;

namespace
{
struct NewtonRun
{
  std::vector<unsigned int> iterations; // per load step
  std::uint64_t dem_steps = 0;          // trials and tangents
  bool converged          = true;
};

NewtonRun biaxial(const DemControl &control, const unsigned int n_steps)
{
  DryMaterialPoint p(coupling_test::prepared_cell(), control);
  const double target = p.committed_stress()[0][0]; // tension positive
  const double tol    = 2e-3 * std::abs(target);
  macro::Strain3 eps;
  NewtonRun out;
  for (unsigned int s = 0; s < n_steps; ++s)
  {
    eps[1][1] -= 1e-4;
    unsigned int it = 0;
    for (;; ++it)
    {
      const macro::MaterialResponse r = p.trial(eps);
      out.dem_steps += p.last_trial().total_steps();
      const double res = r.stress[0][0] - target;
      if (std::abs(res) <= tol)
        break;
      if (it == 30)
      {
        out.converged = false;
        break;
      }
      eps[0][0] -= res / r.tangent[0][0][0][0];
    }
    out.iterations.push_back(it);
    p.commit();
  }
  return out;
}

unsigned int total(const NewtonRun &r)
{
  unsigned int n = 0;
  for (const unsigned int i : r.iterations)
    n += i;
  return n;
}
} // namespace

TEST(DemNewton, SofterTangentsConvergeFasterThanTheAffineOne)
{
  struct Case
  {
    std::string name;
    DemControl control;
  };
  std::vector<Case> cases;
  DemControl mm = coupling_test::control();
  cases.push_back({"micromechanical, every iteration", mm});
  DemControl half    = mm;
  half.tangent_scale = 0.5;
  cases.push_back({"micromechanical x 0.5", half});
  DemControl num     = mm;
  num.tangent        = TangentType::numerical;
  num.scheme         = PerturbationScheme::forward;
  num.tangent_update = TangentUpdate::step;
  cases.push_back({"numerical forward, once per step", num});
  DemControl alg = mm;
  alg.tangent    = TangentType::algorithmic;
  cases.push_back({"algorithmic, every iteration", alg});

  std::vector<NewtonRun> runs;
  for (const auto &c : cases)
  {
    runs.push_back(biaxial(c.control, 3));
    const NewtonRun &r = runs.back();
    std::printf("%-36s iterations per step:", c.name.c_str());
    for (const unsigned int i : r.iterations)
      std::printf(" %u", i);
    std::printf("  total %u, DEM steps %llu%s\n",
                total(r),
                static_cast<unsigned long long>(r.dem_steps),
                r.converged ? "" : "  (NOT converged)");
  }
  for (const std::size_t k : {std::size_t(1), std::size_t(2), std::size_t(3)})
  {
    EXPECT_TRUE(runs[k].converged) << cases[k].name;
    for (const unsigned int i : runs[k].iterations)
      EXPECT_LE(i, 2u) << cases[k].name;
    EXPECT_LT(total(runs[k]), total(runs[0])) << cases[k].name;
  }
}
