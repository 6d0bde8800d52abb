// Eigen 3.4's JacobiSVD<Matrix3d> (ComputeFullU | ComputeFullV) in the four lanes of AVX2
// registers. Each step below names the Eigen code it replays; the operations are the same, in
// the same order, on the same values, so each lane's results are Eigen's to the bit. A lane
// whose 2 x 2 block needs no rotation keeps its values (blend), and the sweeps go on until no
// lane rotates: a lane that has converged sees the same state again and rotates nothing, as its
// own loop would have stopped. This file is compiled with -mavx2 (not -mfma: a fused
// multiply-add would round differently) and called only where the CPU has AVX2.
#include <immintrin.h>

#include <cfloat>
#include <cmath>
#include <utility>

#include "svd3_lanes.h"

namespace acslam {
namespace {

using V4 = __m256d;

inline V4 set1(double x) { return _mm256_set1_pd(x); }
inline V4 vabs(V4 x) { return _mm256_andnot_pd(_mm256_set1_pd(-0.0), x); }
inline V4 neg(V4 x) { return _mm256_xor_pd(_mm256_set1_pd(-0.0), x); }
// std::max(a, b) (Eigen's numext::maxi) for numbers: a unless a < b
inline V4 maxi(V4 a, V4 b) { return _mm256_max_pd(b, a); }
// m ? a : b
inline V4 sel(V4 m, V4 a, V4 b) { return _mm256_blendv_pd(b, a, m); }
inline V4 gt(V4 a, V4 b) { return _mm256_cmp_pd(a, b, _CMP_GT_OQ); }
inline V4 lt(V4 a, V4 b) { return _mm256_cmp_pd(a, b, _CMP_LT_OQ); }
inline V4 eq(V4 a, V4 b) { return _mm256_cmp_pd(a, b, _CMP_EQ_OQ); }
inline V4 add(V4 a, V4 b) { return _mm256_add_pd(a, b); }
inline V4 sub(V4 a, V4 b) { return _mm256_sub_pd(a, b); }
inline V4 mul(V4 a, V4 b) { return _mm256_mul_pd(a, b); }
inline V4 div(V4 a, V4 b) { return _mm256_div_pd(a, b); }

// apply_rotation_in_the_plane(x, y, (c, s)): x' = c x + s y, y' = -s x + c y (real scalars),
// in the lanes of `m` only
inline void rotate(V4 m, V4 c, V4 s, V4* x, V4* y) {
  const V4 xi = *x, yi = *y;
  *x = sel(m, add(mul(c, xi), mul(s, yi)), xi);
  *y = sel(m, add(mul(neg(s), xi), mul(c, yi)), yi);
}

}  // namespace

void svd3Lanes(const Eigen::Matrix3d* in, int n, const bool* finite, Svd3* out) {
  // W(r, c) = w[3 c + r], column-major as Eigen's; unused or non-finite lanes hold the identity
  double buf[4][9];
  for (int l = 0; l < 4; ++l)
    for (int k = 0; k < 9; ++k) buf[l][k] = (l < n && finite[l]) ? in[l].data()[k] : (k % 4 == 0 ? 1.0 : 0.0);
  V4 w[9], u[9], v[9];
  for (int k = 0; k < 9; ++k) {
    w[k] = _mm256_set_pd(buf[3][k], buf[2][k], buf[1][k], buf[0][k]);
    u[k] = v[k] = set1(k % 4 == 0 ? 1.0 : 0.0);  // setIdentity
  }
  // scale = matrix.cwiseAbs().maxCoeff() (finite here); 0 -> 1
  V4 scale = vabs(w[0]);
  for (int k = 1; k < 9; ++k) scale = _mm256_max_pd(scale, vabs(w[k]));
  scale = sel(eq(scale, _mm256_setzero_pd()), set1(1.0), scale);
  for (int k = 0; k < 9; ++k) w[k] = div(w[k], scale);  // m_workMatrix = matrix / scale
  const V4 precision = set1(2.0 * DBL_EPSILON), consider_as_zero = set1(DBL_MIN);
  const V4 one = set1(1.0), zero = _mm256_setzero_pd();
  // maxDiagEntry = m_workMatrix.cwiseAbs().diagonal().maxCoeff()
  V4 max_diag = _mm256_max_pd(_mm256_max_pd(vabs(w[0]), vabs(w[4])), vabs(w[8]));
  auto W = [&w](int r, int c) -> V4& { return w[3 * c + r]; };
  auto U = [&u](int r, int c) -> V4& { return u[3 * c + r]; };
  auto Vm = [&v](int r, int c) -> V4& { return v[3 * c + r]; };
  bool finished = false;
  while (!finished) {
    finished = true;
    for (int p = 1; p < 3; ++p)
      for (int q = 0; q < p; ++q) {
        // threshold = maxi(considerAsZero, precision * maxDiagEntry)
        const V4 threshold = maxi(consider_as_zero, mul(precision, max_diag));
        const V4 m = _mm256_or_pd(gt(vabs(W(p, q)), threshold), gt(vabs(W(q, p)), threshold));
        if (_mm256_movemask_pd(m) == 0) continue;
        finished = false;
        // real_2x2_jacobi_svd(m_workMatrix, p, q, &j_left, &j_right)
        const V4 m00 = W(p, p), m01 = W(p, q), m10 = W(q, p), m11 = W(q, q);
        const V4 t = add(m00, m11), d = sub(m10, m01);
        const V4 d_small = lt(vabs(d), consider_as_zero);
        const V4 uu = div(t, d);
        const V4 tmp = _mm256_sqrt_pd(add(one, mul(uu, uu)));
        const V4 s1 = sel(d_small, zero, div(one, tmp)), c1 = sel(d_small, one, div(uu, tmp));
        // m.applyOnTheLeft(0, 1, rot1) (apply_rotation_in_the_plane returns at once for c == 1,
        // s == 0, leaving a -0 as it is)
        const V4 r1 = _mm256_andnot_pd(_mm256_and_pd(eq(c1, one), eq(s1, zero)), m);
        V4 n00 = m00, n10 = m10, n01 = m01, n11 = m11;
        rotate(r1, c1, s1, &n00, &n10);
        rotate(r1, c1, s1, &n01, &n11);
        // j_right->makeJacobi(m, 0, 1): x = m(0,0), y = m(0,1), z = m(1,1)
        const V4 deno = mul(set1(2.0), vabs(n01));
        const V4 deno_small = lt(deno, consider_as_zero);
        const V4 tau = div(sub(n00, n11), deno);
        const V4 ww = _mm256_sqrt_pd(add(mul(tau, tau), one));
        const V4 tt = sel(gt(tau, zero), div(one, add(tau, ww)), div(one, sub(tau, ww)));
        const V4 sign_t = sel(gt(tt, zero), one, set1(-1.0));
        const V4 nn = div(one, _mm256_sqrt_pd(add(mul(tt, tt), one)));
        // m_s = - sign_t * (conj(y) / abs(y)) * abs(t) * n; m_c = n
        const V4 sr = sel(deno_small, zero, mul(mul(mul(neg(sign_t), div(n01, vabs(n01))), vabs(tt)), nn));
        const V4 cr = sel(deno_small, one, nn);
        // *j_left = rot1 * j_right->transpose(): (c1 c - s1 s, c1 s + s1 c) with (c, s) = (cr, -sr)
        const V4 msr = neg(sr);
        const V4 cl = sub(mul(c1, cr), mul(s1, msr)), sl = add(mul(c1, msr), mul(s1, cr));
        // (each application below returns at once where its rotation is c == 1, s == 0)
        const V4 ml = _mm256_andnot_pd(_mm256_and_pd(eq(cl, one), eq(sl, zero)), m);
        const V4 mr = _mm256_andnot_pd(_mm256_and_pd(eq(cr, one), eq(msr, zero)), m);
        // m_workMatrix.applyOnTheLeft(p, q, j_left): rows p, q
        for (int c = 0; c < 3; ++c) rotate(ml, cl, sl, &W(p, c), &W(q, c));
        // m_matrixU.applyOnTheRight(p, q, j_left.transpose()): columns p, q by (cl, sl)
        for (int r = 0; r < 3; ++r) rotate(ml, cl, sl, &U(r, p), &U(r, q));
        // m_workMatrix.applyOnTheRight(p, q, j_right), m_matrixV too: columns by (cr, -sr)
        for (int r = 0; r < 3; ++r) rotate(mr, cr, msr, &W(r, p), &W(r, q));
        for (int r = 0; r < 3; ++r) rotate(mr, cr, msr, &Vm(r, p), &Vm(r, q));
        // maxDiagEntry = maxi(maxDiagEntry, maxi(abs(W(p,p)), abs(W(q,q))))
        max_diag = sel(m, maxi(max_diag, maxi(vabs(W(p, p)), vabs(W(q, q)))), max_diag);
      }
  }
  double wd[9][4], ud[9][4], vd[9][4], sc[4];
  for (int k = 0; k < 9; ++k) {
    _mm256_storeu_pd(wd[k], w[k]);
    _mm256_storeu_pd(ud[k], u[k]);
    _mm256_storeu_pd(vd[k], v[k]);
  }
  _mm256_storeu_pd(sc, scale);
  for (int l = 0; l < n; ++l) {
    if (!finite[l]) continue;
    Svd3& o = out[l];
    for (int k = 0; k < 9; ++k) {
      o.U.data()[k] = ud[k][l];
      o.V.data()[k] = vd[k][l];
    }
    // step 3: singular values |W(i,i)|, U's column negated where W(i,i) < 0; times scale
    for (int i = 0; i < 3; ++i) {
      const double a = wd[4 * i][l];
      o.sv(i) = std::fabs(a);
      if (a < 0) o.U.col(i) = -o.U.col(i);
    }
    o.sv *= sc[l];
    // step 4: descending order (the first of equal maxima), stopping at a zero maximum
    for (int i = 0; i < 3; ++i) {
      int pos = 0;
      double best = o.sv(i);
      for (int j = 1; j < 3 - i; ++j)
        if (o.sv(i + j) > best) {
          best = o.sv(i + j);
          pos = j;
        }
      if (best == 0.0) break;
      if (pos) {
        pos += i;
        std::swap(o.sv(i), o.sv(pos));
        o.U.col(pos).swap(o.U.col(i));
        o.V.col(pos).swap(o.V.col(i));
      }
    }
  }
}

}  // namespace acslam
