// Shared set-up of the coupling_dem_* tests: one small packing (200 spheres,
// D50 1 mm, D_max/D_min 2, E = 100 MPa, ks/kn = 0.5, mu = 0.5, damping 0.2)
// generated once per test executable with micro's packing generator, and the
// same packing prepared to an isotropic 50 kPa state with prepare_cell().
#pragma once

#include "verification/micro_dem_helpers.h"

#include <coupling/point/dem_material_point.h>
#include <micro/packing.h>

namespace coupling_test
{
// Contact, damping and cell parameters shared with the micro DEM tests.
using dem_test::cell_parameters;
using dem_test::contact;
using dem_test::damping;

/// The control used by the tests (defaults of subsection Coupling).
inline coupling::DemControl control()
{
  return coupling::DemControl{};
}

/// The 200-sphere packing at about 50 kPa, generated once.
inline const micro::Packing &packing()
{
  static const micro::Packing p = []
  {
    micro::PackingParameters pp;
    pp.n_spheres              = 200;
    pp.d50                    = 1e-3;
    pp.size_ratio             = 2.0;
    pp.seed                   = 11;
    pp.pressure               = 50e3;
    pp.initial_solid_fraction = 0.2;
    pp.pressure_tolerance     = 0.02;
    pp.unbalanced_tolerance   = 0.02;
    return micro::generate_packing(pp, contact(), damping(), cell_parameters());
  }();
  return p;
}

/// A fresh cell of packing().
inline micro::DryCell template_cell()
{
  return micro::DryCell(packing(), {contact()}, {damping()}, cell_parameters());
}

/// template_cell() prepared to isotropic 50 kPa (stress and unbalanced force
/// within 1 %), prepared once.
inline const micro::DryCell &prepared_cell()
{
  static const micro::DryCell c = []
  {
    micro::DryCell cell = template_cell();
    coupling::prepare_cell(cell, coupling::isotropic_stress(50e3), control());
    return cell;
  }();
  return c;
}

} // namespace coupling_test
