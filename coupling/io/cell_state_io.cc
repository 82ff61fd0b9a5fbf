#include "coupling/io/cell_state_io.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace coupling
{
namespace
{
using micro::Mat3;
using micro::Vec3;

struct Writer
{
  std::vector<double> &out;
  void put(double x) { out.push_back(x); }
  void put(const Vec3 &v) { out.insert(out.end(), v.data(), v.data() + 3); }
  void put(const Mat3 &m) { out.insert(out.end(), m.data(), m.data() + 9); }
};

struct Reader
{
  const std::vector<double> &in;
  std::size_t &at;
  void need(std::size_t k) const
  {
    if (at > in.size() || k > in.size() - at)
      throw std::invalid_argument("cell state record is truncated (needs " +
                                  std::to_string(at + k) + " numbers, has " +
                                  std::to_string(in.size()) + ")");
  }
  double real()
  {
    need(1);
    return in[at++];
  }
  std::uint64_t whole(const char *what, double max = 9007199254740992.0)
  {
    const double x = real();
    if (!(x >= 0.0 && x <= max && x == std::floor(x)))
      throw std::invalid_argument(std::string("cell state record: ") + what + " = " +
                                  std::to_string(x) + " is not a whole number in [0, " +
                                  std::to_string(max) + "]");
    return static_cast<std::uint64_t>(x);
  }
  Vec3 vec()
  {
    need(3);
    const Vec3 v(in[at], in[at + 1], in[at + 2]);
    at += 3;
    return v;
  }
  Mat3 mat()
  {
    need(9);
    Mat3 m;
    for (int k = 0; k < 9; ++k)
      m.data()[k] = in[at + k];
    at += 9;
    return m;
  }
};
} // namespace

void append_cell_state(const micro::CellState &s, std::vector<double> &out)
{
  Writer w{out};
  const std::size_t n = s.id.size(), np = s.pair_i.size();
  w.put(double(n));
  w.put(double(np));
  w.put(double(s.pair_state_size));
  w.put(double(s.effect_stress.size()));
  w.put(double(s.accumulators.size()));
  for (std::size_t k = 0; k < n; ++k)
  {
    w.put(double(s.id[k]));
    w.put(s.radius.at(k));
    w.put(s.position.at(k));
    w.put(s.velocity.at(k));
    w.put(s.spin.at(k));
    w.put(s.build_position.at(k));
  }
  for (std::size_t q = 0; q < np; ++q)
  {
    w.put(double(s.pair_i[q]));
    w.put(double(s.pair_j.at(q)));
    w.put(double(s.pair_image.at(q)));
    for (std::size_t c = 0; c < s.pair_state_size; ++c)
      w.put(s.pair_state.at(q * s.pair_state_size + c));
  }
  for (const Mat3 *m : {&s.h,
                        &s.deformation_gradient,
                        &s.build_h_inv,
                        &s.velocity_gradient,
                        &s.strain,
                        &s.servo_stiffness})
    w.put(*m);
  const micro::BoundaryControl &c = s.control;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i)
      w.put(c.stress_controlled[i][j] ? 1.0 : 0.0);
  w.put(c.velocity_gradient);
  w.put(c.target_stress);
  w.put(c.max_strain_rate);
  w.put(c.gain);
  w.put(double(c.servo_interval));
  w.put(c.servo_stress == micro::ServoStress::contact ? 1.0 : 0.0);
  w.put(s.density);
  w.put(s.time_step);
  w.put(s.time);
  w.put(double(s.step));
  w.put(double(s.rebuilds));
  w.put(double(s.remaps));
  w.put(s.need_rebuild ? 1.0 : 0.0);
  const micro::CellMeasure &m = s.measure;
  w.put(m.stress);
  w.put(m.strain);
  for (double x : {m.inv.p,
                   m.inv.q,
                   m.inv.lode,
                   m.porosity,
                   m.coordination,
                   double(m.contacts),
                   double(m.interactions),
                   m.unbalanced,
                   m.kinetic_energy,
                   m.inertial_number,
                   m.time,
                   double(m.step)})
    w.put(x);
  for (const Mat3 &e : s.effect_stress)
    w.put(e);
  out.insert(out.end(), s.accumulators.begin(), s.accumulators.end());
}

