// The lane types the virtual RTHS loop is written for, as Drake writes systems for a scalar
// type: `double` is one run; `Lanes<W>` is W runs of the same controller, case and motion on W
// plants, simulated together (the batched kernel). Every operation is element-wise and exactly
// the IEEE operation of one lane — no fused multiply-add, no approximation — so that a lane of a
// batch computes the same bits as the run alone. Code generic over lanes uses only:
//   arithmetic + − * / with lanes or doubles, unary −; comparisons (→ a mask: bool or LaneMask);
//   mask && || !; and the functions below: select, abs_of, sign_of, is_finite, round_half_away,
//   clamp_between, larger_of, sqrt_of, split_exponent, any_of, lane_of (and lane_math.hpp's
//   log_of and sincospi_of, built from them).
#pragma once

#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

/// Functions of the loop are always inlined into the batched kernel's entry point, which the
/// kernel compiles once per instruction set (Highway's dynamic dispatch): so every operation on
/// lanes becomes that instruction set's vector code.
#define RTHS_INLINE [[gnu::always_inline]] inline

// Code compiled for the baseline instruction set (a plug-in, rths's own files outside the
// dispatched kernel) that uses 8 lanes gets from clang "AVX vector argument ... without 'avx512f'
// enabled changes the ABI" on these operations, which take a vector by value. They are always
// inlined and never called across a library boundary (the controller interfaces pass lanes by
// reference), so the warning does not apply; silenced here, for the operations' own lines, so
// that a plug-in built with -Werror compiles with clang as with GCC.
#if defined(__clang__)
#pragma clang diagnostic push
#pragma clang diagnostic ignored "-Wpsabi"
#endif

namespace rths {

// ---- one lane: double --------------------------------------------------------------------------

RTHS_INLINE double select(bool m, double a, double b) { return m ? a : b; }
RTHS_INLINE double abs_of(double x) { return std::fabs(x); }
/// +1, −1 or 0 (also for NaN).
RTHS_INLINE double sign_of(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }
/// False for ±inf and NaN.
RTHS_INLINE bool is_finite(double x) { return x - x == 0.0; }
/// std::round (halves away from zero), written so that every lane type computes it alike:
/// t = trunc(x) and d = x − t are exact, and |d| ≥ 0.5 rounds away.
RTHS_INLINE double round_half_away(double x) {
  const double t = std::trunc(x);
  return abs_of(x - t) >= 0.5 ? t + std::copysign(1.0, x) : t;
}
/// std::clamp(x, lo, hi): lo when x < lo, hi when hi < x, else x.
RTHS_INLINE double clamp_between(double x, double lo, double hi) { return x < lo ? lo : (hi < x ? hi : x); }
/// std::max(a, b): b when a < b, else a.
RTHS_INLINE double larger_of(double a, double b) { return a < b ? b : a; }
RTHS_INLINE bool any_of(bool m) { return m; }
RTHS_INLINE double lane_of(double x, std::size_t) { return x; }
/// Sets lane i of x (for double, x itself).
RTHS_INLINE void set_lane(double& x, std::size_t, double v) { x = v; }

/// √x (IEEE, correctly rounded in every lane type).
RTHS_INLINE double sqrt_of(double x) { return std::sqrt(x); }
/// For a positive normal x: x = m · 2^e with m in [1, 2); returns m and sets e.
RTHS_INLINE double split_exponent(double x, double& e) {
  const auto bits = std::bit_cast<std::uint64_t>(x);
  e = static_cast<double>(static_cast<long long>((bits >> 52) & 0x7ff) - 1023);
  return std::bit_cast<double>((bits & 0x000fffffffffffffULL) | 0x3ff0000000000000ULL);
}

template <class L>
struct LaneCount {
  static constexpr std::size_t value = 1;
};

// ---- W lanes -----------------------------------------------------------------------------------
//
// Stored as GCC/Clang vector types: the compiler emits the vector instructions of the target the
// batched kernel is compiled for (AVX-512: one zmm per 8 doubles; AVX2: two ymm; SSE4: four xmm;
// the baseline: scalar code), element-wise IEEE operations in every case.

/// The vector types of W lanes (GCC's vector_size needs a constant outside templates), aligned to
/// their size explicitly: a vector type's natural alignment depends on the instruction set a
/// function is compiled for (16 bytes without AVX), and the kernel's targets and the rest of rths
/// must agree on it. Aligned lanes never straddle a cache line (unaligned 64-byte loads and stores
/// did, and cost about a tenth of the kernel's time).
template <std::size_t W>
struct LaneVectors;
#define RTHS_LANE_VECTORS(W)                                                  \
  template <>                                                                 \
  struct LaneVectors<W> {                                                     \
    typedef double Vec __attribute__((vector_size(sizeof(double) * W), aligned(sizeof(double) * W)));  \
    typedef long long Bits __attribute__((vector_size(sizeof(long long) * W), aligned(sizeof(long long) * W))); \
    typedef unsigned long long Words __attribute__((vector_size(sizeof(long long) * W), aligned(sizeof(long long) * W))); \
  };
RTHS_LANE_VECTORS(2)
RTHS_LANE_VECTORS(4)
RTHS_LANE_VECTORS(8)
RTHS_LANE_VECTORS(16)
#undef RTHS_LANE_VECTORS

template <std::size_t W>
struct LaneMask {
  typename LaneVectors<W>::Bits m;  ///< −1 (all bits set) where true, 0 where false
};

/// W doubles, one per run.
template <std::size_t W>
struct Lanes {
  using Vec = typename LaneVectors<W>::Vec;
  using Bits = typename LaneVectors<W>::Bits;
  Vec v;

