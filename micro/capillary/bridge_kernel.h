// The wet scene's bridges in the vectorised contact kernel
// (simd::pair_forces with an extra effect, micro/simd_kernels.h): four pairs
// at a time with AVX2 for the table model on the common path (a bridge that
// exists and holds), lane by lane with PendularBridge::apply for the rest
// (formation, rupture, out of range, the exact and approx models).
//
// Bit for bit PendularBridge::apply: the same scalar operations of
// BridgeTable::force_on_curve and PendularBridge::attraction in the same order
// per lane, no fused multiply-add (compiled for "avx2" without "fma"), and the
// same zero where the scalar code returns early.
// tests/unit/micro_dem_simd_kernels.cc checks it against the scalar loop
// (ContactKernel.WetSceneSameAsScalarLoop, WetServoStepsSameAsScalarLoop,
// WetServoOnContactStressSameAsScalarLoop).
#pragma once

#include "micro/capillary/pendular_bridge.h"
#include "micro/simd_kernels.h"

#include <cstdint>
#include <tuple>

namespace micro
{
namespace capillary
{
struct BridgeLanes : simd::LaneEffect<PendularBridge>
{
  static constexpr bool in_registers = true;

#if MICRO_SIMD_AVX2
  /// The forces of PendularBridge on the 4 pairs of a kernel block (as
  /// simd::LaneEffect::block) from the block's geometry in registers: X's
  /// force on lane q into lane q of fe[0..2] (zero, with the state reset, out
  /// of range). The lanes of the common path are found with vector compares
  /// and evaluated in registers (table_lanes); the geometry is stored for
  /// scalar code only on blocks with a lane off it.
  /// Mirrors PendularBridge::apply (micro/capillary/pendular_bridge.h) per
  /// lane; checked bit for bit by ContactKernel.WetSceneSameAsScalarLoop
  /// (tests/unit/micro_dem_simd_kernels.cc).
  template <typename Entry>
  __attribute__((target("avx2"), always_inline)) void
  block_registers(Entry *e, const simd::BlockGeometry &g, __m256d fe[3]) const
  {
    using namespace simd::detail;
    const PendularBridge::Params &p = *params;
    const __m256d zero              = _mm256_setzero_pd();
    alignas(32) double G[simd::g_columns][4], f[3][4];
    if (p.model != BridgeModel::table)
    {
      for (int k = 0; k < 3; ++k)
        _mm256_store_pd(f[k], zero);
      g.store(G);
      simd::LaneEffect<PendularBridge>::block(e, g.in_range_bits, G, f);
      for (int k = 0; k < 3; ++k)
        fe[k] = _mm256_load_pd(f[k]);
      return;
    }
    // common path (vec): in range, the bridge exists and holds (!(gap >
    // D_rupt)); zero force and no change: in range without a bridge and
    // apart; out of range: the state reset; the rest (formation, rupture)
    // lane by lane with PendularBridge::apply
    const PendularBridge::State *s[4];
    int exists = 0;
    for (int q = 0; q < 4; ++q)
    {
      s[q] = &std::get<1>(e[q].state);
      exists |= int(s[q]->exists) << q;
    }
    const __m256d rupt_m = _mm256_setr_pd(
        s[0]->rupture_gap, s[1]->rupture_gap, s[2]->rupture_gap, s[3]->rupture_gap);
    const int in     = g.in_range_bits;
    const int holds  = ~_mm256_movemask_pd(_mm256_cmp_pd(g.gap, rupt_m, _CMP_GT_OQ));
    const int apart  = _mm256_movemask_pd(_mm256_cmp_pd(g.gap, zero, _CMP_GT_OQ));
    const int vec    = in & exists & holds;
    const int scalar = in & ~vec & ~(~exists & apart);
    // out of range: the state reset, a no-op without a bridge (a State
    // without one is State{}), so only lanes with one branch (rare: a bridge
    // breaks before its pair leaves the range)
    const int reset = ~in & exists & 0xf;
    if (reset != 0)
      for (int q = 0; q < 4; ++q)
        if ((reset >> q) & 1)
          std::get<1>(e[q].state) = PendularBridge::State{};
    for (int k = 0; k < 3; ++k)
      fe[k] = zero;
    if (scalar != 0)
    {
      for (int k = 0; k < 3; ++k)
        _mm256_store_pd(f[k], zero);
      g.store(G);
      for (int q = 0; q < 4; ++q)
        if ((scalar >> q) & 1)
          lane(e[q], true, G, q, f);
      for (int k = 0; k < 3; ++k)
        fe[k] = _mm256_load_pd(f[k]);
    }
    if (vec != 0) // after the scalar lanes: form() may grow the curve cache
      table_lanes(e, vec, g, fe);
  }

