// The cell tests of rve and of the calibration: isotropic consolidation by the
// servo (consolidate) and one strain-controlled path to a target strain
// (run_path: isotropic, triaxial, plane strain, simple shear), on a periodic
// cell or a wall box, dry or wet, with history rows, particle output and
// checkpoints. Templates over the cell type, defined here.
#pragma once

#include "coupling/app/progress.h"
#include "coupling/calibration/history.h"
#include "coupling/calibration/loading_path.h"
#include "coupling/calibration/mohr_coulomb_fit.h"
#include "coupling/calibration/path_checkpoint.h"
#include "coupling/io/cell_state_io.h"
#include "coupling/io/particle_output.h"
#include "coupling/point/scenes.h"
#include "coupling/point/wet_stress.h"
#include "micro/capillary/wet_walls.h"
#include "micro/dry.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <variant>
#include <vector>

namespace coupling
{
/// The settings of consolidate and run_path (rve reads them from its
/// Loading, Control and Output entries; the calibration sets its own).
struct CellTestSettings
{
  double rate = 0, inertial = 0, target = 0;
  double gain = 0, max_rate = 0, tol = 0;
  unsigned servo_interval         = 1; ///< steps between servo updates
  micro::ServoStress servo_stress = micro::ServoStress::total; ///< what the servo holds
  std::uint64_t max_steps         = 0;
  std::uint64_t rows              = 0;
  std::uint64_t particle_interval = 0; ///< rows between particle outputs (0: none)
};

template <typename CellT>
micro::Walls::Params &walls_of(CellT &cell)
{
  return std::get<micro::Walls::Params>(cell.body_params());
}

/// A row of a wall box: wall stress and strain, the Love-Weber stress of all
/// forces beside it; the wet columns over the box volume.
template <typename CellT>
void fill_wall_row(const CellT &cell,
                   const micro::Vec3 &ref,
                   const micro::Mat3 &e0,
                   Row &row)
{
  const micro::WallMeasure wm = micro::wall_measure(cell, ref);
  const micro::CellMeasure &m = cell.measure();
  row.stress                  = wm.stress;
  row.strain                  = wm.strain - e0;
  const micro::Invariants inv = micro::invariants(wm.stress);
  row.p                       = inv.p;
  row.q                       = inv.q;
  row.lode                    = inv.lode;
  row.porosity                = wm.porosity;
  row.coordination            = m.coordination;
  row.unbalanced              = m.unbalanced;
  row.kinetic                 = m.kinetic_energy;
  row.inertial                = inv.p > 0 ? wm.rate * cell.mean_diameter() *
                                 std::sqrt(cell.parameters().density / inv.p)
                                          : 0.0;
  row.phi                     = mobilised_friction_angle(wm.stress);
  const micro::Mat3 lw        = wm.internal + wm.boundary;
  const micro::Invariants li  = micro::invariants(lw);
  row.wall                    = {lw(0, 0),
                                 lw(1, 1),
                                 lw(2, 2),
                                 li.p,
                                 li.q,
                                 wm.identity_residual,
                                 static_cast<double>(wm.wall_contacts),
                                 wm.lengths[0],
                                 wm.lengths[1],
                                 wm.lengths[2]};
  if constexpr (has_bridges<CellT>)
    row.wet = wet_history_values(cell, wm.volume, wm.stress);
}

/// The wet columns of a periodic cell's row (a scene with bridges; none
/// otherwise).
template <typename S>
void fill_wet(const micro::Cell<S> &c, const micro::Mat3 &L_last, Row &r)
{
  if constexpr (has_bridges<S>)
    r.wet = wet_history_values(c, L_last);
  (void)c;
  (void)L_last;
  (void)r;
}

/// Advance n steps; L_last receives the velocity gradient of the last step
/// (periodic scenes with bridges only: the capillary identity needs the
/// volume the last forces were evaluated in; the servo changes L after each
/// step).
template <typename S>
void advance(micro::Cell<S> &c, std::uint64_t n, micro::Mat3 &L_last)
{
  if constexpr (has_bridges<S> && !has_walls<S>)
  {
    if (n > 1)
      c.step(n - 1);
    L_last = c.velocity_gradient();
    c.step(1);
  }
  else
  {
    c.step(n);
    (void)L_last;
  }
}

/// The stress the servo holds (Control/Servo stress) at the last measure:
/// the total, or the effective share (micro/effects.h, stress_share).
template <typename CellT>
micro::Mat3 held_stress(const CellT &cell, micro::ServoStress which)
{
  return which == micro::ServoStress::contact
             ? cell.share_stress(micro::StressShare::effective)
             : cell.measure().stress;
}

/// Isotropic consolidation to p by the servo.
template <typename CellT>
std::uint64_t consolidate(CellT &cell, double p, const CellTestSettings &s, Progress *pr)
{
  const double cap = s.max_rate > 0 ? s.max_rate : 1e-4 / cell.time_step();
  // the stress the servo holds: the cell's (total or contact, Control/Servo
  // stress) Love-Weber stress, or the wall stress
  auto held = [&]()
  {
    if constexpr (has_walls<CellT>)
      return micro::wall_measure(cell, walls_of(cell).lengths()).stress;
    else
      return held_stress(cell, s.servo_stress);
  };
  if constexpr (has_walls<CellT>)
  {
    micro::Walls::Params &w = walls_of(cell);
    w.stress_controlled     = {true, true, true};
    w.target_stress         = micro::Vec3::Constant(p);
    w.strain_rate.setZero();
    w.max_strain_rate = cap;
    w.gain            = s.gain;
    cell.set_control(micro::BoundaryControl{});
  }
  else
  {
    micro::BoundaryControl c = micro::BoundaryControl::isotropic(p, cap);
    c.gain                   = s.gain;
    c.servo_interval         = s.servo_interval;
    c.servo_stress           = s.servo_stress;
    cell.set_control(c);
  }
  cell.measure_step();
  const double p0 = held().trace() / 3.0;
  std::uint64_t n = 0;
  while (true)
  {
    cell.step(100);
    n += 100;
    const auto &m            = cell.measure();
    const micro::Mat3 stress = held();
    double err               = 0.0; // each normal component, not only the mean
    for (int k = 0; k < 3; ++k)
      err = std::max(err, std::abs(stress(k, k) - p));
    if (err < s.tol * p && m.unbalanced < s.tol && m.contacts > 0)
      break;
    if (n > s.max_steps)
    {
      std::ostringstream e;
      e << "rve: consolidation to " << p
        << " Pa not reached in Control/Max steps = " << s.max_steps
        << " steps (p = " << m.inv.p << " Pa, unbalanced " << m.unbalanced << ")";
      throw std::runtime_error(e.str());
    }
    if (pr)
    {
      std::ostringstream i;
      const double pm = stress.trace() / 3.0;
      i << "consolidating p = " << std::setprecision(4) << pm << " Pa ubf "
        << m.unbalanced;
      const double f = std::abs(p - p0) > 0
                           ? 1.0 - std::min(1.0, std::abs(pm - p) / std::abs(p - p0))
                           : 0.5;
      pr->update(f, i.str());
    }
  }
  return n;
}

/// The particle snapshot of a cell; a wall box shows its walls as the box.
template <typename CellT>
ParticleSnapshot snapshot_of(const CellT &cell)
{
  ParticleSnapshot p = particle_snapshot(cell);
  if constexpr (has_walls<CellT>)
  {
    const micro::Walls::Params &w = std::get<micro::Walls::Params>(cell.body_params());
    p.origin                      = w.lo;
    p.edges                       = (w.hi - w.lo).asDiagonal();
  }
  return p;
}

struct PathResult
{
  std::vector<Row> rows;
  std::uint64_t steps = 0;
  double rate         = 0;
};

/// The boundary control of a strain-controlled path at strain rate `rate`;
/// a wall box gets its walls' settings instead (the returned control is the
/// default) and `ref` its lengths at the start.
template <typename CellT>
micro::BoundaryControl path_control(CellT &cell,
                                    const LoadingPath path,
                                    double confining,
                                    const CellTestSettings &s,
                                    double rate,
                                    micro::Vec3 &ref)
{
  micro::BoundaryControl c;
  c.gain            = s.gain;
  c.servo_interval  = s.servo_interval;
  c.servo_stress    = s.servo_stress;
  c.max_strain_rate = s.max_rate > 0 ? s.max_rate : 10.0 * rate;
  ref               = micro::Vec3::Ones();
  if constexpr (has_walls<CellT>)
  {
    micro::Walls::Params &w = walls_of(cell);
    w.stress_controlled     = {false, false, false};
    w.strain_rate.setZero();
    w.max_strain_rate = c.max_strain_rate;
    w.gain            = s.gain;
    if (path == LoadingPath::isotropic)
      w.strain_rate = micro::Vec3::Constant(rate);
    else // triaxial or plane strain (simple shear is rejected with walls)
    {
      w.strain_rate[1] = rate;
      for (int k : {0, 2})
        if (k == 0 || path == LoadingPath::triaxial)
        {
          w.stress_controlled[k] = true;
          w.target_stress[k]     = confining;
        }
    }
    ref = w.lengths();
    c   = micro::BoundaryControl{};
  }
  else if (path == LoadingPath::isotropic)
    c.velocity_gradient = -rate * micro::Mat3::Identity();
  else if (path == LoadingPath::triaxial || path == LoadingPath::plane_strain)
  {
    // plane strain: zz is neither stress controlled nor strained (eps_zz = 0)
    c.velocity_gradient(1, 1) = -rate;
    for (int k : {0, 2})
      if (k == 0 || path == LoadingPath::triaxial)
      {
        c.stress_controlled[k][k] = true;
        c.target_stress(k, k)     = confining;
      }
  }
  else // simple shear
  {
    c.velocity_gradient(0, 1) = rate;
    for (int k : {1, 2})
    {
      c.stress_controlled[k][k] = true;
      c.target_stress(k, k)     = confining;
    }
  }
  return c;
}

/// One strain-controlled path to the target strain from the current state,
/// by its steps: the constructor (rate, control, row interval), start (or
/// resume from a checkpoint), then per row record_row, check_steps,
/// checkpoint and advance_row.
template <typename CellT>
class PathRun
{
 public:
  PathRun(CellT &cell,
          const LoadingPath path,
          double confining,
          const CellTestSettings &s,
          Progress *pr,
          PathCheckpointing *ckp,
          ParticleSeries *particles)
      : cell_(cell)
      , path_(path)
      , s_(s)
      , pr_(pr)
      , ckp_(ckp)
      , particles_(particles)
      , resume_(ckp ? ckp->resume : nullptr)
  {
    const double rho = cell.parameters().density;
    r_.rate          = s.rate > 0 ? s.rate
                                  : s.inertial * std::sqrt(confining / rho) / cell.mean_diameter();
    const micro::BoundaryControl c =
        path_control(cell, path, confining, s, r_.rate, ref_);
    if (resume_)
      cell.import_state(read_cell_state_record(resume_->cell)); // its control too
    else
      cell.set_control(c);
    const double strain_per_step = r_.rate * cell.time_step();
    total_steps_ = s.target / (path == LoadingPath::isotropic ? 3.0 * strain_per_step
                                                              : strain_per_step);
    every_ =
        std::max<std::uint64_t>(1, static_cast<std::uint64_t>(total_steps_ / s.rows));
    L_last_ = cell.velocity_gradient(); // of the next step
  }

