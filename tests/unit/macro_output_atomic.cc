// Output files of macro::Problem::output_results and macro::write_file_atomically
// are never half-written: every file is written to .NAME.tmp (hidden) and renamed.
// Checks: after a write no *.tmp is left and every .vtu/.pvtu/.pvd is a
// complete XML document (ends with </VTKFile>); writing the same step again
// replaces each file by a new one (a new inode: renamed into place, not
// rewritten in place, so a reader never sees a truncated file); a failed
// write (missing directory) throws an error naming the file and leaves an
// existing file untouched.
#include "macro/atomic_file.h"
#include "macro/materials/linear_elastic.h"
#include "macro/problem.h"

#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_generator.h>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>
#include <string>
#include <sys/stat.h>

namespace
{
namespace fs = std::filesystem;

std::string slurp(const fs::path &p)
{
  std::ifstream in(p);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

ino_t inode(const fs::path &p)
{
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 ? st.st_ino : 0;
}

fs::path work_dir(const std::string &name)
{
  // One directory for all ranks (rank 0 creates it).
  const fs::path d = fs::temp_directory_path() / ("unsat_fe2_" + name);
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
  {
    fs::remove_all(d);
    fs::create_directories(d);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  return d;
}
} // namespace

TEST(MacroOutputAtomic, FieldFilesCompleteAndRenamed)
{
  using namespace dealii;
  const fs::path dir = work_dir("output_atomic");
  macro::ProblemSettings<2> s;
  s.solver.fe_degree = 1;
  macro::Problem<2> problem(MPI_COMM_WORLD, s);
  GridGenerator::subdivided_hyper_rectangle(
      problem.triangulation(), {4, 2}, Point<2>(0, -1), Point<2>(2, 0), true);
  problem.setup([](const Point<2> &, double)
                { return std::make_unique<macro::LinearElastic>(1e7, 0.3); });
  problem.output_results(dir.string(), "fields", 0, 0.0);
  MPI_Barrier(MPI_COMM_WORLD);
  const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
  unsigned int n_files       = 0;
  std::vector<std::pair<fs::path, ino_t>> first;
  for (const auto &e : fs::directory_iterator(dir))
  {
    const std::string name = e.path().filename().string();
    EXPECT_EQ(name.find(".tmp"), std::string::npos) << "temporary file left: " << name;
    const std::string text = slurp(e.path());
    const auto end         = text.find_last_not_of(" \n\r\t");
    ASSERT_NE(end, std::string::npos) << name << " is empty";
    EXPECT_TRUE(end >= 9 && text.compare(end - 9, 10, "</VTKFile>") == 0)
        << name << " is not a complete VTK XML file";
    first.emplace_back(e.path(), inode(e.path()));
    ++n_files;
  }
  EXPECT_EQ(n_files, n_ranks + 2) << "pieces, .pvtu and .pvd";
  MPI_Barrier(MPI_COMM_WORLD);
  problem.output_results(dir.string(), "fields", 0, 0.0);
  MPI_Barrier(MPI_COMM_WORLD);
  for (const auto &[path, ino] : first)
  {
    EXPECT_TRUE(fs::exists(path));
    EXPECT_NE(inode(path), ino) << path << " was rewritten in place, not renamed";
  }
  EXPECT_TRUE(slurp(dir / "fields.pvd").find("fields_0000.pvtu") != std::string::npos);
}

TEST(MacroOutputAtomic, FailedWriteNamesFileAndKeepsOld)
{
  const fs::path dir = work_dir("output_atomic_fail");
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) != 0)
    return;
  const fs::path good = dir / "summary.json";
  macro::write_file_atomically(good.string(), "old\n");
  EXPECT_EQ(slurp(good), "old\n");
  const fs::path bad = dir / "missing" / "curve.csv";
  try
  {
    macro::write_file_atomically(bad.string(), "x\n");
    ADD_FAILURE() << "no error for a file in a missing directory";
  }
  catch (const std::runtime_error &e)
  {
    EXPECT_NE(std::string(e.what()).find("curve.csv"), std::string::npos) << e.what();
  }
  // A writer that fails half way leaves the old file as it was.
  try
  {
    macro::write_file_atomically(good.string(),
                                 [](std::ostream &out)
                                 {
                                   out << "half";
                                   throw std::runtime_error("writer failed");
                                 });
  }
  catch (const std::runtime_error &)
  {
  }
  EXPECT_EQ(slurp(good), "old\n");
  EXPECT_FALSE(fs::exists(dir / "summary.json.tmp"));
  EXPECT_FALSE(fs::exists(dir / ".summary.json.tmp"));
}
