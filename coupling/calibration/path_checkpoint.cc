#include "coupling/calibration/path_checkpoint.h"

#include "coupling/app/errors.h"
#include "coupling/io/cell_state_io.h"
#include "coupling/io/hdf5_file.h"

#include <algorithm>
#include <stdexcept>

namespace coupling
{
namespace
{
const char *checkpoint_format = "unsat-fe2 rve checkpoint 1";

std::vector<double> flatten_rows(const std::vector<Row> &rows, std::size_t &width)
{
  std::vector<double> d;
  width = 0;
  for (const Row &r : rows)
  {
    const std::size_t before = d.size();
    d.push_back(static_cast<double>(r.step));
    d.push_back(r.time);
    d.insert(d.end(), r.strain.data(), r.strain.data() + 9);
    d.insert(d.end(), r.stress.data(), r.stress.data() + 9);
    for (double v : {r.p,
                     r.q,
                     r.lode,
                     r.porosity,
                     r.coordination,
                     r.unbalanced,
                     r.kinetic,
                     r.inertial,
                     r.phi})
      d.push_back(v);
    d.push_back(static_cast<double>(r.wet.size()));
    d.insert(d.end(), r.wet.begin(), r.wet.end());
    d.push_back(static_cast<double>(r.wall.size()));
    d.insert(d.end(), r.wall.begin(), r.wall.end());
    width = d.size() - before;
  }
  return d;
}

std::vector<double> flatten_packing(const micro::Packing &p)
{
  std::vector<double> d(p.h.data(), p.h.data() + 9);
  const bool v = !p.velocity.empty(), w = !p.spin.empty();
  d.push_back(v ? 1.0 : 0.0);
  d.push_back(w ? 1.0 : 0.0);
  for (std::size_t i = 0; i < p.size(); ++i)
  {
    d.push_back(p.radius[i]);
    for (int k = 0; k < 3; ++k)
      d.push_back(p.position[i][k]);
    for (int k = 0; k < 3 && v; ++k)
      d.push_back(p.velocity[i][k]);
    for (int k = 0; k < 3 && w; ++k)
      d.push_back(p.spin[i][k]);
  }
  return d;
}
} // namespace

micro::CellState read_cell_state_record(const std::vector<double> &data)
{
  std::size_t at     = 0;
  micro::CellState c = read_cell_state(data, at);
  if (at != data.size())
    throw std::invalid_argument("rve checkpoint: the cell state record has " +
                                std::to_string(data.size() - at) + " values too many");
  return c;
}

/// Write `ck` to `file` (hidden temporary `temp`, then renamed).
void write_path_checkpoint(const std::string &file,
                           const std::string &temp,
                           const std::string &fingerprint,
                           const PathCheckpoint &ck)
{
  auto f = h5::File::create(file, "rve checkpoint", MPI_COMM_NULL, temp);
  f.set_attribute("format", checkpoint_format);
  f.write_string("parameters", fingerprint);
  f.write_string("summary_head", ck.head);
  const auto base = flatten_packing(ck.base);
  f.write("base_packing", base, {hsize_t(base.size())});
  f.write("cell_state", ck.cell, {hsize_t(ck.cell.size())});
  std::size_t width = 0;
  const auto rows   = flatten_rows(ck.rows, width);
  f.write("rows", rows, {hsize_t(ck.rows.size()), hsize_t(width)});
  std::vector<double> m(ck.e0.data(), ck.e0.data() + 9);
  m.insert(m.end(), ck.L_last.data(), ck.L_last.data() + 9);
  f.write("e0_and_L_last", m, {2, 3, 3});
  f.set_attribute("t0", ck.t0);
  f.set_attribute("n0", ck.n0);
  f.set_attribute("porosity0", ck.porosity0);
  f.set_attribute("particle_steps", ck.particle_steps);
  f.set_attribute("wall_before", ck.wall_before);
  f.set_units("parameters", "text");
  f.set_units("summary_head", "text");
  f.set_units("base_packing", "mixed: the packing record (SI: m, m/s, rad/s)");
  f.set_units("cell_state", "mixed: the micro::CellState record (SI)");
  f.set_units("rows", "the history.csv columns of each row (history.csv units line)");
  f.set_units("e0_and_L_last", "- (strain), 1/s (velocity gradient)");
  f.commit();
}

/// Read a checkpoint written by write_path_checkpoint for the parameters of
/// `fingerprint`. Throws InputError naming the file when it is missing,
/// corrupt, truncated or of other parameters.
PathCheckpoint read_path_checkpoint(const std::string &file,
                                    const std::string &fingerprint)
{
  try
  {
    const auto f = h5::File::open(file, "rve checkpoint");
    if (!f.has_attribute("format") || f.string_attribute("format") != checkpoint_format)
      f.fail(std::string("not an rve checkpoint (no format \"") + checkpoint_format +
             "\")");
    if (f.read_string("parameters") != fingerprint)
      f.fail("written with other parameters (only subsection Output may change)");
    PathCheckpoint ck;
    ck.head        = f.read_string("summary_head");
    const auto b   = f.read<double>("base_packing");
    std::size_t at = 11;
    if (b.size() < at)
      f.fail("dataset /base_packing is too short");
    std::copy(b.begin(), b.begin() + 9, ck.base.h.data());
    const bool v = b[9] != 0.0, w = b[10] != 0.0;
    const std::size_t per = 4 + (v ? 3 : 0) + (w ? 3 : 0);
    if ((b.size() - at) % per != 0)
      f.fail("dataset /base_packing does not hold whole spheres");
    while (at < b.size())
    {
      ck.base.radius.push_back(b[at++]);
      ck.base.position.emplace_back(b[at], b[at + 1], b[at + 2]);
      at += 3;
      if (v)
        ck.base.velocity.emplace_back(b[at], b[at + 1], b[at + 2]), at += 3;
      if (w)
        ck.base.spin.emplace_back(b[at], b[at + 1], b[at + 2]), at += 3;
    }
    ck.cell = f.read<double>("cell_state");
    std::vector<hsize_t> dims;
    const auto rows = f.read<double>("rows", &dims);
    if (dims.size() != 2)
      f.fail("dataset /rows must be rows x values");
    for (hsize_t i = 0; i < dims[0]; ++i)
    {
      const double *d = rows.data() + i * dims[1];
      const double *e = d + dims[1];
      Row r;
      r.step = static_cast<std::uint64_t>(d[0]);
      r.time = d[1];
      std::copy(d + 2, d + 11, r.strain.data());
      std::copy(d + 11, d + 20, r.stress.data());
      double *dst[] = {&r.p,
                       &r.q,
                       &r.lode,
                       &r.porosity,
                       &r.coordination,
                       &r.unbalanced,
                       &r.kinetic,
                       &r.inertial,
                       &r.phi};
      for (int k = 0; k < 9; ++k)
        *dst[k] = d[20 + k];
      const double *q = d + 29;
      for (std::vector<double> *vec : {&r.wet, &r.wall})
      {
        if (q >= e || q + 1 + static_cast<std::size_t>(*q) > e)
          f.fail("dataset /rows: a row is truncated");
        vec->assign(q + 1, q + 1 + static_cast<std::size_t>(*q));
        q += 1 + static_cast<std::size_t>(*q);
      }
      ck.rows.push_back(std::move(r));
    }
    if (ck.rows.empty())
      f.fail("dataset /rows holds no row");
    const auto m = f.read<double>("e0_and_L_last");
    if (m.size() != 18)
      f.fail("dataset /e0_and_L_last must hold 18 values");
    std::copy(m.begin(), m.begin() + 9, ck.e0.data());
    std::copy(m.begin() + 9, m.end(), ck.L_last.data());
    ck.t0             = f.number_attribute("t0");
    ck.n0             = static_cast<std::uint64_t>(f.number_attribute("n0"));
    ck.porosity0      = f.number_attribute("porosity0");
    ck.particle_steps = f.number_attribute("particle_steps");
    ck.wall_before    = f.number_attribute("wall_before");
    return ck;
  }
  catch (const InputError &)
  {
    throw;
  }
  catch (const std::exception &e)
  {
    throw InputError(std::string("rve --restart: ") + e.what());
  }
}
} // namespace coupling