  PathResult run()
  {
    start();
    bool resuming = resume_ != nullptr;
    while (true)
    {
      if (resuming)
      {
        // the checkpoint was written after this row and its checks
        resuming = false;
        advance_row(steps_to_row(progress_of(r_.rows.back().strain)));
        continue;
      }
      const double f = record_row();
      if (f >= 1.0)
        break;
      check_steps();
      checkpoint();
      advance_row(steps_to_row(f));
    }
    r_.steps = cell_.steps() - n0_;
    return std::move(r_);
  }

 private:
  /// The first measure and the origin of the rows' strain, time and steps
  /// (or those of the checkpoint, with its rows and particle outputs).
  void start()
  {
    // particle output: the snapshot is taken just before the measured step of
    // each row, so that its contacts, bridges and forces are that row's
    if (particles_ && !resume_)
      pending_ = snapshot_of(cell_);
    if (!resume_)
      cell_.measure_step();
    e0_              = resume_            ? resume_->e0
                       : has_walls<CellT> ? micro::Mat3::Zero()
                                          : cell_.measure().strain;
    t0_              = resume_ ? resume_->t0 : cell_.time();
    n0_              = resume_ ? resume_->n0 : cell_.steps();
    last_checkpoint_ = cell_.steps();
    if (resume_)
    {
      r_.rows = resume_->rows;
      L_last_ = resume_->L_last;
      if (particles_) // the outputs of the earlier invocations
        for (std::size_t k = 0; k < r_.rows.size(); k += s_.particle_interval)
          particles_->adopt(k, r_.rows[k].time);
    }
  }

