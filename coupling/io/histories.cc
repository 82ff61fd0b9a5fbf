#include "coupling/io/histories.h"

#include <algorithm>
#include <cmath>
#include <deal.II/base/mpi.h>
#include <deal.II/fe/fe_values.h>
#include <filesystem>
#include <limits>

namespace coupling
{
namespace
{
using namespace dealii;
const char *format_tag = "unsat-fe2 histories 1";
const char *tensors[]  = {
     "stress/total", "stress/effective", "stress/suction_chi", "stress/B", "stress/M"};
const char *scalars[]            = {"state/suction",
                                    "state/suction_stress",
                                    "state/utilisation",
                                    "state/failed",
                                    "state/plastic_multiplier",
                                    "state/degree_of_saturation",
                                    "state/porosity",
                                    "state/contacts",
                                    "state/bridges"};
const char *steps[]              = {"steps/global_step",
                                    "steps/load_factor",
                                    "steps/gravity_factor",
                                    "steps/settlement",
                                    "steps/pressure"};
constexpr unsigned int n_tensors = 5, n_scalars = 9, n_steps = 5;
// the units attribute of each dataset; counts and flags are integers (int32,
// contacts and bridges -1 where the point has no DEM cell), the step number
// unsigned 64-bit, the rest double
const char *scalar_units[n_scalars]       = {"Pa",
                                             "Pa",
                                             "-",
                                             "- (0 or 1)",
                                             "-",
                                             "-",
                                             "-",
                                             "- (count; -1: no DEM cell at the point)",
                                             "- (count; -1: no DEM cell at the point)"};
constexpr bool scalar_is_count[n_scalars] = {
    false, false, false, true, false, false, false, true, true};
const char *step_units[n_steps] = {"-", "-", "-", "m", "Pa"};

/// The units attribute of every dataset of a histories file (also of a file
/// written before they were added, when a restart continues it).
void label_datasets(const h5::File &f)
{
  f.set_units("points/cell_id", "- (deal.II CellId binary)");
  f.set_units("points/quadrature_index", "-");
  f.set_units("points/x", "m");
  for (const char *n : tensors)
    f.set_units(n, "Pa (xx yy zz xy xz yz, compression positive)");
  for (unsigned int k = 0; k < n_scalars; ++k)
    f.set_units(scalars[k], scalar_units[k]);
  for (unsigned int k = 0; k < n_steps; ++k)
    f.set_units(steps[k], step_units[k]);
}

/// A count column as integers: NaN (a point without a DEM cell) as -1.
std::vector<int> as_counts(const std::vector<double> &v)
{
  std::vector<int> c;
  c.reserve(v.size());
  for (const double x : v)
    c.push_back(std::isfinite(x) ? int(std::lround(x)) : -1);
  return c;
}
const unsigned int voigt[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};

/// Points that record themselves (DEM points), else the continuum record.
void default_record(const macro::MaterialPoint &p,
                    const macro::MaterialState &st,
                    PointRecord &r)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (const auto *rec = dynamic_cast<const RecordedPoint *>(&p))
  {
    rec->record(r);
    return;
  }
  // tension positive: s chi = p_s I is written compression positive as +p_s
  r.suction_chi = -st.suction_stress * unit_symmetric_tensor<3>();
  for (auto *t : {&r.contact_line, &r.interface})
    for (const auto &c : voigt)
      (*t)[c[0]][c[1]] = nan;
  r.degree_of_saturation = r.porosity = r.contacts = r.bridges = nan;
}
} // namespace

template <int dim>
void HistoryWriter<dim>::blocks(const long long row,
                                const std::vector<hsize_t> &tail,
                                std::vector<std::vector<hsize_t>> &starts,
                                std::vector<std::vector<hsize_t>> &counts) const
{
  starts.clear();
  counts.clear();
  for (const auto &[first, n] : runs_)
  {
    std::vector<hsize_t> st, ct;
    if (row >= 0)
    {
      st.push_back(hsize_t(row));
      ct.push_back(1);
    }
    st.push_back(first);
    ct.push_back(n);
    for (const hsize_t t : tail)
    {
      st.push_back(0);
      ct.push_back(t);
    }
    starts.push_back(st);
    counts.push_back(ct);
  }
}

