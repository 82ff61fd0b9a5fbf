#include "coupling/io/hdf5_file.h"

#include "macro/atomic_file.h"

#include <filesystem>
#include <numeric>
#include <unistd.h>

namespace coupling::h5
{
struct FileContext
{
  std::string path; ///< the name users know (final name of a created file)
  std::string kind;
  MPI_Comm comm = MPI_COMM_NULL;
  int rank      = 0;
};

namespace
{
void quiet()
{
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

std::string message(const FileContext &c, const std::string &what)
{
  return c.kind + " file " + c.path + ": " + what;
}

Handle file_access(MPI_Comm comm)
{
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  if (comm != MPI_COMM_NULL)
    H5Pset_fapl_mpio(fapl.get(), comm, MPI_INFO_NULL);
  return fapl;
}

int rank_of(MPI_Comm comm)
{
  int r = 0;
  if (comm != MPI_COMM_NULL)
    MPI_Comm_rank(comm, &r);
  return r;
}

/// True on all ranks when `ok` holds on all of them.
bool all_ok(bool ok, MPI_Comm comm)
{
  if (comm == MPI_COMM_NULL)
    return ok;
  int v = ok ? 1 : 0, all = 0;
  MPI_Allreduce(&v, &all, 1, MPI_INT, MPI_MIN, comm);
  return all == 1;
}

Handle string_type(std::size_t size)
{
  Handle t(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(t.get(), std::max<std::size_t>(1, size));
  return t;
}

/// Rank 0's value on every rank (attributes and strings must agree).
std::string broadcast(const std::string &text, MPI_Comm comm)
{
  if (comm == MPI_COMM_NULL)
    return text;
  unsigned long long n = text.size();
  MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, comm);
  std::string s = text;
  s.resize(n);
  MPI_Bcast(s.data(), int(n), MPI_CHAR, 0, comm);
  return s;
}

double broadcast(double v, MPI_Comm comm)
{
  if (comm != MPI_COMM_NULL)
    MPI_Bcast(&v, 1, MPI_DOUBLE, 0, comm);
  return v;
}

long long broadcast(long long v, MPI_Comm comm)
{
  if (comm != MPI_COMM_NULL)
    MPI_Bcast(&v, 1, MPI_LONG_LONG, 0, comm);
  return v;
}

std::string shape(const std::vector<hsize_t> &d)
{
  std::string s;
  for (const hsize_t x : d)
    s += (s.empty() ? "" : " x ") + std::to_string(x);
  return s.empty() ? "scalar" : s;
}
} // namespace

Handle &Handle::operator=(Handle &&o) noexcept
{
  if (this != &o)
  {
    reset();
    id_    = o.id_;
    close_ = o.close_;
    o.id_  = -1;
  }
  return *this;
}

bool Handle::reset()
{
  bool ok = true;
  if (id_ >= 0 && close_)
    ok = close_(id_) >= 0;
  id_ = -1;
  return ok;
}

std::pair<std::uint64_t, std::uint64_t> offset_and_total(std::uint64_t n, MPI_Comm comm)
{
  if (comm == MPI_COMM_NULL)
    return {0, n};
  unsigned long long v = n, first = 0, total = 0;
  MPI_Exscan(&v, &first, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm);
  MPI_Allreduce(&v, &total, 1, MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm);
  if (rank_of(comm) == 0)
    first = 0; // MPI_Exscan leaves rank 0's result undefined
  return {first, total};
}

// ---- Node -------------------------------------------------------------------

Node::Node(std::shared_ptr<const FileContext> ctx, Handle id, std::string where)
    : ctx_(std::move(ctx))
    , id_(std::move(id))
    , where_(std::move(where))
{
}

void Node::fail(const std::string &what) const
{
  throw Error(message(*ctx_, what));
}

const std::string &Node::path() const
{
  return ctx_->path;
}

MPI_Comm Node::communicator() const
{
  return ctx_->comm;
}

bool Node::writes_whole() const
{
  return ctx_->rank == 0;
}

void Node::check_size(const std::string &name,
                      const std::size_t n,
                      const std::vector<hsize_t> &dims) const
{
  const hsize_t want =
      std::accumulate(dims.begin(), dims.end(), hsize_t(1), std::multiplies<>());
  if (want != n)
    fail("dataset " + where_ + name + ": " + std::to_string(n) +
         " values for an extent of " + shape(dims));
}

bool Node::exists(const std::string &name) const
{
  quiet();
  // Check each level, as H5Lexists requires the intermediate groups.
  std::string sofar;
  std::size_t pos = 0;
  while (true)
  {
    const auto slash = name.find('/', pos);
    sofar            = name.substr(0, slash);
    if (H5Lexists(id_.get(), sofar.c_str(), H5P_DEFAULT) <= 0)
      return false;
    if (slash == std::string::npos)
      return true;
    pos = slash + 1;
  }
}

Node Node::group(const std::string &name) const
{
  quiet();
  if (!exists(name))
    fail("missing group " + where_ + name);
  Handle g(H5Gopen2(id_.get(), name.c_str(), H5P_DEFAULT), H5Gclose);
  if (!g.valid())
    fail(where_ + name + " is not a group");
  return Node(ctx_, std::move(g), where_ + name + "/");
}

Node Node::create_group(const std::string &name) const
{
  quiet();
  Handle g(H5Gcreate2(id_.get(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
           H5Gclose);
  if (!g.valid())
    fail("cannot create group " + where_ + name);
  return Node(ctx_, std::move(g), where_ + name + "/");
}

Handle Node::open_dataset(const std::string &name) const
{
  quiet();
  if (!exists(name))
    fail("missing dataset " + where_ + name);
  Handle d(H5Dopen2(id_.get(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.valid())
    fail("cannot open dataset " + where_ + name);
  return d;
}

std::vector<hsize_t> Node::dims(const std::string &name) const
{
  const Handle d = open_dataset(name);
  const Handle space(H5Dget_space(d.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0)
    fail("dataset " + where_ + name + ": unreadable extent");
  std::vector<hsize_t> dims(rank);
  H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

Handle Node::transfer() const
{
  Handle x(H5Pcreate(H5P_DATASET_XFER), H5Pclose);
  if (ctx_->comm != MPI_COMM_NULL)
    H5Pset_dxpl_mpio(x.get(), H5FD_MPIO_COLLECTIVE);
  return x;
}

void Node::create_raw(const std::string &name,
                      const hid_t type,
                      const std::vector<hsize_t> &dims,
                      const std::vector<hsize_t> &max_dims,
                      const std::vector<hsize_t> &chunk) const
{
  quiet();
  if (!max_dims.empty() && max_dims.size() != dims.size())
    fail("dataset " + where_ + name + ": maximum extent of another rank");
  const Handle space(H5Screate_simple(int(dims.size()),
                                      dims.data(),
                                      max_dims.empty() ? nullptr : max_dims.data()),
                     H5Sclose);
  const Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (!max_dims.empty())
  {
    std::vector<hsize_t> c = chunk.empty() ? dims : chunk;
    for (hsize_t &x : c)
      x = std::max<hsize_t>(x, 1);
    H5Pset_chunk(dcpl.get(), int(c.size()), c.data());
  }
  const Handle d(H5Dcreate2(id_.get(),
                            name.c_str(),
                            type,
                            space.get(),
                            H5P_DEFAULT,
                            dcpl.get(),
                            H5P_DEFAULT),
                 H5Dclose);
  if (!d.valid())
    fail("cannot create dataset " + where_ + name + " (" + shape(dims) + ")");
}

void Node::set_extent(const std::string &name, const std::vector<hsize_t> &dims) const
{
  const Handle d = open_dataset(name);
  if (H5Dset_extent(d.get(), dims.data()) < 0)
    fail("dataset " + where_ + name + ": cannot change the extent to " + shape(dims));
}

namespace
{
/// File and memory dataspaces of the block [start, start + count).
std::pair<Handle, Handle> block_spaces(hid_t dataset,
                                       const std::vector<hsize_t> &start,
                                       const std::vector<hsize_t> &count,
                                       std::string &error)
{
  Handle file(H5Dget_space(dataset), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(file.get());
  if (rank != int(start.size()) || rank != int(count.size()))
  {
    error = "has rank " + std::to_string(rank) + ", the block " +
            std::to_string(count.size());
    return {};
  }
  std::vector<hsize_t> dims(rank);
  H5Sget_simple_extent_dims(file.get(), dims.data(), nullptr);
  bool empty = false;
  for (int k = 0; k < rank; ++k)
  {
    empty = empty || count[k] == 0;
    if (start[k] + count[k] > dims[k])
    {
      error = "extent " + shape(dims) + " does not hold the block at " + shape(start) +
              " of " + shape(count);
      return {};
    }
  }
  Handle mem(rank == 0 ? H5Screate(H5S_SCALAR)
                       : H5Screate_simple(rank, count.data(), nullptr),
             H5Sclose);
  if (empty)
  {
    H5Sselect_none(file.get());
    H5Sselect_none(mem.get());
  }
  else if (rank > 0)
    H5Sselect_hyperslab(
        file.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  return {std::move(file), std::move(mem)};
}
} // namespace

void Node::write_raw(const std::string &name,
                     const hid_t type,
                     const void *data,
                     const std::vector<hsize_t> &start,
                     const std::vector<hsize_t> &count) const
{
  move_block(name, type, const_cast<void *>(data), start, count, true);
}

void Node::move_block(const std::string &name,
                      const hid_t type,
                      void *data,
                      const std::vector<hsize_t> &start,
                      const std::vector<hsize_t> &count,
                      const bool write) const
{
  const Handle d = open_dataset(name);
  std::string error;
  auto [file, mem] = block_spaces(d.get(), start, count, error);
  if (!error.empty())
    fail("dataset " + where_ + name + ": " + error);
  if (H5Sget_simple_extent_npoints(file.get()) == 0)
    return; // an empty dataset (the same on every rank)
  double dummy   = 0.0;
  void *buffer   = data ? data : &dummy;
  const Handle x = transfer();
  if ((write ? H5Dwrite(d.get(), type, mem.get(), file.get(), x.get(), buffer)
             : H5Dread(d.get(), type, mem.get(), file.get(), x.get(), buffer)) < 0)
    fail(std::string(write ? "cannot write" : "cannot read") + " dataset " + where_ +
         name);
}

void Node::write_selection(const std::string &name,
                           const hid_t type,
                           const void *data,
                           const std::size_t n,
                           const std::vector<std::vector<hsize_t>> &starts,
                           const std::vector<std::vector<hsize_t>> &counts) const
{
  const Handle d = open_dataset(name);
  const Handle file(H5Dget_space(d.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(file.get());
  std::vector<hsize_t> dims(rank);
  H5Sget_simple_extent_dims(file.get(), dims.data(), nullptr);
  H5Sselect_none(file.get());
  std::size_t selected = 0;
  for (std::size_t b = 0; b < starts.size(); ++b)
  {
    hsize_t size = 1;
    for (int k = 0; k < rank; ++k)
    {
      if (starts[b].size() != std::size_t(rank) ||
          counts[b].size() != std::size_t(rank) || starts[b][k] + counts[b][k] > dims[k])
        fail("dataset " + where_ + name + ": block " + shape(starts[b]) + " of " +
             shape(counts[b]) + " outside the extent " + shape(dims));
      size *= counts[b][k];
    }
    if (size > 0)
      H5Sselect_hyperslab(file.get(),
                          H5S_SELECT_OR,
                          starts[b].data(),
                          nullptr,
                          counts[b].data(),
                          nullptr);
    selected += size;
  }
  if (selected != n)
    fail("dataset " + where_ + name + ": " + std::to_string(n) + " values for " +
         std::to_string(selected) + " selected");
  const hsize_t m = std::max<hsize_t>(n, 1);
  const Handle mem(H5Screate_simple(1, &m, nullptr), H5Sclose);
  if (n == 0)
    H5Sselect_none(mem.get());
  const double dummy = 0.0;
  const Handle x     = transfer();
  if (H5Dwrite(d.get(), type, mem.get(), file.get(), x.get(), n ? data : &dummy) < 0)
    fail("cannot write dataset " + where_ + name);
}

void Node::read_raw(const std::string &name,
                    const hid_t type,
                    void *data,
                    const std::vector<hsize_t> &start,
                    const std::vector<hsize_t> &count) const
{
  move_block(name, type, data, start, count, false);
}

void Node::write_string(const std::string &name, const std::string &value) const
{
  quiet();
  const std::string text = broadcast(value, ctx_->comm);
  const Handle type      = string_type(text.size() + 1);
  const Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  const Handle d(H5Dcreate2(id_.get(),
                            name.c_str(),
                            type.get(),
                            space.get(),
                            H5P_DEFAULT,
                            H5P_DEFAULT,
                            H5P_DEFAULT),
                 H5Dclose);
  if (!d.valid())
    fail("cannot create dataset " + where_ + name);
  if (!writes_whole())
    H5Sselect_none(space.get());
  const Handle x = transfer();
  if (H5Dwrite(d.get(), type.get(), space.get(), space.get(), x.get(), text.c_str()) < 0)
    fail("cannot write dataset " + where_ + name);
}

std::string Node::read_string(const std::string &name) const
{
  const Handle d = open_dataset(name);
  const Handle ft(H5Dget_type(d.get()), H5Tclose);
  if (H5Tget_class(ft.get()) != H5T_STRING)
    fail("dataset " + where_ + name + " is not a string");
  std::string s(H5Tget_size(ft.get()), '\0');
  const Handle mt = string_type(s.size());
  const Handle x  = transfer();
  if (H5Dread(d.get(), mt.get(), H5S_ALL, H5S_ALL, x.get(), s.data()) < 0)
    fail("cannot read dataset " + where_ + name);
  return s.c_str();
}

bool Node::has_attribute(const std::string &name) const
{
  quiet();
  return H5Aexists(id_.get(), name.c_str()) > 0;
}

void Node::set_attribute(const std::string &name, const std::string &text) const
{
  quiet();
  const std::string value = broadcast(text, ctx_->comm);
  const Handle type       = string_type(value.size() + 1);
  const Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  const Handle a(
      H5Acreate2(
          id_.get(), name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
      H5Aclose);
  if (!a.valid() || H5Awrite(a.get(), type.get(), value.c_str()) < 0)
    fail("cannot write attribute " + where_ + name);
}

void Node::set_attribute(const std::string &name, const double number) const
{
  quiet();
  const double value = broadcast(number, ctx_->comm);
  const Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  const Handle a(H5Acreate2(id_.get(),
                            name.c_str(),
                            H5T_NATIVE_DOUBLE,
                            space.get(),
                            H5P_DEFAULT,
                            H5P_DEFAULT),
                 H5Aclose);
  if (!a.valid() || H5Awrite(a.get(), H5T_NATIVE_DOUBLE, &value) < 0)
    fail("cannot write attribute " + where_ + name);
}

void Node::set_attribute(const std::string &name, const long long number) const
{
  quiet();
  const long long value = broadcast(number, ctx_->comm);
  const Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  const Handle a(
      H5Acreate2(
          id_.get(), name.c_str(), H5T_STD_I64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
      H5Aclose);
  if (!a.valid() || H5Awrite(a.get(), H5T_NATIVE_LLONG, &value) < 0)
    fail("cannot write attribute " + where_ + name);
}

void Node::set_units(const std::string &name, const std::string &units) const
{
  quiet();
  if (!exists(name))
    fail("cannot set the units of " + where_ + name + ": no such dataset");
  const std::string value = broadcast(units, ctx_->comm);
  if (H5Aexists_by_name(id_.get(), name.c_str(), "units", H5P_DEFAULT) > 0 &&
      H5Adelete_by_name(id_.get(), name.c_str(), "units", H5P_DEFAULT) < 0)
    fail("cannot replace attribute units of " + where_ + name);
  const Handle type = string_type(value.size() + 1);
  const Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  const Handle a(H5Acreate_by_name(id_.get(),
                                   name.c_str(),
                                   "units",
                                   type.get(),
                                   space.get(),
                                   H5P_DEFAULT,
                                   H5P_DEFAULT,
                                   H5P_DEFAULT),
                 H5Aclose);
  if (!a.valid() || H5Awrite(a.get(), type.get(), value.c_str()) < 0)
    fail("cannot write attribute units of " + where_ + name);
}

std::string Node::units(const std::string &name) const
{
  quiet();
  if (H5Aexists_by_name(id_.get(), name.c_str(), "units", H5P_DEFAULT) <= 0)
    return "";
  const Handle a(
      H5Aopen_by_name(id_.get(), name.c_str(), "units", H5P_DEFAULT, H5P_DEFAULT),
      H5Aclose);
  const Handle ft(H5Aget_type(a.get()), H5Tclose);
  if (!a.valid() || H5Tget_class(ft.get()) != H5T_STRING)
    fail("attribute units of " + where_ + name + " is not a string");
  std::string v(H5Tget_size(ft.get()), '\0');
  const Handle mt = string_type(v.size());
  if (H5Aread(a.get(), mt.get(), v.data()) < 0)
    fail("cannot read attribute units of " + where_ + name);
  return v.c_str();
}

std::string Node::string_attribute(const std::string &name) const
{
  if (!has_attribute(name))
    fail("missing attribute " + where_ + name);
  const Handle a(H5Aopen(id_.get(), name.c_str(), H5P_DEFAULT), H5Aclose);
  const Handle ft(H5Aget_type(a.get()), H5Tclose);
  if (H5Tget_class(ft.get()) != H5T_STRING)
    fail("attribute " + where_ + name + " is not a string");
  std::string s(H5Tget_size(ft.get()), '\0');
  const Handle mt = string_type(s.size());
  if (H5Aread(a.get(), mt.get(), s.data()) < 0)
    fail("cannot read attribute " + where_ + name);
  return s.c_str();
}

double Node::number_attribute(const std::string &name) const
{
  if (!has_attribute(name))
    fail("missing attribute " + where_ + name);
  const Handle a(H5Aopen(id_.get(), name.c_str(), H5P_DEFAULT), H5Aclose);
  const Handle ft(H5Aget_type(a.get()), H5Tclose);
  const auto cls = H5Tget_class(ft.get());
  double v       = 0.0;
  if ((cls != H5T_FLOAT && cls != H5T_INTEGER) ||
      H5Aread(a.get(), H5T_NATIVE_DOUBLE, &v) < 0)
    fail("cannot read attribute " + where_ + name + " as a number");
  return v;
}

// ---- File -------------------------------------------------------------------

File::File(std::shared_ptr<const FileContext> ctx,
           Handle id,
           std::string written,
           std::string final)
    : Node(std::move(ctx), std::move(id), "/")
    , written_(std::move(written))
    , final_(std::move(final))
    , pending_(!final_.empty())
{
}

File::File(File &&o) noexcept
    : Node(std::move(o.ctx_), std::move(o.id_), std::move(o.where_))
    , written_(std::move(o.written_))
    , final_(std::move(o.final_))
    , pending_(o.pending_)
{
  o.pending_ = false;
}

File File::create(const std::string &path,
                  const std::string &kind,
                  MPI_Comm comm,
                  const std::string &temp)
{
  quiet();
  auto ctx  = std::make_shared<FileContext>();
  ctx->path = path;
  ctx->kind = kind;
  ctx->comm = comm;
  ctx->rank = rank_of(comm);
  long pid  = ::getpid();
  if (comm != MPI_COMM_NULL)
    MPI_Bcast(&pid, 1, MPI_LONG, 0, comm);
  // the default temporary is hidden (.NAME.tmp.PID beside NAME): a killed
  // run leaves nothing a user takes for a result
  std::string written = temp;
  if (written.empty())
  {
    const std::filesystem::path p(path);
    written =
        (p.parent_path() / ("." + p.filename().string() + ".tmp." + std::to_string(pid)))
            .string();
  }
  const Handle fapl = file_access(comm);
  Handle f(H5Fcreate(written.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), H5Fclose);
  if (!all_ok(f.valid(), comm))
    throw Error(message(*ctx, "cannot create " + written));
  return File(ctx, std::move(f), written, path);
}

File File::open(const std::string &path,
                const std::string &kind,
                MPI_Comm comm,
                const bool writable)
{
  quiet();
  auto ctx  = std::make_shared<FileContext>();
  ctx->path = path;
  ctx->kind = kind;
  ctx->comm = comm;
  ctx->rank = rank_of(comm);
  if (!std::filesystem::exists(path))
    throw Error(message(*ctx, "does not exist"));
  if (H5Fis_hdf5(path.c_str()) <= 0)
    throw Error(message(*ctx, "not an HDF5 file (corrupt or truncated?)"));
  const Handle fapl = file_access(comm);
  Handle f(H5Fopen(path.c_str(), writable ? H5F_ACC_RDWR : H5F_ACC_RDONLY, fapl.get()),
           H5Fclose);
  if (!all_ok(f.valid(), comm))
    throw Error(message(*ctx, "cannot open (corrupt or truncated?)"));
  return File(ctx, std::move(f), path, "");
}

bool File::parallel() const
{
  return ctx_->comm != MPI_COMM_NULL;
}

void File::flush() const
{
  if (id_.valid() && H5Fflush(id_.get(), H5F_SCOPE_GLOBAL) < 0)
    fail("cannot flush " + written_);
}

void File::close()
{
  const bool ok = id_.reset();
  if (!all_ok(ok, ctx_->comm))
    fail("cannot close " + written_ + " (objects still open?)");
}

void File::commit()
{
  if (final_.empty())
    fail("commit() of a file that was not created");
  commit_as(final_);
}

void File::commit_as(const std::string &target)
{
  close();
  std::string error;
  if (ctx_->rank == 0 && target != written_)
  {
    try
    {
      macro::publish_file(written_, target); // fsync, rename, fsync the directory
    }
    catch (const std::runtime_error &e)
    {
      error = e.what();
      std::error_code ec;
      std::filesystem::remove(written_, ec);
    }
  }
  pending_ = false;
  if (!all_ok(error.empty(), ctx_->comm))
    fail(error.empty() ? "cannot rename " + written_ + " to " + target : error);
}

File::~File()
{
  if (!ctx_)
    return;
  id_.reset();
  if (pending_ && ctx_->rank == 0)
  {
    std::error_code ec;
    std::filesystem::remove(written_, ec);
  }
}
} // namespace coupling::h5
