#include "coupling/calibration/loading_path.h"

#include "macro/choice.h"

namespace coupling
{
namespace
{
const macro::Choices<LoadingPath> loading_path_choices = {
    {"isotropic", LoadingPath::isotropic},
    {"triaxial", LoadingPath::triaxial},
    {"plane strain", LoadingPath::plane_strain},
    {"simple shear", LoadingPath::simple_shear},
    {"calibration", LoadingPath::calibration},
    {"suction", LoadingPath::suction}};

const macro::Choices<CalibrationTest> calibration_test_choices = {
    {"triaxial", CalibrationTest::triaxial},
    {"plane strain", CalibrationTest::plane_strain}};
} // namespace

CalibrationTest calibration_test(const std::string &name)
{
  return macro::parse_choice(name, calibration_test_choices, "Loading/Calibration test");
}

std::string calibration_test_name(const CalibrationTest t)
{
  return macro::choice_name(t, calibration_test_choices);
}

LoadingPath calibration_path(const CalibrationTest t)
{
  return t == CalibrationTest::triaxial ? LoadingPath::triaxial
                                        : LoadingPath::plane_strain;
}

LoadingPath loading_path(const std::string &name)
{
  return macro::parse_choice(name, loading_path_choices, "Loading/Path");
}

std::string loading_path_name(const LoadingPath p)
{
  return macro::choice_name(p, loading_path_choices);
}

std::string loading_path_names()
{
  return macro::choice_names(loading_path_choices);
}

std::string calibration_test_names()
{
  return macro::choice_names(calibration_test_choices);
}
} // namespace coupling
