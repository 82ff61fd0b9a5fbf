#include "coupling/io/particle_output.h"

#include "macro/atomic_file.h"

#include <cstdio>
#include <deal.II/base/data_out_base.h>
#include <deal.II/base/point.h>
#include <filesystem>
#include <stdexcept>
#include <tuple>

namespace coupling
{
namespace fs = std::filesystem;
using dealii::DataComponentInterpretation::component_is_part_of_vector;
using dealii::DataOutBase::Patch;
using Ranges = std::vector<
    std::tuple<unsigned int,
               unsigned int,
               std::string,
               dealii::DataComponentInterpretation::DataComponentInterpretation>>;

namespace
{
const char *const series_names[] = {"spheres", "interactions", "box"};

dealii::Point<3> point(const micro::Vec3 &x)
{
  return dealii::Point<3>(x[0], x[1], x[2]);
}

dealii::DataOutBase::VtkFlags flags(const ParticleSnapshot &s, double time)
{
  dealii::DataOutBase::VtkFlags f(time,
                                  static_cast<unsigned int>(s.step),
                                  false,
                                  dealii::DataOutBase::VtkFlags::best_speed);
  f.physical_units = {{"radius", "m"},
                      {"velocity", "m/s"},
                      {"spin", "rad/s"},
                      {"force", "N"},
                      {"normal_force", "N"},
                      {"tangential_force", "N"},
                      {"gap", "m"},
                      {"bridge_volume", "m^3"},
                      {"filling_angle_1", "deg"},
                      {"filling_angle_2", "deg"},
                      {"volume", "m^3"}};
  return f;
}

void write_spheres(const ParticleSnapshot &s, double time, std::ostream &out)
{
  const std::vector<std::string> names = {"id",
                                          "radius",
                                          "velocity",
                                          "velocity",
                                          "velocity",
                                          "spin",
                                          "spin",
                                          "spin",
                                          "force",
                                          "force",
                                          "force",
                                          "coordination",
                                          "bridges"};
  const Ranges vectors                 = {{2, 4, "velocity", component_is_part_of_vector},
                                          {5, 7, "spin", component_is_part_of_vector},
                                          {8, 10, "force", component_is_part_of_vector}};
  std::vector<Patch<0, 3>> patches(s.radius.size());
  for (std::size_t k = 0; k < patches.size(); ++k)
  {
    Patch<0, 3> &p = patches[k];
    p.vertices[0]  = point(s.position[k]);
    p.patch_index  = static_cast<unsigned int>(k);
    p.data.reinit(names.size(), 1);
    p.data(0, 0) = static_cast<float>(k);
    p.data(1, 0) = static_cast<float>(s.radius[k]);
    for (int c = 0; c < 3; ++c)
    {
      p.data(2 + c, 0) = static_cast<float>(s.velocity[k][c]);
      p.data(5 + c, 0) = static_cast<float>(s.spin[k][c]);
      p.data(8 + c, 0) = static_cast<float>(s.force[k][c]);
    }
    p.data(11, 0) = static_cast<float>(s.coordination[k]);
    p.data(12, 0) = static_cast<float>(s.bridges[k]);
  }
  dealii::DataOutBase::write_vtu(patches, names, vectors, flags(s, time), out);
}

void write_interactions(const ParticleSnapshot &s, double time, std::ostream &out)
{
  const std::vector<std::string> names = {"kind",
                                          "state",
                                          "id1",
                                          "id2",
                                          "normal_force",
                                          "tangential_force",
                                          "gap",
                                          "bridge_volume",
                                          "filling_angle_1",
                                          "filling_angle_2"};
  std::vector<Patch<1, 3>> patches(s.lines.size());
  for (std::size_t k = 0; k < patches.size(); ++k)
  {
    const ParticleSnapshot::Line &l = s.lines[k];
    Patch<1, 3> &p                  = patches[k];
    p.vertices[0]                   = point(l.x1);
    p.vertices[1]                   = point(l.x2);
    p.patch_index                   = static_cast<unsigned int>(k);
    p.n_subdivisions                = 1;
    p.reference_cell                = dealii::ReferenceCells::Line;
    const double v[]                = {static_cast<double>(l.kind),
                                       static_cast<double>(l.state),
                                       static_cast<double>(l.id1),
                                       static_cast<double>(l.id2),
                                       l.normal_force,
                                       l.tangential_force,
                                       l.gap,
                                       l.volume,
                                       l.delta1,
                                       l.delta2};
    p.data.reinit(names.size(), 2);
    for (std::size_t c = 0; c < names.size(); ++c)
      p.data(c, 0) = p.data(c, 1) = static_cast<float>(v[c]); // constant along the line
  }
  dealii::DataOutBase::write_vtu(patches, names, Ranges{}, flags(s, time), out);
}

void write_box(const ParticleSnapshot &s, double time, std::ostream &out)
{
  std::vector<Patch<3, 3>> patches(1);
  Patch<3, 3> &p   = patches[0];
  p.patch_index    = 0;
  p.n_subdivisions = 1;
  p.reference_cell = dealii::ReferenceCells::Hexahedron;
  p.data.reinit(1, 8);
  const double volume = std::abs(s.edges.determinant());
  for (unsigned int v = 0; v < 8; ++v) // deal.II's lexicographic vertex order
  {
    const micro::Vec3 x = s.origin + (v & 1) * s.edges.col(0) +
                          ((v >> 1) & 1) * s.edges.col(1) +
                          ((v >> 2) & 1) * s.edges.col(2);
    p.vertices[v] = point(x);
    p.data(0, v)  = static_cast<float>(volume);
  }
  dealii::DataOutBase::write_vtu(patches, {"volume"}, Ranges{}, flags(s, time), out);
}

bool is_series_file(const std::string &n)
{
  for (const char *w : series_names)
  {
    const std::string b = w;
    if (n == b + ".pvd" || (n.rfind(b + "_", 0) == 0 && n.size() > b.size() + 5 &&
                            n.substr(n.size() - 4) == ".vtu"))
      return true;
  }
  return false;
}
} // namespace

std::string particle_file_name(const std::string &what, const std::size_t index)
{
  char buf[32];
  std::snprintf(buf, sizeof buf, "_%06zu.vtu", index);
  return what + buf;
}

ParticleSeries::ParticleSeries(const std::string &directory, const bool resume)
    : dir_(directory)
{
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (!fs::is_directory(dir_)) // (another rank may have created it meanwhile)
    throw std::runtime_error("cannot create the particle output directory " + dir_ +
                             (ec ? ": " + ec.message() : std::string()));
  if (!resume)
    for (const auto &e : fs::directory_iterator(dir_, ec))
      if (is_series_file(e.path().filename().string()))
        fs::remove(e.path(), ec);
  resume_ = resume;
}

ParticleSeries::~ParticleSeries()
{
  if (keep_)
    return;
  std::error_code ec;
  for (const std::string &f : written_)
    fs::remove(f, ec);
  if (resume_)
  {
    // the earlier invocations' outputs stay: list those only
    try
    {
      write_records();
    }
    catch (...)
    {
    }
  }
  else
    for (const char *what : series_names)
      fs::remove(fs::path(dir_) / (std::string(what) + ".pvd"), ec);
  if (fs::is_empty(dir_, ec))
    fs::remove(dir_, ec);
}

void ParticleSeries::write(const ParticleSnapshot &s,
                           const std::size_t index,
                           const double time)
{
  const auto file = [&](const char *what)
  { return (fs::path(dir_) / particle_file_name(what, index)).string(); };
  const std::string f[] = {file("spheres"), file("interactions"), file("box")};
  macro::write_file_atomically(f[0], [&](std::ostream &o) { write_spheres(s, time, o); });
  macro::write_file_atomically(f[1],
                               [&](std::ostream &o) { write_interactions(s, time, o); });
  macro::write_file_atomically(f[2], [&](std::ostream &o) { write_box(s, time, o); });
  for (const std::string &n : f)
    written_.push_back(n);
  adopt(index, time);
  write_records();
}

void ParticleSeries::adopt(const std::size_t index, const double time)
{
  for (const auto &r : records_)
    if (r.second == index)
      return;
  records_.emplace_back(time, index);
}

void ParticleSeries::write_records() const
{
  for (const char *what : series_names)
  {
    std::vector<std::pair<double, std::string>> entries;
    for (const auto &r : records_)
    {
      const std::string name = particle_file_name(what, r.second);
      if (fs::exists(fs::path(dir_) / name))
        entries.emplace_back(r.first, name);
    }
    const std::string pvd = (fs::path(dir_) / (std::string(what) + ".pvd")).string();
    macro::write_file_atomically(
        pvd, [&](std::ostream &o) { dealii::DataOutBase::write_pvd_record(o, entries); });
  }
}

} // namespace coupling
