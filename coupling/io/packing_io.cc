#include "coupling/io/packing_io.h"

#include "coupling/io/hdf5_file.h"

#include <stdexcept>
#include <vector>

namespace coupling
{
namespace
{
const char *format_tag = "unsat-fe2 packing 1";

std::vector<double> flatten(const std::vector<micro::Vec3> &v)
{
  std::vector<double> d;
  d.reserve(3 * v.size());
  for (const auto &x : v)
    for (int k = 0; k < 3; ++k)
      d.push_back(x[k]);
  return d;
}

std::vector<micro::Vec3>
read_vectors(const h5::File &f, const char *name, std::size_t n, bool optional)
{
  if (optional && !f.exists(name))
    return {};
  std::vector<hsize_t> dims;
  const auto d = f.read<double>(name, &dims);
  if (dims.size() != 2 || dims[0] != n || dims[1] != 3)
    f.fail(std::string("dataset /") + name +
           " must be N x 3 with N = " + std::to_string(n));
  std::vector<micro::Vec3> v(n);
  for (std::size_t i = 0; i < n; ++i)
    v[i] = micro::Vec3(d[3 * i], d[3 * i + 1], d[3 * i + 2]);
  return v;
}
} // namespace

void save_packing(const micro::Packing &p,
                  const std::string &path,
                  const std::string &temp)
{
  auto f = h5::File::create(path, "packing", MPI_COMM_NULL, temp);
  std::vector<double> h(9);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      h[3 * i + j] = p.h(i, j);
  const hsize_t n = p.size();
  f.write("cell", h, {3, 3});
  f.write("position", flatten(p.position), {n, 3});
  f.write("radius", p.radius, {n});
  if (!p.velocity.empty())
    f.write("velocity", flatten(p.velocity), {n, 3});
  if (!p.spin.empty())
    f.write("spin", flatten(p.spin), {n, 3});
  f.set_attribute("format", format_tag);
  f.set_units("cell", "m");
  f.set_units("position", "m");
  f.set_units("radius", "m");
  if (!p.velocity.empty())
    f.set_units("velocity", "m/s");
  if (!p.spin.empty())
    f.set_units("spin", "rad/s");
  f.commit();
}

micro::Packing load_packing(const std::string &path)
{
  const auto f = h5::File::open(path, "packing");
  micro::Packing p;
  std::vector<hsize_t> dims;
  const auto h = f.read<double>("cell", &dims);
  if (h.size() != 9)
    f.fail("dataset /cell must be 3 x 3");
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      p.h(i, j) = h[3 * i + j];
  p.radius = f.read<double>("radius", &dims);
  if (dims.size() != 1)
    f.fail("dataset /radius must be 1-D");
  const std::size_t n = p.radius.size();
  p.position          = read_vectors(f, "position", n, false);
  p.velocity          = read_vectors(f, "velocity", n, true);
  p.spin              = read_vectors(f, "spin", n, true);
  try
  {
    p.validate();
  }
  catch (const std::exception &e)
  {
    f.fail(e.what());
  }
  return p;
}

} // namespace coupling
