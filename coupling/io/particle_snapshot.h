// What a picture of a DEM cell shows (docs/rve.md "Particle output"): the
// spheres, every contact and every capillary bridge as a line, and the box,
// read from a micro::Cell through its public accessors only (no deal.II
// here; coupling/io/particle_output.h writes it as VTK files).
//
// Forces are those the cell's next step evaluates at the current positions:
// each pair effect is applied to a copy of the pair's state (the cell is not
// changed). Taken just before a measured step, the snapshot holds the
// contacts, bridges and forces of that step (rve does so, so its files match
// history.csv row by row).
//
// Sign convention: a normal force is positive in compression (a contact
// pushes the spheres apart: normal_force > 0; a bridge pulls them together:
// normal_force < 0).
#pragma once

#include "micro/capillary/pendular_bridge.h"
#include "micro/contact.h"
#include "micro/sphere.h"
#include "micro/tensor.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <tuple>
#include <vector>

namespace coupling
{
struct ParticleSnapshot
{
  std::uint64_t step = 0; ///< the cell's step counter [-]
  double time        = 0; ///< the cell's time [s]
  /// The box: origin and edge vectors (columns) [m]; the periodic cell, or
  /// the wall box of a walled cell (set by the caller).
  micro::Vec3 origin = micro::Vec3::Zero();
  micro::Mat3 edges  = micro::Mat3::Identity();

  // ---- spheres, in the caller's order (index = sphere id) ----
  std::vector<micro::Vec3> position;  ///< wrapped into the cell [m]
  std::vector<double> radius;         ///< [m]
  std::vector<micro::Vec3> velocity;  ///< fluctuating velocity v - L x [m/s]
  std::vector<micro::Vec3> spin;      ///< [rad/s]
  std::vector<micro::Vec3> force;     ///< resultant of the pair forces [N]
  std::vector<unsigned> coordination; ///< contacts (overlap) of the sphere [-]
  std::vector<unsigned> bridges;      ///< capillary bridges of the sphere [-]