 private:
  // attraction() of the table model and force = 0 - A n on the lanes of
  // `vec` into fe (the other lanes of fe kept). Mirrors
  // PendularBridge::attraction (micro/capillary/pendular_bridge.h) and
  // BridgeTable::force_on_curve (micro/capillary/bridge_table.h), four lanes
  // at a time; checked bit for bit by ContactKernel.WetSceneSameAsScalarLoop
  // (tests/unit/micro_dem_simd_kernels.cc).
  template <typename Entry>
  __attribute__((target("avx2"), always_inline)) void
  table_lanes(Entry *e, int vec, const simd::BlockGeometry &g, __m256d fe[3]) const
  {
    using namespace simd::detail;
    const PendularBridge::Params &p = *params;
    const TableCurveCache &c        = *p.curves;
    const int nw                    = p.table->gap_nodes();
    const double *cv[4];
    alignas(32) double rupt[4];
    for (int q = 0; q < 4; ++q)
    {
      // lanes off the path read a valid curve and give unused numbers: their
      // state's own, or State{}'s 0 (the cache holds at least one curve)
      const std::uint32_t k = std::get<1>(e[q].state).curve;
      cv[q]                 = c.curve(k);
      rupt[q]               = c.rupture_gap(k);
    }
    const __m256d zero = _mm256_setzero_pd();
    const __m256d one  = _mm256_set1_pd(1.0);
    const __m256d r1 = g.r1, r2 = g.r2;
    const __m256d gap = g.gap;
    // rmin = r1 < r2 ? r1 : r2
    const __m256d rmin = select(_mm256_cmp_pd(r1, r2, _CMP_LT_OQ), r1, r2);
    // BridgeTable::force_on_curve(curve, D*_rupt, gap / rmin)
    const __m256d gs     = _mm256_div_pd(gap, rmin);
    const __m256d R      = _mm256_load_pd(rupt);
    const __m256d beyond = _mm256_cmp_pd(gs, R, _CMP_GT_OQ);
    const __m256d gp     = _mm256_and_pd(_mm256_cmp_pd(gs, zero, _CMP_GT_OQ), gs);
    const __m256d w      = mul(_mm256_sqrt_pd(sub(one, _mm256_div_pd(gp, R))),
                          _mm256_set1_pd(double(nw - 1)));
    __m128i si4          = _mm_sub_epi32(_mm256_cvttpd_epi32(w), _mm_set1_epi32(1));
    si4 = _mm_min_epi32(_mm_max_epi32(si4, _mm_setzero_si128()), _mm_set1_epi32(nw - 4));
    const __m256d t = sub(w, _mm256_cvtepi32_pd(si4));
    const __m256d a = sub(t, one), b = sub(t, _mm256_set1_pd(2.0)),
                  cc = sub(t, _mm256_set1_pd(3.0));
    alignas(16) int si[4];
    _mm_store_si128(reinterpret_cast<__m128i *>(si), si4);
    __m256d v0, v1, v2, v3;
    {
      __m256d rows[4];
      for (int q = 0; q < 4; ++q)
        rows[q] = _mm256_loadu_pd(cv[q] + si[q]);
      __m256d cols[4];
      transpose4(rows[0], rows[1], rows[2], rows[3], cols);
      v0 = cols[0];
      v1 = cols[1];
      v2 = cols[2];
      v3 = cols[3];
    }
    const __m256d sixth = _mm256_set1_pd(1.0 / 6);
    const __m256d half  = _mm256_set1_pd(0.5);
    const __m256d X0 =
        mul(mul(mul(_mm256_xor_pd(a, _mm256_set1_pd(-0.0)), b), cc), sixth);
    const __m256d X1 = mul(mul(mul(t, b), cc), half);
    const __m256d X2 = mul(mul(mul(t, a), cc), half);
    const __m256d X3 = mul(mul(mul(t, a), b), sixth);
    const __m256d F  = _mm256_andnot_pd(
        beyond, add(sub(add(mul(X0, v0), mul(X1, v1)), mul(X2, v2)), mul(X3, v3)));
    // PendularBridge::attraction: 2 pi gamma rmin F*
    const __m256d A =
        mul(mul(_mm256_set1_pd(6.283185307179586 * p.surface_tension), rmin), F);
    // force -= A n, from a zero force
    const __m256d m = lane_mask(vec);
    for (int k = 0; k < 3; ++k)
      fe[k] = select(m, sub(zero, mul(A, g.normal[k])), fe[k]);
  }
#endif
};
} // namespace capillary

namespace simd
{
template <>
struct ExtraFor<capillary::PendularBridge>
{
  using type = capillary::BridgeLanes;
};
} // namespace simd
} // namespace micro
