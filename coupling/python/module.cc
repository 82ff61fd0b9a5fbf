// unsat_fe2: the Python module (docs/python.md). This file: the module, its
// version, packings (generate, save, load), one capillary bridge and whole
// rve runs from a .prm file. Cells: cells.cc; DEM material points: point.cc.
#include "coupling/app/cli.h"
#include "coupling/app/provenance.h"
#include "coupling/io/csv_units.h"
#include "coupling/io/packing_io.h"
#include "coupling/python/bindings.h"
#include "coupling/rve/bridge_command.h"
#include "coupling/rve/rve_run.h"
#include "micro/packing.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <unsat_fe2_version.h>

namespace unsat_fe2_python
{
py::array_t<double> rows_of(const std::vector<Vec3> &v)
{
  py::array_t<double> a({static_cast<py::ssize_t>(v.size()), py::ssize_t(3)});
  auto r = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int k = 0; k < 3; ++k)
      r(i, k) = v[i][k];
  return a;
}

std::vector<Vec3> vectors_of(const py::array_t<double> &a, const char *what)
{
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw std::invalid_argument(std::string(what) + " must have shape (N, 3)");
  auto r = a.unchecked<2>();
  std::vector<Vec3> v(a.shape(0));
  for (std::size_t i = 0; i < v.size(); ++i)
    v[i] = Vec3(r(i, 0), r(i, 1), r(i, 2));
  return v;
}

