// Lode-corrected limit states of an rve loading path (summary.json
// "lode_limit_states", docs/rve.md): for each stress measure of the path, the
// row of the largest uncorrected q/p and of the largest mobilised friction
// angle under each criterion of macro/lode_criteria.h (Mohr-Coulomb,
// Matsuoka-Nakai, Lade-Duncan).
#pragma once

#include "coupling/app/json.h"
#include "micro/tensor.h"

#include <string>
#include <vector>

namespace coupling
{
/// One stress measure along a path: its summary.json key and its tensor
/// (compression positive [Pa]) at each history row.
struct StressSeries
{
  std::string name;
  std::vector<micro::Mat3> stress;
};

/// The tensor `name` (e.g. "sigeff") of a row's wet history values
/// (wet_history_values, coupling/rve/rve_wet.h).
micro::Mat3 wet_tensor(const std::vector<double> &wet, const std::string &name);

/// Adds the member "lode_limit_states" to `summary`: per series an object per
/// criterion, "none" (the largest q/p, with the triaxial-compression angle
/// asin(3 eta/(6 + eta))), "mohr_coulomb", "matsuoka_nakai", "lade_duncan" (the
/// largest mobilised angle), each {friction_angle_deg, stress_ratio_tc
/// (6 sin phi/(3 - sin phi)), p, q [Pa], theta_deg, row (0-based)}. Nothing for
/// empty series.
void add_lode_limit_states(Json &summary, const std::vector<StressSeries> &series);
} // namespace coupling
