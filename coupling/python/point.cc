// unsat_fe2: the DEM material point of FE² (coupling::DemMaterialPoint) and
// the preparation of its cell, from Python (docs/python.md). The point works
// in the FE convention (tension positive) inside; every tensor that crosses
// this file is converted by coupling/point/tensor_convert.h, so Python sees
// compression positive as everywhere else. A tangent is the same in both
// conventions (tensor_convert.h).
#include "coupling/point/dem_material_point.h"
#include "coupling/point/tensor_convert.h"
#include "coupling/python/bindings.h"

#include <string>

namespace unsat_fe2_python
{
namespace
{
using coupling::DemControl;

/// (3, 3, 3, 3) array C[i, j, k, l] [Pa] of a tangent.
py::array_t<double> tangent_array(const macro::Tangent3 &t)
{
  py::array_t<double> a({3, 3, 3, 3});
  auto r = a.mutable_unchecked<4>();
  for (unsigned i = 0; i < 3; ++i)
    for (unsigned j = 0; j < 3; ++j)
      for (unsigned k = 0; k < 3; ++k)
        for (unsigned l = 0; l < 3; ++l)
          r(i, j, k, l) = t[i][j][k][l];
  return a;
}

py::dict run_dict(const coupling::RunReport &r)
{
  py::dict d;
  d["strain_steps"]     = r.strain_steps;
  d["relaxation_steps"] = r.relaxation_steps;
  d["converged"]        = r.converged;
  d["strain_rate"]      = r.strain_rate;
  d["unbalanced"]       = r.unbalanced;
  return d;
}

py::dict trial_dict(const coupling::TrialInfo &t)
{
  py::dict d;
  d["run"]               = run_dict(t.run);
  d["tangent_steps"]     = t.tangent_steps;
  d["tangent_converged"] = t.tangent_converged;
  d["contacts"]          = t.contacts;
  d["seconds"]           = t.seconds;
  d["tangent_seconds"]   = t.tangent_seconds;
  d["floor_tangent"]     = t.floor_tangent;
  d["warning"]           = t.warning;
  return d;
}

void bind_control(py::module_ &m)
{
  py::class_<DemControl>(
      m,
      "PointControl",
      "How a DEM material point drives its cell (coupling::DemControl; the fe2 "
      "subsection Coupling, docs/coupling.md). Angles here in radians.")
      .def(py::init([]() { return DemControl{}; }))
      .def_readwrite("max_inertial_number", &DemControl::max_inertial_number, "[-]")
      .def_readwrite("max_strain_rate", &DemControl::max_strain_rate, "[1/s]; 0: none")
      .def_readwrite("reference_pressure", &DemControl::reference_pressure, "[Pa]")
      .def_readwrite("unbalanced_tolerance", &DemControl::unbalanced_tolerance, "[-]")
      .def_readwrite("max_relaxation_steps", &DemControl::max_relaxation_steps)
      .def_readwrite("check_interval", &DemControl::check_interval)
      .def_readwrite("require_equilibrium", &DemControl::require_equilibrium)
      .def_property(
          "tangent",
          [](const DemControl &c) { return coupling::to_string(c.tangent); },
          [](DemControl &c, const std::string &s)
          { c.tangent = coupling::tangent_type(s); },
          "micromechanical | numerical | secant | algorithmic")
      .def_readwrite("perturbation", &DemControl::perturbation, "[-]")
      .def_readwrite("algorithmic_perturbation", &DemControl::algorithmic_perturbation)
      .def_readwrite("tangent_tolerance", &DemControl::tangent_tolerance, "[-]")
      .def_readwrite("tangent_scale", &DemControl::tangent_scale, "[-]")
      .def_readwrite("friction_angle", &DemControl::friction_angle, "[rad]")
      .def_readwrite("cohesion", &DemControl::cohesion, "[Pa]")
      .def_readwrite("tangent_floor", &DemControl::tangent_floor, "[-]")
      .def_readwrite("contactless_last_tangent", &DemControl::contactless_last_tangent)
      .def_readwrite("stress_tolerance", &DemControl::stress_tolerance, "[-]")
      .def_readwrite("max_preparation_steps", &DemControl::max_preparation_steps)
      .def("validate", &DemControl::validate);
}

/// prepare(cell, target, control) and the point class of one scene.
template <typename Scene>
void bind_point_of(py::module_ &m, const char *name)
{
  using Point = coupling::DemMaterialPoint<Scene>;
  using C     = PyCell<Scene>;
  m.def(
      "prepare_cell",
      [](C &c, const Mat3 &target, const DemControl &control)
      {
        coupling::PreparationReport r;
        {
          py::gil_scoped_release release;
          r = coupling::prepare_cell(c.cell, target, control);
        }
        py::dict d;
        d["steps"]      = r.steps;
        d["error"]      = r.error;
        d["unbalanced"] = r.unbalanced;
        d["converged"]  = r.converged;
        return d;
      },
      py::arg("cell"),
      py::arg("target"),
      py::arg("control"),
      "Bring the cell to the diagonal target stress [Pa] (compression positive) "
      "with the servo on all nine components, as fe2 prepares its points "
      "(coupling::prepare_cell). Returns steps, error, unbalanced, converged; "
      "raises RuntimeError if not converged within control.max_preparation_steps.");

  py::class_<Point>(m,
                    name,
                    "One FE² Gauss point backed by a periodic DEM cell "
                    "(coupling::DemMaterialPoint; docs/coupling.md). trial(strain) "
                    "restores the committed cell, imposes the strain increment at a "
                    "bounded rate, relaxes, and returns the stress and tangent; "
                    "commit() keeps the trial cell, revert() drops it. Strain [-] "
                    "and stress [Pa] compression positive (3, 3); the tangent "
                    "(3, 3, 3, 3) [Pa].")
      .def(py::init([](const C &prepared, const DemControl &control, double suction)
                    { return Point(prepared.cell, control, suction); }),
           py::arg("cell"),
           py::arg("control"),
           py::arg("suction") = 0.0,
           "A point whose committed state is a copy of `cell` at zero strain; "
           "`suction` [Pa] is reported in state().")
      .def(
          "trial",
          [](Point &p, const Mat3 &strain)
          {
            macro::MaterialResponse r;
            {
              py::gil_scoped_release release;
              r = p.trial(coupling::to_macro_strain(strain));
            }
            py::dict d;
            d["stress"]  = coupling::to_micro_stress(r.stress);
            d["tangent"] = tangent_array(r.tangent);
            d["ok"]      = r.ok;
            return d;
          },
          py::arg("strain"),
          "Total strain (3, 3) since the start, compression positive. Returns "
          "stress (3, 3) [Pa], tangent (3, 3, 3, 3) [Pa], ok.")
      .def("commit", &Point::commit)
      .def("revert", &Point::revert)
      .def(
          "tangent",
          [](const Point &p, const std::string &type)
          {
            macro::Tangent3 t;
            {
              py::gil_scoped_release release;
              t = p.tangent(coupling::tangent_type(type));
            }
            return tangent_array(t);
          },
          py::arg("type"),
          "A tangent of `type` (micromechanical | numerical | secant | algorithmic) "
          "at the last trial cell [Pa], (3, 3, 3, 3).")
      .def_property_readonly("committed_stress",
                             [](const Point &p)
                             { return coupling::to_micro_stress(p.committed_stress()); })
      .def_property_readonly("committed_strain",
                             [](const Point &p)
                             { return coupling::to_micro_strain(p.committed_strain()); })
      .def_property_readonly(
          "committed_cell",
          [](const Point &p) {
            return C{p.committed_cell(), Mat3::Zero()};
          },
          "A copy of the committed cell.")
      .def_property_readonly(
          "trial_cell",
          [](const Point &p) {
            return C{p.trial_cell(), Mat3::Zero()};
          },
          "A copy of the last trial's cell (the committed one if none).")
      .def(
          "last_trial",
          [](const Point &p) { return trial_dict(p.last_trial()); },
          "What the last trial did: run {strain_steps, relaxation_steps, "
          "converged, strain_rate, unbalanced}, tangent_steps, contacts, seconds, "
          "warning, ...")
      .def(
          "state",
          [](const Point &p)
          {
            const macro::MaterialState s = p.state();
            py::dict d;
            d["effective_stress"] = coupling::to_micro_stress(s.effective_stress);
            d["suction_stress"]   = s.suction_stress;
            d["suction"]          = s.suction;
            d["utilisation"]      = s.utilisation;
            d["at_failure"]       = s.at_failure;
            return d;
          },
          "The committed state: effective_stress (the contact stress sigma_c, "
          "(3, 3) [Pa]), suction_stress p_s = tr(sigma_c - sigma)/3 [Pa], suction "
          "[Pa], utilisation of the Mohr-Coulomb envelope of the control, "
          "at_failure.")
      .def_property_readonly("warnings", &Point::warnings)
      .def_property_readonly("suction", &Point::suction);
}
} // namespace

void bind_point(py::module_ &m)
{
  bind_control(m);
  bind_point_of<micro::DryScene>(m, "DryPoint");
  bind_point_of<micro::WetScene>(m, "WetPoint");
}

} // namespace unsat_fe2_python
