// Vectorised kernels of the DEM step (AVX2, 256-bit registers), selected at
// run time on x86-64 CPUs that have AVX2 (the build needs no -march flag):
// - pair_forces: the pair loop of scenes whose pair effects are LinearContact
//   alone (micro::DryCell) or LinearContact and one more effect X without a
//   couple or partner (the wet scene, X = PendularBridge; Cell::vectorised_pairs),
//   four pairs at a time;
// - integrate: the integration loop of scenes whose only body effect is
//   LocalDamping, one sphere per register row.
// Both run on unmeasured and servo steps (Cell::step_impl<Measure, false>).
// The generic scalar loops of Cell::step_impl (Cell::scalar_pair_forces,
// Cell::integrate) stay the reference: they run on fully measured steps, on
// the pairs and spheres the kernels leave (at least the last of each list),
// for every other scene (rolling resistance, walls, any effect with a couple
// or partner) and on CPUs without AVX2.
//
// Bit for bit the same result as the scalar loops: every lane performs the
// scalar operations in the same order (no reassociation, no fused
// multiply-add: compiled for "avx2" without "fma", and -DUNSAT_NATIVE adds
// -ffp-contract=off), branches become selects of the same values, and
// forces are added to the spheres lane by lane in list order, so each
// sphere's sums are formed in the same order.
// tests/unit/micro_dem_simd_kernels.cc checks it (ContactKernel.*: dry and
// wet scenes, both stiffness modes, servo steps).
//
// Mirrors (each kernel repeats these scalar functions; change both together,
// the scalar sources name this file):
//   pair_forces     <- Cell::scalar_pair_forces, the scalar pair loop
//                      (micro/cell_impl.h), step by step: load_block,
//                      block_geometry and contact_velocity <- pair_geometry;
//                      reset_block <- the loop's reset out of range;
//                      linear_contact, store_springs, contact_force <-
//                      LinearContact::apply (micro/contact.h); add_wrenches
//                      <- add_pair_wrench; measure_block and store_sums <-
//                      measure_pair (and the effects' stress sums);
//                      Cell::take_simd_sums hands the sums to the loop
//   LaneEffect      <- PairModel::evaluate_one (micro/effects.h): X::apply
//                      into a zero force, state reset out of range
//   integrate       <- Cell::integrate's scalar loop (micro/cell_impl.h,
//                      "integration loop") and LocalDamping::apply
//                      (micro/damping.h)
//   bridge lanes    <- PendularBridge::apply (micro/capillary/bridge_kernel.h
//                      names its own sources)
//
// Data movement per block of 4 pairs: the 96-byte Sphere records are read as
// three 4-double rows each and transposed in registers (no gathers); forces
// and torques are transposed back and added to each 48-byte Wrench with one
// 4-double and one 2-double read-modify-write per sphere.
#pragma once

#include "micro/contact.h"
#include "micro/damping.h"
#include "micro/effects.h"
#include "micro/sphere.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <tuple>
#include <type_traits>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define MICRO_SIMD_AVX2 1
#include <immintrin.h>
#else
#define MICRO_SIMD_AVX2 0
#endif

namespace micro
{
namespace simd
{
/// Whether the CPU can run the vectorised kernel (AVX2).
inline bool supported()
{
#if MICRO_SIMD_AVX2
  static const bool s = __builtin_cpu_supports("avx2");
  return s;
#else
  return false;
#endif
}

namespace detail
{
// UNSAT_SIMD=off (or 0) in the environment starts the process with the
// scalar loops (A/B timing of whole runs such as `rve`, with one binary).
inline bool env_off()
{
  const char *v = std::getenv("UNSAT_SIMD");
  return v != nullptr && (std::strcmp(v, "off") == 0 || std::strcmp(v, "0") == 0);
}
inline bool &enabled_flag()
{
  static bool e = supported() && !env_off();
  return e;
}
} // namespace detail

/// Whether cells use the vectorised kernel (default: when supported, unless
/// the environment has UNSAT_SIMD=off).
inline bool enabled()
{
  return detail::enabled_flag();
}
/// Switch the kernel on or off for the whole process (benchmarks and tests
/// compare both paths); it stays off on CPUs that do not support it.
inline void set_enabled(bool on)
{
  detail::enabled_flag() = on && supported();
}

/// What the pair kernel reads besides the pairs.
struct PairInput
{
  const Sphere *spheres;    ///< storage order
  Wrench *wrench;           ///< accumulated into (not cleared)
  const double (*shift)[4]; ///< 27 image shifts h n [m], 4th component 0
  const double *L;          ///< velocity gradient, row-major [1/s]
  double range;             ///< pair search range beyond contact [m]
  double dt;                ///< [s]
  LinearContact::Params params;
};

/// Sums of a measured (servo) step over the pairs a kernel did, each formed
/// in list order exactly as Cell::scalar_pair_forces forms it (measure_pair
/// and the effects' stresses; the scalar loop continues them with the
/// remaining pairs, Cell::take_simd_sums): per effect the
/// Love-Weber sum f_E (x) l, the servo stiffness sum of the contacts, the
/// counts and the sum of |pair force|. Row-major rows of 4 (the 4th unused).
struct PairSums
{
  alignas(32) double stress[2][3][4] = {};  ///< [effect][i][j]: sum f_i l_j [N m]
  alignas(32) double stiffness[3][4] = {};  ///< [i][j]: sum of the K_ij terms [N m]
  std::size_t contacts               = 0;   ///< pairs with gap < 0
  std::size_t loaded                 = 0;   ///< pairs with |f| > 0
  double force_sum                   = 0.0; ///< sum of |f| [N]
};

/// What the integration kernel reads and writes (BodyModel<LocalDamping>).
struct IntegrateInput
{
  Sphere *spheres;      ///< advanced in place
  const Wrench *wrench; ///< resultants of the pair loop
  const Vec3 *x_build;  ///< positions at the last neighbour build [m]
  const double *L;      ///< velocity gradient, row-major [1/s]
  const double *F_rel;  ///< (I + dt L) h h_build^-1, row-major [-]
  double dt;            ///< [s]
  double damping;       ///< LocalDamping coefficient [-]
};

/// Spheres done [0, done), the largest squared displacement since the build
/// among them [m^2], the last with a non-finite one (or `done` if none).
struct IntegrateResult
{
  std::size_t done = 0;
  double disp2_max = 0.0;
  std::size_t bad  = 0;
  // measured steps only (integrate<true>), summed in sphere order:
  double resultant_sum = 0.0; ///< sum of |resultant force| [N]
  double kinetic       = 0.0; ///< kinetic energy at the mid-step velocities [J]
};

/// No effect besides LinearContact (the dry scene): pair_forces' default.
struct NoExtra
{
  static constexpr bool active       = false;
  static constexpr bool in_registers = false;
  template <typename Entry>
  void block(Entry *, int, const double (*)[4], double (*)[4]) const
  {
  }
};

/// Columns of the lane geometry pair_forces hands to an extra effect:
/// G[c][lane], the numbers of the PairGeometry of Cell::pair_geometry.
enum GeometryColumn
{
  g_branch   = 0, ///< 0..2 branch vector l [m]
  g_distance = 3, ///< |l| [m]
  g_normal   = 4, ///< 4..6 unit normal [-]
  g_r1       = 7,
  g_r2       = 8,
  g_gap      = 9,
  g_a1       = 10,
  g_a2       = 11,
  g_w1       = 12, ///< 12..14 spin of sphere 1 [rad/s]
  g_w2       = 15, ///< 15..17 spin of sphere 2 [rad/s]
  g_v_rel    = 18, ///< 18..20 contact-point relative velocity [m/s]
  g_columns  = 21
};

/// An extra pair effect X (the second of PairModel<LinearContact, X>) for
/// pair_forces, evaluated lane by lane in scalar code: X::apply on the lane's
/// geometry into a zero force, as PairModel::evaluate does, and X's state
/// reset out of range, as the scalar loop does. ExtraFor<X> may name a
/// faster equivalent (micro/capillary/bridge_kernel.h).
/// Mirrors PairModel::evaluate_one (micro/effects.h) and the scalar pair
/// loop's reset of an out-of-range pair (Cell::scalar_pair_forces, micro/cell_impl.h);
/// checked bit for bit by ContactKernel.WetSceneSameAsScalarLoop and
/// WetServoStepsSameAsScalarLoop (tests/unit/micro_dem_simd_kernels.cc).
template <typename X>
struct LaneEffect
{
  static constexpr bool active = true;
  /// false: pair_forces hands this effect the geometry as G[c][lane] arrays
  /// (block); true: as registers (simd::BlockGeometry, block_registers).
  static constexpr bool in_registers = false;
  const typename X::Params *params   = nullptr;

