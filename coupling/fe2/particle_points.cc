#include "coupling/fe2/particle_points.h"

#include "coupling/io/csv_units.h"
#include "coupling/io/histories.h"
#include "coupling/point/dem_point.h"
#include "macro/atomic_file.h"

#include <algorithm>
#include <cmath>
#include <deal.II/base/mpi.h>
#include <deal.II/grid/cell_id.h>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

namespace coupling
{
namespace fs = std::filesystem;

template <int dim>
Fe2ParticleOutput<dim>::Fe2ParticleOutput(const Fe2Parameters &p,
                                          macro::Problem<dim> &problem,
                                          const std::string &dir,
                                          const bool resumed,
                                          const unsigned int restart_step)
    : p_(p)
    , problem_(problem)
    , dir_(dir + "/particles")
    , root_(dealii::Utilities::MPI::this_mpi_process(problem.communicator()) == 0)
{
  points_csv_ = with_units_line("step,series,point,utilisation,spheres,lines,contacts,"
                                "bridges,measured_contacts,measured_bridges\n");
  if (p_.particle_interval == 0)
    return;
  if (root_)
  {
    std::error_code ec;
    if (!resumed)
      fs::remove_all(dir_, ec); // a fresh run: the outputs of an earlier one go
    else
    {
      // keep the rows up to the restart step
      std::ifstream in(dir_ + "/points.csv");
      std::string line;
      std::getline(in, line);
      while (std::getline(in, line))
        if (!line.empty() && line[0] != '#' && std::stoull(line) <= restart_step)
          points_csv_ += line + "\n";
    }
  }
  MPI_Barrier(problem.communicator());
}

template <int dim>
ParticleSeries &Fe2ParticleOutput<dim>::series(const std::string &name,
                                               const unsigned int step)
{
  auto &s = series_[name];
  if (!s)
  {
    // resume = true: files of this series may come from another rank (the
    // point moved) or an earlier invocation; the records list those that exist
    s = std::make_unique<ParticleSeries>(dir_ + "/" + name, true);
    s->keep(); // fe2 keeps its outputs of a failed run (as curve.csv)
  }
  for (unsigned int k = p_.particle_interval; k < step; k += p_.particle_interval)
    s->adopt(k, k);
  return *s;
}

template <int dim>
void Fe2ParticleOutput<dim>::after_step(const unsigned int step)
{
  if (p_.particle_interval == 0 || step % p_.particle_interval != 0)
    return;
  const MPI_Comm comm = problem_.communicator();
  // this rank's DEM points in the histories.h5 numbering
  std::vector<std::pair<unsigned long long, const DemPoint *>> local;
  for (const auto &[id, cell, first] : number_owned_cells(problem_))
  {
    const auto data = problem_.point_data(cell);
    for (unsigned int q = 0; q < data.size(); ++q)
      if (const auto *d = dynamic_cast<const DemPoint *>(data[q]->point.get()))
        local.emplace_back(first + q, d);
  }
  std::ostringstream rows; // this rank's rows of points.csv
  rows.precision(10);
  auto write = [&](const std::string &name, const unsigned long long k, const DemPoint &d)
  {
    ParticleSnapshot s = d.particles();
    s.step             = step; // CYCLE: the global step
    series(name, step).write(s, step, step);
    rows << step << ',' << name << ',' << k << ',' << d.state().utilisation << ','
         << s.radius.size() << ',' << s.lines.size() << ',' << s.contacts << ','
         << s.bridge_count << ',' << s.measured_contacts << ',' << s.measured_bridges
         << '\n';
  };
  if (!p_.particle_largest_utilisation)
    for (const unsigned long long k : p_.particle_points)
    {
      const auto it = std::lower_bound(local.begin(),
                                       local.end(),
                                       k,
                                       [](const auto &a, unsigned long long b)
                                       { return a.first < b; });
      if (it != local.end() && it->first == k)
        write("point_" + std::to_string(k), k, *it->second);
    }
  else
  {
    // the largest utilisation over all ranks (ties: the lowest rank, then
    // the lowest index)
    struct
    {
      double value;
      int rank;
    } mine_best{-std::numeric_limits<double>::infinity(),
                static_cast<int>(dealii::Utilities::MPI::this_mpi_process(comm))},
        best{};
    const DemPoint *point    = nullptr;
    unsigned long long index = 0;
    for (const auto &[k, d] : local)
    {
      const double u = d->state().utilisation;
      if (std::isnan(u))
        continue;
      if (!point || u > mine_best.value)
      {
        mine_best.value = u;
        point           = d;
        index           = k;
      }
    }
    MPI_Allreduce(&mine_best, &best, 1, MPI_DOUBLE_INT, MPI_MAXLOC, comm);
    if (best.rank == mine_best.rank && point)
      write("largest_utilisation", index, *point);
  }
  const std::vector<std::string> all_rows =
      dealii::Utilities::MPI::gather(comm, rows.str(), 0);
  if (root_)
  {
    std::vector<std::string> lines;
    for (const std::string &r : all_rows)
    {
      std::istringstream in(r);
      for (std::string l; std::getline(in, l);)
        lines.push_back(l);
    }
    std::sort(lines.begin(), lines.end()); // the same order for any rank count
    for (const std::string &l : lines)
      points_csv_ += l + "\n";
    fs::create_directories(dir_);
    macro::write_file_atomically(dir_ + "/points.csv", points_csv_);
  }
}

template class Fe2ParticleOutput<2>;
template class Fe2ParticleOutput<3>;
} // namespace coupling
