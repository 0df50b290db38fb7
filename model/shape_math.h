// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The paper's shape g(u; a, b) (model-spec D4) for many frames at once, in
// lanes of a GCC vector type, with exp, ln and sin written out in plain
// double arithmetic instead of libm's:
//  - each lane goes through the same IEEE operations in the same order
//    whatever the vector's width (2 lanes on x86-64's baseline SSE2, 4 with
//    AVX2) and whichever lane it is in, so a frame has the same bits alone
//    (one lane used) or in a run of any length at any offset: what gaze
//    scripts need for chunk-size and start-frame invariance;
//  - there are no calls, table lookups or data-dependent branches, only
//    selects, so four frames cost about what one does;
//  - the result is the same on every C library (libm's exp, log and sin
//    differ in the last bit between versions and vendors).
// Each function is accurate to a few ulp on its domain
// (tests/model/shape_math_test.cc measures them against long double), so g
// is within 1e-15 of the exact value: far inside the contract's 1e-6 degrees
// and the scripts' 1e-9 degrees against Synthesize, which keeps libm's.
// The model is compiled with -ffp-contract=off so that no build fuses a
// product and a sum into an FMA in one lane width and not in another.

#ifndef HEADEYE_MODEL_SHAPE_MATH_H_
#define HEADEYE_MODEL_SHAPE_MATH_H_

#include <cstdint>

