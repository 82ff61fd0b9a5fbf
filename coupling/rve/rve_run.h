// The `rve` application: one loading path (isotropic, triaxial, simple shear)
// or a calibration (dry triaxial tests at several confining pressures and a
// Mohr-Coulomb fit) on a periodic DEM cell. Documented in docs/rve.md. The cell
// tests and the calibration maths are in coupling/calibration/.
#pragma once

#include "micro/dry.h"

#include <deal.II/base/parameter_handler.h>
#include <string>

namespace coupling
{
/// Declare every entry of an rve parameter file (subsections Packing,
/// Material, Loading, Control, Output).
void declare_rve_parameters(dealii::ParameterHandler &prm);

/// Run what `prm` (already read and checked) describes. Output files are
/// kept in memory and written under hidden temporary names, renamed at the
/// end; on failure none of them is left. A loading path of a periodic cell
/// writes checkpoint.h5 every Output/Checkpoint interval DEM steps (removed
/// at the end); `restart_dir` non-empty: continue from its checkpoint.h5
/// (the run then ends as the uninterrupted one). Throws InputError for
/// inconsistent input found before the run (a bad checkpoint too),
/// std::runtime_error when the run fails.
void run_rve(const dealii::ParameterHandler &prm, const std::string &restart_dir = "");

/// Read and validate every setting of `prm` as run_rve does (including the
/// capillary subsection), without running or writing anything. Throws
/// InputError naming the entry on inconsistent input.
void check_rve(const dealii::ParameterHandler &prm);

/// "total" | "contact" (Control/Servo stress) to the enum; throws
/// std::invalid_argument.
micro::ServoStress servo_stress(const std::string &name);
/// The enum's name as in the parameter files.
std::string to_string(micro::ServoStress s);

} // namespace coupling
