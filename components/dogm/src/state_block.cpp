#include "state_block.hpp"

#include <cstdint>
#include <cstring>

#include "cell_kernels.hpp"

#if defined(__GNUC__) && defined(__x86_64__) && !defined(__SANITIZE_THREAD__)
#define RDOGM_STATE_AVX2 1
#include <immintrin.h>
#endif

namespace rdogm::dogm::block {

void gather(const StateParams& p, const MeasurementGrid& meas, std::size_t k0, int n,
            const float* det_p_moving, const DetectionSet& dets, const CellGrid& grid, Scratch& s) {
  const float* pu = grid.p_unknown.data();
  const float* pf = grid.p_free.data();
  const float* ps = grid.p_static.data();
  const float* pd = grid.p_dynamic.data();
  for (int i = 0; i < n; ++i) {
    const std::size_t k = k0 + static_cast<std::size_t>(i);
    const std::int32_t c = meas.cell[k];
    const int det = meas.det[k];
    const float f_ism = meas.f_ism[k];
    s.f[i] = f_ism >= 0.0f ? f_ism : kernel::fd(meas.dist_m[k], p.sigma_d_m);  // eqs. 5-6
    s.pm[i] = det >= 0 ? det_p_moving[det] : 0.0;
    s.r[i] = det >= 0 && p.rcs_weighting ? dets.rcs_norm[static_cast<std::size_t>(det)] : 1.0;
    s.pu[i] = pu[c];
    s.pf[i] = pf[c];
    s.ps[i] = ps[c];
    s.pd[i] = pd[c];
  }
}

namespace {

void massesScalar(const StateParams& p, MeasurementGrid& meas, std::size_t k0, int from, int n,
                  const Scratch& s) {
  for (int i = from; i < n; ++i) {
    const std::size_t k = k0 + static_cast<std::size_t>(i);
    float m[4];
    kernel::massesOf(s.f[i], meas.cls[k], s.pm[i], s.r[i], s.ps[i], s.pd[i], meas.weight[k],
                     p.free_mass_max, m);
    meas.m_u[k] = m[kU];
    meas.m_f[k] = m[kF];
    meas.m_s[k] = m[kS];
    meas.m_d[k] = m[kD];
  }
}

void combineScalar(const MeasurementGrid& meas, std::size_t k0, int from, int n, Scratch& s,
                   double min_p, double conflict_to_unknown, double free_to_dynamic) {
  for (int i = from; i < n; ++i) {
    const std::size_t k = k0 + static_cast<std::size_t>(i);
    const State4 prior = {s.pu[i], s.pf[i], s.ps[i], s.pd[i]};
    const State4 m = {meas.m_u[k], meas.m_f[k], meas.m_s[k], meas.m_d[k]};
    const State4 o = kernel::combine(prior, m, min_p, conflict_to_unknown, free_to_dynamic);
    s.pu[i] = static_cast<float>(o[kU]);
    s.pf[i] = static_cast<float>(o[kF]);
    s.ps[i] = static_cast<float>(o[kS]);
    s.pd[i] = static_cast<float>(o[kD]);
  }
}

#if defined(RDOGM_STATE_AVX2)
// The scalar kernels step by step (cell_kernels.hpp: cellVectorF, blendRcs, toMass, massesOf and
// combine); a branch is a select between values computed as the scalar code computes them, and
// std::max(0.0, x) is max_pd(x, 0) (the same value for NaN and -0 as well).
#define RDOGM_AVX2 __attribute__((target("avx2")))

RDOGM_AVX2 inline __m256d sel(__m256d mask, __m256d a, __m256d b) {
  return _mm256_blendv_pd(b, a, mask);  // mask ? a : b
}
RDOGM_AVX2 inline __m256d load4f(const float* p) { return _mm256_cvtps_pd(_mm_loadu_ps(p)); }
RDOGM_AVX2 inline void store4f(float* p, __m256d v) { _mm_storeu_ps(p, _mm256_cvtpd_ps(v)); }

RDOGM_AVX2 int massesAvx2(const StateParams& p, MeasurementGrid& meas, std::size_t k0, int n,
                          const Scratch& s) {
  const __m256d one = _mm256_set1_pd(1.0), zero = _mm256_setzero_pd();
  const __m256d half = _mm256_set1_pd(0.5), two = _mm256_set1_pd(2.0);
  const __m256d fmm = _mm256_set1_pd(p.free_mass_max);
  const __m256i k_free = _mm256_set1_epi64x(static_cast<long long>(MeasClass::kFree));
  const __m256i k_occ = _mm256_set1_epi64x(static_cast<long long>(MeasClass::kOccupied));
  const auto* cls = reinterpret_cast<const std::uint8_t*>(meas.cls.data()) + k0;
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    const std::size_t k = k0 + static_cast<std::size_t>(i);
    const __m256d f = _mm256_load_pd(s.f + i), pm = _mm256_load_pd(s.pm + i);
    const __m256d r = _mm256_load_pd(s.r + i);
    const __m256d ps = load4f(s.ps + i), pd = load4f(s.pd + i);
    const __m256d w = load4f(meas.weight.data() + k);
    std::int32_t c4;
    std::memcpy(&c4, cls + i, 4);
    const __m256i cl = _mm256_cvtepu8_epi64(_mm_cvtsi32_si128(c4));
    const __m256d is_free = _mm256_castsi256_pd(_mm256_cmpeq_epi64(cl, k_free));
    const __m256d is_occ = _mm256_castsi256_pd(_mm256_cmpeq_epi64(cl, k_occ));
    // cellVectorF
    const __m256d omf = _mm256_sub_pd(one, f);
    const __m256d f_pm = _mm256_mul_pd(f, pm);
    const __m256d f_still = _mm256_mul_pd(f, _mm256_sub_pd(one, pm));
    const __m256d p_dyn = _mm256_add_pd(f_pm, _mm256_mul_pd(omf, pd));        // eq. 8
    const __m256d p_static = _mm256_add_pd(f_still, _mm256_mul_pd(omf, ps));  // eq. 9
    const __m256d occ_u = _mm256_max_pd(_mm256_sub_pd(_mm256_sub_pd(one, p_static), p_dyn), zero);
    const __m256d v0 = sel(is_free, _mm256_sub_pd(one, omf), sel(is_occ, occ_u, omf));
    const __m256d v1 = sel(is_free, omf, zero);
    const __m256d v2 = sel(is_free, zero, sel(is_occ, p_static, f_still));
    const __m256d v3 = sel(is_free, zero, sel(is_occ, p_dyn, f_pm));
    // blendRcs (eq. 12)
    const __m256d rest = _mm256_mul_pd(_mm256_sub_pd(one, r), half);
    const __m256d q0 = _mm256_add_pd(_mm256_mul_pd(r, v0), rest);
    const __m256d q1 = _mm256_add_pd(_mm256_mul_pd(r, v1), rest);
    const __m256d q2 = _mm256_add_pd(_mm256_mul_pd(r, v2), rest);
    const __m256d q3 = _mm256_add_pd(_mm256_mul_pd(r, v3), rest);
    // toMass
    const __m256d rr =
        _mm256_sub_pd(two, _mm256_add_pd(_mm256_add_pd(_mm256_add_pd(q0, q1), q2), q3));
    const __m256d off = _mm256_mul_pd(half, _mm256_sub_pd(one, rr));
    __m256d mf = _mm256_max_pd(_mm256_sub_pd(q1, off), zero);
    const __m256d ms = _mm256_max_pd(_mm256_sub_pd(q2, off), zero);
    const __m256d md = _mm256_max_pd(_mm256_sub_pd(q3, off), zero);
    __m256d mu = _mm256_max_pd(_mm256_sub_pd(_mm256_sub_pd(_mm256_sub_pd(one, mf), ms), md), zero);
    // free-evidence bound
    const __m256d has_f = _mm256_cmp_pd(mf, zero, _CMP_GT_OQ);
    const __m256d fm = _mm256_mul_pd(_mm256_mul_pd(mf, fmm), w);
    mu = sel(has_f, _mm256_add_pd(mu, _mm256_sub_pd(mf, fm)), mu);
    mf = sel(has_f, fm, mf);
    store4f(meas.m_u.data() + k, mu);
    store4f(meas.m_f.data() + k, mf);
    store4f(meas.m_s.data() + k, ms);
    store4f(meas.m_d.data() + k, md);
  }
  return i;
}

RDOGM_AVX2 int combineAvx2(const MeasurementGrid& meas, std::size_t k0, int n, Scratch& s,
                           double min_p, double conflict_to_unknown, double free_to_dynamic) {
  const __m256d one = _mm256_set1_pd(1.0), zero = _mm256_setzero_pd();
  const __m256d tiny = _mm256_set1_pd(1e-9), ctu = _mm256_set1_pd(conflict_to_unknown);
  const __m256d floor = _mm256_set1_pd(min_p), ftd = _mm256_set1_pd(free_to_dynamic);
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    const std::size_t k = k0 + static_cast<std::size_t>(i);
    const __m256d pu = load4f(s.pu + i), pf = load4f(s.pf + i);
    const __m256d ps = load4f(s.ps + i), pd = load4f(s.pd + i);
    const __m256d mu = load4f(meas.m_u.data() + k), mf = load4f(meas.m_f.data() + k);
    const __m256d ms = load4f(meas.m_s.data() + k), md = load4f(meas.m_d.data() + k);
    __m256d of = _mm256_add_pd(_mm256_mul_pd(pf, _mm256_add_pd(mf, mu)), _mm256_mul_pd(pu, mf));
    __m256d os = _mm256_add_pd(_mm256_mul_pd(ps, _mm256_add_pd(ms, mu)), _mm256_mul_pd(pu, ms));
    __m256d od = _mm256_add_pd(
        _mm256_add_pd(_mm256_mul_pd(pd, _mm256_add_pd(md, mu)), _mm256_mul_pd(pu, md)),
        _mm256_mul_pd(_mm256_mul_pd(ftd, pf), md));
    __m256d ou = _mm256_mul_pd(pu, mu);
    const __m256d kept = _mm256_add_pd(_mm256_add_pd(_mm256_add_pd(ou, of), os), od);
    const __m256d conflict = _mm256_sub_pd(one, kept);
    const __m256d c1 = _mm256_cmp_pd(conflict, zero, _CMP_GT_OQ);
    const __m256d to_u =
        sel(_mm256_cmp_pd(kept, tiny, _CMP_GT_OQ), _mm256_mul_pd(ctu, conflict), conflict);
    ou = sel(c1, _mm256_add_pd(ou, to_u), ou);
    const __m256d rest = _mm256_sub_pd(conflict, to_u);
    const __m256d c2 = _mm256_and_pd(c1, _mm256_cmp_pd(rest, zero, _CMP_GT_OQ));
    const __m256d g = _mm256_add_pd(one, _mm256_div_pd(rest, kept));
    ou = sel(c2, _mm256_add_pd(_mm256_mul_pd(_mm256_sub_pd(ou, to_u), g), to_u), ou);
    of = sel(c2, _mm256_mul_pd(of, g), of);
    os = sel(c2, _mm256_mul_pd(os, g), os);
    od = sel(c2, _mm256_mul_pd(od, g), od);
    ou = sel(_mm256_cmp_pd(ou, floor, _CMP_LT_OQ), floor, ou);
    of = sel(_mm256_cmp_pd(of, floor, _CMP_LT_OQ), floor, of);
    os = sel(_mm256_cmp_pd(os, floor, _CMP_LT_OQ), floor, os);
    od = sel(_mm256_cmp_pd(od, floor, _CMP_LT_OQ), floor, od);
    const __m256d s2 =
        _mm256_add_pd(_mm256_add_pd(_mm256_add_pd(_mm256_add_pd(zero, ou), of), os), od);
    const __m256d inv = _mm256_div_pd(one, s2);
    store4f(s.pu + i, _mm256_mul_pd(ou, inv));
    store4f(s.pf + i, _mm256_mul_pd(of, inv));
    store4f(s.ps + i, _mm256_mul_pd(os, inv));
    store4f(s.pd + i, _mm256_mul_pd(od, inv));
  }
  return i;
}

bool haveAvx2() {
  static const bool yes = __builtin_cpu_supports("avx2");
  return yes;
}
#endif

}  // namespace

void masses(const StateParams& p, MeasurementGrid& meas, std::size_t k0, int n, const Scratch& s) {
  int done = 0;
#if defined(RDOGM_STATE_AVX2)
  if (haveAvx2()) done = massesAvx2(p, meas, k0, n, s);
#endif
  massesScalar(p, meas, k0, done, n, s);
}

void combine(const MeasurementGrid& meas, std::size_t k0, int n, Scratch& s, double min_p,
             double conflict_to_unknown, double free_to_dynamic) {
  int done = 0;
#if defined(RDOGM_STATE_AVX2)
  if (haveAvx2()) done = combineAvx2(meas, k0, n, s, min_p, conflict_to_unknown, free_to_dynamic);
#endif
  combineScalar(meas, k0, done, n, s, min_p, conflict_to_unknown, free_to_dynamic);
}

}  // namespace rdogm::dogm::block