  /// Lane q of a block: X's force into fe[0..2][q].
  template <typename Entry>
  void lane(Entry &e, bool in_range, const double (*G)[4], int q, double (*fe)[4]) const
  {
    auto &s = std::get<1>(e.state);
    if (!in_range)
    {
      s        = typename X::State{};
      fe[0][q] = fe[1][q] = fe[2][q] = 0.0;
      return;
    }
    PairGeometry g;
    g.branch   = Vec3(G[g_branch][q], G[g_branch + 1][q], G[g_branch + 2][q]);
    g.distance = G[g_distance][q];
    g.normal   = Vec3(G[g_normal][q], G[g_normal + 1][q], G[g_normal + 2][q]);
    g.r1       = G[g_r1][q];
    g.r2       = G[g_r2][q];
    g.gap      = G[g_gap][q];
    g.a1       = G[g_a1][q];
    g.a2       = G[g_a2][q];
    g.w1       = Vec3(G[g_w1][q], G[g_w1 + 1][q], G[g_w1 + 2][q]);
    g.w2       = Vec3(G[g_w2][q], G[g_w2 + 1][q], G[g_w2 + 2][q]);
    g.v_rel    = Vec3(G[g_v_rel][q], G[g_v_rel + 1][q], G[g_v_rel + 2][q]);
    g.dt       = dt;
    Vec3 f     = Vec3::Zero();
    X::apply(*params, g, s, f);
    fe[0][q] = f[0];
    fe[1][q] = f[1];
    fe[2][q] = f[2];
  }
  /// The 4 pairs of a block (bit q of in_range: lane q within the search
  /// range): X's forces into fe[0..2][lane].
  template <typename Entry>
  void block(Entry *e, int in_range, const double (*G)[4], double (*fe)[4]) const
  {
    for (int q = 0; q < 4; ++q)
      lane(e[q], ((in_range >> q) & 1) != 0, G, q, fe);
  }
  double dt = 0.0; ///< [s], set by the cell
};

/// The pair_forces extra effect used for X (default: lane by lane).
template <typename X>
struct ExtraFor
{
  using type = LaneEffect<X>;
};

#if MICRO_SIMD_AVX2
namespace detail
{
// Columns 0, 1, 2 of four rows (x, y, z, w).
__attribute__((target("avx2"), always_inline)) inline void transpose3(
    __m256d r0, __m256d r1, __m256d r2, __m256d r3, __m256d &x, __m256d &y, __m256d &z)
{
  const __m256d t0 = _mm256_unpacklo_pd(r0, r1);
  const __m256d t1 = _mm256_unpackhi_pd(r0, r1);
  const __m256d t2 = _mm256_unpacklo_pd(r2, r3);
  const __m256d t3 = _mm256_unpackhi_pd(r2, r3);
  x                = _mm256_permute2f128_pd(t0, t2, 0x20);
  y                = _mm256_permute2f128_pd(t1, t3, 0x20);
  z                = _mm256_permute2f128_pd(t0, t2, 0x31);
}

// Column 3 of four rows.
__attribute__((target("avx2"), always_inline)) inline __m256d
column3(__m256d r0, __m256d r1, __m256d r2, __m256d r3)
{
  return _mm256_permute2f128_pd(
      _mm256_unpackhi_pd(r0, r1), _mm256_unpackhi_pd(r2, r3), 0x31);
}

// Rows (x_k, y_k, z_k, w_k), k = 0..3, from four columns.
__attribute__((target("avx2"), always_inline)) inline void
transpose4(__m256d x, __m256d y, __m256d z, __m256d w, __m256d r[4])
{
  const __m256d t0 = _mm256_unpacklo_pd(x, y); // x0 y0 x2 y2
  const __m256d t1 = _mm256_unpackhi_pd(x, y); // x1 y1 x3 y3
  const __m256d t2 = _mm256_unpacklo_pd(z, w); // z0 w0 z2 w2
  const __m256d t3 = _mm256_unpackhi_pd(z, w); // z1 w1 z3 w3
  r[0]             = _mm256_permute2f128_pd(t0, t2, 0x20);
  r[1]             = _mm256_permute2f128_pd(t1, t3, 0x20);
  r[2]             = _mm256_permute2f128_pd(t0, t2, 0x31);
  r[3]             = _mm256_permute2f128_pd(t1, t3, 0x31);
}

// Lane k of (a, b) as a pair of doubles, k = 0..3.
__attribute__((target("avx2"), always_inline)) inline void
pairs2(__m256d a, __m256d b, __m128d r[4])
{
  const __m256d lo = _mm256_unpacklo_pd(a, b); // a0 b0 a2 b2
  const __m256d hi = _mm256_unpackhi_pd(a, b); // a1 b1 a3 b3
  r[0]             = _mm256_castpd256_pd128(lo);
  r[1]             = _mm256_castpd256_pd128(hi);
  r[2]             = _mm256_extractf128_pd(lo, 1);
  r[3]             = _mm256_extractf128_pd(hi, 1);
}

__attribute__((target("avx2"), always_inline)) inline __m256d mul(__m256d a, __m256d b)
{
  return _mm256_mul_pd(a, b);
}
__attribute__((target("avx2"), always_inline)) inline __m256d add(__m256d a, __m256d b)
{
  return _mm256_add_pd(a, b);
}
__attribute__((target("avx2"), always_inline)) inline __m256d sub(__m256d a, __m256d b)
{
  return _mm256_sub_pd(a, b);
}

// Column j of a row-major 3x3 matrix, 4th component 0.
__attribute__((target("avx2"), always_inline)) inline __m256d column(const double *M,
                                                                     int j)
{
  return _mm256_setr_pd(M[j], M[3 + j], M[6 + j], 0.0);
}

// 1, -1 or 0 per component (0 for 0 and NaN), as LocalDamping.
__attribute__((target("avx2"), always_inline)) inline __m256d sign_of(__m256d v)
{
  const __m256d zero = _mm256_setzero_pd();
  return _mm256_or_pd(
      _mm256_and_pd(_mm256_cmp_pd(v, zero, _CMP_GT_OQ), _mm256_set1_pd(1.0)),
      _mm256_and_pd(_mm256_cmp_pd(v, zero, _CMP_LT_OQ), _mm256_set1_pd(-1.0)));
}

__attribute__((target("avx2"), always_inline)) inline __m256d
select(__m256d mask, __m256d yes, __m256d no)
{
  return _mm256_blendv_pd(no, yes, mask);
}

// Row I of a contact's servo stiffness term, (c_Ij l_j) l_j with c_II =
// A_I and c_Ij = B_I (j != I) of lane q (Cell::measure_pair's K_ term).
template <int I>
__attribute__((target("avx2"), always_inline)) inline __m256d
stiffness_row(const double (*A)[4], const double (*B)[4], int q, __m256d l)
{
  const __m256d c = _mm256_blend_pd(
      _mm256_broadcast_sd(&B[I][q]), _mm256_broadcast_sd(&A[I][q]), 1 << I);
  return mul(mul(c, l), l);
}

// All ones on lane q where bit q of `bits` (0..15) is set, else zero.
__attribute__((target("avx2"), always_inline)) inline __m256d lane_mask(int bits)
{
  alignas(32) static constexpr std::int64_t table[16][4] = {{0, 0, 0, 0},
                                                            {-1, 0, 0, 0},
                                                            {0, -1, 0, 0},
                                                            {-1, -1, 0, 0},
                                                            {0, 0, -1, 0},
                                                            {-1, 0, -1, 0},
                                                            {0, -1, -1, 0},
                                                            {-1, -1, -1, 0},
                                                            {0, 0, 0, -1},
                                                            {-1, 0, 0, -1},
                                                            {0, -1, 0, -1},
                                                            {-1, -1, 0, -1},
                                                            {0, 0, -1, -1},
                                                            {-1, 0, -1, -1},
                                                            {0, -1, -1, -1},
                                                            {-1, -1, -1, -1}};
  return _mm256_castsi256_pd(
      _mm256_load_si256(reinterpret_cast<const __m256i *>(table[bits & 15])));
}

// (v_0 + v_1) + v_2: the scalar x*x + y*y + z*z of squares in a row.
__attribute__((target("avx2"), always_inline)) inline double sum3(__m256d v)
{
  const __m128d lo = _mm256_castpd256_pd128(v);
  return _mm_cvtsd_f64(
      _mm_add_sd(_mm_add_sd(lo, _mm_unpackhi_pd(lo, lo)), _mm256_extractf128_pd(v, 1)));
}
} // namespace detail

/// The lane geometry of one block of pair_forces in registers (lane q of
/// each: pair q of the block), for an extra effect with in_registers: the
/// same numbers as the G columns (GeometryColumn) without the 21 stores.
struct BlockGeometry
{
  __m256d branch[3], distance, normal[3], r1, r2, gap, a1, a2, w1[3], w2[3], v_rel[3];
  __m256d in_range;  ///< all ones on lanes within the search range
  int in_range_bits; ///< bit q: lane q within the search range

