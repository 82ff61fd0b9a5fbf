// HDF5 histories of fe2 runs (docs/fe2.md, "histories.h5"): per quadrature
// point and converged step the stress tensors and state scalars, compression
// positive, SI units. Points are numbered by cell id (sorted), then
// quadrature index: the same numbering for any rank count, so a restart on
// another rank count continues the same file. Each rank writes its own points
// with collective hyperslab writes. The rows are appended in place to the
// hidden DIR/.histories.h5.part, which is renamed to histories.h5 when a run
// ends or stops. HDF5 is not safe against a kill in the middle of a write
// (a killed append left the file unreadable), so at every checkpoint the
// flushed file is copied to DIR/histories.h5.part (through a hidden temporary
// and a rename): the visible files are always complete. A restart continues
// from a copy of histories.h5.part (or histories.h5) and drops the rows
// written after the checkpoint.
#pragma once

#include "coupling/io/hdf5_file.h"
#include "macro/problem.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace coupling
{
/// What a history holds of one point beyond macro::MaterialState; NaN where
/// the point's model does not define a quantity. Tensors tension positive
/// (converted on writing), xx yy zz xy xz yz.
struct PointRecord
{
  macro::Stress3 suction_chi;        ///< -s chi [Pa] (continuum: -p_s I)
  macro::Stress3 contact_line;       ///< -B [Pa]
  macro::Stress3 interface;          ///< -M [Pa]
  double degree_of_saturation = 0.0; ///< S_r [-]
  double porosity             = 0.0; ///< [-]
  double contacts             = 0.0; ///< contacts with a force [-]
  double bridges              = 0.0; ///< liquid bridges [-]
};

/// A point that fills its own history record (the DEM points,
/// coupling/point/dem_point.h); other points get the continuum record
/// (suction_chi = -p_s I, the rest NaN).
class RecordedPoint
{
 public:
  virtual ~RecordedPoint() = default;
  /// The record of the committed state.
  virtual void record(PointRecord &r) const = 0;
};

/// Fills the record of a point and returns true when it knows the point's
/// type; otherwise RecordedPoint::record or the continuum record applies.
using PointRecorder = std::function<bool(const macro::MaterialPoint &, PointRecord &)>;

/// One locally owned cell in the histories.h5 point numbering: its points
/// are first .. first + n_q - 1.
template <int dim>
struct NumberedCell
{
  dealii::CellId::binary_type id;
  typename dealii::DoFHandler<dim>::active_cell_iterator cell;
  unsigned long long first = 0;
};

/// This rank's cells, sorted by id, numbered over all ranks' cells (sorted by
/// id) times the quadrature points per cell; `total` (optional) receives the
/// number of points of all ranks. Collective.
template <int dim>
std::vector<NumberedCell<dim>> number_owned_cells(const macro::Problem<dim> &problem,
                                                  unsigned long long *total = nullptr);

template <int dim>
class HistoryWriter
{
 public:
  /// Fresh: create DIR/.histories.h5.part with the point table. Restart
  /// (`restart_dir` non-empty): continue restart_dir's histories with its
  /// first `rows` steps.
  HistoryWriter(const std::string &dir,
                macro::Problem<dim> &problem,
                const std::string &restart_dir = "",
                unsigned long long rows        = 0,
                PointRecorder recorder         = {});
  /// One row: the committed state of every point after a converged step.
  void append(const macro::StepInfo &info);
  /// Write buffered rows to disk and publish them as DIR/histories.h5.part,
  /// a complete file (before a checkpoint). Collective.
  void flush();
  unsigned long long rows() const { return rows_; }
  /// Close and rename to DIR/histories.h5; remove DIR/histories.h5.part.
  void finish();

 private:
  macro::Problem<dim> &problem_;
  PointRecorder recorder_;
  std::string final_, work_,
      snapshot_; ///< DIR/histories.h5, .histories.h5.part, histories.h5.part
  std::unique_ptr<h5::File> file_;
  /// This rank's cells in point order, and its runs of consecutive points
  /// (first point, number of points).
  std::vector<typename dealii::DoFHandler<dim>::active_cell_iterator> cells_;
  std::vector<std::pair<hsize_t, hsize_t>> runs_;
  unsigned long long rows_ = 0, total_ = 0, local_ = 0;
  unsigned int partition_version_ = 0;
  /// cells_, runs_, local_, total_ of the current partition; the point table
  /// (cell ids, quadrature indices, positions) of this rank's points.
  void index_points(std::vector<unsigned int> &ids,
                    std::vector<unsigned int> &qs,
                    std::vector<double> &xs);
  /// Blocks of this rank's runs at `row` (row < 0: no leading step index)
  /// with trailing extent `tail`.
  void blocks(long long row,
              const std::vector<hsize_t> &tail,
              std::vector<std::vector<hsize_t>> &starts,
              std::vector<std::vector<hsize_t>> &counts) const;
};

extern template class HistoryWriter<2>;
extern template class HistoryWriter<3>;
} // namespace coupling