  Lanes() = default;
  /// Every lane `x`, bit for bit. 0 + x is x but for x = −0, which gets its own vector (0 + x
  /// alone turned −0 into +0). Other exact forms (−0 + x, x − 0, a loop of stores) compiled to a
  /// batched PI-P 5 % slower (measured): GCC folds 0 + constant best.
  RTHS_INLINE Lanes(double x) : v(x == 0.0 && std::signbit(x) ? -Vec{} : Vec{} + x) {}  // NOLINT: implicit, so that constants mix with lanes as with doubles
  RTHS_INLINE static Lanes of(Vec x) {
    Lanes r;
    r.v = x;
    return r;
  }
  RTHS_INLINE double operator[](std::size_t i) const { return v[i]; }
  RTHS_INLINE void set(std::size_t i, double x) { v[i] = x; }
};

template <std::size_t W>
struct LaneCount<Lanes<W>> {
  static constexpr std::size_t value = W;
};

#define RTHS_LANES_BINARY(OP)                                                               \
  template <std::size_t W>                                                                  \
  RTHS_INLINE Lanes<W> operator OP(const Lanes<W>& a, const Lanes<W>& b) {                  \
    return Lanes<W>::of(a.v OP b.v);                                                        \
  }                                                                                         \
  template <std::size_t W>                                                                  \
  RTHS_INLINE Lanes<W> operator OP(const Lanes<W>& a, double b) {                           \
    return Lanes<W>::of(a.v OP b);                                                          \
  }                                                                                         \
  template <std::size_t W>                                                                  \
  RTHS_INLINE Lanes<W> operator OP(double a, const Lanes<W>& b) {                           \
    return Lanes<W>::of(a OP b.v);                                                          \
  }                                                                                         \
  template <std::size_t W>                                                                  \
  RTHS_INLINE Lanes<W>& operator OP##=(Lanes<W>& a, const Lanes<W>& b) {                    \
    a.v = a.v OP b.v;                                                                       \
    return a;                                                                               \
  }
RTHS_LANES_BINARY(+)
RTHS_LANES_BINARY(-)
RTHS_LANES_BINARY(*)
RTHS_LANES_BINARY(/)
#undef RTHS_LANES_BINARY

template <std::size_t W>
RTHS_INLINE Lanes<W> operator-(const Lanes<W>& a) {
  return Lanes<W>::of(-a.v);
}

#define RTHS_LANES_COMPARE(OP)                                                              \
  template <std::size_t W>                                                                  \
  RTHS_INLINE LaneMask<W> operator OP(const Lanes<W>& a, const Lanes<W>& b) {               \
    return LaneMask<W>{a.v OP b.v};                                                         \
  }                                                                                         \
  template <std::size_t W>                                                                  \
  RTHS_INLINE LaneMask<W> operator OP(const Lanes<W>& a, double b) {                        \
    return LaneMask<W>{a.v OP(typename Lanes<W>::Vec{} + b)};                               \
  }                                                                                         \
  template <std::size_t W>                                                                  \
  RTHS_INLINE LaneMask<W> operator OP(double a, const Lanes<W>& b) {                        \
    return LaneMask<W>{(typename Lanes<W>::Vec{} + a) OP b.v};                              \
  }
