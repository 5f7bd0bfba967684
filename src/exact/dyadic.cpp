#include "cutfold/exact/dyadic.hpp"

#include <algorithm>
#include <cmath>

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
  return cmp(shifted(a, e), shifted(b, e));
}

int dyadic_orientation(const std::array<Dyadic, 2>& a, const std::array<Dyadic, 2>& b,
                       const std::array<Dyadic, 2>& c) {
  long e = a[0].exponent;
  for (const auto* p : {&a, &b, &c}) e = std::min({e, (*p)[0].exponent, (*p)[1].exponent});
  mpz_class ax = shifted(a[0], e), ay = shifted(a[1], e);
  mpz_class bx = shifted(b[0], e) - ax, by = shifted(b[1], e) - ay;
  mpz_class cx = shifted(c[0], e) - ax, cy = shifted(c[1], e) - ay;
  mpz_class det = bx * cy - cx * by;
  return sgn(det);
}

std::string dyadic_text(const Dyadic& d) { return d.mantissa.get_str() + " " + std::to_string(d.exponent); }

}  // namespace cutfold