template <int dim>
std::vector<NumberedCell<dim>> number_owned_cells(const macro::Problem<dim> &problem,
                                                  unsigned long long *total)
{
  using Id = CellId::binary_type;
  std::vector<NumberedCell<dim>> mine;
  for (const auto &cell : problem.dof_handler().active_cell_iterators())
    if (cell->is_locally_owned())
      mine.push_back({cell->id().template to_binary<dim>(), cell, 0});
  std::sort(
      mine.begin(), mine.end(), [](const auto &a, const auto &b) { return a.id < b.id; });
  std::vector<Id> local_ids;
  for (const auto &m : mine)
    local_ids.push_back(m.id);
  std::vector<Id> all;
  for (const auto &v : Utilities::MPI::all_gather(problem.communicator(), local_ids))
    all.insert(all.end(), v.begin(), v.end());
  std::sort(all.begin(), all.end());
  const unsigned long long n_q = problem.quadrature().size();
  for (auto &m : mine)
    m.first = (std::lower_bound(all.begin(), all.end(), m.id) - all.begin()) * n_q;
  if (total)
    *total = all.size() * n_q;
  return mine;
}

template <int dim>
void HistoryWriter<dim>::index_points(std::vector<unsigned int> &ids,
                                      std::vector<unsigned int> &qs,
                                      std::vector<double> &xs)
{
  const unsigned n_q                        = problem_.quadrature().size();
  unsigned long long total                  = 0;
  const std::vector<NumberedCell<dim>> mine = number_owned_cells(problem_, &total);
  total_                                    = total;
  ids.clear();
  qs.clear();
  xs.clear();
  cells_.clear();
  runs_.clear();
  FEValues<dim> fv(
      problem_.dof_handler().get_fe(), problem_.quadrature(), update_quadrature_points);
  for (const auto &[id, cell, first] : mine)
  {
    cells_.push_back(cell);
    const hsize_t pos = first;
    if (!runs_.empty() && runs_.back().first + runs_.back().second == pos)
      runs_.back().second += n_q;
    else
      runs_.emplace_back(pos, n_q);
    fv.reinit(cell);
    for (unsigned int q = 0; q < n_q; ++q)
    {
      ids.insert(ids.end(), id.begin(), id.end());
      qs.push_back(q);
      for (unsigned int d = 0; d < dim; ++d)
        xs.push_back(fv.quadrature_point(q)[d]);
    }
  }
  local_             = qs.size();
  partition_version_ = problem_.partition_version();
}

