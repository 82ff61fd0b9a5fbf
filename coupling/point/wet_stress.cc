#include "coupling/point/wet_stress.h"

#include <stdexcept>

namespace coupling
{
namespace
{
using micro::Mat3;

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

namespace wet_stress_detail
{
std::vector<double> values(const micro::capillary::CapillaryStress &cs,
                           const Mat3 &sc,
                           const Mat3 &scap,
                           const Mat3 &bridge_stress,
                           const Mat3 &total,
                           const double suction,
                           const std::size_t overlapping_menisci)
{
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
  v.push_back(static_cast<double>(overlapping_menisci));
  v.push_back(suction);
  v.push_back(micro::capillary::identity_residual(bridge_stress, cs));
  return v;
}
} // namespace wet_stress_detail

} // namespace coupling