  /// The fraction of the path done at strain e (1: the target).
  double progress_of(const micro::Mat3 &e) const
  {
    if (path_ == LoadingPath::isotropic)
      return e.trace() / s_.target;
    if (path_ == LoadingPath::triaxial || path_ == LoadingPath::plane_strain)
      return e(1, 1) / s_.target;
    return -2.0 * e(0, 1) / s_.target;
  }

  /// Steps to the next row at progress f: the row interval, or fewer so as
  /// not to overshoot the target by more than one step.
  std::uint64_t steps_to_row(const double f) const
  {
    std::uint64_t n        = every_;
    const double remaining = (1.0 - f) * total_steps_;
    if (remaining < every_)
      n = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(remaining)));
    return n;
  }

  /// n steps to the next row (the last one measured).
  void advance_row(const std::uint64_t n)
  {
    if (!particles_)
    {
      advance(cell_, n, L_last_);
      return;
    }
    if (n > 1)
      advance(cell_, n - 1, L_last_);
    pending_ = snapshot_of(cell_);
    advance(cell_, 1, L_last_);
  }

  /// The row of the last measure, its particle output and the progress
  /// report; returns the progress.
  double record_row()
  {
    const micro::CellMeasure &m = cell_.measure();
    Row row                     = measured_row(m, n0_, t0_, e0_);
    if constexpr (has_walls<CellT>)
      fill_wall_row(cell_, ref_, e0_, row);
    else
      fill_wet(cell_, L_last_, row);
    r_.rows.push_back(row);
    const double f          = progress_of(row.strain);
    const std::size_t index = r_.rows.size() - 1;
    if (particles_ && pending_ && (index % s_.particle_interval == 0 || f >= 1.0))
    {
      // the row's label: its measure is that of the forces at the start of its
      // last step, the state the snapshot shows
      pending_->step = row.step;
      pending_->time = row.time;
      particles_->write(*pending_, index, row.time);
    }
    if (pr_)
    {
      std::ostringstream i;
      i << loading_path_name(path_) << " step " << row.step << " q/p "
        << std::setprecision(3) << (row.p > 0 ? row.q / row.p : 0.0) << " I "
        << row.inertial;
      pr_->update(f, i.str());
    }
    return f;
  }

  /// Throws when the path has run Control/Max steps.
  void check_steps() const
  {
    if (cell_.steps() - n0_ > s_.max_steps)
    {
      std::ostringstream e;
      e << "rve: " << loading_path_name(path_)
        << " path did not reach Loading/Target strain = " << s_.target
        << " within Control/Max steps = " << s_.max_steps << " steps";
      throw std::runtime_error(e.str());
    }
  }

  /// The path checkpoint, when its interval has passed.
  void checkpoint()
  {
    if (ckp_ && ckp_->interval > 0 && cell_.steps() - last_checkpoint_ >= ckp_->interval)
    {
      last_checkpoint_  = cell_.steps();
      PathCheckpoint ck = ckp_->fixed;
      append_cell_state(cell_.export_state(), ck.cell);
      ck.rows           = r_.rows;
      ck.e0             = e0_;
      ck.L_last         = L_last_;
      ck.t0             = t0_;
      ck.n0             = n0_;
      ck.particle_steps = ckp_->particle_steps_before_path;
      ck.wall_before    = ckp_->fixed.wall_before + ckp_->wall_seconds();
      write_path_checkpoint(ckp_->file, ckp_->temp, ckp_->fingerprint, ck);
    }
  }

  CellT &cell_;
  const LoadingPath path_;
  const CellTestSettings &s_;
  Progress *const pr_;
  PathCheckpointing *const ckp_;
  ParticleSeries *const particles_;
  const PathCheckpoint *const resume_; ///< continue this one (or null)
  PathResult r_;
  micro::Vec3 ref_; ///< wall lengths at the start (a wall box)
  double total_steps_  = 0;
  std::uint64_t every_ = 1; ///< DEM steps per row
  micro::Mat3 L_last_;      ///< velocity gradient of the next step
  std::optional<ParticleSnapshot> pending_;
  micro::Mat3 e0_;
  double t0_                     = 0;
  std::uint64_t n0_              = 0;
  std::uint64_t last_checkpoint_ = 0;
};

/// One strain-controlled path to the target strain from the current state.
template <typename CellT>
PathResult run_path(CellT &cell,
                    const LoadingPath path,
                    double confining,
                    const CellTestSettings &s,
                    Progress *pr,
                    PathCheckpointing *ckp    = nullptr,
                    ParticleSeries *particles = nullptr)
{
  return PathRun<CellT>(cell, path, confining, s, pr, ckp, particles).run();
}
} // namespace coupling