template <int dim>
HistoryWriter<dim>::HistoryWriter(const std::string &dir,
                                  macro::Problem<dim> &problem,
                                  const std::string &restart_dir,
                                  const unsigned long long rows,
                                  PointRecorder recorder)
    : problem_(problem)
    , recorder_(std::move(recorder))
    , final_(dir + "/histories.h5")
    , work_(dir + "/.histories.h5.part")
    , snapshot_(dir + "/histories.h5.part")
{
  std::vector<unsigned int> ids, qs;
  std::vector<double> xs;
  index_points(ids, qs, xs);
  const MPI_Comm comm     = problem.communicator();
  const std::string &part = work_;
  const hsize_t P         = total_;
  if (restart_dir.empty())
  {
    using Id = CellId::binary_type;
    file_ = std::make_unique<h5::File>(h5::File::create(final_, "histories", comm, part));
    auto &f = *file_;
    f.set_attribute("format", format_tag);
    f.set_attribute("dimension", dim);
    f.set_attribute("n_points", P);
    f.set_attribute("sign_convention", "compression positive");
    f.set_attribute("units", "per dataset: the attribute units of each");
    f.set_attribute("tensor_components", "xx yy zz xy xz yz");
    {
      const auto pts  = f.create_group("points");
      const hsize_t w = std::tuple_size_v<Id>;
      std::vector<std::vector<hsize_t>> st, ct;
      pts.template create_dataset<unsigned int>("cell_id", {P, w});
      blocks(-1, {w}, st, ct);
      pts.write_blocks("cell_id", ids, st, ct);
      pts.template create_dataset<unsigned int>("quadrature_index", {P});
      blocks(-1, {}, st, ct);
      pts.write_blocks("quadrature_index", qs, st, ct);
      pts.template create_dataset<double>("x", {P, hsize_t(dim)});
      blocks(-1, {hsize_t(dim)}, st, ct);
      pts.write_blocks("x", xs, st, ct);
      f.create_group("stress");
      f.create_group("state");
      f.create_group("steps");
    }
    for (const char *n : tensors)
      f.template create_dataset<double>(n, {0, P, 6}, {H5S_UNLIMITED, P, 6}, {1, P, 6});
    for (unsigned int k = 0; k < n_scalars; ++k)
      if (scalar_is_count[k])
        f.template create_dataset<int>(scalars[k], {0, P}, {H5S_UNLIMITED, P}, {1, P});
      else
        f.template create_dataset<double>(scalars[k], {0, P}, {H5S_UNLIMITED, P}, {1, P});
    f.template create_dataset<unsigned long long>(steps[0], {0}, {H5S_UNLIMITED}, {64});
    for (unsigned int k = 1; k < n_steps; ++k)
      f.template create_dataset<double>(steps[k], {0}, {H5S_UNLIMITED}, {64});
    label_datasets(f);
    return;
  }
  // Restart: continue the histories of restart_dir with its first `rows` rows,
  // from a copy of the snapshot of its last checkpoint (histories.h5.part)
  // or of its histories.h5 (a run that stopped): the file itself stays as it
  // is until this run publishes its own, so a kill of the restart loses
  // nothing either.
  namespace fs          = std::filesystem;
  const fs::path latest = fs::path(restart_dir) / "histories.h5.part";
  const fs::path src =
      fs::exists(latest) ? latest : fs::path(restart_dir) / "histories.h5";
  std::string error;
  if (Utilities::MPI::this_mpi_process(comm) == 0 && fs::exists(src))
  {
    std::error_code ec;
    fs::copy_file(src, part, fs::copy_options::overwrite_existing, ec);
    if (ec)
      error = "cannot copy " + src.string() + " to " + part + ": " + ec.message();
  }
  if (Utilities::MPI::max(error.empty() ? 0 : 1, comm) != 0)
    throw h5::Error("histories file " + src.string() + ": " +
                    (error.empty() ? std::string("cannot be copied") : error));
  file_   = std::make_unique<h5::File>(h5::File::open(part, "histories", comm, true));
  auto &f = *file_;
  if (f.number_attribute("n_points") != double(P))
    f.fail("holds " + std::to_string(f.number_attribute("n_points")) +
           " points, this run " + std::to_string(P));
  if (f.dims(steps[0])[0] < rows)
    f.fail("holds fewer steps than the checkpoint (" + std::to_string(rows) + ")");
  for (const char *n : tensors)
    f.set_extent(n, {rows, P, 6});
  for (const char *n : scalars)
    f.set_extent(n, {rows, P});
  for (const char *n : steps)
    f.set_extent(n, {rows});
  label_datasets(f);
  rows_ = rows;
}

