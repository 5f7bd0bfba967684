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

double dyadic_approx(const Dyadic& d) {
  long e = 0;
  double m = mpz_get_d_2exp(&e, d.mantissa.get_mpz_t());
  return std::ldexp(m, static_cast<int>(std::clamp<long>(e + d.exponent, -2000, 2000)));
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
  return cmp(t3_, t4_);
}

std::string dyadic_text(const Dyadic& d) { return d.mantissa.get_str() + " " + std::to_string(d.exponent); }

}  // namespace cutfold
