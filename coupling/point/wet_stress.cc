#include "coupling/point/wet_stress.h"

#include <stdexcept>

namespace coupling
{
namespace
{
using micro::Mat3;
using micro::capillary::PendularBridge;

const char *tensor_names[] = {
    "sigc", "sigcap", "schi", "B", "M", "clamp", "sigtot", "sigeff"};

std::vector<std::string> make_columns()
{
  std::vector<std::string> c;
  for (const char *t : tensor_names)
    for (const char *k : {"xx", "yy", "zz", "xy", "xz", "yz", "p", "dyx"})
      c.push_back(std::string(t) + "_" + k);
  for (const char *n : {"Sr",
                        "liquid_fraction",
                        "bridges",
                        "contact_bridges",
                        "distant_bridges",
                        "overlapping_menisci",
                        "suction",
                        "identity_residual"})
    c.push_back(n);
  return c;
}

void push_tensor(std::vector<double> &v, const Mat3 &a)
{
  const Mat3 s = micro::sym(a);
  for (double x : {s(0, 0), s(1, 1), s(2, 2), s(0, 1), s(0, 2), s(1, 2)})
    v.push_back(x);
  v.push_back(s.trace() / 3.0);
  v.push_back(s(1, 1) - s(0, 0));
}
} // namespace

const std::vector<std::string> &wet_history_columns()
{
  static const std::vector<std::string> c = make_columns();
  return c;
}

std::size_t wet_history_column(const std::string &name)
{
  const auto &c = wet_history_columns();
  for (std::size_t k = 0; k < c.size(); ++k)
    if (c[k] == name)
      return k;
  throw std::out_of_range("rve: no wet history column " + name);
}

namespace
{
/// The wet columns from the pieces: pair-force stresses sc, scap over V [Pa],
/// the total stress [Pa], the bridge accumulator summed in volume V.
template <typename CellT>
std::vector<double> wet_values(
    const CellT &cell, double V, const Mat3 &sc, const Mat3 &scap, const Mat3 &total)
{
  const auto cs = micro::capillary::capillary_stress(
      cell.template accumulator<PendularBridge>(), V, V - cell.solid_volume());
  const auto &p     = cell.pair_params();
  const double suct = std::get<micro::WetPair::index<PendularBridge>()>(p).suction;
  std::vector<double> v;
  v.reserve(wet_history_columns().size());
  for (const Mat3 &t :
       {sc, scap, cs.s_chi, cs.B, cs.M, cs.clamp, total, Mat3(total + cs.s_chi + cs.B)})
    push_tensor(v, t);
  v.push_back(cs.saturation);
  v.push_back(cs.liquid_fraction);
  v.push_back(static_cast<double>(cs.bridges));
  v.push_back(static_cast<double>(cs.contact_bridges));
  v.push_back(static_cast<double>(cs.distant_bridges));
  v.push_back(static_cast<double>(micro::capillary::overlapping_menisci(cell).size()));
  v.push_back(suct);
  v.push_back(micro::capillary::identity_residual(scap, cs));
  return v;
}
} // namespace

std::vector<double> wet_history_values(const micro::WetCell &cell, const Mat3 &L_last)
{
  // The forces of the measured step were evaluated in the cell before that
  // step's deformation A = I + dt L (micro/cell_impl.h divides them by that
  // volume): V is that volume.
  const Mat3 A   = Mat3::Identity() + cell.time_step() * L_last;
  const double V = cell.cell().volume() / A.determinant();
  return wet_values(cell,
                    V,
                    cell.effect_stress<micro::LinearContact>(),
                    cell.effect_stress<PendularBridge>(),
                    cell.measure().stress);
}

std::vector<double> wet_history_values(const micro::WetWallCell &cell,
                                       double box_volume,
                                       const Mat3 &wall_stress)
{
  // the host cell is not deformed: its stresses scale by V_host / V_box
  const double f = cell.cell().volume() / box_volume;
  return wet_values(cell,
                    box_volume,
                    Mat3(f * cell.effect_stress<micro::LinearContact>()),
                    Mat3(f * cell.effect_stress<PendularBridge>()),
                    wall_stress);
}

} // namespace coupling
