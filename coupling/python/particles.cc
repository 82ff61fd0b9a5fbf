// unsat_fe2.ParticleWriter: the particle files of rve (docs/rve.md "Particle
// output") from a cell stepped in Python, so that a script's grains and
// bridges open in ParaView. It binds coupling::ParticleSeries and
// coupling::particle_snapshot_measured, the code rve and fe2 write with.
#include "coupling/io/particle_output.h"
#include "coupling/io/particle_snapshot.h"
#include "coupling/python/bindings.h"

#include <memory>
#include <string>

namespace unsat_fe2_python
{
namespace
{
/// One series directory: spheres.pvd, interactions.pvd, box.pvd and the
/// numbered .vtu files they list.
struct ParticleWriter
{
  std::unique_ptr<coupling::ParticleSeries> series;
  std::size_t next = 0;

  explicit ParticleWriter(const std::string &dir)
      : series(std::make_unique<coupling::ParticleSeries>(dir))
  {
    series->keep(); // a script has no failed run to clean up after
  }

  template <typename Scene>
  py::dict write(const PyCell<Scene> &c, py::object time)
  {
    const coupling::ParticleSnapshot s = coupling::particle_snapshot_measured(c.cell);
    const double t          = time.is_none() ? c.cell.time() : time.cast<double>();
    const std::size_t index = next++;
    series->write(s, index, t);
    py::dict d;
    d["index"]             = index;
    d["time"]              = t;
    d["spheres"]           = s.position.size();
    d["contacts"]          = s.contacts;
    d["bridges"]           = s.bridge_count;
    d["measured_contacts"] = s.measured_contacts;
    d["measured_bridges"]  = s.measured_bridges;
    const std::string dir  = series->directory();
    d["files"] =
        py::make_tuple(dir + "/" + coupling::particle_file_name("spheres", index),
                       dir + "/" + coupling::particle_file_name("interactions", index),
                       dir + "/" + coupling::particle_file_name("box", index));
    return d;
  }
};
} // namespace

void bind_particles(py::module_ &m)
{
  py::class_<ParticleWriter>(
      m,
      "ParticleWriter",
      "Particle files for ParaView in `directory` (created; old files of a series "
      "there are removed): spheres.pvd (radius, velocity, spin, force, coordination, "
      "bridges, id), interactions.pvd (contacts and bridges as lines: normal force "
      "compression positive, tangential force, gap, bridge volume, filling angles, "
      "kind, state), box.pvd (the periodic cell), one numbered .vtu of each per "
      "write(); the files rve writes with Output/Particle interval (docs/rve.md). "
      "Open spheres.pvd in ParaView and apply a Glyph filter (sphere, scale by "
      "radius, factor 2).")
      .def(py::init<const std::string &>(), py::arg("directory"))
      .def(
          "write",
          [](ParticleWriter &w, const PyDryCell &c, py::object t)
          { return w.write(c, t); },
          py::arg("cell"),
          py::arg("time") = py::none(),
          "Write the cell now as the next output (time: the .pvd time, default the "
          "cell's time [s]); returns a dict index, time, spheres, contacts, bridges "
          "(the lines of each kind), measured_contacts, measured_bridges (micro's count "
          "of a measured step of a copy), files.")
      .def(
          "write",
          [](ParticleWriter &w, const PyWetCell &c, py::object t)
          { return w.write(c, t); },
          py::arg("cell"),
          py::arg("time") = py::none())
      .def_property_readonly(
          "directory", [](const ParticleWriter &w) { return w.series->directory(); })
      .def_property_readonly("outputs",
                             [](const ParticleWriter &w) { return w.series->outputs(); });
}
} // namespace unsat_fe2_python