  /// The columns G[c][lane] (for lanes evaluated in scalar code).
  __attribute__((target("avx2"), always_inline)) void store(double (*G)[4]) const
  {
    const __m256d cols[g_columns] = {
        branch[0], branch[1], branch[2], distance, normal[0], normal[1], normal[2],
        r1,        r2,        gap,       a1,       a2,        w1[0],     w1[1],
        w1[2],     w2[0],     w2[1],     w2[2],    v_rel[0],  v_rel[1],  v_rel[2]};
    for (int c = 0; c < g_columns; ++c)
      _mm256_store_pd(G[c], cols[c]);
  }
};

namespace detail
{
#define MICRO_SIMD_INLINE __attribute__((target("avx2"), always_inline)) inline

/// The broadcasts pair_forces' blocks use (set up once per call).
struct PairConstants
{
  __m256d zero, half, dt, hdt, range, kn_c, E2, alpha, mu, m1, sign;
  bool const_kn; ///< a constant normal stiffness (else Hertz-like 2 E r1 r2 / (r1 + r2))
  __m256d Lm[9]; ///< the velocity gradient, row-major
};

MICRO_SIMD_INLINE PairConstants pair_constants(const PairInput &in)
{
  const auto &P = in.params;
  PairConstants c;
  c.zero     = _mm256_setzero_pd();
  c.half     = _mm256_set1_pd(0.5);
  c.dt       = _mm256_set1_pd(in.dt);
  c.hdt      = _mm256_set1_pd(0.5 * in.dt);
  c.range    = _mm256_set1_pd(in.range);
  c.const_kn = P.normal_stiffness > 0.0;
  c.kn_c     = _mm256_set1_pd(P.normal_stiffness);
  c.E2       = _mm256_set1_pd(2.0 * P.youngs_modulus);
  c.alpha    = _mm256_set1_pd(P.stiffness_ratio);
  c.mu       = _mm256_set1_pd(P.friction);
  c.m1       = _mm256_set1_pd(-1.0);
  c.sign     = _mm256_set1_pd(-0.0);
  for (int k = 0; k < 9; ++k)
    c.Lm[k] = _mm256_set1_pd(in.L[k]);
  return c;
}

/// One block of 4 pairs in registers (lane q: pair q of the block), filled
/// step by step: load_block, block_geometry, contact_velocity, linear_contact,
/// contact_force.
struct PairBlock
{
  // load_block
  __m256d rl[4]; ///< branch rows (lx, ly, lz, r2 - r1) of the lanes
  __m256d lx, ly, lz, dvx, dvy, dvz, w1x, w1y, w1z, w2x, w2y, w2z, ux, uy, uz, r1, r2;
  // block_geometry
  __m256d d, nx, ny, nz, gap, a1, a2;
  __m256d on;       ///< all ones on lanes in range and touching
  __m256d in_range; ///< all ones on lanes within the search range
  // contact_velocity: the relative velocity at the contact point
  __m256d vx, vy, vz;
  // linear_contact: the normal stiffness, the normal force's magnitude and the
  // tangential force (the springs ux, uy, uz updated)
  __m256d kn, fn, fx, fy, fz;
  // contact_force: the contact's force on b, zero where not touching
  __m256d Fx, Fy, Fz;
};

/// The measured sums of pair_forces<true> over its blocks: rows of f_c (x) l,
/// f_X (x) l and K.
struct BlockSums
{
  __m256d Sc[3], Sx[3], Sk[3];
  std::size_t contacts = 0, loaded = 0;
  double force_sum = 0.0;
};

/// The block's spheres, image shifts and springs: branch rows l = (x_b -
/// x_a) + shift, dv = v_b - v_a, the spins, the springs, the radii.
template <typename Entry>
MICRO_SIMD_INLINE void load_block(const Entry *e, const PairInput &in, PairBlock &b)
{
  const Sphere *const sp = in.spheres;
  const Sphere *A[4], *B[4];
  for (int q = 0; q < 4; ++q)
  {
    A[q] = sp + e[q].i;
    B[q] = sp + e[q].j;
  }
  __m256d xa[4], xb[4], rv[4], rwa[4], rwb[4], ru[4];
  for (int q = 0; q < 4; ++q)
  {
    xa[q]   = _mm256_loadu_pd(A[q]->x.data());
    xb[q]   = _mm256_loadu_pd(B[q]->x.data());
    b.rl[q] = add(sub(xb[q], xa[q]), _mm256_loadu_pd(in.shift[e[q].image]));
    rv[q]   = sub(_mm256_loadu_pd(B[q]->v.data()), _mm256_loadu_pd(A[q]->v.data()));
    rwa[q]  = _mm256_loadu_pd(A[q]->w.data());
    rwb[q]  = _mm256_loadu_pd(B[q]->w.data());
    ru[q]   = _mm256_loadu_pd(std::get<0>(e[q].state).spring.data());
  }
  transpose3(b.rl[0], b.rl[1], b.rl[2], b.rl[3], b.lx, b.ly, b.lz);
  transpose3(rv[0], rv[1], rv[2], rv[3], b.dvx, b.dvy, b.dvz);
  transpose3(rwa[0], rwa[1], rwa[2], rwa[3], b.w1x, b.w1y, b.w1z);
  transpose3(rwb[0], rwb[1], rwb[2], rwb[3], b.w2x, b.w2y, b.w2z);
  transpose3(ru[0], ru[1], ru[2], ru[3], b.ux, b.uy, b.uz);
  b.r1 = column3(xa[0], xa[1], xa[2], xa[3]);
  b.r2 = column3(xb[0], xb[1], xb[2], xb[3]);
}

/// The pair geometry (as Cell::pair_geometry): distance, normal, gap, the
/// lever arms, and the lanes in range and touching.
MICRO_SIMD_INLINE void block_geometry(const PairConstants &c, PairBlock &b)
{
  const __m256d d2    = add(add(mul(b.lx, b.lx), mul(b.ly, b.ly)), mul(b.lz, b.lz));
  const __m256d reach = add(add(b.r1, b.r2), c.range);
  b.d                 = _mm256_sqrt_pd(d2);
  const __m256d inv   = _mm256_div_pd(_mm256_set1_pd(1.0), b.d);
  b.nx                = mul(b.lx, inv);
  b.ny                = mul(b.ly, inv);
  b.nz                = mul(b.lz, inv);
  b.gap               = sub(sub(b.d, b.r1), b.r2);
  b.a1                = add(b.r1, mul(c.half, b.gap));
  b.a2                = add(b.r2, mul(c.half, b.gap));
  // in range and touching: !(d2 >= reach^2) && !(gap >= 0)
  b.on       = _mm256_and_pd(_mm256_cmp_pd(d2, mul(reach, reach), _CMP_NGE_UQ),
                       _mm256_cmp_pd(b.gap, c.zero, _CMP_NGE_UQ));
  b.in_range = _mm256_cmp_pd(d2, mul(reach, reach), _CMP_NGE_UQ);
}

/// A block none of whose lanes the scalar loop would evaluate: the springs
/// (and the extra effect's state) reset.
template <bool Active, typename Entry>
MICRO_SIMD_INLINE void reset_block(Entry *e)
{
  for (int q = 0; q < 4; ++q)
  {
    std::get<0>(e[q].state).spring.setZero();
    if constexpr (Active)
      std::get<1>(e[q].state) = std::tuple_element_t<1, decltype(Entry::state)>{};
  }
}

/// The relative velocity at the contact point: dv - a2 (w2 x n) - a1 (w1 x n)
/// + L l.
MICRO_SIMD_INLINE void contact_velocity(const PairConstants &c, PairBlock &b)
{
  const __m256d wbx = sub(mul(b.w2y, b.nz), mul(b.w2z, b.ny));
  const __m256d wby = sub(mul(b.w2z, b.nx), mul(b.w2x, b.nz));
  const __m256d wbz = sub(mul(b.w2x, b.ny), mul(b.w2y, b.nx));
  const __m256d wax = sub(mul(b.w1y, b.nz), mul(b.w1z, b.ny));
  const __m256d way = sub(mul(b.w1z, b.nx), mul(b.w1x, b.nz));
  const __m256d waz = sub(mul(b.w1x, b.ny), mul(b.w1y, b.nx));
  b.vx = add(add(add(sub(sub(b.dvx, mul(b.a2, wbx)), mul(b.a1, wax)), mul(c.Lm[0], b.lx)),
                 mul(c.Lm[1], b.ly)),
             mul(c.Lm[2], b.lz));
  b.vy = add(add(add(sub(sub(b.dvy, mul(b.a2, wby)), mul(b.a1, way)), mul(c.Lm[3], b.lx)),
                 mul(c.Lm[4], b.ly)),
             mul(c.Lm[5], b.lz));
  b.vz = add(add(add(sub(sub(b.dvz, mul(b.a2, wbz)), mul(b.a1, waz)), mul(c.Lm[6], b.lx)),
                 mul(c.Lm[7], b.ly)),
             mul(c.Lm[8], b.lz));
}

/// LinearContact::apply: the spring carried into the new tangent plane,
/// incremented, the tangential force and the Coulomb slip.
MICRO_SIMD_INLINE void linear_contact(const PairConstants &c, PairBlock &b)
{
  const __m256d zero = c.zero;
  const __m256d nx = b.nx, ny = b.ny, nz = b.nz;
  __m256d ux = b.ux, uy = b.uy, uz = b.uz;
  const __m256d kn =
      c.const_kn ? c.kn_c : _mm256_div_pd(mul(mul(c.E2, b.r1), b.r2), add(b.r1, b.r2));
  const __m256d fn = mul(_mm256_xor_pd(kn, c.sign), b.gap);
  const __m256d u2 = add(add(mul(ux, ux), mul(uy, uy)), mul(uz, uz));
  {
    const __m256d un = add(add(mul(nx, ux), mul(ny, uy)), mul(nz, uz));
    __m256d px = sub(ux, mul(nx, un)), py = sub(uy, mul(ny, un)),
            pz = sub(uz, mul(nz, un));
    const __m256d tw =
        mul(c.hdt,
            add(add(mul(nx, add(b.w1x, b.w2x)), mul(ny, add(b.w1y, b.w2y))),
                mul(nz, add(b.w1z, b.w2z))));
    const __m256d cx      = sub(mul(ny, pz), mul(nz, py));
    const __m256d cy      = sub(mul(nz, px), mul(nx, pz));
    const __m256d cz      = sub(mul(nx, py), mul(ny, px));
    px                    = add(px, mul(tw, cx));
    py                    = add(py, mul(tw, cy));
    pz                    = add(pz, mul(tw, cz));
    const __m256d v2      = add(add(mul(px, px), mul(py, py)), mul(pz, pz));
    const __m256d sc      = _mm256_sqrt_pd(_mm256_div_pd(u2, v2));
    const __m256d rescale = _mm256_cmp_pd(v2, zero, _CMP_GT_OQ);
    px                    = select(rescale, mul(px, sc), px);
    py                    = select(rescale, mul(py, sc), py);
    pz                    = select(rescale, mul(pz, sc), pz);
    const __m256d carry   = _mm256_cmp_pd(u2, zero, _CMP_GT_OQ);
    ux                    = select(carry, px, ux);
    uy                    = select(carry, py, uy);
    uz                    = select(carry, pz, uz);
  }
  const __m256d vn  = add(add(mul(nx, b.vx), mul(ny, b.vy)), mul(nz, b.vz));
  ux                = add(ux, mul(sub(b.vx, mul(nx, vn)), c.dt));
  uy                = add(uy, mul(sub(b.vy, mul(ny, vn)), c.dt));
  uz                = add(uz, mul(sub(b.vz, mul(nz, vn)), c.dt));
  const __m256d ks  = mul(c.alpha, kn);
  const __m256d mks = _mm256_xor_pd(ks, c.sign);
  __m256d fx = mul(mks, ux), fy = mul(mks, uy), fz = mul(mks, uz);
  const __m256d ft_max = mul(c.mu, fn);
  const __m256d ft2    = add(add(mul(fx, fx), mul(fy, fy)), mul(fz, fz));
  const __m256d slide  = _mm256_cmp_pd(ft2, mul(ft_max, ft_max), _CMP_GT_OQ);
  if (_mm256_movemask_pd(_mm256_and_pd(slide, b.on)) != 0)
  {
    const __m256d sc = _mm256_div_pd(ft_max, _mm256_sqrt_pd(ft2));
    const __m256d sx = mul(fx, sc), sy = mul(fy, sc), sz = mul(fz, sc);
    const __m256d back =
        _mm256_and_pd(_mm256_cmp_pd(ks, zero, _CMP_GT_OQ), _mm256_div_pd(c.m1, ks));
    fx = select(slide, sx, fx);
    fy = select(slide, sy, fy);
    fz = select(slide, sz, fz);
    ux = select(slide, mul(sx, back), ux);
    uy = select(slide, mul(sy, back), uy);
    uz = select(slide, mul(sz, back), uz);
  }
  b.ux = ux;
  b.uy = uy;
  b.uz = uz;
  b.kn = kn;
  b.fn = fn;
  b.fx = fx;
  b.fy = fy;
  b.fz = fz;
}

/// The springs written back, zero where not touching.
template <typename Entry>
MICRO_SIMD_INLINE void store_springs(Entry *e, const PairConstants &c, const PairBlock &b)
{
  __m256d rows[4];
  transpose4(_mm256_and_pd(b.on, b.ux),
             _mm256_and_pd(b.on, b.uy),
             _mm256_and_pd(b.on, b.uz),
             c.zero,
             rows);
  for (int q = 0; q < 4; ++q)
  {
    double *s = std::get<0>(e[q].state).spring.data();
    _mm_storeu_pd(s, _mm256_castpd256_pd128(rows[q]));
    _mm_store_sd(s + 2, _mm256_extractf128_pd(rows[q], 1));
  }
}

/// The contact's force on b, zero where not touching.
MICRO_SIMD_INLINE void contact_force(PairBlock &b)
{
  b.Fx = _mm256_and_pd(b.on, add(mul(b.fn, b.nx), b.fx));
  b.Fy = _mm256_and_pd(b.on, add(mul(b.fn, b.ny), b.fy));
  b.Fz = _mm256_and_pd(b.on, add(mul(b.fn, b.nz), b.fz));
}

/// The extra effect's forces (in fe if Measure) added to the force on b.
template <bool Measure, typename Entry, typename Extra>
MICRO_SIMD_INLINE void
add_extra_force(const Extra &extra, Entry *e, PairBlock &b, double (*fe)[4])
{
  // the pair geometry lane by lane, as Cell::pair_geometry builds it
  const BlockGeometry bg{{b.lx, b.ly, b.lz},
                         b.d,
                         {b.nx, b.ny, b.nz},
                         b.r1,
                         b.r2,
                         b.gap,
                         b.a1,
                         b.a2,
                         {b.w1x, b.w1y, b.w1z},
                         {b.w2x, b.w2y, b.w2z},
                         {b.vx, b.vy, b.vz},
                         b.in_range,
                         _mm256_movemask_pd(b.in_range)};
  __m256d X[3];
  if constexpr (Extra::in_registers)
  {
    extra.block_registers(e, bg, X);
    if constexpr (Measure)
      for (int c = 0; c < 3; ++c)
        _mm256_store_pd(fe[c], X[c]);
  }
  else
  {
    alignas(32) double G[g_columns][4];
    bg.store(G);
    extra.block(e, bg.in_range_bits, G, fe);
    for (int c = 0; c < 3; ++c)
      X[c] = _mm256_load_pd(fe[c]);
  }
  b.Fx = add(b.Fx, X[0]);
  b.Fy = add(b.Fy, X[1]);
  b.Fz = add(b.Fz, X[2]);
}

/// The block's terms of the measured sums, lane by lane in list order: f_c
/// (x) l (fc, the contact's forces), f_X (x) l (fe) and the K terms of the
/// contacts (k = kn: the extra effect has no stiffness), zero elsewhere:
/// coefficient A_i = k n_i^2 (K_ii), B_i = k (n_i^2 + (1 - n_i^2)/2) (K_ij,
/// j != i); the contacts, the loaded pairs and the sum of |f|.
template <bool Active>
MICRO_SIMD_INLINE void measure_block(const PairConstants &c,
                                     const PairBlock &b,
                                     const double (*fc)[4],
                                     const double (*fe)[4],
                                     BlockSums &s)
{
  const __m256d kc  = _mm256_and_pd(b.on, b.kn);
  const __m256d one = _mm256_set1_pd(1.0);
  alignas(32) double cA[3][4], cB[3][4], fm[4];
  const __m256d nn[3] = {b.nx, b.ny, b.nz};
  for (int i = 0; i < 3; ++i)
  {
    const __m256d n2 = mul(nn[i], nn[i]);
    _mm256_store_pd(cA[i], mul(kc, n2));
    _mm256_store_pd(cB[i], mul(kc, add(n2, mul(c.half, sub(one, n2)))));
  }
  _mm256_store_pd(
      fm, _mm256_sqrt_pd(add(add(mul(b.Fx, b.Fx), mul(b.Fy, b.Fy)), mul(b.Fz, b.Fz))));
  s.contacts += static_cast<std::size_t>(__builtin_popcount(_mm256_movemask_pd(b.on)));
  for (int q = 0; q < 4; ++q)
  {
    const __m256d l = b.rl[q]; // (lx, ly, lz, r2 - r1): 4th lane unused
    for (int i = 0; i < 3; ++i)
    {
      s.Sc[i] = add(s.Sc[i], mul(_mm256_broadcast_sd(&fc[i][q]), l));
      if constexpr (Active)
        s.Sx[i] = add(s.Sx[i], mul(_mm256_broadcast_sd(&fe[i][q]), l));
    }
    s.Sk[0] = add(s.Sk[0], stiffness_row<0>(cA, cB, q, l));
    s.Sk[1] = add(s.Sk[1], stiffness_row<1>(cA, cB, q, l));
    s.Sk[2] = add(s.Sk[2], stiffness_row<2>(cA, cB, q, l));
    if (fm[q] > 0.0)
    {
      ++s.loaded;
      s.force_sum += fm[q];
    }
  }
}

/// The forces and torques added to the spheres' wrenches, lane by lane in
/// list order. a: f -= F, t -= a1 t; b: f += F, t -= a2 t (written as +=
/// -(a2 t)), t = n x F.
template <bool Active, typename Entry>
MICRO_SIMD_INLINE void
add_wrenches(const Entry *e, Wrench *wr, const PairConstants &c, const PairBlock &b)
{
  const __m256d tx = sub(mul(b.ny, b.Fz), mul(b.nz, b.Fy));
  const __m256d ty = sub(mul(b.nz, b.Fx), mul(b.nx, b.Fz));
  const __m256d tz = sub(mul(b.nx, b.Fy), mul(b.ny, b.Fx));
  __m256d ra[4], rb[4];
  __m128d ra2[4], rb2[4];
  // torques of the pairs the scalar loop evaluates: in range with an extra
  // effect (the round-off torque n x f of a central bridge force at a
  // distance is not zero), else touching
  const __m256d tm = Active ? b.in_range : b.on;
  transpose4(b.Fx, b.Fy, b.Fz, _mm256_and_pd(tm, mul(b.a1, tx)), ra);
  pairs2(_mm256_and_pd(tm, mul(b.a1, ty)), _mm256_and_pd(tm, mul(b.a1, tz)), ra2);
  transpose4(
      b.Fx, b.Fy, b.Fz, _mm256_xor_pd(_mm256_and_pd(tm, mul(b.a2, tx)), c.sign), rb);
  pairs2(_mm256_xor_pd(_mm256_and_pd(tm, mul(b.a2, ty)), c.sign),
         _mm256_xor_pd(_mm256_and_pd(tm, mul(b.a2, tz)), c.sign),
         rb2);
  for (int q = 0; q < 4; ++q)
  {
    double *fa = wr[e[q].i].f.data();
    double *ta = wr[e[q].i].t.data() + 1;
    _mm256_storeu_pd(fa, sub(_mm256_loadu_pd(fa), ra[q]));
    _mm_storeu_pd(ta, _mm_sub_pd(_mm_loadu_pd(ta), ra2[q]));
    double *fb = wr[e[q].j].f.data();
    double *tb = wr[e[q].j].t.data() + 1;
    _mm256_storeu_pd(fb, add(_mm256_loadu_pd(fb), rb[q]));
    _mm_storeu_pd(tb, _mm_add_pd(_mm_loadu_pd(tb), rb2[q]));
  }
}

/// The measured sums written to *sums.
MICRO_SIMD_INLINE void store_sums(const BlockSums &s, PairSums *sums)
{
  for (int i = 0; i < 3; ++i)
  {
    _mm256_store_pd(sums->stress[0][i], s.Sc[i]);
    _mm256_store_pd(sums->stress[1][i], s.Sx[i]);
    _mm256_store_pd(sums->stiffness[i], s.Sk[i]);
  }
  sums->contacts  = s.contacts;
  sums->loaded    = s.loaded;
  sums->force_sum = s.force_sum;
}
#undef MICRO_SIMD_INLINE
} // namespace detail

/// Evaluate LinearContact on pairs [0, m) of `pairs` with m the largest
/// multiple of 4 below `n` (at least one pair is left to the scalar loop, so
/// the 4-double read of a pair's spring never leaves the array). Updates the
/// springs and adds forces and torques into `in.wrench`, exactly as the scalar
/// loop would. Returns m. Call only if supported().
///
/// Extra (active = true): the scene is PairModel<LinearContact, X> with one
/// more effect X (the wet scene: X = PendularBridge): extra.block(e, in_range,
/// G, fe) gets each block's lane geometry G (GeometryColumn; the same numbers
/// as the scalar loop's PairGeometry) and the in-range lanes, and returns X's
/// forces in fe (zero, with X's state reset, out of range: LaneEffect, or a
/// vectorised equivalent named by ExtraFor<X>; one with in_registers gets
/// the geometry as a BlockGeometry of registers through
/// extra.block_registers(e, g, X) instead and stores it only if it needs it);
/// they are added to the contact forces as Cell::scalar_pair_forces does (contact + X).
/// Without Extra, blocks of 4 pairs of which none touches only reset the springs; with
/// it, blocks of which none is in range.
///
/// Measure (a servo step, Cell::step_impl<true, false>): also the sums of
/// PairSums into *sums (from zero), lane by lane in list order with the
/// scalar loop's operations (f_E l_j per effect, the K_ij term of a contact
/// ((k n_i^2 or k (n_i^2 + (1 - n_i^2)/2)) l_j) l_j, |f| = sqrt of the sum
/// of squares in x, y, z order), so they are bit for bit the scalar loop's.
/// Rows of 4 in registers: row i of a sum gets f_i l (a broadcast times the
/// branch row), so no transposes are needed.
// Mirrors the scalar pair loop Cell::scalar_pair_forces (micro/cell_impl.h:
// pair_geometry, the reset out of range, add_pair_wrench, measure_pair) and
// LinearContact::apply (micro/contact.h); checked bit for bit by the ContactKernel tests
// of tests/unit/micro_dem_simd_kernels.cc (SameAsScalarLoop*, ServoSteps*, Wet*).
template <bool Measure = false, typename Entry, typename Extra = NoExtra>
__attribute__((target("avx2"), noinline)) std::size_t
pair_forces(Entry *pairs,
            std::size_t n,
            const PairInput &in,
            const Extra &extra = {},
            PairSums *sums     = nullptr)
{
  using namespace detail;
  static_assert(sizeof(Sphere) == 12 * sizeof(double) && sizeof(Wrench) == 48,
                "the kernel reads Sphere as 3 rows of 4 doubles");
  static_assert(std::is_same_v<std::tuple_element_t<0, decltype(Entry::state)>,
                               LinearContact::State> &&
                    std::tuple_size_v<decltype(Entry::state)> == (Extra::active ? 2 : 1),
                "the kernel evaluates LinearContact alone, or with one extra effect");
  const PairConstants c = pair_constants(in);
  BlockSums s;
  for (int i = 0; i < 3; ++i)
    s.Sc[i] = s.Sx[i] = s.Sk[i] = c.zero;

  const std::size_t m = n == 0 ? 0 : ((n - 1) / 4) * 4;
  for (std::size_t k = 0; k < m; k += 4)
  {
    Entry *const e = pairs + k;
    PairBlock b;
    load_block(e, in, b);
    block_geometry(c, b);
    if (_mm256_movemask_pd(Extra::active ? b.in_range : b.on) == 0)
    {
      reset_block<Extra::active>(e);
      continue;
    }
    contact_velocity(c, b);
    linear_contact(c, b);
    store_springs(e, c, b);
    contact_force(b);
    alignas(32) double fc[3][4], fe[3][4] = {};
    if constexpr (Measure)
    {
      _mm256_store_pd(fc[0], b.Fx);
      _mm256_store_pd(fc[1], b.Fy);
      _mm256_store_pd(fc[2], b.Fz);
    }
    if constexpr (Extra::active)
      add_extra_force<Measure>(extra, e, b, fe);
    if constexpr (Measure)
      measure_block<Extra::active>(c, b, fc, fe, s);
    add_wrenches<Extra::active>(e, in.wrench, c, b);
  }
  if constexpr (Measure)
    store_sums(s, sums);
  (void)sums;
  return m;
}

/// One unmeasured step of the integration of Cell::integrate for the spheres
/// [0, n - 1) (the last is left to the scalar loop, so 4-double reads stay in
/// the arrays): local damping, leapfrog update of v, w and x, displacement
/// since the build. Each sphere is one register row (x, y, z, -); the same
/// scalar operations in the same order as the cell's loop. Call only if
/// supported().
// Mirrors the scalar integration loop of Cell::integrate (micro/cell_impl.h,
// "The integration loop") and LocalDamping::apply (micro/damping.h); checked
// bit for bit by the ContactKernel tests of tests/unit/micro_dem_simd_kernels.cc
// (positions, velocities and spins after every run).
template <bool Measure = false>
__attribute__((target("avx2"), noinline)) IntegrateResult
integrate(std::size_t n, const IntegrateInput &in)
{
  using namespace detail;
  IntegrateResult res;
  res.done          = n == 0 ? 0 : n - 1;
  res.bad           = res.done;
  const __m256d dt  = _mm256_set1_pd(in.dt);
  const __m256d hdt = _mm256_set1_pd(0.5 * in.dt);
  const __m256d c   = _mm256_set1_pd(in.damping);
  const __m256d abs = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7fffffffffffffffLL));
  // columns of L and F_rel, 4th component 0
  const __m256d L0 = column(in.L, 0), L1 = column(in.L, 1), L2 = column(in.L, 2);
  const __m256d F0 = column(in.F_rel, 0), F1 = column(in.F_rel, 1),
                F2 = column(in.F_rel, 2);
  double disp2     = 0.0;
  for (std::size_t i = 0; i < res.done; ++i)
  {
    Sphere &s           = in.spheres[i];
    const __m256d X     = _mm256_loadu_pd(s.x.data());
    const __m256d V     = _mm256_loadu_pd(s.v.data());
    const __m256d W     = _mm256_loadu_pd(s.w.data());
    __m256d f           = _mm256_loadu_pd(in.wrench[i].f.data());
    __m256d t           = _mm256_loadu_pd(in.wrench[i].t.data());
    const __m256d im    = _mm256_permute4x64_pd(V, 0xff);
    const __m256d ii    = _mm256_permute4x64_pd(W, 0xff);
    const __m256d v_mid = add(V, mul(mul(hdt, im), f));
    const __m256d w_mid = add(W, mul(mul(hdt, ii), t));
    if constexpr (Measure)
    {
      // |f|, and 0.5 m |v_mid|^2 + 0.5 I |w_mid|^2, as the scalar loop
      res.resultant_sum += std::sqrt(sum3(mul(f, f)));
      res.kinetic += 0.5 * (1.0 / s.inv_mass) * sum3(mul(v_mid, v_mid)) +
                     0.5 / s.inv_inertia * sum3(mul(w_mid, w_mid));
    }
    // LocalDamping::apply: f -= c |f| sign(v)
    f                = sub(f, mul(mul(c, _mm256_and_pd(abs, f)), sign_of(v_mid)));
    t                = sub(t, mul(mul(c, _mm256_and_pd(abs, t)), sign_of(w_mid)));
    const __m256d Vn = _mm256_blend_pd(add(V, mul(mul(dt, im), f)), V, 0x8);
    const __m256d Wn = _mm256_blend_pd(add(W, mul(mul(dt, ii), t)), W, 0x8);
    const __m256d x0 = _mm256_permute4x64_pd(X, 0x00);
    const __m256d x1 = _mm256_permute4x64_pd(X, 0x55);
    const __m256d x2 = _mm256_permute4x64_pd(X, 0xaa);
    const __m256d Y  = _mm256_blend_pd(
        add(X, mul(dt, add(add(add(Vn, mul(L0, x0)), mul(L1, x1)), mul(L2, x2)))),
        X,
        0x8);
    _mm256_storeu_pd(s.v.data(), Vn);
    _mm256_storeu_pd(s.w.data(), Wn);
    _mm256_storeu_pd(s.x.data(), Y);
    const __m256d R  = _mm256_loadu_pd(in.x_build[i].data());
    const __m256d e  = sub(Y,
                          add(add(mul(F0, _mm256_permute4x64_pd(R, 0x00)),
                                  mul(F1, _mm256_permute4x64_pd(R, 0x55))),
                              mul(F2, _mm256_permute4x64_pd(R, 0xaa))));
    const double d2s = sum3(mul(e, e));
    if (!(d2s <= 1e300))
      res.bad = i;
    disp2 = std::max(disp2, d2s);
  }
  res.disp2_max = disp2;
  return res;
}
#else
template <bool Measure = false, typename Entry, typename Extra = NoExtra>
std::size_t pair_forces(
    Entry *, std::size_t, const PairInput &, const Extra & = {}, PairSums * = nullptr)
{
  return 0;
}
template <bool Measure = false>
IntegrateResult integrate(std::size_t, const IntegrateInput &)
{
  return {};
}
#endif

} // namespace simd
} // namespace micro
