// 1 vs 2 ranks on a tiny FE² footing (Coupling/Fidelity = full: 4 Q1 cells,
// 16 DEM cells of 150 spheres, geostatic stage + 2 footing steps). Quantity:
// the footing pressure of every converged step (curve.csv). Reference: the
// same run on one rank (MPI_COMM_SELF of rank 0), compared with the run on
// all ranks of MPI_COMM_WORLD. Tolerance: 1e-6 relative. The DEM cells are
// deterministic and do not depend on the partition; what differs is the
// summation order of the assembly and the direct solve (round-off ~1e-15),
// which the DEM's chaotic response amplifies but, over a few Newton
// iterations, stays far below 1e-6 (observed difference in docs/fe2.md).
// A partition-dependent seed, rotation or preparation shows up at 1e-3 or more.
// At 1 rank both runs are the same process layout (the test still checks the
// run and the determinism of two identical runs).
#include <coupling/fe2/dem_runs.h>
#include <deal.II/base/mpi.h>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

namespace
{
std::string prm_text(const std::string &dir, const std::string &coupling = "")
{
  return "subsection Macro\n set Width = 2\n set Depth = 1\n set Footing width = 1\n"
         " set Cells under footing = 1\n set Cells beside footing = 1\n"
         " set Cells in depth = 2\n set Finite element degree = 1\n"
         " set Newton tolerance = 2e-3\nend\n"
         "subsection Material\n set Friction angle = 28\n set Dilatancy angle = 28\nend\n"
         "subsection Loading\n set Self weight = true\n set Maximum settlement = 0.0005\n"
         " set Initial step = 0.5\n set Maximum step = 0.5\nend\n"
         "subsection Micro\n set Number of spheres = 150\n set D50 = 2e-5\n"
         " set Packing pressure = 10e3\n set Young modulus = 1e7\nend\n"
         "subsection Coupling\n set Fidelity = full\n set Unbalanced force tolerance = "
         "1e-3\n"
         " set Friction angle = 28\n set Initial stress bin = 4e3\n"
         " set Minimum initial stress = 4e3\n" +
         coupling +
         "end\n"
         "subsection Output\n set Directory = " +
         dir + "\n set Write fields = false\nend\n";
}

/// curve.csv as rows of numbers (stage column as 0), rank 0 only.
std::vector<std::vector<double>> curve(const std::string &dir)
{
  std::vector<std::vector<double>> rows;
  std::ifstream in(dir + "/curve.csv");
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line))
  {
    if (line.rfind("#", 0) == 0)
      continue; // the units line (coupling/io/csv_units.h)
    std::stringstream ss(line);
    std::vector<double> r;
    for (std::string v; std::getline(ss, v, ',');)
      r.push_back(r.size() == 1 ? 0.0 : std::stod(v));
    rows.push_back(r);
  }
  return rows;
}

std::vector<double>
run(MPI_Comm comm, const std::string &dir, const std::string &coupling = "")
{
  dealii::ParameterHandler prm;
  coupling::Fe2Parameters::declare_parameters(prm);
  prm.parse_input_from_string(prm_text(dir, coupling));
  coupling::Fe2Parameters p;
  p.parse_parameters(prm);
  coupling::run_fe2(p, comm, "test");
  std::vector<double> q;
  if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
  {
    std::ifstream in(dir + "/curve.csv");
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line))
    {
      if (line.rfind("#", 0) == 0)
        continue; // the units line
      std::stringstream ss(line);
      std::string v;
      for (int k = 0; k < 7; ++k)
        std::getline(ss, v, ',');
      q.push_back(std::stod(v)); // pressure_Pa
    }
  }
  return q;
}
/// The run on all ranks of MPI_COMM_WORLD (shared by the tests below).
const std::vector<double> &world_run(const std::string &tag)
{
  static const std::vector<double> r =
      run(MPI_COMM_WORLD, "fe2_dem_ranks_" + tag + "_world");
  return r;
}
} // namespace