RTHS_LANES_COMPARE(<)
RTHS_LANES_COMPARE(>)
RTHS_LANES_COMPARE(<=)
RTHS_LANES_COMPARE(>=)
RTHS_LANES_COMPARE(==)
#undef RTHS_LANES_COMPARE

template <std::size_t W>
RTHS_INLINE LaneMask<W> operator&&(const LaneMask<W>& a, const LaneMask<W>& b) {
  return LaneMask<W>{a.m & b.m};
}
template <std::size_t W>
RTHS_INLINE LaneMask<W> operator||(const LaneMask<W>& a, const LaneMask<W>& b) {
  return LaneMask<W>{a.m | b.m};
}
template <std::size_t W>
RTHS_INLINE LaneMask<W> operator!(const LaneMask<W>& a) {
  return LaneMask<W>{~a.m};
}

template <std::size_t W>
RTHS_INLINE Lanes<W> select(const LaneMask<W>& m, const Lanes<W>& a, const Lanes<W>& b) {
  return Lanes<W>::of(m.m ? a.v : b.v);
}
template <std::size_t W>
RTHS_INLINE Lanes<W> abs_of(const Lanes<W>& x) {
  using Bits = typename Lanes<W>::Bits;
  return Lanes<W>::of(reinterpret_cast<typename Lanes<W>::Vec>(reinterpret_cast<Bits>(x.v) & 0x7fffffffffffffffLL));
}
/// The magnitude of x with the sign of s.
template <std::size_t W>
RTHS_INLINE Lanes<W> copysign_of(const Lanes<W>& x, const Lanes<W>& s) {
  using Bits = typename Lanes<W>::Bits;
  const Bits sign = reinterpret_cast<Bits>(s.v) & static_cast<long long>(0x8000000000000000ULL);
  return Lanes<W>::of(
      reinterpret_cast<typename Lanes<W>::Vec>((reinterpret_cast<Bits>(x.v) & 0x7fffffffffffffffLL) | sign));
}
template <std::size_t W>
RTHS_INLINE Lanes<W> sign_of(const Lanes<W>& x) {
  return select(x > 0.0, Lanes<W>(1.0), select(x < 0.0, Lanes<W>(-1.0), Lanes<W>(0.0)));
}
template <std::size_t W>
RTHS_INLINE LaneMask<W> is_finite(const Lanes<W>& x) {
  return (x - x) == 0.0;
}
/// std::trunc lane by lane (exact in IEEE arithmetic): the compiler turns the loop into the
/// target's rounding instruction (SSE4.1's roundpd, AVX-512's vrndscalepd; the kernel is built
/// with -fno-trapping-math for that), one instruction instead of eight in each quantizer of the
/// PI-P law's chain of operations and in the noise's sincospi_of.
template <std::size_t W>
RTHS_INLINE Lanes<W> trunc_of(const Lanes<W>& x) {
  Lanes<W> r;
  for (std::size_t i = 0; i < W; ++i) r.v[i] = std::trunc(x.v[i]);
  return r;
}
template <std::size_t W>
RTHS_INLINE Lanes<W> round_half_away(const Lanes<W>& x) {
  const Lanes<W> t = trunc_of(x);
  return select(abs_of(x - t) >= 0.5, t + copysign_of(Lanes<W>(1.0), x), t);
}
template <std::size_t W>
RTHS_INLINE Lanes<W> clamp_between(const Lanes<W>& x, const Lanes<W>& lo, const Lanes<W>& hi) {
  return select(x < lo, lo, select(hi < x, hi, x));
}
template <std::size_t W>
RTHS_INLINE Lanes<W> larger_of(const Lanes<W>& a, const Lanes<W>& b) {
  return select(a < b, b, a);
}
/// True when any element of the integer vector v is nonzero: OR of its halves down to one
/// element (a few vector instructions, no branch per lane).
template <class V>
RTHS_INLINE bool any_bits(const V& v) {
  constexpr std::size_t n = sizeof(V) / sizeof(long long);
  if constexpr (n == 1) {
    return v[0] != 0;
  } else if constexpr (n == 2) {
    return (v[0] | v[1]) != 0;
  } else if constexpr (n == 4) {
    return any_bits(__builtin_shufflevector(v, v, 0, 1) | __builtin_shufflevector(v, v, 2, 3));
  } else if constexpr (n == 8) {
    return any_bits(__builtin_shufflevector(v, v, 0, 1, 2, 3) | __builtin_shufflevector(v, v, 4, 5, 6, 7));
  } else {
    static_assert(n == 16, "any_bits: 1 to 16 lanes");
    return any_bits(__builtin_shufflevector(v, v, 0, 1, 2, 3, 4, 5, 6, 7) |
                    __builtin_shufflevector(v, v, 8, 9, 10, 11, 12, 13, 14, 15));
  }
}
template <std::size_t W>
RTHS_INLINE bool any_of(const LaneMask<W>& m) {
  return any_bits(m.m);
}
template <std::size_t W>
RTHS_INLINE bool lane_of(const LaneMask<W>& m, std::size_t i) {
  return m.m[i] != 0;
}
template <std::size_t W>
RTHS_INLINE double lane_of(const Lanes<W>& x, std::size_t i) {
  return x.v[i];
}
RTHS_INLINE bool lane_of(bool m, std::size_t) { return m; }
template <std::size_t W>
RTHS_INLINE void set_lane(Lanes<W>& x, std::size_t i, double v) {
  x.set(i, v);
}