micro::CellState read_cell_state(const std::vector<double> &data, std::size_t &at)
{
  Reader r{data, at};
  micro::CellState s;
  const auto n  = r.whole("number of spheres", 4294967295.0);
  const auto np = r.whole("number of pairs");
  const auto m  = r.whole("numbers per pair state", 1000);
  const auto ne = r.whole("number of effects", 1000);
  const auto na = r.whole("number of accumulator numbers", 1e6);
  if (n > data.size() || np > data.size())
    r.need(data.size() + 1); // truncated: before allocating
  r.need(n * 14 + np * (3 + m));
  s.id.resize(n);
  s.radius.resize(n);
  s.position.resize(n);
  s.velocity.resize(n);
  s.spin.resize(n);
  s.build_position.resize(n);
  for (std::size_t k = 0; k < n; ++k)
  {
    s.id[k]             = static_cast<std::uint32_t>(r.whole("sphere id", 4294967295.0));
    s.radius[k]         = r.real();
    s.position[k]       = r.vec();
    s.velocity[k]       = r.vec();
    s.spin[k]           = r.vec();
    s.build_position[k] = r.vec();
  }
  s.pair_state_size = m;
  s.pair_i.resize(np);
  s.pair_j.resize(np);
  s.pair_image.resize(np);
  s.pair_state.resize(np * m);
  for (std::size_t q = 0; q < np; ++q)
  {
    s.pair_i[q]     = static_cast<std::uint32_t>(r.whole("pair index", 4294967295.0));
    s.pair_j[q]     = static_cast<std::uint32_t>(r.whole("pair index", 4294967295.0));
    s.pair_image[q] = static_cast<std::uint32_t>(r.whole("pair image", 26));
    for (std::size_t c = 0; c < m; ++c)
      s.pair_state[q * m + c] = r.real();
  }
  for (Mat3 *t : {&s.h,
                  &s.deformation_gradient,
                  &s.build_h_inv,
                  &s.velocity_gradient,
                  &s.strain,
                  &s.servo_stiffness})
    *t = r.mat();
  micro::BoundaryControl &c = s.control;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i)
      c.stress_controlled[i][j] = r.whole("stress-controlled flag", 1) == 1;
  c.velocity_gradient   = r.mat();
  c.target_stress       = r.mat();
  c.max_strain_rate     = r.real();
  c.gain                = r.real();
  c.servo_interval      = static_cast<unsigned>(r.whole("servo interval", 1e6));
  c.servo_stress        = r.whole("servo stress (0 total, 1 contact)", 1) == 1
                              ? micro::ServoStress::contact
                              : micro::ServoStress::total;
  s.density             = r.real();
  s.time_step           = r.real();
  s.time                = r.real();
  s.step                = r.whole("step");
  s.rebuilds            = r.whole("rebuild count");
  s.remaps              = r.whole("re-map count");
  s.need_rebuild        = r.whole("need-rebuild flag", 1) == 1;
  micro::CellMeasure &e = s.measure;
  e.stress              = r.mat();
  e.strain              = r.mat();
  e.inv.p               = r.real();
  e.inv.q               = r.real();
  e.inv.lode            = r.real();
  e.porosity            = r.real();
  e.coordination        = r.real();
  e.contacts            = r.whole("contact count");
  e.interactions        = r.whole("interaction count");
  e.unbalanced          = r.real();
  e.kinetic_energy      = r.real();
  e.inertial_number     = r.real();
  e.time                = r.real();
  e.step                = r.whole("measured step");
  s.effect_stress.resize(ne);
  for (auto &t : s.effect_stress)
    t = r.mat();
  r.need(na);
  s.accumulators.assign(data.begin() + at, data.begin() + at + na);
  at += na;
  return s;
}

} // namespace coupling
