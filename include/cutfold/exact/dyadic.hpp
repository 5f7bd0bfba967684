// Dyadic numbers m * 2^e with a GMP integer mantissa: the exact form of the
// big-float coordinates the precision ladder returns.
#pragma once

#include <gmpxx.h>

#include <array>
#include <string>

namespace cutfold {

struct Dyadic {
  mpz_class mantissa;  // any size
  long exponent = 0;   // value = mantissa * 2^exponent
};

// Exactly x (a finite double).
Dyadic dyadic_from_double(double x);

// The sign of orient2d(a, b, c) = (b - a) x (c - a), computed exactly in GMP
// integers after shifting all six mantissas to the smallest exponent (no
// rounding, no overflow: mpz grows as needed). +1 counter-clockwise.
int dyadic_orientation(const std::array<Dyadic, 2>& a, const std::array<Dyadic, 2>& b,
                       const std::array<Dyadic, 2>& c);

// Compares two dyadics exactly: -1, 0, +1.
int dyadic_compare(const Dyadic& a, const Dyadic& b);

// The text form used in side files: "MANTISSA EXPONENT" (decimal integers).
std::string dyadic_text(const Dyadic& d);

}  // namespace cutfold
