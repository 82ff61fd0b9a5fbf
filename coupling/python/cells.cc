// unsat_fe2: boundary control, bridge parameters and the periodic cells
// DryCell and WetCell (micro::Cell of the dry and wet scenes), stepped from
// Python; their measures and the stress decomposition of docs/physics.md §3
// as numpy arrays (docs/python.md).
#include "coupling/io/bridge_table_io.h"
#include "coupling/python/bindings.h"
#include "coupling/rve/rve_run.h"
#include "coupling/rve/rve_wet.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace unsat_fe2_python
{
namespace
{
using micro::BoundaryControl;

/// Symmetric 3x3 from the columns NAME_xx ... NAME_yz of the wet history.
Mat3 tensor_from(const std::vector<double> &v, const std::string &name)
{
  auto at = [&](const char *k)
  { return v[coupling::wet_history_column(name + "_" + k)]; };
  Mat3 t;
  t << at("xx"), at("xy"), at("xz"), at("xy"), at("yy"), at("yz"), at("xz"), at("yz"),
      at("zz");
  return t;
}

const char *const tensor_names[] = {
    "sigc", "sigcap", "schi", "B", "M", "clamp", "sigtot", "sigeff"};

/// The decomposition of a wet cell: the columns of rve's history.csv
/// (coupling::wet_history_values) as tensors and scalars.
py::dict decomposition(const PyWetCell &c)
{
  const std::vector<double> v =
      coupling::wet_history_values(c.cell, c.last_velocity_gradient);
  py::dict d;
  for (const char *t : tensor_names)
    d[t] = tensor_from(v, t);
  for (const char *n : {"Sr", "liquid_fraction", "suction", "identity_residual"})
    d[n] = v[coupling::wet_history_column(n)];
  for (const char *n :
       {"bridges", "contact_bridges", "distant_bridges", "overlapping_menisci"})
    d[n] = static_cast<std::size_t>(v[coupling::wet_history_column(n)]);
  d["contacts"] = c.cell.measure().contacts;
  return d;
}

/// The same keys for a dry cell: every stress is the contact stress, the
/// capillary terms are zero.
py::dict decomposition(const PyDryCell &c)
{
  const Mat3 s = micro::sym(c.cell.measure().stress);
  py::dict d;
  for (const char *t : tensor_names)
    d[t] = (std::string(t) == "sigc" || std::string(t) == "sigtot" ||
            std::string(t) == "sigeff")
               ? s
               : Mat3(Mat3::Zero());
  for (const char *n : {"Sr", "liquid_fraction", "suction", "identity_residual"})
    d[n] = 0.0;
  for (const char *n :
       {"bridges", "contact_bridges", "distant_bridges", "overlapping_menisci"})
    d[n] = std::size_t(0);
  d["contacts"] = c.cell.measure().contacts;
  return d;
}

py::dict measure_dict(const micro::CellMeasure &m)
{
  py::dict d;
  d["step"]            = m.step;
  d["time"]            = m.time;
  d["stress"]          = m.stress;
  d["strain"]          = m.strain;
  d["p"]               = m.inv.p;
  d["q"]               = m.inv.q;
  d["lode_deg"]        = m.inv.lode * 180.0 / M_PI;
  d["porosity"]        = m.porosity;
  d["coordination"]    = m.coordination;
  d["contacts"]        = m.contacts;
  d["interactions"]    = m.interactions;
  d["unbalanced"]      = m.unbalanced;
  d["kinetic_energy"]  = m.kinetic_energy;
  d["inertial_number"] = m.inertial_number;
  return d;
}

/// Cell parameters as rve derives them: skin = skin_factor x mean radius.
micro::CellParameters cell_parameters(const micro::Packing &p,
                                      double density,
                                      double safety,
                                      double skin_factor,
                                      double max_skew,
                                      double time_step)
{
  double r_mean = 0;
  for (double r : p.radius)
    r_mean += r / p.size();
  micro::CellParameters c;
  c.density   = density;
  c.safety    = safety;
  c.skin      = skin_factor * r_mean;
  c.max_skew  = max_skew;
  c.time_step = time_step;
  return c;
}

using Bool3 = std::array<std::array<bool, 3>, 3>;

py::array_t<bool> bool_array(const Bool3 &b)
{
  py::array_t<bool> a({3, 3});
  auto r = a.mutable_unchecked<2>();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      r(i, j) = b[i][j];
  return a;
}

Bool3 bools_of(const py::array_t<bool> &a)
{
  if (a.ndim() != 2 || a.shape(0) != 3 || a.shape(1) != 3)
    throw std::invalid_argument("Control: stress_controlled must have shape (3, 3)");
  auto r = a.unchecked<2>();
  Bool3 b{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      b[i][j] = r(i, j);
  return b;
}

void bind_control(py::module_ &m)
{
  py::class_<BoundaryControl>(
      m,
      "Control",
      "Mixed boundary control of a periodic cell (micro::BoundaryControl). Each "
      "component (i, j) of the velocity gradient L = dv_i/dx_j [1/s] is either "
      "prescribed (velocity_gradient; negative diagonal = compression) or, where "
      "stress_controlled[i, j], set every servo_interval steps by a servo that "
      "drives the stress (compression positive) to target_stress [Pa]: "
      "L_ij = -gain (target - sigma) / (K_ij dt), |L_ij| <= max_strain_rate. "
      "servo_stress: 'total' (all forces, what a boundary carries) or 'contact' "
      "(the contact forces alone, sigma_c).")
      .def(py::init(
               [](const Mat3 &velocity_gradient,
                  const py::array_t<bool> &stress_controlled,
                  const Mat3 &target_stress,
                  double max_strain_rate,
                  double gain,
                  unsigned servo_interval,
                  const std::string &servo_stress)
               {
                 BoundaryControl c;
                 c.velocity_gradient = velocity_gradient;
                 c.stress_controlled = bools_of(stress_controlled);
                 c.target_stress     = target_stress;
                 c.max_strain_rate   = max_strain_rate;
                 c.gain              = gain;
                 c.servo_interval    = servo_interval;
                 c.servo_stress      = coupling::servo_stress(servo_stress);
                 c.validate();
                 return c;
               }),
           py::arg("velocity_gradient") = Mat3(Mat3::Zero()),
           py::arg("stress_controlled") = bool_array(Bool3{}),
           py::arg("target_stress")     = Mat3(Mat3::Zero()),
           py::arg("max_strain_rate")   = 1.0,
           py::arg("gain")              = 0.05,
           py::arg("servo_interval")    = 1,
           py::arg("servo_stress")      = "total")
      .def_static("isotropic",
                  &BoundaryControl::isotropic,
                  py::arg("p"),
                  py::arg("max_strain_rate"),
                  "Isotropic stress p [Pa] held on the three normal components.")
      .def_static("strain_rate",
                  &BoundaryControl::strain_rate,
                  py::arg("velocity_gradient"),
                  "L prescribed, nothing servoed.")
      .def_readwrite("velocity_gradient", &BoundaryControl::velocity_gradient)
      .def_readwrite("target_stress", &BoundaryControl::target_stress)
      .def_readwrite("max_strain_rate", &BoundaryControl::max_strain_rate)
      .def_readwrite("gain", &BoundaryControl::gain)
      .def_readwrite("servo_interval", &BoundaryControl::servo_interval)
      .def_property(
          "stress_controlled",
          [](const BoundaryControl &c) { return bool_array(c.stress_controlled); },
          [](BoundaryControl &c, const py::array_t<bool> &a)
          { c.stress_controlled = bools_of(a); })
      .def_property(
          "servo_stress",
          [](const BoundaryControl &c) { return coupling::to_string(c.servo_stress); },
          [](BoundaryControl &c, const std::string &s)
          { c.servo_stress = coupling::servo_stress(s); })
      .def("validate", &BoundaryControl::validate);
}

void bind_bridges(py::module_ &m)
{
  using B = coupling::BridgeParameters;
  py::class_<B>(m,
                "Bridges",
                "Pendular capillary bridges of a wet cell (the rve's subsection "
                "'Capillary bridges'): suction [Pa], surface_tension [N/m], "
                "contact_angle [deg], model exact | table | approx, table_cache "
                "(directory of the bridge tables; '' = build, do not keep).")
      .def(py::init(
               [](double suction,
                  double surface_tension,
                  double contact_angle,
                  const std::string &model,
                  const std::string &table_cache)
               {
                 B b;
                 b.enabled     = true;
                 b.suction     = suction;
                 b.gamma       = surface_tension;
                 b.theta_deg   = contact_angle;
                 b.model       = coupling::bridge_model(model);
                 b.cache       = table_cache;
                 b.table.theta = contact_angle * 3.14159265358979323846 / 180;
                 coupling::check_bridge_parameters(b, 0, 0);
                 return b;
               }),
           py::arg("suction"),
           py::arg("surface_tension") = 0.0728,
           py::arg("contact_angle")   = 0.0,
           py::arg("model")           = "table",
           py::arg("table_cache")     = "")
      .def_readonly("suction", &B::suction)
      .def_readonly("surface_tension", &B::gamma)
      .def_readonly("contact_angle", &B::theta_deg)
      .def_property_readonly("model",
                             [](const B &b) { return coupling::to_string(b.model); })
      .def_readonly("table_cache", &B::cache);
}

/// The methods both cells share.
template <typename Scene>
void bind_cell_methods(py::class_<PyCell<Scene>> &c)
{
  using C = PyCell<Scene>;
  c.def(
       "set_control",
       [](C &c, const BoundaryControl &b) { c.cell.set_control(b); },
       py::arg("control"))
      .def_property_readonly("control", [](const C &c) { return c.cell.control(); })
      .def("step",
           &C::step,
           py::arg("n") = 1,
           py::call_guard<py::gil_scoped_release>(),
           "Advance n steps; the last one is fully measured (measure(), "
           "decomposition()).")
      .def("measure_step",
           &C::measure_step,
           py::call_guard<py::gil_scoped_release>(),
           "One fully measured step.")
      .def(
          "measure",
          [](const C &c) { return measure_dict(c.cell.measure()); },
          "The last measured step: step, time [s], stress (3, 3) [Pa] (Love-Weber, "
          "all forces), strain (3, 3) [-] (-integral of sym(L) dt), p, q [Pa], "
          "lode_deg, porosity, coordination, contacts, interactions, unbalanced, "
          "kinetic_energy [J], inertial_number. Compression positive.")
      .def(
          "decomposition",
          [](const C &c) { return decomposition(c); },
          "The stress decomposition of the last fully measured step (docs/"
          "physics.md §3; the wet columns of rve's history.csv): 3x3 tensors [Pa] "
          "sigc (contact forces), sigcap (bridge forces), schi, B, M, clamp, sigtot "
          "(all forces) and sigeff = sigtot + schi + B; Sr, liquid_fraction, "
          "suction [Pa], identity_residual; counts bridges, contact_bridges, "
          "distant_bridges, overlapping_menisci, contacts. A dry cell gives "
          "sigc = sigtot = sigeff and zeros.")
      .def_property_readonly(
          "stress", [](const C &c) { return c.cell.measure().stress; }, "[Pa]")
      .def_property_readonly(
          "strain", [](const C &c) { return c.cell.measure().strain; }, "[-]")
      .def_property_readonly(
          "contact_stress",
          [](const C &c)
          { return c.cell.template effect_stress<micro::LinearContact>(); },
          "Love-Weber stress of the contact forces alone [Pa]")
      .def_property_readonly("velocity_gradient",
                             [](const C &c) { return c.cell.velocity_gradient(); })
      .def_property_readonly("h", [](const C &c) { return c.cell.cell().h(); })
      .def_property_readonly("volume", [](const C &c) { return c.cell.cell().volume(); })
      .def_property_readonly("time_step", [](const C &c) { return c.cell.time_step(); })
      .def_property_readonly("critical_time_step",
                             [](const C &c) { return c.cell.critical_time_step(); })
      .def_property_readonly("time", [](const C &c) { return c.cell.time(); })
      .def_property_readonly("steps", [](const C &c) { return c.cell.steps(); })
      .def_property_readonly("remaps", [](const C &c) { return c.cell.remaps(); })
      .def_property_readonly("mean_diameter",
                             [](const C &c) { return c.cell.mean_diameter(); })
      .def_property_readonly("solid_volume",
                             [](const C &c) { return c.cell.solid_volume(); })
      .def_property(
          "friction",
          [](C &c) { return c.cell.template params<micro::LinearContact>().friction; },
          [](C &c, double f)
          {
            if (!(f >= 0.0 && std::isfinite(f)))
              throw std::invalid_argument("friction must be >= 0");
            c.cell.template params<micro::LinearContact>().friction = f;
          },
          "Contact friction coefficient tan(phi_mu) [-] (may be changed)")
      .def("__len__", [](const C &c) { return c.cell.size(); })
      .def(
          "packing",
          [](const C &c) { return c.cell.packing(); },
          "The spheres now (positions wrapped, velocities, spins).")
      .def(
          "copy", [](const C &c) { return C(c); }, "An independent copy (same state).")
      .def("__copy__", [](const C &c) { return C(c); });
}

/// A cell of `p` with the pair parameters of its scene and the arguments
/// DryCell and WetCell share.
template <typename Scene>
PyCell<Scene> make_cell(const micro::Packing &p,
                        const typename Scene::Pair::Params &pair,
                        double damping,
                        double density,
                        double safety,
                        double skin_factor,
                        double max_skew,
                        double time_step)
{
  return {micro::Cell<Scene>(
              p,
              pair,
              {micro::LocalDamping::Params{damping}},
              cell_parameters(p, density, safety, skin_factor, max_skew, time_step)),
          Mat3::Zero()};
}

/// c.def(py::init(make), packing, `lead`..., the arguments DryCell and WetCell
/// share, with their defaults, doc).
template <typename C, typename Make, typename... Lead>
void def_init(py::class_<C> &c, Make make, const char *doc, Lead... lead)
{
  c.def(py::init(make),
        py::arg("packing"),
        lead...,
        py::arg("contact")     = micro::LinearContact::Params{},
        py::arg("damping")     = 0.2,
        py::arg("density")     = 2650.0,
        py::arg("safety")      = 0.2,
        py::arg("skin_factor") = 0.3,
        py::arg("max_skew")    = 0.75,
        py::arg("time_step")   = 0.0,
        doc);
}

void bind_dry_cell(py::module_ &m)
{
  py::class_<PyDryCell> c(m,
                          "DryCell",
                          "Periodic cell of frictional spheres (contacts and local "
                          "damping): micro::DryCell.");
  def_init(
      c,
      [](const micro::Packing &p,
         const micro::LinearContact::Params &contact,
         double damping,
         double density,
         double safety,
         double skin_factor,
         double max_skew,
         double time_step)
      {
        return make_cell<micro::DryScene>(
            p, {contact}, damping, density, safety, skin_factor, max_skew, time_step);
      },
      "A cell of `packing`: contact law, local damping coefficient [-], solid "
      "density [kg/m^3], time step = safety x min sqrt(m/kn) (or time_step [s] "
      "when > 0), Verlet skin = skin_factor x mean radius, re-map beyond "
      "max_skew (the rve's Material and Control entries).");
  bind_cell_methods(c);
}

void bind_wet_cell(py::module_ &m)
{
  py::class_<PyWetCell> c(m,
                          "WetCell",
                          "Periodic cell with contacts and pendular bridges at "
                          "constant suction: micro::WetCell. Bridges form on "
                          "touching pairs, live to their rupture gap and re-form on "
                          "contact.");
  def_init(
      c,
      [](const micro::Packing &p,
         const coupling::BridgeParameters &bridges,
         const micro::LinearContact::Params &contact,
         double damping,
         double density,
         double safety,
         double skin_factor,
         double max_skew,
         double time_step)
      {
        if (p.radius.empty())
          throw std::invalid_argument("WetCell: empty packing");
        const auto [lo, hi] = std::minmax_element(p.radius.begin(), p.radius.end());
        micro::capillary::PendularBridge::Params bp;
        {
          py::gil_scoped_release release; // may build the table
          bp = coupling::make_pendular_params(bridges, *lo, *hi);
        }
        return make_cell<micro::WetScene>(
            p, {contact, bp}, damping, density, safety, skin_factor, max_skew, time_step);
      },
      "A wet cell of `packing` with the `bridges` (Bridges; a table model reads "
      "or builds its table now); other arguments as DryCell.",
      py::arg("bridges"));
  bind_cell_methods(c);
}
} // namespace

void bind_cells(py::module_ &m)
{
  bind_control(m);
  bind_bridges(m);
  bind_dry_cell(m);
  bind_wet_cell(m);
}

} // namespace unsat_fe2_python
