#include "cutfold/exact/dyadic.hpp"

#include <algorithm>
#include <cmath>

#include "cutfold/error.hpp"

namespace cutfold {

Dyadic dyadic_from_double(double x) {
  Dyadic d;
  if (x == 0) return d;
  int e = 0;
  double m = std::frexp(x, &e);               // x = m * 2^e, 0.5 <= |m| < 1
  double mi = std::ldexp(m, 53);              // an integer, exactly
  d.mantissa = static_cast<long>(mi);         // |mi| < 2^53 fits in long
  d.exponent = e - 53;
  return d;
}

namespace {
mpz_class shifted(const Dyadic& d, long to) {
  mpz_class r;
  mpz_mul_2exp(r.get_mpz_t(), d.mantissa.get_mpz_t(), static_cast<mp_bitcnt_t>(d.exponent - to));
  return r;
}
}  // namespace

int dyadic_compare(const Dyadic& a, const Dyadic& b) {
  long e = std::min(a.exponent, b.exponent);
  const int c = cmp(shifted(a, e), shifted(b, e));
  return (c > 0) - (c < 0);
}

double dyadic_approx(const Dyadic& d) {
  long e = 0;
  double m = mpz_get_d_2exp(&e, d.mantissa.get_mpz_t());
  // Clamp before adding: both may be near the range of long.
  const long a = std::clamp<long>(e, -(1L << 40), 1L << 40), b = std::clamp<long>(d.exponent, -(1L << 40), 1L << 40);
  return std::ldexp(m, static_cast<int>(std::clamp<long>(a + b, -2000, 2000)));
}

FixedPointSet::FixedPointSet(const std::vector<std::array<Dyadic, 2>>& points) : p_(points.size()) {
  long e = 0;
  bool any = false;
  for (const auto& q : points)
    for (const auto& c : q)
      if (sgn(c.mantissa) != 0) {
        e = any ? std::min(e, c.exponent) : c.exponent;
        any = true;
      }
  // Every shift c.exponent - e must be a bit count GMP can hold; a wider
  // span is refused before anything is allocated.
  for (const auto& q : points)
    for (const auto& c : q) {
      long shift = 0;
      if (sgn(c.mantissa) != 0 && (__builtin_sub_overflow(c.exponent, e, &shift) || shift > (1L << 32)))
        throw Unsupported("FixedPointSet: the exponents span more than 2^32 bits (from 2^" + std::to_string(e) +
                          " to 2^" + std::to_string(c.exponent) + ")");
    }
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int k = 0; k < 2; ++k) {
      const Dyadic& c = points[i][k];
      if (sgn(c.mantissa) != 0)
        mpz_mul_2exp(p_[i][k].get_mpz_t(), c.mantissa.get_mpz_t(), static_cast<mp_bitcnt_t>(c.exponent - e));
    }
}

int FixedPointSet::orientation(std::size_t a, std::size_t b, std::size_t c) const {
  // (bx - ax)(cy - ay) - (cx - ax)(by - ay)
  mpz_sub(t1_.get_mpz_t(), p_[b][0].get_mpz_t(), p_[a][0].get_mpz_t());
  mpz_sub(t2_.get_mpz_t(), p_[c][1].get_mpz_t(), p_[a][1].get_mpz_t());
  mpz_mul(t3_.get_mpz_t(), t1_.get_mpz_t(), t2_.get_mpz_t());
  mpz_sub(t1_.get_mpz_t(), p_[c][0].get_mpz_t(), p_[a][0].get_mpz_t());
  mpz_sub(t2_.get_mpz_t(), p_[b][1].get_mpz_t(), p_[a][1].get_mpz_t());
  mpz_mul(t4_.get_mpz_t(), t1_.get_mpz_t(), t2_.get_mpz_t());
  const int sign = cmp(t3_, t4_);
  return (sign > 0) - (sign < 0);
}

std::string dyadic_text(const Dyadic& d) { return d.mantissa.get_str() + " " + std::to_string(d.exponent); }

}  // namespace cutfold
