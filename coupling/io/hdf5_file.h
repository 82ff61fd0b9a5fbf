// The one HDF5 layer of the project (docs/design.md: one HDF5 library per process,
// the MPI build that deal.II links). RAII handles over the C API; typed
// reads and writes of n-D arrays of double and integers, string datasets and
// string/number attributes; serial files or MPI-parallel files (MPI-IO,
// collective hyperslab writes). A created file is written under a temporary
// name and renamed by commit(); a file that is never committed is removed, so
// no half-written file is ever left under the final name. Every error is an
// h5::Error naming the file (and the dataset or attribute).
//
// Parallel files: every call is collective (all ranks of the communicator,
// same names and shapes) except that write_block/read_block take each rank's
// own block; whole-array write() writes rank 0's data (the others pass
// anything of the same size); strings and attributes are rank 0's values.
#pragma once

#include <algorithm>
#include <cstdint>
#include <hdf5.h>
#include <memory>
#include <mpi.h>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace coupling::h5
{
/// An HDF5 failure; the message names the file and the object.
class Error : public std::runtime_error
{
 public:
  using std::runtime_error::runtime_error;
};

/// One HDF5 identifier with its close function (move only).
class Handle
{
 public:
  using Closer = herr_t (*)(hid_t);
  Handle()     = default;
  Handle(hid_t id, Closer close)
      : id_(id)
      , close_(close)
  {
  }
  Handle(Handle &&o) noexcept
      : id_(o.id_)
      , close_(o.close_)
  {
    o.id_ = -1;
  }
  Handle &operator=(Handle &&o) noexcept;
  Handle(const Handle &)            = delete;
  Handle &operator=(const Handle &) = delete;
  ~Handle() { reset(); }
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  /// Close now; returns false when the close failed.
  bool reset();

 private:
  hid_t id_     = -1;
  Closer close_ = nullptr;
};

/// The HDF5 memory type of T (double, float, int, unsigned, long, unsigned
/// long, long long, unsigned long long, char, unsigned char).
template <class T>
hid_t native_type();

/// Exclusive prefix sum of `n` over the ranks of `comm` (0 on MPI_COMM_NULL)
/// and the total.
std::pair<std::uint64_t, std::uint64_t> offset_and_total(std::uint64_t n, MPI_Comm comm);

struct FileContext; // path, kind, communicator (shared by a file and its groups)

/// A file or a group in it: datasets, attributes and subgroups by name
/// (relative names; "a/b" reaches into subgroups).
class Node
{
 public:
  bool exists(const std::string &name) const;
  Node group(const std::string &name) const;        ///< open an existing group
  Node create_group(const std::string &name) const; ///< new group

  /// Extent of dataset `name` (throws when it is missing).
  std::vector<hsize_t> dims(const std::string &name) const;

  /// New dataset `name` of element type T and extent `dims`; `max_dims`
  /// (same rank, H5S_UNLIMITED allowed) makes it extensible, chunked by
  /// `chunk` (default: dims, zero entries as 1).
  template <class T>
  void create_dataset(const std::string &name,
                      const std::vector<hsize_t> &dims,
                      const std::vector<hsize_t> &max_dims = {},
                      const std::vector<hsize_t> &chunk    = {}) const;
  /// Whole dataset `name` of extent `dims` (product = data.size()).
  template <class T>
  void write(const std::string &name,
             const std::vector<T> &data,
             std::vector<hsize_t> dims) const;
  /// Whole dataset; `dims` (optional) gets its extent. Throws when missing.
  template <class T>
  std::vector<T> read(const std::string &name,
                      std::vector<hsize_t> *dims = nullptr) const;
  /// This rank's block [start, start + count) of an existing dataset
  /// (row-major data; a zero count writes nothing but takes part).
  template <class T>
  void write_block(const std::string &name,
                   const std::vector<T> &data,
                   const std::vector<hsize_t> &start,
                   const std::vector<hsize_t> &count) const;
  template <class T>
  std::vector<T> read_block(const std::string &name,
                            const std::vector<hsize_t> &start,
                            const std::vector<hsize_t> &count) const;
  /// Several blocks (sorted in the file's row-major order, disjoint) of an
  /// existing dataset; `data` holds them one after the other.
  template <class T>
  void write_blocks(const std::string &name,
                    const std::vector<T> &data,
                    const std::vector<std::vector<hsize_t>> &starts,
                    const std::vector<std::vector<hsize_t>> &counts) const;
  /// Rows of all ranks, in rank order, as one dataset of extent
  /// {sum of rows, row_shape...}; `local` holds this rank's rows. Returns the
  /// first row of this rank.
  template <class T>
  hsize_t write_distributed(const std::string &name,
                            const std::vector<T> &local,
                            const std::vector<hsize_t> &row_shape = {}) const;
  /// Change the extent of an extensible dataset.
  void set_extent(const std::string &name, const std::vector<hsize_t> &dims) const;

  /// A text as a scalar fixed-length string dataset (no size limit).
  void write_string(const std::string &name, const std::string &text) const;
  std::string read_string(const std::string &name) const;

  /// Attributes on this node (short strings, numbers).
  void set_attribute(const std::string &name, const std::string &value) const;
  void set_attribute(const std::string &name, const char *value) const
  {
    set_attribute(name, std::string(value));
  }
  void set_attribute(const std::string &name, double value) const;
  /// An integer attribute, stored as a 64-bit integer (counts, indices).
  void set_attribute(const std::string &name, long long value) const;
  template <class I, std::enable_if_t<std::is_integral_v<I>, int> = 0>
  void set_attribute(const std::string &name, I value) const
  {
    set_attribute(name, static_cast<long long>(value));
  }
  /// The string attribute "units" of dataset `name` (replaced if present):
  /// every dataset the project writes carries one ("Pa", "m", "-" for
  /// dimensionless numbers and counts, "text", or what a record holds).
  void set_units(const std::string &name, const std::string &units) const;
  /// The "units" attribute of dataset `name` ("" when it has none).
  std::string units(const std::string &name) const;
  bool has_attribute(const std::string &name) const;
  std::string string_attribute(const std::string &name) const;
  double number_attribute(const std::string &name) const;

  /// "KIND file PATH: what" (for callers' own consistency checks).
  [[noreturn]] void fail(const std::string &what) const;
  const std::string &path() const;
  hid_t id() const { return id_.get(); }

 protected:
  Node(std::shared_ptr<const FileContext> ctx, Handle id, std::string where);
  std::shared_ptr<const FileContext> ctx_;
  Handle id_;
  std::string where_; ///< "/" or "/group/"

 private:
  MPI_Comm communicator() const;
  bool writes_whole() const; ///< this rank writes whole arrays (serial or rank 0)
  void check_size(const std::string &name,
                  std::size_t n,
                  const std::vector<hsize_t> &dims) const;
  Handle open_dataset(const std::string &name) const;
  Handle transfer() const; ///< dataset transfer property list (collective in parallel)
  void write_raw(const std::string &name,
                 hid_t type,
                 const void *data,
                 const std::vector<hsize_t> &start,
                 const std::vector<hsize_t> &count) const;
  void read_raw(const std::string &name,
                hid_t type,
                void *data,
                const std::vector<hsize_t> &start,
                const std::vector<hsize_t> &count) const;
  /// Write (or read) one block through the transfer property list.
  void move_block(const std::string &name,
                  hid_t type,
                  void *data,
                  const std::vector<hsize_t> &start,
                  const std::vector<hsize_t> &count,
                  bool write) const;
  void write_selection(const std::string &name,
                       hid_t type,
                       const void *data,
                       std::size_t n,
                       const std::vector<std::vector<hsize_t>> &starts,
                       const std::vector<std::vector<hsize_t>> &counts) const;
  void create_raw(const std::string &name,
                  hid_t type,
                  const std::vector<hsize_t> &dims,
                  const std::vector<hsize_t> &max_dims,
                  const std::vector<hsize_t> &chunk) const;
};

/// An HDF5 file. `kind` names what it is in error messages ("packing",
/// "checkpoint", ...); `comm` = MPI_COMM_NULL: a serial file of this process.
class File : public Node
{
 public:
  /// New file that appears as `path` at commit(); until then it is written
  /// as `temp` (default: the hidden .NAME.tmp.PID beside path, PID of rank 0).
  /// Collective.
  static File create(const std::string &path,
                     const std::string &kind,
                     MPI_Comm comm           = MPI_COMM_NULL,
                     const std::string &temp = "");
  /// Existing file (read only, or writable). Throws naming the file when it
  /// is missing or not HDF5. Collective.
  static File open(const std::string &path,
                   const std::string &kind,
                   MPI_Comm comm = MPI_COMM_NULL,
                   bool writable = false);
  File(File &&o) noexcept;
  File &operator=(File &&) = delete;
  /// A created, uncommitted file is closed and removed.
  ~File();
  /// Close and rename the file to its final name (create()), or to `target`.
  /// Collective; after it the File is closed.
  void commit();
  void commit_as(const std::string &target);
  /// Write buffered data to disk (the file stays open).
  void flush() const;
  /// Close without renaming (a writable open()ed file stays where it is).
  void close();
  bool parallel() const;

 private:
  File(std::shared_ptr<const FileContext> ctx,
       Handle id,
       std::string written,
       std::string final);
  std::string written_; ///< name on disk now
  std::string final_;   ///< name after commit() ("": an opened file)
  bool pending_ = false;
};

// ---- inline templates --------------------------------------------------

template <class T>
hid_t native_type()
{
  if constexpr (std::is_same_v<T, double>)
    return H5T_NATIVE_DOUBLE;
  else if constexpr (std::is_same_v<T, float>)
    return H5T_NATIVE_FLOAT;
  else if constexpr (std::is_same_v<T, int>)
    return H5T_NATIVE_INT;
  else if constexpr (std::is_same_v<T, unsigned int>)
    return H5T_NATIVE_UINT;
  else if constexpr (std::is_same_v<T, long>)
    return H5T_NATIVE_LONG;
  else if constexpr (std::is_same_v<T, unsigned long>)
    return H5T_NATIVE_ULONG;
  else if constexpr (std::is_same_v<T, long long>)
    return H5T_NATIVE_LLONG;
  else if constexpr (std::is_same_v<T, unsigned long long>)
    return H5T_NATIVE_ULLONG;
  else if constexpr (std::is_same_v<T, char>)
    return H5T_NATIVE_CHAR;
  else
  {
    static_assert(std::is_same_v<T, unsigned char>, "no HDF5 type for T");
    return H5T_NATIVE_UCHAR;
  }
}

template <class T>
void Node::create_dataset(const std::string &name,
                          const std::vector<hsize_t> &dims,
                          const std::vector<hsize_t> &max_dims,
                          const std::vector<hsize_t> &chunk) const
{
  create_raw(name, native_type<T>(), dims, max_dims, chunk);
}

template <class T>
void Node::write(const std::string &name,
                 const std::vector<T> &data,
                 std::vector<hsize_t> dims) const
{
  check_size(name, data.size(), dims);
  create_raw(name, native_type<T>(), dims, {}, {});
  std::vector<hsize_t> start(dims.size(), 0);
  if (!writes_whole())
    std::fill(dims.begin(), dims.end(), 0);
  write_raw(name, native_type<T>(), data.data(), start, dims);
}

template <class T>
std::vector<T> Node::read(const std::string &name, std::vector<hsize_t> *dims) const
{
  const auto d = this->dims(name);
  if (dims)
    *dims = d;
  return read_block<T>(name, std::vector<hsize_t>(d.size(), 0), d);
}

template <class T>
void Node::write_block(const std::string &name,
                       const std::vector<T> &data,
                       const std::vector<hsize_t> &start,
                       const std::vector<hsize_t> &count) const
{
  check_size(name, data.size(), count);
  write_raw(name, native_type<T>(), data.data(), start, count);
}

template <class T>
void Node::write_blocks(const std::string &name,
                        const std::vector<T> &data,
                        const std::vector<std::vector<hsize_t>> &starts,
                        const std::vector<std::vector<hsize_t>> &counts) const
{
  write_selection(name, native_type<T>(), data.data(), data.size(), starts, counts);
}

template <class T>
std::vector<T> Node::read_block(const std::string &name,
                                const std::vector<hsize_t> &start,
                                const std::vector<hsize_t> &count) const
{
  hsize_t n = 1;
  for (const hsize_t c : count)
    n *= c;
  std::vector<T> data(n);
  read_raw(name, native_type<T>(), data.data(), start, count);
  return data;
}

template <class T>
hsize_t Node::write_distributed(const std::string &name,
                                const std::vector<T> &local,
                                const std::vector<hsize_t> &row_shape) const
{
  hsize_t row = 1;
  for (const hsize_t c : row_shape)
    row *= c;
  if (row == 0 || local.size() % row != 0)
    fail("dataset " + where_ + name + ": " + std::to_string(local.size()) +
         " values are not whole rows of " + std::to_string(row));
  const auto [first, total] = offset_and_total(local.size() / row, communicator());
  std::vector<hsize_t> dims{total}, start{first}, count{local.size() / row};
  for (const hsize_t c : row_shape)
  {
    dims.push_back(c);
    start.push_back(0);
    count.push_back(c);
  }
  create_raw(name, native_type<T>(), dims, {}, {});
  write_raw(name, native_type<T>(), local.data(), start, count);
  return first;
}
} // namespace coupling::h5