template <int dim>
void HistoryWriter<dim>::append(const macro::StepInfo &info)
{
  if (problem_.partition_version() != partition_version_)
  {
    std::vector<unsigned int> ids, qs;
    std::vector<double> xs;
    index_points(ids, qs, xs); // the cells moved (macro::Problem::repartition)
  }
  std::vector<std::vector<double>> t(n_tensors), s(n_scalars);
  for (auto &v : t)
    v.reserve(6 * local_);
  for (auto &v : s)
    v.reserve(local_);
  PointRecord r;
  for (const auto &cell : cells_)
    for (const auto &d : problem_.point_data(cell))
    {
      const macro::MaterialState st = d->point->state();
      if (!(recorder_ && recorder_(*d->point, r)))
        default_record(*d->point, st, r);
      const macro::Stress3 total =
          st.effective_stress + st.suction_stress * unit_symmetric_tensor<3>();
      const macro::Stress3 *ts[n_tensors] = {
          &total, &st.effective_stress, &r.suction_chi, &r.contact_line, &r.interface};
      for (unsigned int k = 0; k < n_tensors; ++k)
        for (const auto &c : voigt)
          t[k].push_back(0.0 - (*ts[k])[c[0]][c[1]]); // compression positive (no -0)
      const double v[n_scalars] = {st.suction,
                                   st.suction_stress,
                                   st.utilisation,
                                   st.at_failure ? 1.0 : 0.0,
                                   st.plastic_multiplier,
                                   r.degree_of_saturation,
                                   r.porosity,
                                   r.contacts,
                                   r.bridges};
      for (unsigned int k = 0; k < n_scalars; ++k)
        s[k].push_back(v[k]);
    }
  auto &f         = *file_;
  const hsize_t P = total_, row = rows_;
  std::vector<std::vector<hsize_t>> st, ct;
  blocks(row, {6}, st, ct);
  for (unsigned int k = 0; k < n_tensors; ++k)
  {
    f.set_extent(tensors[k], {row + 1, P, 6});
    f.write_blocks(tensors[k], t[k], st, ct);
  }
  blocks(row, {}, st, ct);
  for (unsigned int k = 0; k < n_scalars; ++k)
  {
    f.set_extent(scalars[k], {row + 1, P});
    if (scalar_is_count[k])
      f.write_blocks(scalars[k], as_counts(s[k]), st, ct);
    else
      f.write_blocks(scalars[k], s[k], st, ct);
  }
  const double sv[n_steps] = {double(info.global_step),
                              info.load_factor,
                              info.gravity,
                              info.settlement,
                              info.pressure};
  const bool root = Utilities::MPI::this_mpi_process(problem_.communicator()) == 0;
  f.set_extent(steps[0], {row + 1});
  f.write_block(steps[0],
                root ? std::vector<unsigned long long>{info.global_step}
                     : std::vector<unsigned long long>{},
                {row},
                {root ? 1u : 0u});
  for (unsigned int k = 1; k < n_steps; ++k)
  {
    f.set_extent(steps[k], {row + 1});
    f.write_block(steps[k],
                  root ? std::vector<double>{sv[k]} : std::vector<double>{},
                  {row},
                  {root ? 1u : 0u});
  }
  ++rows_;
}

template <int dim>
void HistoryWriter<dim>::flush()
{
  if (!file_)
    return; // finished: histories.h5 is complete (the checkpoint at the end)
  file_->flush();
  const MPI_Comm comm = problem_.communicator();
  // rank 0 copies the flushed file while the others wait (no rank writes
  // into it meanwhile); the copy becomes visible only when complete
  std::string error;
  if (Utilities::MPI::this_mpi_process(comm) == 0)
  {
    namespace fs         = std::filesystem;
    const fs::path final = fs::path(snapshot_);
    const fs::path tmp = final.parent_path() / ("." + final.filename().string() + ".tmp");
    std::error_code ec;
    fs::copy_file(work_, tmp, fs::copy_options::overwrite_existing, ec);
    if (!ec)
      fs::rename(tmp, final, ec);
    if (ec)
    {
      error = "cannot copy " + work_ + " to " + snapshot_ + ": " + ec.message();
      fs::remove(tmp, ec);
    }
  }
  if (Utilities::MPI::max(error.empty() ? 0 : 1, comm) != 0)
    throw h5::Error("histories file " + snapshot_ + ": " +
                    (error.empty() ? std::string("cannot be written") : error));
}

template <int dim>
void HistoryWriter<dim>::finish()
{
  file_->commit_as(final_);
  file_.reset();
  // histories.h5 is complete: the checkpoint snapshot is not needed
  if (Utilities::MPI::this_mpi_process(problem_.communicator()) == 0)
  {
    std::error_code ec;
    std::filesystem::remove(snapshot_, ec);
  }
}

template class HistoryWriter<2>;
template class HistoryWriter<3>;
template std::vector<NumberedCell<2>> number_owned_cells(const macro::Problem<2> &,
                                                         unsigned long long *);
template std::vector<NumberedCell<3>> number_owned_cells(const macro::Problem<3> &,
                                                         unsigned long long *);
} // namespace coupling
