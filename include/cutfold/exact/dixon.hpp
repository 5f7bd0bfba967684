// The exact rational solution of a sparse integer system, by p-adic lifting
// (Dixon 1982): the precision ladder's last rung.
#pragma once

#include <gmpxx.h>

#include <array>
#include <cstdint>
#include <vector>

namespace cutfold {

// A x = b with integer A (n x n, a symmetric pattern: a_ij != 0 iff
// a_ji != 0) and two integer right-hand sides.
struct IntegerSystem {
  std::size_t n = 0;
  std::vector<std::vector<std::pair<std::uint32_t, mpz_class>>> rows;  // (column, value), diagonal included
  std::vector<std::array<mpz_class, 2>> rhs;
};

struct ExactSolution {
  std::vector<std::array<mpz_class, 2>> numerator;  // x = numerator / denominator, exactly
  mpz_class denominator;                            // > 0
  std::size_t lifting_steps = 0;
  std::uint64_t prime = 0;
};

// Requires that Gaussian elimination without pivoting succeeds mod p in
// the given elimination order (true for the irreducibly diagonally dominant
// Tutte matrices over the rationals; a prime that divides a pivot is
// replaced by the next one, up to 8 primes). Steps: sparse LU mod a 31-bit
// prime p in `order`; lifting x = sum_k y_k p^k with r <- (r - A y_k) / p
// until p^K exceeds twice the square of the Hadamard bound of [A | b]
// (which bounds every numerator and the denominator, by Cramer's rule);
// rational reconstruction of one coordinate gives the denominator, the rest
// follow by one multiplication each; finally A * numerator == denominator * b
// is checked exactly. Throws InternalError if the check fails or no prime
// works. Cost: K = O(log H / 31) lifting steps of one sparse solve mod p and
// one sparse integer product each.
// max_total_bits: refuse (Unsupported, before any lifting) when n times
// twice the Hadamard bound's bits exceeds it: the exact answer would not
// fit in memory or in a side file.
ExactSolution solve_exact(const IntegerSystem& system, const std::vector<std::uint32_t>& order,
                          double max_total_bits = 4e8);

}  // namespace cutfold