template <std::size_t W>
RTHS_INLINE Lanes<W> sqrt_of(const Lanes<W>& x) {
  Lanes<W> r;
  for (std::size_t i = 0; i < W; ++i) r.v[i] = std::sqrt(x.v[i]);
  return r;
}
template <std::size_t W>
RTHS_INLINE Lanes<W> split_exponent(const Lanes<W>& x, Lanes<W>& e) {
  using Bits = typename Lanes<W>::Bits;
  using Vec = typename Lanes<W>::Vec;
  const Bits bits = reinterpret_cast<Bits>(x.v);
  const Bits biased = (bits >> 52) & 0x7ff;
  e = Lanes<W>::of(__builtin_convertvector(biased - 1023, Vec));
  return Lanes<W>::of(reinterpret_cast<Vec>((bits & 0x000fffffffffffffLL) | 0x3ff0000000000000LL));
}

/// 64-bit words, one per lane (the sensor noise's random bits): std::uint64_t for one lane, a
/// vector of W words for Lanes<W>.
template <class L>
struct LaneWordsOf {
  using type = std::uint64_t;
};
template <std::size_t W>
struct LaneWordsOf<Lanes<W>> {
  using type = typename LaneVectors<W>::Words;
};
template <class L>
using LaneWords = typename LaneWordsOf<L>::type;

/// The words of every lane of L from p[0 .. W) (aligned to the vector's size).
template <class L>
RTHS_INLINE LaneWords<L> load_words(const std::uint64_t* p) {
  LaneWords<L> w;
  std::memcpy(&w, p, sizeof w);
  return w;
}
/// Each word, below 2⁵², as the double of that value (exact): the word's bits under the exponent
/// of 2⁵², minus 2⁵². Two operations in every instruction set (a 64-bit integer conversion is a
/// sequence of them without AVX-512).
template <class L>
RTHS_INLINE L small_words_to_lanes(const LaneWords<L>& w) {
  constexpr std::uint64_t kExponent52 = 0x4330000000000000ULL;  // the bits of 2⁵²
  constexpr double kTwo52 = 4503599627370496.0;
  if constexpr (LaneCount<L>::value == 1) {
    return std::bit_cast<double>(w | kExponent52) - kTwo52;
  } else {
    const auto bits = w | kExponent52;
    typename L::Vec v;
    std::memcpy(&v, &bits, sizeof v);
    return L::of(v) - kTwo52;
  }
}
/// Each word as an unsigned integer, or as a signed (two's complement) one, converted to the
/// nearest double (correctly rounded in every lane type and instruction set).
template <class L>
RTHS_INLINE L unsigned_words_to_lanes(const LaneWords<L>& w) {
  if constexpr (LaneCount<L>::value == 1) {
    return static_cast<double>(w);
  } else {
    return L::of(__builtin_convertvector(w, typename L::Vec));
  }
}
template <class L>
RTHS_INLINE L signed_words_to_lanes(const LaneWords<L>& w) {
  if constexpr (LaneCount<L>::value == 1) {
    return static_cast<double>(static_cast<std::int64_t>(w));
  } else {
    return L::of(__builtin_convertvector(reinterpret_cast<typename L::Bits>(w), typename L::Vec));
  }
}

/// The number of runs a batch of the kernel simulates together (one AVX-512 vector of doubles;
/// without AVX-512 the built-in controllers' batch runs as four loops of 2 lanes, and a
/// plug-in's batched form gets two AVX2 or four SSE4 vectors).
inline constexpr std::size_t kBatchLanes = 8;
using BatchLanes = Lanes<kBatchLanes>;

}  // namespace rths

#if defined(__clang__)
#pragma clang diagnostic pop
#endif