namespace headeye::internal {

// Vectors of doubles and their lanes' bits (GCC and Clang vector
// extensions: element-wise operators, a scalar operand broadcast, casts
// between same-sized vector types reinterpreting the bits, comparisons
// giving 0 or -1 per lane, and ?: selecting per lane).
typedef double Double2 __attribute__((vector_size(16)));
typedef int64_t Int2 __attribute__((vector_size(16)));
typedef double Double4 __attribute__((vector_size(32)));
typedef int64_t Int4 __attribute__((vector_size(32)));

// Always inlined, so that a caller compiled for wider vectors (AVX2) gets
// them in its own instructions rather than calling a copy compiled for the
// baseline, whose way of passing a 32-byte vector differs.
#define HEADEYE_LANES __attribute__((always_inline))

template <typename V>
struct LaneBits;
template <>
struct LaneBits<Double2> {
  using Type = Int2;
};
template <>
struct LaneBits<Double4> {
  using Type = Int4;
};

template <typename V>
HEADEYE_LANES inline V Splat(double x) {
  return V{} + x;
}

// 1.5 * 2^52: adding it to a double of magnitude below 2^51 rounds that to
// an integer held in the low bits of the sum's mantissa (and back again).
inline constexpr double kRoundingShift = 6755399441055744.0;
inline constexpr int64_t kRoundingShiftBits = 0x4338000000000000LL;
inline constexpr double kLn2Hi = 6.93147180369123816490e-01;  // 32 bits.
inline constexpr double kLn2Lo = 1.90821492927058770002e-10;

// sin(pi u / 2) for u in [0, 1]: exactly 0 at u = 0 and 1 at u >= 1. The
// odd Taylor series of sin(pi x / 2) to x^23 (the first left-out term is
// below 6e-21 on [0, 1]); as x P(x^2) it keeps its relative accuracy as u
// goes to 0, where the shape takes its logarithm.
template <typename V>
HEADEYE_LANES inline V SinHalfPi(V u) {
  const V x2 = u * u;
  V p = Splat<V>(-1.2538995405354577e-18);  // -(pi/2)^23 / 23!.
  p = p * x2 + 2.571422892860474e-16;
  p = p * x2 - 4.377065467313742e-14;
  p = p * x2 + 6.0669357311061955e-12;
  p = p * x2 - 6.688035109811468e-10;
  p = p * x2 + 5.692172921967927e-08;
  p = p * x2 - 3.598843235212085e-06;
  p = p * x2 + 1.6044118478735983e-04;
  p = p * x2 - 4.681754135318688e-03;
  p = p * x2 + 7.969262624616705e-02;  // (pi/2)^5 / 5!.
  p = p * x2 - 6.459640975062463e-01;  // -(pi/2)^3 / 3!.
  p = p * x2 + 1.5707963267948966;     // pi/2.
  return u >= 1.0 ? Splat<V>(1.0) : u * p;
}

// ln y for finite y >= 0: -infinity at 0, exactly 0 at 1. y = m 2^e with m
// in [sqrt(1/2), sqrt(2)), ln m = 2 atanh(s) with s = (m - 1) / (m + 1),
// |s| <= 0.1716, by its series to s^23 (left-out term below 1e-18), and
// e ln 2 in two parts so that it adds no rounding of its own.
template <typename V>
HEADEYE_LANES inline V Log(V y) {
  using I = typename LaneBits<V>::Type;
  // A subnormal y (below 2^-1022) is scaled by 2^54 into the normal range.
  const I tiny = y < 2.2250738585072014e-308;
  const V scaled = tiny ? y * 18014398509481984.0 : y;
  const I bits = (I)scaled;
  const I mantissa = bits & 0x000FFFFFFFFFFFFFLL;
  // At or above sqrt(2)'s mantissa m is taken in [sqrt(1/2), 1), with the
  // exponent one up.
  const I high = mantissa >= 0x6A09E667F3BCDLL;
  const I m_bits = mantissa | (high ? I{} + 0x3FE0000000000000LL   // 0.5
                                    : I{} + 0x3FF0000000000000LL);  // 1.0
  const I exponent = (bits >> 52) - 1023 + (high & 1) - (tiny & 54);
  // The integer exponent as a double, exactly (|exponent| < 2^51).
  const V e = (V)(exponent + kRoundingShiftBits) - kRoundingShift;
  const V m = (V)m_bits;
  const V s = (m - 1.0) / (m + 1.0);
  const V s2 = s * s;
  V p = Splat<V>(1.0 / 23.0);
  p = p * s2 + 1.0 / 21.0;
  p = p * s2 + 1.0 / 19.0;
  p = p * s2 + 1.0 / 17.0;
  p = p * s2 + 1.0 / 15.0;
  p = p * s2 + 1.0 / 13.0;
  p = p * s2 + 1.0 / 11.0;
  p = p * s2 + 1.0 / 9.0;
  p = p * s2 + 1.0 / 7.0;
  p = p * s2 + 1.0 / 5.0;
  p = p * s2 + 1.0 / 3.0;
  // 2 s + 2 s^3 p, the leading 2 s kept apart from the small rest.
  const V ln_m = 2.0 * s + 2.0 * s * (s2 * p);
  const V ln = e * kLn2Hi + (e * kLn2Lo + ln_m);
  return y > 0.0 ? ln : Splat<V>(-__builtin_inf());
}

// e^z for z <= 709 (the shape's exponent is at most about 0.01): 0 below
// -746 and for -infinity, exactly 1 at 0. z = k ln 2 + r with k the
// nearest integer to z / ln 2 and |r| <= 0.347, e^r by its Taylor series
// to r^14 (left-out term below 2e-19), times 2^k in two steps so that a
// subnormal result is rounded once.
template <typename V>
HEADEYE_LANES inline V Exp(V z) {
  using I = typename LaneBits<V>::Type;
  const I zero = !(z > -746.0);  // Also -infinity and NaN.
  const V zc = zero ? V{} : z;
  const V shifted = zc * 1.44269504088896338700 + kRoundingShift;
  const V k = shifted - kRoundingShift;  // The nearest integer.
  const I ki = (I)shifted - kRoundingShiftBits;
  const V r = (zc - k * kLn2Hi) - k * kLn2Lo;
  V p = Splat<V>(1.0 / 87178291200.0);  // 1 / 14!.
  p = p * r + 1.0 / 6227020800.0;
  p = p * r + 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  // 1 + (r + r^2 p), the 1 added last.
  const V er = 1.0 + (r + r * (r * p));
  // 2^k as 2^k1 2^k2, each a normal power of two for |k| <= 2044.
  const I k1 = ki >> 1;
  const I k2 = ki - k1;
  const V two_k1 = (V)((k1 + 1023) << 52);
  const V two_k2 = (V)((k2 + 1023) << 52);
  return zero ? V{} : (er * two_k1) * two_k2;
}

// g(u; a, b) = e^(a (u - 1)) sin(pi u / 2)^b for u in [0, 1] per lane, as
// e^(a (u - 1) + b ln sin(pi u / 2)): 0 at u = 0 (b > 0), exactly 1 at 1.
template <typename V>
HEADEYE_LANES inline V PaperShape(V u, V a, V b) {
  return Exp(a * (u - 1.0) + b * Log(SinHalfPi(u)));
}

// One frame's g, through the same lanes' arithmetic.
inline double PaperShape(double u, double a, double b) {
  return PaperShape(Splat<Double2>(u), Splat<Double2>(a), Splat<Double2>(b))[0];
}

}  // namespace headeye::internal

#endif  // HEADEYE_MODEL_SHAPE_MATH_H_