TEST(Fe2DemRanks, OneAndTwoRanksAgree)
{
  const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
  const unsigned int size = dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
  const std::string tag   = "np" + std::to_string(size);
  const auto &all         = world_run(tag);
  std::vector<double> one;
  if (rank == 0)
    one = run(MPI_COMM_SELF, "fe2_dem_ranks_" + tag + "_self");
  if (rank == 0)
  {
    ASSERT_EQ(all.size(), one.size());
    ASSERT_GE(all.size(), 3u); // geostatic + 2 footing steps
    double worst = 0.0;
    for (std::size_t k = 0; k < all.size(); ++k)
    {
      const double rel = std::abs(all[k] - one[k]) / std::max(1.0, std::abs(one[k]));
      worst            = std::max(worst, rel);
      EXPECT_LT(rel, 1e-6) << "step " << k << ": " << all[k] << " vs " << one[k];
    }
    std::printf("%u rank(s) vs 1: %zu steps, max relative pressure difference %.3g\n",
                size,
                all.size(),
                worst);
    EXPECT_GT(all.back(), all.front()); // the footing was loaded
  }
}

// Cost-weighted repartitioning after every step (Repartition weights = steps:
// the DEM time steps of each cell's points, deterministic; threshold 1:
// repartition whenever the weights are unbalanced at all, so cells move) on
// the same footing: (a) the pressures of every step equal those of the run
// without repartitioning to 1e-6 relative (the DEM point states move exactly,
// MaterialPoint::save/load; only the partition-dependent summation order of
// assembly and MUMPS changes, as between 1 and 2 ranks above); (b) after each
// repartitioning the weight per rank max/mean is at most 1 + the largest
// cell weight / mean (p4est balances to within one cell). At 2 ranks cells
// must move; at 1 rank nothing moves and the run is the plain one.
TEST(Fe2DemRanks, RepartitioningGivesTheSameResult)
{
  const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
  const unsigned int size = dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
  const std::string tag   = "np" + std::to_string(size);
  const auto &plain       = world_run(tag);
  const std::string dir   = "fe2_dem_repart_" + tag + "_moved";
  const auto moved        = run(MPI_COMM_WORLD,
                         dir,
                         " set Repartition every = 1\n set Repartition weights = steps\n"
                                " set Repartition threshold = 1\n");
  if (rank != 0)
    return;
  ASSERT_EQ(moved.size(), plain.size());
  ASSERT_GE(plain.size(), 3u);
  double worst = 0.0;
  for (std::size_t k = 0; k < plain.size(); ++k)
  {
    const double rel = std::abs(moved[k] - plain[k]) / std::max(1.0, std::abs(plain[k]));
    worst            = std::max(worst, rel);
    EXPECT_LT(rel, 1e-6) << "step " << k << ": " << moved[k] << " vs " << plain[k];
  }
  // columns: ..., repartitioned_cells, weight_imbalance_before, _after, weight_cell_max
  double cells_moved = 0.0;
  for (const auto &r : curve(dir))
  {
    ASSERT_GE(r.size(), 4u);
    const double n = r[r.size() - 4], before = r[r.size() - 3], after = r[r.size() - 2],
                 cell = r[r.size() - 1];
    cells_moved += n;
    if (n > 0)
    {
      EXPECT_LE(after, 1.0 + cell + 1e-12) << "balanced to within one cell";
      std::printf("step %.0f: %.0f cells moved, weights max/mean %.3f -> %.3f (one "
                  "cell: %.3f of the mean)\n",
                  r[0],
                  n,
                  before,
                  after,
                  cell);
    }
  }
  std::printf("with/without repartitioning: max relative pressure difference %.3g, %.0f "
              "cells moved\n",
              worst,
              cells_moved);
  if (size == 2)
  {
    EXPECT_GT(cells_moved, 0.0) << "the test must move cells";
  }
  else
  {
    EXPECT_EQ(cells_moved, 0.0);
  }
}
