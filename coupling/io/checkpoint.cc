#include "coupling/io/checkpoint.h"

#include "coupling/io/hdf5_file.h"

#include <deal.II/base/mpi.h>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

namespace coupling
{
namespace
{
using namespace dealii;
const char *format_tag = "unsat-fe2 checkpoint 1";
const char *kind       = "checkpoint";

/// Calls f(name, member) for every scalar of the run state (one list for
/// writing and reading).
template <class State, class F>
void visit_scalars(State &s, F &&f)
{
  auto &ss = s.stage_state;
  auto &r  = ss.result;
  f("stage", s.stage);
  f("steps_before", s.steps_before);
  f("newton_before", s.newton_before);
  f("last_settlement", s.last_settlement);
  f("last_band_to_surface", s.last_band);
  f("last_global_step", s.last_global_step);
  f("field_index", s.field_index);
  f("last_written", s.last_written);
  f("wall_before", s.wall_before);
  f("history_rows", s.history_rows);
  f("lambda", ss.lambda);
  f("step", ss.step);
  f("previous_reaction", ss.previous_reaction);
  f("first_rate", ss.first_rate);
  f("plateau", ss.plateau);
  f("peak_settlement", ss.peak_settlement);
  f("finished", ss.finished);
  f("reached_end", r.reached_end);
  f("limit_detected", r.limit_detected);
  f("limit_load_factor", r.limit_load_factor);
  f("peak_reaction", r.peak_reaction);
  f("peak_pressure", r.peak_pressure);
  f("stage_steps", r.steps);
  f("stage_newton_iterations", r.newton_iterations);
  f("stage_cuts", r.cuts);
}

using Binary = CellId::binary_type;

/// Throws (on all ranks) the first non-empty error of any rank.
void collective_fail(const h5::Node &f, const std::string &error, MPI_Comm comm)
{
  for (const auto &e : Utilities::MPI::all_gather(comm, error))
    if (!e.empty())
      f.fail(e);
}

std::string first_difference(const std::string &a, const std::string &b)
{
  std::istringstream sa(a), sb(b);
  std::string la, lb;
  for (unsigned int line = 1;; ++line)
  {
    const bool ea = !std::getline(sa, la), eb = !std::getline(sb, lb);
    if (ea && eb)
      return "";
    if (ea || eb || la != lb)
      return "line " + std::to_string(line) +
             " of the printed parameters: checkpoint \"" + (ea ? "<end>" : la) +
             "\", this run \"" + (eb ? "<end>" : lb) + "\"";
  }
}
/// The format tag and the parameters of an opened checkpoint (else fails).
void check_identity(const h5::File &f, const std::string &fingerprint)
{
  if (!f.has_attribute("format") || f.string_attribute("format") != format_tag)
    f.fail(std::string("not a checkpoint (no format attribute \"") + format_tag + "\")");
  // the stored text filtered again: a checkpoint of a binary whose filter
  // kept more entries (Macro/Threads per rank before Dec 25, 2026) matches
  const std::string diff =
      first_difference(restart_fingerprint(f.read_string("parameters")), fingerprint);
  if (!diff.empty())
    f.fail("written with other parameters (" + diff + ")");
}
} // namespace

CheckpointInfo
inspect_checkpoint(const std::string &file, const std::string &fingerprint, MPI_Comm comm)
{
  const auto f = h5::File::open(file, kind, comm);
  check_identity(f, fingerprint);
  const auto load = f.group("load");
  CheckpointInfo i;
  i.finished    = load.number_attribute("finished") != 0.0;
  i.global_step = static_cast<unsigned int>(load.number_attribute("global_step"));
  return i;
}

std::string restart_fingerprint(const std::string &printed)
{
  // entries that set the run's resources, not its results (bit for bit the
  // same whatever their value): a restart may change them
  const std::vector<std::pair<std::string, std::string>> resources = {
      {"Macro", "set Threads per rank "}};
  std::istringstream in(printed);
  std::ostringstream out;
  int depth = 0, skip_depth = -1;
  std::string top; // the top-level subsection the line is in
  for (std::string line; std::getline(in, line);)
  {
    const auto first    = line.find_first_not_of(' ');
    const std::string t = first == std::string::npos ? "" : line.substr(first);
    if (t.empty() || t[0] == '#')
      continue;
    const bool open = t.rfind("subsection ", 0) == 0, close = t == "end";
    if (open && depth == 0)
      top = t.substr(11);
    if (open && depth == 0 && top == "Output")
      skip_depth = depth;
    bool resource = false;
    for (const auto &[section, entry] : resources)
      resource = resource || (depth == 1 && top == section && t.rfind(entry, 0) == 0);
    if (skip_depth < 0 && !resource)
      out << t << '\n';
    if (open)
      ++depth;
    if (close && --depth == skip_depth)
      skip_depth = -1;
  }
  return out.str();
}

template <int dim>
void write_checkpoint(const std::string &file,
                      macro::Problem<dim> &problem,
                      const RunState &state,
                      const std::string &fingerprint)
{
  const MPI_Comm comm            = problem.communicator();
  const auto &dh                 = problem.dof_handler();
  const unsigned int n_dofs_cell = dh.get_fe().n_dofs_per_cell();
  const unsigned int n_q         = problem.quadrature().size();
  std::vector<unsigned int> ids;
  std::vector<double> dofs, velocity, mass, points;
  std::vector<unsigned long long> lengths;
  std::vector<unsigned char> failed;
  Vector<double> values(n_dofs_cell);
  std::vector<double> saved;
  const auto dynamics = problem.dynamics_state();
  auto append         = [&](const macro::LA::MPI::Vector &v, const auto &cell, auto &to)
  {
    cell->get_dof_values(v, values);
    to.insert(to.end(), values.begin(), values.end());
  };
  for (const auto &cell : dh.active_cell_iterators())
    if (cell->is_locally_owned())
    {
      const Binary b = cell->id().template to_binary<dim>();
      ids.insert(ids.end(), b.begin(), b.end());
      append(problem.solution(), cell, dofs);
      append(dynamics.velocity, cell, velocity);
      append(dynamics.mass, cell, mass);
      for (const auto &d : problem.point_data(cell))
      {
        d->point->save(saved);
        points.insert(points.end(), saved.begin(), saved.end());
        lengths.push_back(saved.size());
        failed.push_back(d->was_failed ? 1 : 0);
      }
    }
  auto f = h5::File::create(file, kind, comm);
  f.set_attribute("format", format_tag);
  f.set_attribute("dimension", dim);
  f.set_attribute("mpi_ranks", Utilities::MPI::n_mpi_processes(comm));
  f.set_attribute("fe_degree", dh.get_fe().degree);
  f.set_attribute("n_active_cells", problem.triangulation().n_global_active_cells());
  f.set_attribute("n_dofs", dh.n_dofs());
  f.set_attribute("quadrature_points_per_cell", n_q);
  f.write_string("parameters", fingerprint);
  f.set_units("parameters", "text");
  {
    const auto mesh = f.create_group("mesh");
    mesh.write_distributed("cell_id", ids, {hsize_t(std::tuple_size_v<Binary>)});
    const auto sol = f.create_group("solution");
    sol.write_distributed("cell_dofs", dofs, {n_dofs_cell});
    const auto pts = f.create_group("points");
    pts.write_distributed("length", lengths, {n_q});
    pts.write_distributed("was_failed", failed, {n_q});
    pts.write_distributed("state", points);
    mesh.set_units("cell_id", "- (deal.II CellId binary)");
    sol.set_units("cell_dofs", "m (displacement degrees of freedom of each cell)");
    // explicit dynamics (zero otherwise), so that a restart continues bit for bit
    const auto dyn = f.create_group("dynamics");
    dyn.write_distributed("cell_velocity", velocity, {n_dofs_cell});
    dyn.write_distributed("cell_mass", mass, {n_dofs_cell});
    dyn.set_attribute("kinetic_energy", dynamics.kinetic_energy);
    dyn.set_attribute("external_work", dynamics.external_work);
    dyn.set_attribute("largest_loading_speed", dynamics.largest_loading_speed);
    dyn.set_units(
        "cell_velocity",
        "m per pseudo-time step (nodal velocity of explicit dynamics, per cell)");
    dyn.set_units("cell_mass",
                  "N per m per pseudo-time step^2 (the stage's lumped mass, per cell)");
    pts.set_units("length", "- (numbers of each point's state record)");
    pts.set_units("was_failed", "- (0 or 1)");
    pts.set_units("state", "mixed: each point's save() record (SI; docs/fe2.md)");
    const auto load = f.create_group("load");
    visit_scalars(state,
                  [&](const char *name, const auto &v)
                  { load.set_attribute(name, double(v)); });
    load.set_attribute("global_step", problem.global_step());
    load.set_attribute("reaction", problem.footing_reaction());
    load.write_string("message", state.stage_state.result.message);
    load.write_string("curve", state.curve);
    load.set_units("message", "text");
    load.set_units(
        "curve", "text (curve.csv so far; its units line is added on writing the file)");
    if (!state.driver_counters.empty())
    {
      load.write("driver_counters",
                 state.driver_counters,
                 {hsize_t(state.driver_counters.size())});
      load.set_units("driver_counters", "- (the driver's running totals)");
    }
    const auto out = f.create_group("output");
    std::vector<double> times;
    std::string names;
    for (const auto &[t, n] : problem.output_records())
    {
      times.push_back(t);
      names += n + '\n';
    }
    out.write("pvd_time", times, {times.size()});
    out.write_string("pvd_file", names);
    out.set_units("pvd_time", "- (the .pvd time of each fields output: its global step)");
    out.set_units("pvd_file", "text");
  }
  f.commit();
}

namespace
{
/// The mesh and discretisation of the file are those of this run (else fails).
template <int dim>
void check_layout(const h5::File &f, macro::Problem<dim> &problem)
{
  const auto &dh = problem.dof_handler();
  auto expect    = [&](const char *name, double want)
  {
    const double got = f.number_attribute(name);
    if (got != want)
    {
      std::ostringstream os;
      os << "written for " << name << " = " << got << ", this run has " << want;
      f.fail(os.str());
    }
  };
  expect("dimension", dim);
  expect("fe_degree", dh.get_fe().degree);
  expect("n_active_cells", double(problem.triangulation().n_global_active_cells()));
  expect("n_dofs", double(dh.n_dofs()));
  expect("quadrature_points_per_cell", problem.quadrature().size());
}

/// This rank's cells with their file rows, and the span [lo, lo + n_rows) of
/// rows they lie in (one contiguous block to read).
template <int dim>
struct OwnedRows
{
  std::vector<std::pair<typename DoFHandler<dim>::active_cell_iterator, hsize_t>> cells;
  hsize_t lo     = 0;
  hsize_t n_rows = 0;
};

/// Finds the file row of every locally owned cell by its id (fails on all
/// ranks if a cell is not in the file).
template <int dim>
OwnedRows<dim> locate_rows(const h5::File &f, macro::Problem<dim> &problem)
{
  const auto mesh = f.group("mesh");
  std::vector<hsize_t> id_dims;
  const auto ids    = mesh.template read<unsigned int>("cell_id", &id_dims);
  const hsize_t w   = std::tuple_size_v<Binary>;
  const hsize_t n_c = problem.triangulation().n_global_active_cells();
  if (id_dims != std::vector<hsize_t>{n_c, w})
    f.fail("dataset /mesh/cell_id does not hold one id per cell");
  std::map<Binary, hsize_t> row_of;
  for (hsize_t r = 0; r < n_c; ++r)
  {
    Binary b;
    std::copy(ids.begin() + r * w, ids.begin() + (r + 1) * w, b.begin());
    row_of[b] = r;
  }
  OwnedRows<dim> rows;
  hsize_t lo = n_c, hi = 0;
  std::string error;
  for (const auto &cell : problem.dof_handler().active_cell_iterators())
    if (cell->is_locally_owned() && error.empty())
    {
      const auto it = row_of.find(cell->id().template to_binary<dim>());
      if (it == row_of.end())
      {
        std::ostringstream os;
        os << "cell " << cell->id()
           << " of this mesh is not in the checkpoint (another mesh)";
        error = os.str();
        break;
      }
      rows.cells.emplace_back(cell, it->second);
      lo = std::min(lo, it->second);
      hi = std::max(hi, it->second);
    }
  collective_fail(f, error, problem.communicator());
  rows.n_rows = rows.cells.empty() ? 0 : hi - lo + 1;
  rows.lo     = rows.cells.empty() ? 0 : lo;
  return rows;
}

/// The file's rows [lo, lo + n_rows) of the cell and point datasets.
struct CellBlocks
{
  std::vector<double> dofs;
  /// explicit dynamics: absent in checkpoints written before Dec 25, 2026,
  /// whose explicit stages continue from rest
  bool has_dynamics = false;
  std::vector<double> velocity, mass;
  /// start of each point's record in /points/state (all points of the file)
  std::vector<unsigned long long> offset;
  /// the first entry of /points/state read, and the entries from there
  hsize_t s0 = 0;
  std::vector<double> state;
  std::vector<unsigned char> failed;
};

/// Reads this rank's block of rows, checking each dataset's shape.
CellBlocks read_blocks(const h5::File &f,
                       const std::string &file,
                       MPI_Comm comm,
                       const hsize_t lo,
                       const hsize_t n_rows,
                       const hsize_t n_c,
                       const unsigned int n_dofs_cell,
                       const unsigned int n_q)
{
  CellBlocks b;
  const auto sol = f.group("solution");
  if (sol.dims("cell_dofs") != std::vector<hsize_t>{n_c, n_dofs_cell})
    f.fail("dataset /solution/cell_dofs is not cells x dofs per cell");
  b.dofs = sol.template read_block<double>("cell_dofs", {lo, 0}, {n_rows, n_dofs_cell});
  b.has_dynamics = f.exists("dynamics");
  if (b.has_dynamics)
  {
    const auto dyn = f.group("dynamics");
    for (const char *name : {"cell_velocity", "cell_mass"})
      if (dyn.dims(name) != std::vector<hsize_t>{n_c, n_dofs_cell})
        f.fail(std::string("dataset /dynamics/") + name +
               " is not cells x dofs per cell");
    b.velocity =
        dyn.template read_block<double>("cell_velocity", {lo, 0}, {n_rows, n_dofs_cell});
    b.mass = dyn.template read_block<double>("cell_mass", {lo, 0}, {n_rows, n_dofs_cell});
  }
  else if (Utilities::MPI::this_mpi_process(comm) == 0)
    std::cerr << "fe2: warning: checkpoint " << file
              << " holds no explicit velocities (written before Dec 25, 2026): an "
                 "explicit stage continues from rest\n";
  const auto pts = f.group("points");
  std::vector<hsize_t> ld;
  const auto lengths = pts.template read<unsigned long long>("length", &ld);
  if (ld != std::vector<hsize_t>{n_c, n_q})
    f.fail("dataset /points/length is not cells x quadrature points");
  b.offset.assign(n_c * n_q + 1, 0);
  for (std::size_t k = 0; k < lengths.size(); ++k)
    b.offset[k + 1] = b.offset[k] + lengths[k];
  if (pts.dims("state") != std::vector<hsize_t>{b.offset.back()})
    f.fail("dataset /points/state does not hold the lengths of /points/length");
  b.s0             = b.offset[lo * n_q];
  const hsize_t s1 = b.offset[(lo + n_rows) * n_q];
  b.state          = pts.template read_block<double>("state", {b.s0}, {s1 - b.s0});
  b.failed = pts.template read_block<unsigned char>("was_failed", {lo, 0}, {n_rows, n_q});
  return b;
}

/// The displacement and the explicit dynamics' velocity and mass, rebuilt.
struct RestoredFields
{
  RestoredFields(const IndexSet &owned, MPI_Comm comm)
      : u(owned, comm)
      , v(u)
      , m(u)
  {
  }
  macro::LA::MPI::Vector u, v, m;
};

/// Puts the blocks into this rank's degrees of freedom and points: their
/// state records and failure flags (fails on all ranks if a point refuses
/// its record).
template <int dim>
RestoredFields scatter_blocks(const h5::File &f,
                              macro::Problem<dim> &problem,
                              const OwnedRows<dim> &rows,
                              const CellBlocks &b)
{
  const MPI_Comm comm            = problem.communicator();
  const auto &dh                 = problem.dof_handler();
  const unsigned int n_dofs_cell = dh.get_fe().n_dofs_per_cell();
  const unsigned int n_q         = problem.quadrature().size();
  const hsize_t lo               = rows.lo;
  RestoredFields x(dh.locally_owned_dofs(), comm);
  std::vector<types::global_dof_index> idx(n_dofs_cell);
  std::vector<double> saved;
  std::string error;
  for (const auto &[cell, row] : rows.cells)
  {
    cell->get_dof_indices(idx);
    for (unsigned int i = 0; i < n_dofs_cell; ++i)
      if (x.u.in_local_range(idx[i]))
      {
        const std::size_t at = (row - lo) * n_dofs_cell + i;
        x.u[idx[i]]          = b.dofs[at];
        if (b.has_dynamics)
        {
          x.v[idx[i]] = b.velocity[at];
          x.m[idx[i]] = b.mass[at];
        }
      }
    const auto data = problem.point_data(cell);
    for (unsigned int q = 0; q < n_q; ++q)
    {
      const std::size_t k = row * n_q + q;
      saved.assign(b.state.begin() + (b.offset[k] - b.s0),
                   b.state.begin() + (b.offset[k + 1] - b.s0));
      try
      {
        data[q]->point->load(saved);
      }
      catch (const std::exception &e)
      {
        std::ostringstream os;
        os << "point " << q << " of cell " << cell->id() << ": " << e.what();
        if (error.empty())
          error = os.str();
      }
      data[q]->was_failed = b.failed[(row - lo) * n_q + q] != 0;
    }
  }
  x.u.compress(VectorOperation::insert);
  x.v.compress(VectorOperation::insert);
  x.m.compress(VectorOperation::insert);
  collective_fail(f, error, comm);
  return x;
}

/// Reads the run state, restores the problem's fields, step, reaction and
/// explicit dynamics, and its list of fields outputs.
template <int dim>
RunState restore_run(const h5::File &f,
                     macro::Problem<dim> &problem,
                     const RestoredFields &x,
                     const bool has_dynamics)
{
  RunState s;
  const auto load = f.group("load");
  visit_scalars(s,
                [&](const char *name, auto &v) {
                  v = static_cast<std::decay_t<decltype(v)>>(load.number_attribute(name));
                });
  s.stage_state.result.message = load.read_string("message");
  s.curve                      = load.read_string("curve");
  if (load.exists("driver_counters"))
    s.driver_counters = load.template read<double>("driver_counters");
  problem.restore(x.u,
                  static_cast<unsigned int>(load.number_attribute("global_step")),
                  load.number_attribute("reaction"));
  if (has_dynamics)
  {
    const auto dyn = f.group("dynamics");
    problem.restore_dynamics(x.v,
                             x.m,
                             dyn.number_attribute("kinetic_energy"),
                             dyn.number_attribute("external_work"),
                             dyn.has_attribute("largest_loading_speed")
                                 ? dyn.number_attribute("largest_loading_speed")
                                 : 0.0);
  }
  const auto out   = f.group("output");
  const auto times = out.template read<double>("pvd_time");
  std::istringstream names(out.read_string("pvd_file"));
  auto &records = problem.output_records();
  records.clear();
  for (const double t : times)
  {
    std::string n;
    std::getline(names, n);
    records.emplace_back(t, n);
  }
  return s;
}
} // namespace

template <int dim>
RunState read_checkpoint(const std::string &file,
                         macro::Problem<dim> &problem,
                         const std::string &fingerprint)
{
  const auto f = h5::File::open(file, kind, problem.communicator());
  check_identity(f, fingerprint);
  check_layout(f, problem);
  const auto rows     = locate_rows(f, problem);
  const auto blocks   = read_blocks(f,
                                  file,
                                  problem.communicator(),
                                  rows.lo,
                                  rows.n_rows,
                                  problem.triangulation().n_global_active_cells(),
                                  problem.dof_handler().get_fe().n_dofs_per_cell(),
                                  problem.quadrature().size());
  const auto restored = scatter_blocks(f, problem, rows, blocks);
  return restore_run(f, problem, restored, blocks.has_dynamics);
}

template void write_checkpoint<2>(const std::string &,
                                  macro::Problem<2> &,
                                  const RunState &,
                                  const std::string &);
template void write_checkpoint<3>(const std::string &,
                                  macro::Problem<3> &,
                                  const RunState &,
                                  const std::string &);
template RunState
read_checkpoint<2>(const std::string &, macro::Problem<2> &, const std::string &);
template RunState
read_checkpoint<3>(const std::string &, macro::Problem<3> &, const std::string &);
} // namespace coupling
