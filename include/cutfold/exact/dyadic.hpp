// Dyadic numbers m * 2^e with a GMP integer mantissa: the exact form of the
// big-float coordinates the precision ladder returns.
#pragma once

#include <gmpxx.h>

#include <array>
#include <string>
#include <vector>

namespace cutfold {

struct Dyadic {
  mpz_class mantissa;  // any size
  long exponent = 0;   // value = mantissa * 2^exponent
};

// Exactly x (a finite double).
Dyadic dyadic_from_double(double x);

// Compares two dyadics exactly: -1, 0, +1.
int dyadic_compare(const Dyadic& a, const Dyadic& b);  // -1, 0 or +1

// Points with dyadic coordinates brought to one common exponent once, so
// that predicates are plain GMP integer arithmetic (exact; integers grow as
// needed, about bits + exponent range). Built in O(n); each predicate O(1)
// big-integer operations. Throws Unsupported when the exponents span more
// than 2^32 bits (a shift GMP could not hold; no side file the reader
// accepts comes near).
class FixedPointSet {
 public:
  explicit FixedPointSet(const std::vector<std::array<Dyadic, 2>>& points);
  int orientation(std::size_t a, std::size_t b, std::size_t c) const;  // sign of orient2d
  // -1, 0 or +1 (GMP's cmp may return any sign-carrying int).
  int compare_x(std::size_t a, std::size_t b) const { return unit(cmp(p_[a][0], p_[b][0])); }
  int compare_y(std::size_t a, std::size_t b) const { return unit(cmp(p_[a][1], p_[b][1])); }
  std::size_t size() const { return p_.size(); }

 private:
  static int unit(int c) { return (c > 0) - (c < 0); }
  std::vector<std::array<mpz_class, 2>> p_;
  mutable mpz_class t1_, t2_, t3_, t4_;  // scratch: no allocation per call
};

// A double within one unit in the last place of d (truncating), for
// bounding boxes that are then widened: never used for a decision.
double dyadic_approx(const Dyadic& d);

// The text form used in side files: "MANTISSA EXPONENT" (decimal integers).
std::string dyadic_text(const Dyadic& d);

}  // namespace cutfold