namespace
{
py::array_t<double> array_of(const std::vector<double> &v)
{
  return py::array_t<double>(v.size(), v.data());
}

void bind_packing(py::module_ &m)
{
  py::class_<micro::Packing>(m,
                             "Packing",
                             "Spheres in a periodic cell as arrays in the caller's "
                             "order: h (3, 3) cell matrix, columns = edge vectors [m]; "
                             "position (N, 3) [m]; radius (N,) [m]; velocity (N, 3) "
                             "[m/s] and spin (N, 3) [rad/s] (empty = zero).")
      .def(py::init(
               [](const Mat3 &h,
                  const py::array_t<double> &position,
                  const std::vector<double> &radius)
               {
                 micro::Packing p;
                 p.h        = h;
                 p.position = vectors_of(position, "position");
                 p.radius   = radius;
                 p.validate();
                 return p;
               }),
           py::arg("h"),
           py::arg("position"),
           py::arg("radius"))
      .def_readwrite("h", &micro::Packing::h)
      .def_property(
          "position",
          [](const micro::Packing &p) { return rows_of(p.position); },
          [](micro::Packing &p, const py::array_t<double> &a)
          { p.position = vectors_of(a, "position"); })
      .def_property(
          "radius",
          [](const micro::Packing &p) { return array_of(p.radius); },
          [](micro::Packing &p, const std::vector<double> &r) { p.radius = r; })
      .def_property(
          "velocity",
          [](const micro::Packing &p) { return rows_of(p.velocity); },
          [](micro::Packing &p, const py::array_t<double> &a)
          { p.velocity = vectors_of(a, "velocity"); })
      .def_property(
          "spin",
          [](const micro::Packing &p) { return rows_of(p.spin); },
          [](micro::Packing &p, const py::array_t<double> &a)
          { p.spin = vectors_of(a, "spin"); })
      .def("__len__", &micro::Packing::size)
      .def("solid_fraction",
           &micro::Packing::solid_fraction,
           "sum(4/3 pi r^3) / det(h) [-]")
      .def("validate",
           &micro::Packing::validate,
           "Raise ValueError naming the sphere for a bad radius or position, "
           "mismatched sizes, a singular cell or a sphere wider than half the cell.");

  m.def(
      "generate_packing",
      [](std::size_t n_spheres,
         double d50,
         double size_ratio,
         std::uint64_t seed,
         double pressure,
         double target_porosity,
         double initial_solid_fraction,
         const micro::LinearContact::Params &contact,
         double damping,
         double density,
         double safety,
         double skin_factor)
      {
        micro::PackingParameters pp;
        pp.n_spheres              = n_spheres;
        pp.d50                    = d50;
        pp.size_ratio             = size_ratio;
        pp.seed                   = seed;
        pp.pressure               = pressure;
        pp.target_porosity        = target_porosity;
        pp.initial_solid_fraction = initial_solid_fraction;
        micro::CellParameters cp;
        cp.density = density;
        cp.safety  = safety;
        cp.skin    = skin_factor * 0.5 * d50; // as rve: of the mean radius
        micro::PackingReport rep;
        micro::Packing p;
        {
          py::gil_scoped_release release;
          p = micro::generate_packing(pp, contact, {damping}, cp, &rep);
        }
        py::dict r;
        r["porosity"]      = rep.porosity;
        r["pressure"]      = rep.pressure;
        r["unbalanced"]    = rep.unbalanced;
        r["friction_used"] = rep.friction_used;
        r["coordination"]  = rep.coordination;
        r["steps"]         = rep.steps;
        return py::make_tuple(p, r);
      },
      py::arg("n_spheres")              = 1000,
      py::arg("d50")                    = 1e-3,
      py::arg("size_ratio")             = 3.0,
      py::arg("seed")                   = 1,
      py::arg("pressure")               = 100e3,
      py::arg("target_porosity")        = 0.0,
      py::arg("initial_solid_fraction") = 0.1,
      py::arg("contact")                = micro::LinearContact::Params{},
      py::arg("damping")                = 0.2,
      py::arg("density")                = 2650.0,
      py::arg("safety")                 = 0.2,
      py::arg("skin_factor")            = 0.3,
      "A random cloud of n_spheres (diameters uniform in [D_min, D_max], mean "
      "d50 [m], D_max/D_min = size_ratio) compressed isotropically by the stress "
      "servo to `pressure` [Pa], dry (micro::generate_packing; the rve's "
      "Packing/Packing source = generate). target_porosity > 0 lowers the friction while "
      "compressing. Returns (Packing, report dict: porosity, pressure [Pa], "
      "unbalanced, friction_used, coordination, steps). Same seed, same packing.");
  m.def(
      "save_packing",
      [](const micro::Packing &p, const std::string &file)
      { coupling::save_packing(p, file); },
      py::arg("packing"),
      py::arg("file"),
      "Write an HDF5 packing (/cell, /position, /radius, /velocity, /spin; the "
      "rve's Packing/File format).");
  m.def("load_packing",
        &coupling::load_packing,
        py::arg("file"),
        "Read an HDF5 packing written by save_packing or rve's Packing/Save as.");
  m.def(
      "csv_units_line",
      [](const std::string &header) { return coupling::csv_units_line(header); },
      py::arg("header"),
      "The '# units: ...' line (with its newline) that follows the header of every "
      "CSV file of the programs: one unit per comma-separated column of `header` "
      "(Pa, m, s, J, 1/s, deg; '-' dimensionless or a count; 'text'; '?' for a "
      "column the project does not know). coupling/io/csv_units.h.");
}

void bind_bridge(py::module_ &m)
{
  m.def(
      "bridge",
      [](double r1,
         double r2,
         double gap,
         double suction,
         double gamma,
         double theta_deg,
         const std::string &model,
         const std::string &table_cache)
      {
        micro::capillary::BridgeSpec spec;
        spec.r1      = r1;
        spec.r2      = r2;
        spec.suction = suction;
        spec.gamma   = gamma;
        spec.theta   = theta_deg * M_PI / 180;
        coupling::BridgeResult b;
        {
          py::gil_scoped_release release;
          b = coupling::solve_bridge(spec, gap, model, table_cache);
        }
        py::dict d;
        d["exists"]      = b.exists;
        d["force"]       = b.force;
        d["volume"]      = b.volume;
        d["delta1_deg"]  = b.delta1 * 180 / M_PI;
        d["delta2_deg"]  = b.delta2 * 180 / M_PI;
        d["neck_radius"] = b.neck_radius;
        d["rupture_gap"] = b.rupture_gap;
        d["area_lg"]     = b.area_lg;
        return d;
      },
      py::arg("r1"),
      py::arg("r2"),
      py::arg("gap"),
      py::arg("suction"),
      py::arg("gamma")       = 0.0728,
      py::arg("theta")       = 0.0,
      py::arg("model")       = "exact",
      py::arg("table_cache") = "",
      "One pendular bridge between spheres r1, r2 [m] at surface gap `gap` [m] "
      "(< 0 clamped to 0), matric suction [Pa], surface tension gamma [N/m], "
      "contact angle theta [deg], model exact | table | approx (what `rve bridge` "
      "prints). Returns a dict: exists, force [N] (attraction > 0), volume [m^3], "
      "delta1_deg, delta2_deg (filling angles), neck_radius [m], rupture_gap [m], "
      "area_lg [m^2]; beyond rupture all but rupture_gap are 0; approx leaves the "
      "angles, neck and area nan.");
}

void bind_run_rve(py::module_ &m)
{
  m.def(
      "run_rve",
      [](const std::string &prm_file,
         const std::map<std::string, std::string> &set,
         const std::string &output)
      {
        coupling::CommandLine cl;
        cl.program    = "rve";
        cl.output_dir = output;
        for (const auto &[k, v] : set)
          cl.sets.emplace_back(k, v);
        dealii::ParameterHandler prm;
        coupling::declare_rve_parameters(prm);
        coupling::read_parameters(prm, prm_file, cl);
        // summary.json "provenance": this call, in this Python process
        coupling::record_run_start(
            0, nullptr, unsat_fe2::version, unsat_fe2::git_describe);
        py::gil_scoped_release release;
        coupling::run_rve(prm);
      },
      py::arg("prm_file"),
      py::arg("set")    = std::map<std::string, std::string>{},
      py::arg("output") = "",
      "Run `rve prm_file` in this process: `set` maps 'Subsection/Entry' to a "
      "value (as --set), `output` replaces Output/Directory (as --output). Writes "
      "history.csv, summary.json, used.prm there (docs/rve.md). A bad entry raises "
      "RuntimeError naming the file and entry.");
}

void bind_contact(py::module_ &m)
{
  using P = micro::LinearContact::Params;
  py::class_<P>(m,
                "Contact",
                "Linear elastic-frictional contact: kn = 2 E R1 R2/(R1 + R2) (or the "
                "constant normal_stiffness [N/m] when > 0), ks = stiffness_ratio kn, "
                "Coulomb friction coefficient `friction` = tan(phi_mu).")
      .def(py::init(
               [](double youngs_modulus,
                  double stiffness_ratio,
                  double friction,
                  double normal_stiffness)
               {
                 P p{youngs_modulus, normal_stiffness, stiffness_ratio, friction};
                 p.validate();
                 return p;
               }),
           py::arg("youngs_modulus")   = 1e8,
           py::arg("stiffness_ratio")  = 0.5,
           py::arg("friction")         = 0.5,
           py::arg("normal_stiffness") = 0.0)
      .def_readwrite("youngs_modulus", &P::youngs_modulus, "[Pa]")
      .def_readwrite("normal_stiffness", &P::normal_stiffness, "[N/m]; 0: from E")
      .def_readwrite("stiffness_ratio", &P::stiffness_ratio, "ks/kn [-]")
      .def_readwrite("friction", &P::friction, "tan(phi_mu) [-]");
}
} // namespace
} // namespace unsat_fe2_python

PYBIND11_MODULE(unsat_fe2, m)
{
  using namespace unsat_fe2_python;
  m.doc() = "unsat-fe2 from Python: packings, periodic DEM cells (dry and wet), "
            "their stress decomposition, one capillary bridge, the DEM material "
            "point of FE2 and whole rve runs. SI units, compression positive. "
            "docs/python.md.";
  m.attr("__version__")  = unsat_fe2::version;
  m.attr("git_describe") = unsat_fe2::git_describe;
  // user errors of the .prm handling are complete messages
  py::register_exception<coupling::InputError>(m, "InputError", PyExc_RuntimeError);
  bind_contact(m);
  bind_packing(m);
  bind_bridge(m);
  bind_run_rve(m);
  bind_cells(m);
  bind_particles(m);
  bind_point(m);
}
