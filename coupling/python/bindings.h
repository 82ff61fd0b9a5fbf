// Shared pieces of the Python module unsat_fe2 (docs/python.md): conversions
// between numpy arrays and the project's types, and the cell wrapper that
// the cell and material-point bindings both hand out.
//
// Conventions at the Python surface: SI units, compression positive for
// every stress and strain (as in every file the executables write); 3x3
// tensors are numpy arrays of shape (3, 3), sphere data (N, 3) or (N,).
#pragma once

#include "micro/capillary/wet.h"
#include "micro/dry.h"

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <vector>

namespace unsat_fe2_python
{
namespace py = pybind11;
using micro::Mat3;
using micro::Vec3;

/// (N, 3) array of `v`.
py::array_t<double> rows_of(const std::vector<Vec3> &v);
/// `a` of shape (N, 3) as vectors; throws std::invalid_argument naming `what`.
std::vector<Vec3> vectors_of(const py::array_t<double> &a, const char *what);

/// A cell as Python holds it: the micro cell and the velocity gradient of its
/// last step (the wet stress decomposition needs the volume the last forces
/// were evaluated in, coupling::wet_history_values; the servo changes L after
/// the step).
template <typename Scene>
struct PyCell
{
  micro::Cell<Scene> cell;
  Mat3 last_velocity_gradient = Mat3::Zero(); ///< [1/s]

  /// n steps, the last one fully measured (micro::Cell::step).
  void step(std::uint64_t n)
  {
    if (n == 0)
      return;
    if (n > 1)
      cell.step(n - 1);
    last_velocity_gradient = cell.velocity_gradient();
    cell.step(1);
  }
  /// One fully measured step.
  void measure_step()
  {
    last_velocity_gradient = cell.velocity_gradient();
    cell.measure_step();
  }
};

using PyDryCell = PyCell<micro::DryScene>;
using PyWetCell = PyCell<micro::WetScene>;

void bind_cells(py::module_ &m);
void bind_point(py::module_ &m);
void bind_particles(py::module_ &m);

} // namespace unsat_fe2_python
