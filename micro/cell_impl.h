// Implementation of micro::Cell (included by micro/cell.h).
#pragma once

#include "micro/simd_kernels.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <sstream>

namespace micro
{
inline void CellParameters::validate() const
{
  if (!(density > 0.0 && std::isfinite(density)))
    throw std::invalid_argument("Cell: density must be > 0 [kg/m^3] (got " +
                                std::to_string(density) + ")");
  if (!std::isfinite(skin))
    throw std::invalid_argument("Cell: skin is not finite");
  if (!std::isfinite(time_step))
    throw std::invalid_argument("Cell: time step is not finite");
  if (!(safety > 0.0 && safety <= 1.0))
    throw std::invalid_argument("Cell: time step safety factor must be in (0, 1] (got " +
                                std::to_string(safety) + ")");
  if (!(max_skew > 0.5))
    throw std::invalid_argument("Cell: max skew must be > 0.5 (got " +
                                std::to_string(max_skew) + ")");
  if (!(max_replication >= 1.0))
    throw std::invalid_argument("Cell: max replication must be >= 1 (got " +
                                std::to_string(max_replication) + ")");
}

namespace detail
{
inline std::uint32_t image_index(int nx, int ny, int nz)
{
  return static_cast<std::uint32_t>((nx + 1) + 3 * (ny + 1) + 9 * (nz + 1));
}
} // namespace detail

template <typename S>
Cell<S>::Cell(const Packing &packing,
              const PairParams &pair_params,
              const BodyParams &body_params,
              const CellParameters &parameters)
    : cell_(Mat3::Identity())
    , pair_params_(pair_params)
    , body_params_(body_params)
    , parameters_(parameters)
{
  packing.validate();
  parameters.validate();
  Pair::validate(pair_params);
  Body::validate(body_params);
  cell_ = PeriodicCell(packing.h);

  const std::size_t n = packing.size();
  if (n >= std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("Cell: too many spheres");
  spheres_.resize(n);
  wrench_.resize(n);
  id_.resize(n);
  density_ = parameters.density;
  for (std::size_t i = 0; i < n; ++i)
  {
    Sphere &s = spheres_[i];
    s.x       = cell_.wrap(packing.position[i]);
    s.radius  = packing.radius[i];
    s.v       = packing.velocity.empty() ? Vec3::Zero() : packing.velocity[i];
    s.w       = packing.spin.empty() ? Vec3::Zero() : packing.spin[i];
    id_[i]    = static_cast<std::uint32_t>(i);
  }
  built_size_ = n;
  derive_from_radii();
  if (parameters.print_time_step)
    std::fprintf(
        stderr,
        "micro::Cell: time step %.6g s = %.3g x critical min sqrt(m/k) = %.6g s\n",
        dt_,
        dt_ / dt_crit_,
        dt_crit_);
  validate_geometry_limits();

  // Overlaps deeper than 10 % of the smaller radius are an error in the input.
  rebuild();
  for (const PairEntry &p : pairs_)
  {
    const PairGeometry g = geometry(p);
    const double rmin    = std::min(g.r1, g.r2);
    if (g.gap < -0.1 * rmin)
    {
      std::ostringstream m;
      m << "Cell: spheres " << id_[p.i] << " and " << id_[p.j] << " overlap by " << -g.gap
        << " m (more than 10 % of the smaller radius " << rmin
        << " m): overlapping or impossible packing";
      throw std::invalid_argument(m.str());
    }
  }
}

template <typename S>
void Cell<S>::derive_from_radii()
{
  for (Sphere &s : spheres_)
  {
    const double r = s.radius;
    const double m = density_ * 4.0 / 3.0 * M_PI * r * r * r;
    s.inv_mass     = 1.0 / m;
    s.inv_inertia  = 1.0 / (0.4 * m * r * r);
  }
  derive_sums();

  dt_crit_ = 1e300;
  for (const Sphere &s : spheres_)
  {
    const double k = Pair::stiffness(pair_params_, s.radius, r_max_);
    if (k > 0.0)
      dt_crit_ = std::min(dt_crit_, std::sqrt(1.0 / (s.inv_mass * k)));
  }
  if (parameters_.time_step > 0.0)
  {
    if (parameters_.time_step > dt_crit_)
      throw std::invalid_argument(
          "Cell: time step " + std::to_string(parameters_.time_step) +
          " s is above the stability limit min sqrt(m/k) = " + std::to_string(dt_crit_) +
          " s");
    dt_ = parameters_.time_step;
  }
  else
  {
    if (!(dt_crit_ < 1e300))
      throw std::invalid_argument(
          "Cell: no effect defines a stiffness: give a time step");
    dt_ = parameters_.safety * dt_crit_;
  }
  // The tangential springs: two touching equal spheres slipping and spinning
  // together oscillate at omega^2 = 7 ks / m (translation 2/m and both spins
  // 2 r^2 / I = 5/m), stiffer than the normal mode (2 kn / m) for ks/kn >
  // 2/7. The limit has the margin sqrt(m/kn) has on the normal mode: sqrt(2)
  // / omega, i.e. sqrt(2 m / (7 ks)); with a larger ks/kn, a time step that
  // passes sqrt(m/k) grows without bound (stability/micro_dem_time_step_limit).
  if constexpr (Pair::template contains<LinearContact>())
  {
    const auto &c = std::get<Pair::template index<LinearContact>()>(pair_params_);
    double dt_t   = 1e300;
    if (c.stiffness_ratio > 0.0)
      for (const Sphere &s : spheres_)
      {
        const double ks =
            c.stiffness_ratio * LinearContact::stiffness(c, s.radius, r_max_);
        dt_t = std::min(dt_t, std::sqrt(2.0 / (7.0 * s.inv_mass * ks)));
      }
    if (dt_ > dt_t)
      throw std::invalid_argument(
          "Cell: time step " + std::to_string(dt_) +
          " s is above the stability limit of the tangential springs min sqrt(2 m / (7 "
          "ks)) = " +
          std::to_string(dt_t) +
          " s (contact stiffness ratio ks/kn = " + std::to_string(c.stiffness_ratio) +
          "): lower the time step (or its safety factor) or the stiffness ratio");
  }
}

template <typename S>
void Cell<S>::derive_sums()
{
  // summed in the caller's order: independent of the storage order
  const std::size_t n = spheres_.size();
  std::vector<double> r_by_id(n);
  for (std::size_t k = 0; k < n; ++k)
    r_by_id[id_[k]] = spheres_[k].radius;
  double r_sum  = 0.0;
  r_max_        = 0.0;
  solid_volume_ = 0.0;
  for (const double r : r_by_id)
  {
    r_max_ = std::max(r_max_, r);
    r_sum += r;
    solid_volume_ += 4.0 / 3.0 * M_PI * r * r * r;
  }
  mean_diameter_ = 2.0 * r_sum / n;
  skin_          = parameters_.skin > 0.0 ? parameters_.skin : 0.3 * r_sum / n;
  range_         = Pair::range(pair_params_, r_max_);
  cutoff_max_    = 2.0 * r_max_ + range_ + skin_;
}

template <typename S>
void Cell<S>::validate_geometry_limits(const double slack) const
{
  const Vec3 w = cell_.widths();
  if (w.minCoeff() <= 2.0 * (cutoff_max_ - slack))
  {
    std::ostringstream m;
    m << "Cell: the cell (smallest width " << w.minCoeff()
      << " m) is too small for the search range 2 x (2 r_max + range + skin"
      << (slack > 0.0 ? " - skin" : "") << ") = " << 2.0 * (cutoff_max_ - slack)
      << " m; use more spheres or a smaller skin";
    if (parameters_.replicate_thin)
      m << " (replicated to " << spheres_.size() << " spheres, at most "
        << parameters_.max_replication << " x the " << built_size_
        << " it was built with)";
    throw std::invalid_argument(m.str());
  }
}

template <typename S>
void Cell<S>::set_control(const BoundaryControl &control)
{
  control.validate();
  if constexpr (Pair::share_count(StressShare::effective) == 0)
    if (control.servo_stress == ServoStress::contact)
      throw std::invalid_argument("Control: servo on the contact stress needs an "
                                  "effect of the effective share in the scene");
  control_ = control;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (!control_.stress_controlled[i][j])
        L_(i, j) = control_.velocity_gradient(i, j);
}

template <typename S>
PairGeometry Cell<S>::geometry(const PairEntry &p) const
{
  const Sphere &a = spheres_[p.i];
  const Sphere &b = spheres_[p.j];
  const int ix = p.image % 3 - 1, iy = (p.image / 3) % 3 - 1, iz = p.image / 9 - 1;
  PairGeometry g;
  g.branch   = b.x - a.x + cell_.h() * Vec3(ix, iy, iz);
  g.distance = g.branch.norm();
  g.normal   = g.branch / g.distance;
  g.r1       = a.radius;
  g.r2       = b.radius;
  g.gap      = g.distance - a.radius - b.radius;
  g.a1       = a.radius + 0.5 * g.gap;
  g.a2       = b.radius + 0.5 * g.gap;
  g.w1       = a.w;
  g.w2       = b.w;
  g.v_rel    = (b.v - g.a2 * b.w.cross(g.normal)) - (a.v + g.a1 * a.w.cross(g.normal)) +
            L_ * g.branch;
  g.dt = dt_;
  return g;
}

template <typename S>
#if defined(__GNUC__)
__attribute__((noinline))
#endif
void Cell<S>::rebuild()
{
  reshape_for_build();
  validate_geometry_limits();
  // the old states keyed before the spheres are re-sorted
  const OldPairs old       = take_old_pairs();
  const NeighbourBins bins = sort_into_bins();
  pairs_.reserve(old.pairs.size() + old.pairs.size() / 8 + 64);
  find_pairs(bins);
  carry_pair_states(old);
  record_build();
}

template <typename S>
void Cell<S>::reshape_for_build()
{
  if (cell_.remap(parameters_.max_skew))
    ++remaps_;
  // a thin cell below the skew threshold: a full reduction of its basis
  // (same lattice) may still widen it (large shear in an FE² shear band)
  if (cell_.widths().minCoeff() <= 2.0 * cutoff_max_ && cell_.remap(0.5))
    ++remaps_;
  // still too thin (a stretched, not a skewed cell: compression in an FE²
  // shear band): the same periodic system in a cell twice as wide
  if constexpr (!Body::positional)
    if (parameters_.replicate_thin)
      while (cell_.widths().minCoeff() <= 2.0 * cutoff_max_ &&
             2.0 * static_cast<double>(spheres_.size()) <=
                 parameters_.max_replication * static_cast<double>(built_size_))
      {
        const Vec3 w = cell_.widths();
        int k        = 0;
        for (int c = 1; c < 3; ++c)
          if (w[c] < w[k])
            k = c;
        replicate(k);
      }
}

template <typename S>
std::uint64_t Cell<S>::pair_key(std::uint32_t i, std::uint32_t j) const
{
  return (static_cast<std::uint64_t>(id_[i]) << 32) | id_[j];
}

template <typename S>
typename Cell<S>::OldPairs Cell<S>::take_old_pairs()
{
  OldPairs old;
  old.keys.reserve(pairs_.size());
  for (std::uint32_t k = 0; k < pairs_.size(); ++k)
    old.keys.emplace_back(pair_key(pairs_[k].i, pairs_[k].j), k);
  std::sort(old.keys.begin(), old.keys.end());
  old.pairs.swap(pairs_);
  return old;
}

template <typename S>
typename Cell<S>::NeighbourBins Cell<S>::sort_into_bins()
{
  // Bins in reduced coordinates, at least the search cutoff wide in space.
  NeighbourBins bins;
  const std::size_t n    = spheres_.size();
  const Vec3 w           = cell_.widths();
  std::array<int, 3> &nb = bins.n;
  for (int k = 0; k < 3; ++k)
    nb[k] = std::max(1, std::min(1024, static_cast<int>(std::floor(w[k] / cutoff_max_))));
  const std::size_t n_bins = static_cast<std::size_t>(nb[0]) * nb[1] * nb[2];

  std::vector<std::uint32_t> bin(n);
  std::vector<std::array<int, 3>> bin3(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    spheres_[i].x = cell_.wrap(spheres_[i].x);
    const Vec3 s  = cell_.reduced(spheres_[i].x);
    std::array<int, 3> b;
    for (int k = 0; k < 3; ++k)
      b[k] = std::min(nb[k] - 1, std::max(0, static_cast<int>(s[k] * nb[k])));
    bin3[i] = b;
    bin[i]  = static_cast<std::uint32_t>(b[0] + nb[0] * (b[1] + nb[1] * b[2]));
  }
  // Counting sort of the spheres by bin: spatial order for the pair loop.
  std::vector<std::uint32_t> &start = bins.start;
  start.assign(n_bins + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    ++start[bin[i] + 1];
  for (std::size_t b = 0; b < n_bins; ++b)
    start[b + 1] += start[b];
  std::vector<std::uint32_t> order(n);
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      order[fill[bin[i]]++] = static_cast<std::uint32_t>(i);
  }
  std::vector<Sphere> s2(n);
  std::vector<std::uint32_t> id2(n);
  bins.of.resize(n);
  for (std::size_t k = 0; k < n; ++k)
  {
    s2[k]      = spheres_[order[k]];
    id2[k]     = id_[order[k]];
    bins.of[k] = bin3[order[k]];
  }
  spheres_.swap(s2);
  id_.swap(id2);
  return bins;
}

template <typename S>
void Cell<S>::find_pairs(const NeighbourBins &bins)
{
  const Mat3 &h = cell_.h();
  std::array<Vec3, 27> shift;
  for (int z = -1; z <= 1; ++z)
    for (int y = -1; y <= 1; ++y)
      for (int x = -1; x <= 1; ++x)
        shift[detail::image_index(x, y, z)] = h * Vec3(x, y, z);

  for (std::uint32_t i = 0; i < spheres_.size(); ++i)
  {
    const std::size_t first = pairs_.size();
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          add_pairs_in_bin(i, neighbour_bin(bins, i, {dx, dy, dz}), bins, shift);
    std::sort(pairs_.begin() + first,
              pairs_.end(),
              [](const PairEntry &p, const PairEntry &q) { return p.j < q.j; });
  }
}

template <typename S>
typename Cell<S>::NeighbourBin Cell<S>::neighbour_bin(const NeighbourBins &bins,
                                                      std::uint32_t i,
                                                      const std::array<int, 3> &d) const
{
  // with fewer than 3 bins a direction is visited once per image
  const std::array<int, 3> &b  = bins.of[i];
  const std::array<int, 3> &nb = bins.n;
  int c[3], img[3];
  for (int k = 0; k < 3; ++k)
  {
    int ck = b[k] + d[k];
    img[k] = 0;
    if (ck < 0)
    {
      ck += nb[k];
      img[k] = -1;
    }
    else if (ck >= nb[k])
    {
      ck -= nb[k];
      img[k] = 1;
    }
    c[k] = ck;
  }
  return {static_cast<std::size_t>(c[0] + nb[0] * (c[1] + nb[1] * c[2])),
          detail::image_index(img[0], img[1], img[2])};
}

template <typename S>
void Cell<S>::add_pairs_in_bin(std::uint32_t i,
                               const NeighbourBin &nbin,
                               const NeighbourBins &bins,
                               const std::array<Vec3, 27> &shift)
{
  const Sphere &a = spheres_[i];
  for (std::uint32_t j = bins.start[nbin.bin]; j < bins.start[nbin.bin + 1]; ++j)
  {
    if (id_[j] <= id_[i])
      continue;
    const Sphere &bs = spheres_[j];
    const Vec3 l     = bs.x + shift[nbin.image] - a.x;
    const double cut = a.radius + bs.radius + range_ + skin_;
    if (l.squaredNorm() < cut * cut)
      pairs_.push_back(PairEntry{i, j, nbin.image, PairState{}});
  }
}

template <typename S>
void Cell<S>::carry_pair_states(const OldPairs &old)
{
  for (PairEntry &p : pairs_)
  {
    const std::uint64_t key = pair_key(p.i, p.j);
    auto it                 = std::lower_bound(
        old.keys.begin(), old.keys.end(), std::make_pair(key, std::uint32_t(0)));
    if (it != old.keys.end() && it->first == key)
      p.state = old.pairs[it->second].state;
  }
}

template <typename S>
void Cell<S>::record_build()
{
  const std::size_t n = spheres_.size();
  x_build_.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    x_build_[i] = spheres_[i].x;
  h_build_inv_  = cell_.h_inv();
  need_rebuild_ = false;
  ++rebuilds_;
}

template <typename S>
template <bool Measure, bool Full>
#if defined(__GNUC__)
__attribute__((flatten))
#endif
void Cell<S>::step_impl() // flatten: its parts below are inlined into it
{
  const Mat3 &h = cell_.h();
  std::array<Vec3, 27> shift;
  for (int z = -1; z <= 1; ++z)
    for (int y = -1; y <= 1; ++y)
      for (int x = -1; x <= 1; ++x)
        shift[detail::image_index(x, y, z)] = h * Vec3(x, y, z);

  std::fill(wrench_.begin(), wrench_.end(), Wrench{Vec3::Zero(), Vec3::Zero()});
  PairTotals tot;
  if constexpr (Measure)
  {
    for (auto &m : tot.stress)
      m.setZero();
    if constexpr (Full)
      acc_ = typename Pair::Accumulators{};
    K_.setZero();
  }
  pair_forces<Measure, Full>(shift, tot);
  const IntegrationTotals it = integrate<Measure, Full>();
  advance_cell(it);
  if constexpr (Measure)
    store_measure(tot, it);
}

/// The forces and torques of every pair into wrench_ (and, measured, the
/// stress, K_ and the counts into `tot`): the vectorised kernel first where
/// it runs, the scalar pair loop for the pairs it leaves.
template <typename S>
template <bool Measure, bool Full>
void Cell<S>::pair_forces(const std::array<Vec3, 27> &shift, PairTotals &tot)
{
  std::size_t first_pair = 0; // pairs before it done by the vectorised kernel
  if constexpr (simd_pair_step<Measure, Full>)
    if (simd::enabled())
      first_pair = simd_pair_forces<Measure>(shift, tot);
  scalar_pair_forces<Measure, Full>(first_pair, shift, tot);
}

/// The vectorised kernel (simd::pair_forces) on the leading pairs; returns
/// how many it did. Measured: its sums into `tot` and K_, where the scalar
/// loop continues them.
template <typename S>
template <bool Measure>
std::size_t Cell<S>::simd_pair_forces(const std::array<Vec3, 27> &shift, PairTotals &tot)
{
  double shift4[27][4], L_rows[9];
  for (int k = 0; k < 27; ++k)
    for (int c = 0; c < 4; ++c)
      shift4[k][c] = c < 3 ? shift[k][c] : 0.0;
  for (int k = 0; k < 9; ++k)
    L_rows[k] = L_(k / 3, k % 3);
  const simd::PairInput in{spheres_.data(),
                           wrench_.data(),
                           shift4,
                           L_rows,
                           range_,
                           dt_,
                           std::get<0>(pair_params_)};
  simd::PairSums sums;
  std::size_t done = 0;
  if constexpr (detail::ContactPlusOne<Pair>::value)
  {
    using X = typename detail::ContactPlusOne<Pair>::Extra;
    typename simd::ExtraFor<X>::type extra;
    extra.params = &std::get<1>(pair_params_);
    extra.dt     = dt_;
    done = simd::pair_forces<Measure>(pairs_.data(), pairs_.size(), in, extra, &sums);
  }
  else
    done = simd::pair_forces<Measure>(
        pairs_.data(), pairs_.size(), in, simd::NoExtra{}, &sums);
  if constexpr (Measure)
    take_simd_sums(sums, tot);
  return done;
}

template <typename S>
void Cell<S>::take_simd_sums(const simd::PairSums &sums, PairTotals &tot)
{
  for (std::size_t e = 0; e < Pair::size; ++e)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        tot.stress[e](i, j) = sums.stress[e][i][j];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      K_(i, j) = sums.stiffness[i][j];
  tot.contacts  = sums.contacts;
  tot.loaded    = sums.loaded;
  tot.force_sum = sums.force_sum;
}

/// The scalar pair loop from pair `first` on (all pairs where no kernel
/// runs). Mirror: simd::pair_forces (micro/simd_kernels.h) repeats it (its
/// steps pair_geometry, the reset out of range, the effects, add_pair_wrench
/// and measure_pair) for the dry scene and contact + X; change both
/// together; tests/unit/micro_dem_simd_kernels.cc checks both bit for bit.
template <typename S>
template <bool Measure, bool Full>
void Cell<S>::scalar_pair_forces(std::size_t first,
                                 const std::array<Vec3, 27> &shift,
                                 PairTotals &tot)
{
  // copies: the loop's stores into the wrenches cannot change them
  ScalarPairInput in{spheres_.data(), wrench_.data(), range_, dt_, {}};
  for (int k = 0; k < 9; ++k)
    in.L[k] = L_(k / 3, k % 3);
  for (std::size_t k = first; k < pairs_.size(); ++k)
  {
    PairEntry &p = pairs_[k];
    PairGeometry g;
    if (!pair_geometry(in, p, shift[p.image], g))
    {
      p.state = PairState{}; // out of range: the effects forget the pair
      continue;
    }
    Vec3 f, couple; // couple: pure couples on b (effects that carry one)
    if constexpr (Pair::has_torque)
    {
      couple.setZero();
      f = Pair::template evaluate<Measure, Full>(
          pair_params_, g, p.state, &tot.stress, &acc_, couple);
    }
    else
      f = Pair::template evaluate<Measure, Full>(
          pair_params_, g, p.state, &tot.stress, &acc_);
    add_pair_wrench(in.wrench, p, g, f, couple);
    if constexpr (Measure)
      measure_pair(g, f, tot);
  }
}

/// The geometry of pair p (image shift `sh`) into g; false (g untouched)
/// when the pair is out of range. Mirror: simd::detail::load_block,
/// block_geometry and contact_velocity (micro/simd_kernels.h; the columns an
/// extra effect gets: add_extra_force).
template <typename S>
bool Cell<S>::pair_geometry(const ScalarPairInput &in,
                            const PairEntry &p,
                            const Vec3 &sh,
                            PairGeometry &g)
{
  const Sphere &a    = in.spheres[p.i];
  const Sphere &b    = in.spheres[p.j];
  const double lx    = b.x[0] - a.x[0] + sh[0];
  const double ly    = b.x[1] - a.x[1] + sh[1];
  const double lz    = b.x[2] - a.x[2] + sh[2];
  const double d2    = lx * lx + ly * ly + lz * lz;
  const double reach = a.radius + b.radius + in.range;
  if (d2 >= reach * reach)
    return false;
  const double d   = std::sqrt(d2);
  const double inv = 1.0 / d;
  const double nx = lx * inv, ny = ly * inv, nz = lz * inv;
  const double gap = d - a.radius - b.radius;
  const double a1 = a.radius + 0.5 * gap, a2 = b.radius + 0.5 * gap;
  // contact-point velocity of b relative to a:
  //   v_b - a2 w_b x n - v_a - a1 w_a x n + L l
  const double wbx = b.w[1] * nz - b.w[2] * ny, wby = b.w[2] * nx - b.w[0] * nz,
               wbz = b.w[0] * ny - b.w[1] * nx;
  const double wax = a.w[1] * nz - a.w[2] * ny, way = a.w[2] * nx - a.w[0] * nz,
               waz = a.w[0] * ny - a.w[1] * nx;
  const double *L  = in.L;
  g.branch         = Vec3(lx, ly, lz);
  g.distance       = d;
  g.normal         = Vec3(nx, ny, nz);
  g.r1             = a.radius;
  g.r2             = b.radius;
  g.gap            = gap;
  g.a1             = a1;
  g.a2             = a2;
  g.w1             = a.w;
  g.w2             = b.w;
  g.v_rel =
      Vec3(b.v[0] - a.v[0] - a2 * wbx - a1 * wax + L[0] * lx + L[1] * ly + L[2] * lz,
           b.v[1] - a.v[1] - a2 * wby - a1 * way + L[3] * lx + L[4] * ly + L[5] * lz,
           b.v[2] - a.v[2] - a2 * wbz - a1 * waz + L[6] * lx + L[7] * ly + L[8] * lz);
  g.dt = in.dt;
  return true;
}

/// The pair force f (on b, -f on a), its lever-arm torques and the pure
/// couple (effects that carry one) added to the two spheres' wrenches.
/// Mirror: simd::detail::add_wrenches (micro/simd_kernels.h).
template <typename S>
void Cell<S>::add_pair_wrench(Wrench *wr,
                              const PairEntry &p,
                              const PairGeometry &g,
                              const Vec3 &f,
                              const Vec3 &couple)
{
  const double nx = g.normal[0], ny = g.normal[1], nz = g.normal[2];
  const double a1 = g.a1, a2 = g.a2;
  const double fx = f[0], fy = f[1], fz = f[2];
  const double tx = ny * fz - nz * fy, ty = nz * fx - nx * fz, tz = nx * fy - ny * fx;
  Wrench &wa = wr[p.i];
  Wrench &wb = wr[p.j];
  wa.f[0] -= fx;
  wa.f[1] -= fy;
  wa.f[2] -= fz;
  wb.f[0] += fx;
  wb.f[1] += fy;
  wb.f[2] += fz;
  wa.t[0] -= a1 * tx;
  wa.t[1] -= a1 * ty;
  wa.t[2] -= a1 * tz;
  wb.t[0] -= a2 * tx;
  wb.t[1] -= a2 * ty;
  wb.t[2] -= a2 * tz;
  if constexpr (Pair::has_torque)
    for (int c = 0; c < 3; ++c)
    {
      wa.t[c] -= couple[c];
      wb.t[c] += couple[c];
    }
}

/// A measured step's counts, force sum and servo stiffness K_ of one pair
/// (its stresses: the effects, in evaluate). Mirror: simd::detail::
/// measure_block and store_sums (simd::PairSums, micro/simd_kernels.h).
template <typename S>
void Cell<S>::measure_pair(const PairGeometry &g, const Vec3 &f, PairTotals &tot)
{
  const double fm = f.norm();
  if (fm > 0.0)
  {
    ++tot.loaded;
    tot.force_sum += fm;
  }
  if (g.gap < 0.0) // mechanical contact (not a distant bridge)
  {
    ++tot.contacts;
    const double k = Pair::stiffness(pair_params_, g.r1, g.r2);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
      {
        const double ni2 = g.normal[i] * g.normal[i];
        K_(i, j) += (i == j ? k * ni2 : k * (ni2 + 0.5 * (1.0 - ni2))) * g.branch[j] *
                    g.branch[j];
      }
  }
}

/// The leapfrog update of every sphere (body effects, damping), with the
/// displacement since the last neighbour build.
template <typename S>
template <bool Measure, bool Full>
typename Cell<S>::IntegrationTotals Cell<S>::integrate()
{
  const std::size_t n = spheres_.size();
  const Mat3 &h       = cell_.h();
  const double dt     = dt_;
  const Mat3 L        = L_;
  Sphere *const sp    = spheres_.data();
  Wrench *const wr    = wrench_.data();
  const double L00 = L(0, 0), L01 = L(0, 1), L02 = L(0, 2), L10 = L(1, 0), L11 = L(1, 1),
               L12 = L(1, 2), L20 = L(2, 0), L21 = L(2, 1), L22 = L(2, 2);
  // The integration loop. Mirror: simd::integrate (micro/simd_kernels.h)
  // repeats it for BodyModel<LocalDamping>; change both together;
  // tests/unit/micro_dem_simd_kernels.cc checks both bit for bit.
  IntegrationTotals it;
  it.A             = Mat3::Identity() + dt * L;
  it.F_rel         = it.A * h * h_build_inv_;
  it.bad           = n;
  const Mat3 F_rel = it.F_rel;
  double disp2_max = 0.0, resultant_sum = 0.0, kinetic = 0.0;
  std::size_t bad  = n;
  const double F00 = F_rel(0, 0), F01 = F_rel(0, 1), F02 = F_rel(0, 2), F10 = F_rel(1, 0),
               F11 = F_rel(1, 1), F12 = F_rel(1, 2), F20 = F_rel(2, 0), F21 = F_rel(2, 1),
               F22 = F_rel(2, 2);
  const Vec3 *xb   = x_build_.data();
  if constexpr (Body::positional)
    Body::begin_step(body_params_, dt);
  std::size_t first_sphere = 0; // spheres before it done by the vectorised kernel
  if constexpr (!Full && vectorised_integration)
    if (simd::enabled())
    {
      double L_rows[9], F_rows[9];
      for (int k = 0; k < 9; ++k)
      {
        L_rows[k] = L(k / 3, k % 3);
        F_rows[k] = F_rel(k / 3, k % 3);
      }
      const simd::IntegrateResult r = simd::integrate<Measure>(
          n,
          simd::IntegrateInput{
              sp, wr, xb, L_rows, F_rows, dt, std::get<0>(body_params_).coefficient});
      first_sphere  = r.done;
      disp2_max     = r.disp2_max;
      resultant_sum = r.resultant_sum;
      kinetic       = r.kinetic;
      if (r.bad < r.done)
        bad = r.bad;
    }
  for (std::size_t i = first_sphere; i < n; ++i)
  {
    Sphere &s = sp[i];
    Vec3 f    = wr[i].f;
    Vec3 t    = wr[i].t;
    if constexpr (Body::positional) // walls (micro/walls.h)
      Body::add_forces(body_params_, s.x, s.radius, f, t);
    if constexpr (Measure)
      resultant_sum += f.norm();
    const double hm = 0.5 * dt * s.inv_mass, hi = 0.5 * dt * s.inv_inertia;
    const Vec3 v_mid(s.v[0] + hm * f[0], s.v[1] + hm * f[1], s.v[2] + hm * f[2]);
    const Vec3 w_mid(s.w[0] + hi * t[0], s.w[1] + hi * t[1], s.w[2] + hi * t[2]);
    const double m = 1.0 / s.inv_mass;
    Body::apply(body_params_, v_mid, w_mid, m, f, t);
    if constexpr (Measure)
      kinetic +=
          0.5 * m * v_mid.squaredNorm() + 0.5 / s.inv_inertia * w_mid.squaredNorm();
    const double dm = dt * s.inv_mass, di = dt * s.inv_inertia;
    const double vx = s.v[0] + dm * f[0], vy = s.v[1] + dm * f[1],
                 vz = s.v[2] + dm * f[2];
    s.v[0]          = vx;
    s.v[1]          = vy;
    s.v[2]          = vz;
    s.w[0] += di * t[0];
    s.w[1] += di * t[1];
    s.w[2] += di * t[2];
    const double x0 = s.x[0], x1 = s.x[1], x2 = s.x[2];
    const double y0 = x0 + dt * (vx + L00 * x0 + L01 * x1 + L02 * x2);
    const double y1 = x1 + dt * (vy + L10 * x0 + L11 * x1 + L12 * x2);
    const double y2 = x2 + dt * (vz + L20 * x0 + L21 * x1 + L22 * x2);
    s.x[0]          = y0;
    s.x[1]          = y1;
    s.x[2]          = y2;
    const Vec3 &r   = xb[i];
    const double e0 = y0 - (F00 * r[0] + F01 * r[1] + F02 * r[2]);
    const double e1 = y1 - (F10 * r[0] + F11 * r[1] + F12 * r[2]);
    const double e2 = y2 - (F20 * r[0] + F21 * r[1] + F22 * r[2]);
    const double d2 = e0 * e0 + e1 * e1 + e2 * e2;
    if (!(d2 <= 1e300))
      bad = i;
    disp2_max = std::max(disp2_max, d2);
  }
  it.disp2_max     = disp2_max;
  it.resultant_sum = resultant_sum;
  it.kinetic       = kinetic;
  it.bad           = bad;
  return it;
}

/// The cell's own update (deformation, strain, time), the divergence checks
/// and whether the neighbour list must be rebuilt.
template <typename S>
void Cell<S>::advance_cell(const IntegrationTotals &it)
{
  const std::size_t n = spheres_.size();
  const Mat3 L        = L_;
  const double dt     = dt_;
  cell_.deform(L, dt);
  strain_ -= dt * sym(L);
  time_ += dt;
  ++step_;
  if (it.bad < n)
  {
    std::ostringstream m;
    m << "Cell: non-finite state of sphere " << id_[it.bad] << " at step " << step_
      << " (time " << time_ << " s): the run diverged (time step too large, "
      << "or a non-finite input)";
    throw DivergenceError(m.str());
  }
  if (!L.allFinite() || !cell_.h().allFinite())
  {
    std::ostringstream m;
    m << "Cell: non-finite velocity gradient or cell at step " << step_;
    throw DivergenceError(m.str());
  }
  const double e_aff = (it.F_rel - Mat3::Identity()).norm();
  if (2.0 * std::sqrt(it.disp2_max) + e_aff * cutoff_max_ > skin_ ||
      cell_.skew() > parameters_.max_skew)
    need_rebuild_ = true;
}

/// The measures of a measured step: stress per effect, K_, counts,
/// unbalanced force ratio, kinetic energy, inertial number.
template <typename S>
void Cell<S>::store_measure(const PairTotals &tot, const IntegrationTotals &it)
{
  const std::size_t n  = spheres_.size();
  const double V       = cell_.volume(); // volume at the force time is the old one
  const double V_force = V / it.A.determinant();
  measure_.stress.setZero();
  for (std::size_t k = 0; k < Pair::size; ++k)
  {
    effect_stress_[k] = tot.stress[k] / V_force;
    measure_.stress += effect_stress_[k];
  }
  K_ /= V_force;
  measure_.strain       = strain_;
  measure_.inv          = invariants(measure_.stress);
  measure_.porosity     = 1.0 - solid_volume_ / V;
  measure_.contacts     = tot.contacts;
  measure_.coordination = 2.0 * static_cast<double>(tot.contacts) / n;
  measure_.interactions = tot.loaded;
  measure_.unbalanced =
      tot.loaded > 0 ? (it.resultant_sum / n) / (tot.force_sum / tot.loaded) : 0.0;
  measure_.kinetic_energy = it.kinetic;
  const double rate       = sym(L_).norm();
  measure_.inertial_number =
      measure_.inv.p > 0.0 ? rate * mean_diameter_ * std::sqrt(density_ / measure_.inv.p)
                           : 0.0;
  measure_.time = time_;
  measure_.step = step_;
  if (!measure_.stress.allFinite())
  {
    std::ostringstream m;
    m << "Cell: non-finite stress at step " << step_;
    throw DivergenceError(m.str());
  }
}

template <typename S>
void Cell<S>::servo()
{
  const double floor_k = 1e-300;
  const Mat3 *held     = &measure_.stress;
  // ServoStress::contact: the effective share (micro/effects.h), one effect's
  // stress as it is, or the sum of several
  constexpr std::size_t n_effective = Pair::share_count(StressShare::effective);
  [[maybe_unused]] Mat3 effective;
  if constexpr (n_effective == 1)
  {
    if (control_.servo_stress == ServoStress::contact)
      held = &effect_stress_[Pair::first_of_share(StressShare::effective)];
  }
  else if constexpr (n_effective > 1)
  {
    if (control_.servo_stress == ServoStress::contact)
    {
      effective = share_stress(StressShare::effective);
      held      = &effective;
    }
  }
  const Mat3 &sigma = *held;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (control_.stress_controlled[i][j])
      {
        const double err = control_.target_stress(i, j) - sigma(i, j);
        double rate      = control_.max_strain_rate;
        const double K   = K_(i, j);
        double L_ij      = -(err > 0 ? 1.0 : -1.0) * rate;
        if (K > floor_k)
          L_ij = -control_.gain * err / (K * dt_ * control_.servo_interval);
        L_(i, j) = std::clamp(L_ij, -rate, rate);
      }
}

template <typename S>
void Cell<S>::full_step()
{
  // without accumulators the full measure adds nothing to the stress-level
  // one, whose sums the kernels make bit for bit as the scalar loop
  // (tests/unit/micro_dem_simd_kernels.cc)
  if constexpr (Pair::has_accumulators)
    step_impl<true, true>();
  else
    step_impl<true, false>();
}

template <typename S>
void Cell<S>::advance(const bool last, const bool servoed)
{
  if (need_rebuild_)
    rebuild();
  if (last)
  {
    full_step();
    if (servoed)
      servo();
  }
  else if (servoed && step_ % control_.servo_interval == 0)
  {
    step_impl<true, false>();
    servo();
  }
  else
    step_impl<false, false>();
}

template <typename S>
void Cell<S>::step(std::uint64_t n)
{
  const bool servoed = control_.any_stress_controlled();
  for (std::uint64_t k = 0; k < n; ++k)
    advance(k + 1 == n, servoed);
}

template <typename S>
template <typename After>
bool Cell<S>::check_step(const std::function<bool(const CellMeasure &)> &stop,
                         const bool servoed,
                         const bool full,
                         CheckCopy &copy,
                         After &&after)
{
  if (need_rebuild_)
    rebuild(); // before the copy: the retake starts from the rebuilt lists
  // Fully measured at once: nothing to save (no accumulators: full_step is
  // the stress-level step), the budget's last step, or walls (Body
  // parameters that move with the step, not in the copy).
  if (!Pair::has_accumulators || Body::positional || full)
  {
    full_step();
    if (servoed)
      servo();
    after();
    return stop(measure_);
  }
  // What the step changes (wrench_, the measures, K_ and the accumulators it
  // rewrites from scratch; x_build_ and the lists only rebuild changes).
  copy.spheres.assign(spheres_.begin(), spheres_.end());
  copy.pairs.assign(pairs_.begin(), pairs_.end());
  copy.cell   = cell_;
  copy.L      = L_;
  copy.strain = strain_;
  copy.dt     = dt_;
  copy.time   = time_;
  copy.step   = step_;
  step_impl<true, false>();
  if (servoed)
    servo();
  after();
  if (!stop(measure_))
    return false;
  // The test holds: the step again from the copy, fully measured. The same
  // trajectory (the full and the stress-level steps are bit for bit the
  // same motion and stresses), so the same measure and the same decision;
  // stop is not called twice (a caller's test may count its calls).
  spheres_.assign(copy.spheres.begin(), copy.spheres.end());
  pairs_.assign(copy.pairs.begin(), copy.pairs.end());
  cell_         = copy.cell;
  L_            = copy.L;
  strain_       = copy.strain;
  dt_           = copy.dt;
  time_         = copy.time;
  step_         = copy.step;
  need_rebuild_ = false; // as after the rebuild above
  step_impl<true, true>();
  if (servoed)
    servo();
  after();
  return true;
}

template <typename S>
bool Cell<S>::step_and_check(const std::uint64_t n,
                             const std::function<bool(const CellMeasure &)> &stop,
                             const bool full)
{
  const bool servoed = control_.any_stress_controlled();
  if (n == 0)
    return stop(measure_);
  for (std::uint64_t k = 0; k + 1 < n; ++k)
    advance(false, servoed);
  CheckCopy copy;
  return check_step(stop, servoed, full, copy, [] {});
}

template <typename S>
void Cell<S>::fire_update(const FireParameters &fp, const double dt0, FireState &st)
{
  const std::size_t n = spheres_.size();
  double power = 0.0, v2 = 0.0, a2 = 0.0, w2 = 0.0, b2 = 0.0;
  for (std::size_t i = 0; i < n; ++i)
  {
    const Sphere &s = spheres_[i];
    const Wrench &q = wrench_[i];
    power += q.f.dot(s.v) + q.t.dot(s.w);
    v2 += s.v.squaredNorm();
    w2 += s.w.squaredNorm();
    a2 += s.inv_mass * s.inv_mass * q.f.squaredNorm();
    b2 += s.inv_inertia * s.inv_inertia * q.t.squaredNorm();
  }
  if (power > 0.0)
  {
    const double keep = 1.0 - st.alpha;
    const double cv   = a2 > 0.0 ? st.alpha * std::sqrt(v2 / a2) : 0.0;
    const double cw   = b2 > 0.0 ? st.alpha * std::sqrt(w2 / b2) : 0.0;
    for (std::size_t i = 0; i < n; ++i)
    {
      Sphere &s       = spheres_[i];
      const Wrench &q = wrench_[i];
      s.v             = keep * s.v + (cv * s.inv_mass) * q.f;
      s.w             = keep * s.w + (cw * s.inv_inertia) * q.t;
    }
    if (++st.positive > fp.n_min)
    {
      dt_ = std::min(fp.f_inc * dt_, fp.max_time_step_factor * dt0);
      st.alpha *= fp.f_alpha;
    }
  }
  else
  {
    for (Sphere &s : spheres_)
    {
      s.v.setZero();
      s.w.setZero();
    }
    st.alpha    = fp.alpha_start;
    st.positive = 0;
    dt_         = std::max(fp.f_dec * dt_, dt0);
  }
}

template <typename S>
std::uint64_t Cell<S>::relax_fire(const std::function<bool(const CellMeasure &)> &stop,
                                  std::uint64_t every,
                                  const std::uint64_t max_steps,
                                  const FireParameters &fire)
{
  fire.validate();
  if (control_.any_stress_controlled() || !L_.isZero(0.0))
    throw std::invalid_argument("Cell::relax_fire: the boundary must be fixed (L = 0, "
                                "nothing stress controlled)");
  if constexpr (Body::positional)
    throw std::invalid_argument(
        "Cell::relax_fire: not for scenes with positional body effects (walls)");
  if (fire.max_time_step_factor * dt_ > dt_crit_)
    throw std::invalid_argument("Cell::relax_fire: max time step factor x time step " +
                                std::to_string(fire.max_time_step_factor * dt_) +
                                " s exceeds the critical time step " +
                                std::to_string(dt_crit_) + " s");
  every            = std::max<std::uint64_t>(every, 1);
  const double dt0 = dt_;
  FireState st;
  st.alpha           = fire.alpha_start;
  std::uint64_t done = 0;
  CheckCopy copy;
  try
  {
    while (done < max_steps)
    {
      const std::uint64_t n = std::min(every, max_steps - done);
      for (std::uint64_t k = 0; k + 1 < n; ++k)
      {
        advance(false, false);
        fire_update(fire, dt0, st);
      }
      done += n;
      // the FIRE state before the check step: a retake updates from it again
      // (dt_ is in the copy)
      const FireState before = st;
      if (check_step(stop,
                     false,
                     done >= max_steps,
                     copy,
                     [&]
                     {
                       st = before;
                       fire_update(fire, dt0, st);
                     }))
        break;
    }
  }
  catch (...)
  {
    dt_ = dt0;
    throw;
  }
  dt_ = dt0;
  return done;
}

template <typename S>
const CellMeasure &Cell<S>::measure_step()
{
  if (need_rebuild_)
    rebuild();
  full_step();
  if (control_.any_stress_controlled())
    servo();
  return measure_;
}

template <typename S>
std::uint64_t Cell<S>::run_until(const std::function<bool(const CellMeasure &)> &stop,
                                 std::uint64_t every,
                                 std::uint64_t max_steps)
{
  every              = std::max<std::uint64_t>(every, 1);
  const bool servoed = control_.any_stress_controlled();
  std::uint64_t done = 0;
  CheckCopy copy;
  while (done < max_steps)
  {
    const std::uint64_t n = std::min(every, max_steps - done);
    for (std::uint64_t k = 0; k + 1 < n; ++k)
      advance(false, servoed);
    done += n;
    if (check_step(stop, servoed, done >= max_steps, copy, [] {}))
      break;
  }
  return done;
}

template <typename S>
double Cell<S>::pair_energy() const
{
  double e = 0.0;
  for (const PairEntry &p : pairs_)
    e += Pair::energy(pair_params_, geometry(p), p.state);
  return e;
}

template <typename S>
double Cell<S>::kinetic_energy() const
{
  double e = 0.0;
  for (const Sphere &s : spheres_)
    e += 0.5 / s.inv_mass * (s.v + L_ * s.x).squaredNorm() +
         0.5 / s.inv_inertia * s.w.squaredNorm();
  return e;
}

template <typename S>
Vec3 Cell<S>::momentum() const
{
  Vec3 p = Vec3::Zero();
  for (const Sphere &s : spheres_)
    p += s.v / s.inv_mass;
  return p;
}

template <typename S>
Packing Cell<S>::packing() const
{
  Packing p;
  const std::size_t n = spheres_.size();
  p.h                 = cell_.h();
  p.position.resize(n);
  p.radius.resize(n);
  p.velocity.resize(n);
  p.spin.resize(n);
  for (std::size_t k = 0; k < n; ++k)
  {
    const std::uint32_t i = id_[k];
    p.position[i]         = cell_.wrap(spheres_[k].x);
    p.radius[i]           = spheres_[k].radius;
    p.velocity[i]         = spheres_[k].v;
    p.spin[i]             = spheres_[k].w;
  }
  return p;
}

template <typename S>
std::size_t Cell<S>::memory_bytes() const
{
  return spheres_.capacity() * sizeof(Sphere) + wrench_.capacity() * sizeof(Wrench) +
         id_.capacity() * sizeof(std::uint32_t) + x_build_.capacity() * sizeof(Vec3) +
         pairs_.capacity() * sizeof(PairEntry) + sizeof(*this);
}

template <typename S>
void Cell<S>::set_velocity(std::uint32_t id, const Vec3 &v, const Vec3 &w)
{
  for (std::size_t k = 0; k < spheres_.size(); ++k)
    if (id_[k] == id)
    {
      spheres_[k].v = v;
      spheres_[k].w = w;
      return;
    }
  throw std::invalid_argument("Cell::set_velocity: no sphere " + std::to_string(id));
}

template <typename S>
CellState Cell<S>::export_state() const
{
  CellState st;
  const std::size_t n = spheres_.size();
  st.id               = id_;
  st.radius.resize(n);
  st.position.resize(n);
  st.velocity.resize(n);
  st.spin.resize(n);
  for (std::size_t k = 0; k < n; ++k)
  {
    st.radius[k]   = spheres_[k].radius;
    st.position[k] = spheres_[k].x;
    st.velocity[k] = spheres_[k].v;
    st.spin[k]     = spheres_[k].w;
  }
  st.build_position    = x_build_;
  const std::size_t np = pairs_.size();
  st.pair_i.resize(np);
  st.pair_j.resize(np);
  st.pair_image.resize(np);
  st.pair_state_size = Pair::state_size;
  st.pair_state.resize(np * Pair::state_size);
  for (std::size_t q = 0; q < np; ++q)
  {
    st.pair_i[q]     = pairs_[q].i;
    st.pair_j[q]     = pairs_[q].j;
    st.pair_image[q] = pairs_[q].image;
    Pair::save_state(pairs_[q].state, st.pair_state.data() + q * Pair::state_size);
  }
  st.h                    = cell_.h();
  st.deformation_gradient = cell_.deformation_gradient();
  st.build_h_inv          = h_build_inv_;
  st.velocity_gradient    = L_;
  st.strain               = strain_;
  st.servo_stiffness      = K_;
  st.control              = control_;
  st.density              = density_;
  st.time_step            = dt_;
  st.time                 = time_;
  st.step                 = step_;
  st.rebuilds             = rebuilds_;
  st.remaps               = remaps_;
  st.replications         = replications_;
  st.need_rebuild         = need_rebuild_;
  st.measure              = measure_;
  st.effect_stress.assign(effect_stress_.begin(), effect_stress_.end());
  st.accumulators.resize(Pair::accumulator_size);
  Pair::save_accumulators(acc_, st.accumulators.data());
  return st;
}

namespace detail
{
[[noreturn]] inline void bad_state(const std::string &what)
{
  throw std::invalid_argument("Cell::import_state: " + what);
}
inline bool finite(const Vec3 &v)
{
  return v.allFinite();
}
inline bool finite(const Mat3 &m)
{
  return m.allFinite();
}
inline bool finite(double x)
{
  return std::isfinite(x);
}
template <typename T>
void check_array(const std::vector<T> &a, std::size_t n, const char *name)
{
  if (a.size() != n)
    bad_state(std::string(name) + " has " + std::to_string(a.size()) +
              " entries, expected " + std::to_string(n));
  for (std::size_t k = 0; k < n; ++k)
    if (!finite(a[k]))
      bad_state(std::string(name) + " of entry " + std::to_string(k) + " is not finite");
}
inline void check_finite(const Mat3 &m, const char *name)
{
  if (!m.allFinite())
    bad_state(std::string(name) + " is not finite");
}
} // namespace detail

template <typename S>
void Cell<S>::import_state(const CellState &st)
{
  check_state_spheres(st);
  check_state_pairs(st);
  check_state_cell(st);
  // Everything is built on a copy: the cell is unchanged on any error.
  Cell c(*this);
  c.load_state_geometry(st);
  c.load_state_clock(st);
  c.load_state_pairs(st);
  *this = std::move(c);
}

/// import_state's checks of the spheres: sizes, finite values, ids a
/// permutation, radii > 0.
template <typename S>
void Cell<S>::check_state_spheres(const CellState &st)
{
  using detail::bad_state;
  const std::size_t n = st.id.size();
  if (n == 0)
    bad_state("the state has no spheres");
  if (n >= std::numeric_limits<std::uint32_t>::max())
    bad_state("too many spheres");
  detail::check_array(st.radius, n, "radius");
  detail::check_array(st.position, n, "position");
  detail::check_array(st.velocity, n, "velocity");
  detail::check_array(st.spin, n, "spin");
  detail::check_array(st.build_position, n, "build position");
  {
    std::vector<char> seen(n, 0);
    for (std::size_t k = 0; k < n; ++k)
    {
      if (st.id[k] >= n || seen[st.id[k]])
        bad_state("ids are not a permutation of 0.." + std::to_string(n - 1) +
                  " (record " + std::to_string(k) + " has id " +
                  std::to_string(st.id[k]) + ")");
      seen[st.id[k]] = 1;
      if (!(st.radius[k] > 0.0))
        bad_state("radius of sphere " + std::to_string(st.id[k]) + " is not > 0");
    }
  }
}

/// import_state's checks of the pairs: sizes, finite states of this scene's
/// size, indices, images, order by id and no pair twice.
template <typename S>
void Cell<S>::check_state_pairs(const CellState &st)
{
  using detail::bad_state;
  const std::size_t n  = st.id.size();
  const std::size_t np = st.pair_i.size();
  if (st.pair_j.size() != np || st.pair_image.size() != np)
    bad_state("pair arrays have different sizes (i " + std::to_string(np) + ", j " +
              std::to_string(st.pair_j.size()) + ", image " +
              std::to_string(st.pair_image.size()) + ")");
  if (st.pair_state_size != Pair::state_size)
    bad_state("pair state size " + std::to_string(st.pair_state_size) +
              " differs from this scene's " + std::to_string(Pair::state_size) +
              " (another scene?)");
  if (st.pair_state.size() != np * Pair::state_size)
    bad_state("pair states have " + std::to_string(st.pair_state.size()) +
              " numbers, expected " + std::to_string(np * Pair::state_size));
  for (std::size_t k = 0; k < st.pair_state.size(); ++k)
    if (!std::isfinite(st.pair_state[k]))
      bad_state("state of pair " + std::to_string(k / Pair::state_size) +
                " is not finite");
  {
    std::vector<std::uint64_t> keys(np);
    for (std::size_t q = 0; q < np; ++q)
    {
      const std::uint32_t i = st.pair_i[q], j = st.pair_j[q];
      if (i >= n || j >= n || st.pair_image[q] >= 27)
        bad_state("pair " + std::to_string(q) + " names a sphere beyond " +
                  std::to_string(n) + " or an image beyond 27");
      if (!(st.id[i] < st.id[j]))
        bad_state("pair " + std::to_string(q) + " is not ordered by id (ids " +
                  std::to_string(st.id[i]) + ", " + std::to_string(st.id[j]) + ")");
      keys[q] = (static_cast<std::uint64_t>(st.id[i]) << 32) | st.id[j];
    }
    std::sort(keys.begin(), keys.end());
    const auto dup = std::adjacent_find(keys.begin(), keys.end());
    if (dup != keys.end())
      bad_state("pair of spheres " + std::to_string(*dup >> 32) + " and " +
                std::to_string(*dup & 0xffffffffu) + " is listed twice");
  }
}

/// import_state's checks of the cell: matrices, time and density, effect
/// stresses, accumulators, the measure and the control.
template <typename S>
void Cell<S>::check_state_cell(const CellState &st) const
{
  using detail::bad_state;
  detail::check_finite(st.h, "cell matrix h");
  detail::check_finite(st.deformation_gradient, "deformation gradient");
  detail::check_finite(st.build_h_inv, "build h^-1");
  detail::check_finite(st.velocity_gradient, "velocity gradient");
  detail::check_finite(st.strain, "strain");
  detail::check_finite(st.servo_stiffness, "servo stiffness");
  if (!std::isfinite(st.time))
    bad_state("time is not finite");
  if (st.density != density_)
    bad_state("density " + std::to_string(st.density) + " differs from this cell's " +
              std::to_string(density_) + " kg/m^3");
  if (st.effect_stress.size() != Pair::size)
    bad_state("effect stresses: " + std::to_string(st.effect_stress.size()) +
              ", this scene has " + std::to_string(Pair::size) + " effects");
  for (const Mat3 &m : st.effect_stress)
    detail::check_finite(m, "effect stress");
  detail::check_array(st.accumulators, Pair::accumulator_size, "accumulators");
  {
    const CellMeasure &m = st.measure;
    detail::check_finite(m.stress, "measured stress");
    detail::check_finite(m.strain, "measured strain");
    for (double x : {m.inv.p,
                     m.inv.q,
                     m.inv.lode,
                     m.porosity,
                     m.coordination,
                     m.unbalanced,
                     m.kinetic_energy,
                     m.inertial_number,
                     m.time})
      if (!std::isfinite(x))
        bad_state("a measured quantity is not finite");
  }
  try
  {
    st.control.validate();
    if constexpr (Pair::share_count(StressShare::effective) == 0)
      if (st.control.servo_stress == ServoStress::contact)
        bad_state("servo on the contact stress needs an effect of the effective share "
                  "in the scene");
  }
  catch (const std::invalid_argument &e)
  {
    bad_state(e.what());
  }
}

/// import_state on the copy: the periodic cell, the spheres, the quantities
/// derived from the radii (the time step must be the state's).
template <typename S>
void Cell<S>::load_state_geometry(const CellState &st)
{
  using detail::bad_state;
  const std::size_t n = st.id.size();
  try
  {
    cell_ = PeriodicCell(st.h);
    cell_.set_deformation_gradient(st.deformation_gradient);
  }
  catch (const std::invalid_argument &e)
  {
    bad_state(e.what());
  }
  spheres_.resize(n);
  wrench_.assign(n, Wrench{Vec3::Zero(), Vec3::Zero()});
  id_ = st.id;
  for (std::size_t k = 0; k < n; ++k)
  {
    Sphere &s = spheres_[k];
    s.x       = st.position[k];
    s.radius  = st.radius[k];
    s.v       = st.velocity[k];
    s.w       = st.spin[k];
  }
  try
  {
    derive_from_radii();
    // a state between neighbour builds (a checkpoint): the running cell
    // checks the full range at its next build, as the uninterrupted run
    validate_geometry_limits(skin_);
  }
  catch (const std::invalid_argument &e)
  {
    bad_state(e.what());
  }
  if (dt_ != st.time_step)
  {
    std::ostringstream m;
    m.precision(17);
    m << "time step " << st.time_step << " s differs from this cell's " << dt_
      << " s (other cell parameters or radii)";
    bad_state(m.str());
  }
}

/// import_state on the copy: Verlet references, the deformation, the
/// control, the clock and counters, the measure and the effects' stresses.
template <typename S>
void Cell<S>::load_state_clock(const CellState &st)
{
  x_build_      = st.build_position;
  h_build_inv_  = st.build_h_inv;
  L_            = st.velocity_gradient;
  strain_       = st.strain;
  K_            = st.servo_stiffness;
  control_      = st.control;
  time_         = st.time;
  step_         = st.step;
  rebuilds_     = st.rebuilds;
  remaps_       = st.remaps;
  replications_ = st.replications;
  need_rebuild_ = st.need_rebuild;
  measure_      = st.measure;
  std::copy(st.effect_stress.begin(), st.effect_stress.end(), effect_stress_.begin());
  acc_ = typename Pair::Accumulators{};
}

/// import_state on the copy: the accumulators and the pairs with their
/// effects' states.
template <typename S>
void Cell<S>::load_state_pairs(const CellState &st)
{
  using detail::bad_state;
  const std::size_t np = st.pair_i.size();
  pairs_.resize(np);
  try
  {
    Pair::load_accumulators(st.accumulators.data(), acc_);
    for (std::size_t q = 0; q < np; ++q)
    {
      PairEntry &e = pairs_[q];
      e.i          = st.pair_i[q];
      e.j          = st.pair_j[q];
      e.image      = st.pair_image[q];
      e.state      = PairState{};
      Pair::load_state(pair_params_,
                       geometry(e),
                       st.pair_state.data() + q * Pair::state_size,
                       e.state);
    }
  }
  catch (const std::invalid_argument &e)
  {
    bad_state(e.what());
  }
  catch (const std::out_of_range &e)
  {
    bad_state(e.what());
  }
}

template <typename S>
void Cell<S>::replicate(const int k)
{
  if (k < 0 || k > 2)
    throw std::invalid_argument("Cell::replicate: direction " + std::to_string(k) +
                                " is not 0, 1 or 2");
  if constexpr (Body::positional)
    throw std::invalid_argument(
        "Cell::replicate: not for scenes with positional body effects (walls)");
  const std::size_t n = spheres_.size();
  if (2 * n >= std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("Cell::replicate: too many spheres");

  // Copy c of sphere s is record s + c n, id 2 id + c: id(i) < id(j) of a
  // pair implies the same of both its copies.
  const Vec3 a       = cell_.h().col(k);
  const Vec3 a_build = h_build_inv_.inverse().col(k); // a_k at the last build
  spheres_.resize(2 * n);
  wrench_.resize(2 * n);
  id_.resize(2 * n);
  x_build_.resize(2 * n);
  for (std::size_t s = 0; s < n; ++s)
  {
    spheres_[s + n] = spheres_[s];
    spheres_[s + n].x += a;
    wrench_[s + n]  = wrench_[s];
    id_[s + n]      = 2 * id_[s] + 1;
    id_[s]          = 2 * id_[s];
    x_build_[s + n] = x_build_[s] + a_build;
  }
  // Sphere i of copy c meets j of copy c' through the doubled lattice: the
  // old shift s_k a_k is (c' - c + 2 n_k) a_k with c' = (c + s_k) mod 2 and
  // n_k = floor((c + s_k) / 2), the other components unchanged.
  const std::size_t np = pairs_.size();
  pairs_.resize(2 * np);
  const int stride = k == 0 ? 1 : (k == 1 ? 3 : 9);
  for (std::size_t q = 0; q < np; ++q)
  {
    const PairEntry p = pairs_[q];
    const int s_k     = static_cast<int>(p.image) / stride % 3 - 1;
    for (int c = 0; c < 2; ++c)
    {
      const int t   = c + s_k; // -1 .. 2
      const int c2  = (t + 2) % 2;
      const int n_k = t < 0 ? -1 : t / 2;
      PairEntry &e  = pairs_[q + c * np];
      e.i           = p.i + static_cast<std::uint32_t>(c * n);
      e.j           = p.j + static_cast<std::uint32_t>(c2 * n);
      e.image =
          static_cast<std::uint32_t>(static_cast<int>(p.image) + (n_k - s_k) * stride);
      e.state = p.state;
    }
  }
  Mat3 h = cell_.h();
  h.col(k) *= 2.0;
  cell_.set_h(h); // F unchanged: the deformation, not the basis
  // h h_build^-1 (the Verlet test's affine part) unchanged: row k halved
  h_build_inv_.row(k) *= 0.5;

  // Intensive: stresses, K (a sum over contacts per volume), coordination,
  // porosity, unbalanced ratio, inertial number. Extensive: counts, energy
  // and the effects' accumulators (sums over pairs, micro/effects.h).
  measure_.contacts *= 2;
  measure_.interactions *= 2;
  measure_.kinetic_energy *= 2.0;
  if constexpr (Pair::accumulator_size > 0)
  {
    std::array<double, Pair::accumulator_size> a_num;
    Pair::save_accumulators(acc_, a_num.data());
    for (double &x : a_num)
      x *= 2.0;
    Pair::load_accumulators(a_num.data(), acc_);
  }
  // masses and the time step are per sphere (unchanged, and FIRE's current
  // step is kept); the sums as an import of this state would find them
  derive_sums();
  ++replications_;
}

template <typename S>
void Cell<S>::rotate(const Mat3 &R)
{
  if (!R.allFinite() || (R.transpose() * R - Mat3::Identity()).norm() > 1e-12 ||
      std::abs(R.determinant() - 1.0) > 1e-12)
    throw std::invalid_argument("Cell::rotate: R is not a rotation (orthonormal, det 1)");
  auto rot = [&R](const Mat3 &A) -> Mat3 { return R * A * R.transpose(); };
  for (Sphere &s : spheres_)
  {
    s.x = R * s.x;
    s.v = R * s.v;
    s.w = R * s.w;
  }
  for (Vec3 &x : x_build_)
    x = R * x;
  const Mat3 F = cell_.deformation_gradient();
  cell_.set_h(R * cell_.h());
  cell_.set_deformation_gradient(rot(F));
  h_build_inv_ = h_build_inv_ * R.transpose();
  L_           = rot(L_);
  strain_      = rot(strain_);
  for (PairEntry &p : pairs_)
    Pair::rotate_state(p.state, R);
  measure_.stress = rot(measure_.stress);
  measure_.strain = rot(measure_.strain);
  for (Mat3 &m : effect_stress_)
    m = rot(m);
  acc_          = typename Pair::Accumulators{};
  need_rebuild_ = true;
}

} // namespace micro