  // ---- interactions: one line per contact and one per bridge ----
  enum Kind : int
  {
    contact = 1,
    bridge  = 2
  };
  struct Line
  {
    std::uint32_t id1 = 0, id2 = 0; ///< spheres (id1 < id2)
    micro::Vec3 x1, x2;             ///< centre of id1, and of the image of id2 [m]
    int kind = contact;
    /// contact: 0 sticking, 1 sliding (|f_t| at the Coulomb limit);
    /// bridge: 0 at contact (gap < 0), 1 at a distance
    int state               = 0;
    double normal_force     = 0;   ///< compression positive [N]
    double tangential_force = 0;   ///< |f_t| [N] (bridges: 0)
    double gap              = 0;   ///< |l| - r1 - r2, negative = overlap [m]
    double volume           = 0;   ///< bridge liquid volume [m^3] (contacts: 0)
    double delta1 = 0, delta2 = 0; ///< filling angles on id1, id2 [deg] (NaN: none)
  };
  std::vector<Line> lines;
  std::size_t contacts     = 0; ///< lines of kind contact
  std::size_t bridge_count = 0; ///< lines of kind bridge
  bool wet                 = false;
  /// The cell's own count of the same state (micro::CellMeasure of a measured
  /// step from these positions, and the bridge accumulator), when the caller
  /// measured it (particle_snapshot_measured); -1: not measured.
  long long measured_contacts = -1, measured_bridges = -1;
};

/// The snapshot of `cell` (any scene; contacts need LinearContact, bridges
/// PendularBridge in its pair model; other effects add no line).
template <typename CellT>
ParticleSnapshot particle_snapshot(const CellT &cell)
{
  using Pair = typename CellT::Pair;
  using micro::Vec3;
  ParticleSnapshot s;
  s.step                  = cell.steps();
  s.time                  = cell.time();
  const micro::Packing pk = cell.packing(); // caller's order, wrapped
  const std::size_t n     = pk.size();
  s.edges                 = pk.h;
  s.position              = pk.position;
  s.radius                = pk.radius;
  s.velocity              = pk.velocity;
  s.spin                  = pk.spin;
  s.force.assign(n, Vec3::Zero());
  s.coordination.assign(n, 0);
  s.bridges.assign(n, 0);
  s.wet = Pair::template contains<micro::PendularBridge>();
  for (const auto &e : cell.pairs())
  {
    const micro::PairGeometry g = cell.geometry(e);
    auto state                  = e.state; // a copy: the cell is left as it is
    const std::uint32_t i = cell.id(e.i), j = cell.id(e.j);
    ParticleSnapshot::Line base;
    base.id1   = i;
    base.id2   = j;
    base.x1    = pk.position[i];
    base.x2    = pk.position[i] + g.branch;
    base.gap   = g.gap;
    Vec3 total = Vec3::Zero();
    if constexpr (Pair::template contains<micro::LinearContact>())
    {
      constexpr std::size_t k = Pair::template index<micro::LinearContact>();
      const auto &p           = std::get<k>(cell.pair_params());
      Vec3 f                  = Vec3::Zero();
      micro::LinearContact::apply(p, g, std::get<k>(state), f);
      if (g.gap < 0.0)
      {
        ParticleSnapshot::Line l = base;
        l.kind                   = ParticleSnapshot::contact;
        l.normal_force           = f.dot(g.normal);
        l.tangential_force       = (f - l.normal_force * g.normal).norm();
        l.state  = l.tangential_force >= (1.0 - 1e-9) * p.friction * l.normal_force &&
                          l.tangential_force > 0.0
                       ? 1
                       : 0;
        l.delta1 = l.delta2 = std::numeric_limits<double>::quiet_NaN();
        s.lines.push_back(l);
        ++s.contacts;
        ++s.coordination[i];
        ++s.coordination[j];
      }
      total += f;
    }
    if constexpr (Pair::template contains<micro::PendularBridge>())
    {
      constexpr std::size_t k = Pair::template index<micro::PendularBridge>();
      const auto &p           = std::get<k>(cell.pair_params());
      auto &bs                = std::get<k>(state);
      Vec3 f                  = Vec3::Zero();
      micro::PendularBridge::apply(p, g, bs, f); // forms, keeps or ruptures
      if (bs.exists)
      {
        ParticleSnapshot::Line l = base;
        l.kind                   = ParticleSnapshot::bridge;
        l.state                  = g.gap < 0.0 ? 0 : 1;
        l.normal_force           = f.dot(g.normal);
        micro::capillary::BridgeGeometry b;
        if (micro::PendularBridge::geometry(p, g, bs, b))
        {
          l.volume = b.volume;
          l.delta1 = b.delta1 * 180.0 / M_PI;
          l.delta2 = b.delta2 * 180.0 / M_PI;
        }
        else
          l.delta1 = l.delta2 = std::numeric_limits<double>::quiet_NaN();
        s.lines.push_back(l);
        ++s.bridge_count;
        ++s.bridges[i];
        ++s.bridges[j];
      }
      total += f;
    }
    s.force[j] += total; // the pair's force on sphere 2
    s.force[i] -= total;
  }
  return s;
}

/// particle_snapshot(cell), and micro's own count of its contacts and bridges:
/// a copy of the cell takes one measured step from the same positions (the
/// cell itself is not changed).
template <typename CellT>
ParticleSnapshot particle_snapshot_measured(const CellT &cell)
{
  ParticleSnapshot s  = particle_snapshot(cell);
  CellT copy          = cell;
  s.measured_contacts = static_cast<long long>(copy.measure_step().contacts);
  s.measured_bridges  = 0;
  if constexpr (CellT::Pair::template contains<micro::PendularBridge>())
    s.measured_bridges = static_cast<long long>(
        copy.template accumulator<micro::PendularBridge>().bridges);
  return s;
}

} // namespace coupling
