// solve_exact: Dixon's p-adic lifting.
//
// Glossary:
//   pos[v]     the elimination position of unknown v (order[pos[v]] == v)
//   U[k]       row k of U mod p (positions >= k), sorted; U[k][0] is the pivot
//   Lc[k]      column k of the unit lower factor: (row position > k, l)
//   digits     y_k for every lifting step k, per unknown and column
// All modular values are in [0, p); signed digits are the symmetric residues.
#include "cutfold/exact/dixon.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "cutfold/error.hpp"

namespace cutfold {
namespace {

using u64 = std::uint64_t;

u64 pow_mod(u64 a, u64 e, u64 p) {
  u64 r = 1;
  a %= p;
  while (e) {
    if (e & 1) r = r * a % p;
    a = a * a % p;
    e >>= 1;
  }
  return r;
}
u64 inv_mod(u64 a, u64 p) { return pow_mod(a, p - 2, p); }

u64 mod_of(const mpz_class& z, u64 p) { return mpz_fdiv_ui(z.get_mpz_t(), static_cast<unsigned long>(p)); }

struct ModLU {
  u64 p;
  std::size_t n;
  std::vector<std::vector<std::pair<std::uint32_t, u64>>> U;
  std::vector<std::vector<std::pair<std::uint32_t, u64>>> Lc;
  std::vector<u64> inv_pivot;

  // false if a pivot vanishes mod p
  bool factor(const IntegerSystem& s, const std::vector<std::uint32_t>& pos) {
    U.assign(n, {});
    Lc.assign(n, {});
    inv_pivot.assign(n, 0);
    std::vector<std::vector<std::pair<std::uint32_t, u64>>> rows(n);
    for (std::size_t v = 0; v < n; ++v) {
      auto& r = rows[pos[v]];
      for (const auto& [c, a] : s.rows[v]) r.emplace_back(pos[c], mod_of(a, p));
      std::sort(r.begin(), r.end());
    }
    std::vector<std::pair<std::uint32_t, u64>> merged;
    for (std::uint32_t k = 0; k < n; ++k) {
      auto& rk = rows[k];
      // entries left of k were eliminated
      auto first = std::lower_bound(rk.begin(), rk.end(), std::make_pair(k, u64(0)));
      U[k].assign(first, rk.end());
      rk.clear();
      rk.shrink_to_fit();
      if (U[k].empty() || U[k][0].first != k || U[k][0].second == 0) return false;
      inv_pivot[k] = inv_mod(U[k][0].second, p);
      // Rows j > k with an entry in column k: by the symmetric pattern,
      // the columns j > k of row k.
      for (std::size_t t = 1; t < U[k].size(); ++t) {
        std::uint32_t j = U[k][t].first;
        auto& rj = rows[j];
        auto it = std::lower_bound(rj.begin(), rj.end(), std::make_pair(k, u64(0)));
        if (it == rj.end() || it->first != k || it->second == 0) continue;
        u64 l = it->second * inv_pivot[k] % p;
        Lc[k].emplace_back(j, l);
        // rj -= l * U[k]
        merged.clear();
        auto a = rj.begin();
        auto b = U[k].begin();
        while (a != rj.end() || b != U[k].end()) {
          if (b == U[k].end() || (a != rj.end() && a->first < b->first)) {
            merged.push_back(*a++);
          } else {
            u64 sub = l * b->second % p;
            if (a != rj.end() && a->first == b->first) {
              u64 v = (a->second + p - sub) % p;
              // Structural zeros are kept so that the pattern stays symmetric.
              if (b->first != k) merged.emplace_back(a->first, v);
              ++a;
            } else if (b->first != k) {
              merged.emplace_back(b->first, (p - sub) % p);
            }
            ++b;
          }
        }
        rj.swap(merged);
      }
    }
    return true;
  }

  // x = A^-1 r mod p, r given by position
  void solve(std::vector<u64>& r) const {
    for (std::uint32_t k = 0; k < n; ++k)
      for (const auto& [j, l] : Lc[k]) r[j] = (r[j] + p - l * r[k] % p) % p;
    for (std::uint32_t k = static_cast<std::uint32_t>(n); k-- > 0;) {
      u64 acc = r[k];
      for (std::size_t t = 1; t < U[k].size(); ++t) acc = (acc + p - U[k][t].second * r[U[k][t].first] % p) % p;
      r[k] = acc * inv_pivot[k] % p;
    }
  }
};

// sum_{k} d[k] p^k by halves, d signed digits.
mpz_class combine(const std::vector<std::int32_t>& d, std::size_t lo, std::size_t hi, const std::vector<mpz_class>& pw) {
  if (hi - lo == 1) return mpz_class(static_cast<long>(d[lo]));
  std::size_t half = 1;
  int level = 0;
  while (2 * half < hi - lo) {
    half *= 2;
    ++level;
  }
  return combine(d, lo, lo + half, pw) + combine(d, lo + half, hi, pw) * pw[level];
}

// n/d = x mod m with |n|, d <= bound (extended Euclid); false if none.
bool reconstruct(const mpz_class& x, const mpz_class& m, const mpz_class& bound, mpz_class& num, mpz_class& den) {
  mpz_class r0 = m, r1, t0 = 0, t1 = 1, q, tmp;
  mpz_fdiv_r(r1.get_mpz_t(), x.get_mpz_t(), m.get_mpz_t());
  while (r1 > bound) {
    mpz_fdiv_q(q.get_mpz_t(), r0.get_mpz_t(), r1.get_mpz_t());
    tmp = r0 - q * r1;
    r0 = r1;
    r1 = tmp;
    tmp = t0 - q * t1;
    t0 = t1;
    t1 = tmp;
  }
  if (abs(t1) > bound || t1 == 0) return false;
  num = t1 < 0 ? mpz_class(-r1) : r1;
  den = abs(t1);
  return true;
}

// log2 of the Hadamard bound of [A | b] (with margin).
double log2_hadamard(const IntegerSystem& s) {
  double log2h = 0;
  for (std::size_t i = 0; i < s.n; ++i) {
    double sum = 0;
    for (const auto& [c, a] : s.rows[i]) sum += std::ldexp(1.0, 2 * static_cast<int>(mpz_sizeinbase(a.get_mpz_t(), 2)));
    for (int k = 0; k < 2; ++k) sum += std::ldexp(1.0, 2 * static_cast<int>(mpz_sizeinbase(s.rhs[i][k].get_mpz_t(), 2)));
    log2h += 0.5 * std::log2(sum);
  }
  return log2h;
}

// Dixon's lifting: K p-adic digits of each coordinate of A^-1 b, by the
// LU modulo p; every residual must stay divisible by p.
std::vector<std::vector<std::int32_t>> lift(const IntegerSystem& s, ModLU& lu, const std::vector<std::uint32_t>& pos,
                                            std::size_t K) {
  const std::size_t n = s.n;
  const u64 p = lu.p;
  std::vector<std::vector<std::int32_t>> digits(2 * n, std::vector<std::int32_t>(K));
  std::vector<std::array<mpz_class, 2>> r = s.rhs;
  std::vector<u64> rm(n);
  std::vector<std::int64_t> y(n);
  mpz_class acc;
  for (std::size_t step = 0; step < K; ++step)
    for (int col = 0; col < 2; ++col) {
      for (std::size_t v = 0; v < n; ++v) rm[pos[v]] = mod_of(r[v][col], p);
      lu.solve(rm);
      for (std::size_t v = 0; v < n; ++v) {
        u64 t = rm[pos[v]];
        y[v] = t > p / 2 ? static_cast<std::int64_t>(t) - static_cast<std::int64_t>(p) : static_cast<std::int64_t>(t);
        digits[2 * v + col][step] = static_cast<std::int32_t>(y[v]);
      }
      for (std::size_t i = 0; i < n; ++i) {
        acc = r[i][col];
        for (const auto& [c, a] : s.rows[i]) acc -= a * y[c];
        if (mpz_divisible_ui_p(acc.get_mpz_t(), static_cast<unsigned long>(p)) == 0)
          throw InternalError("solve_exact: a lifting residual is not divisible by p");
        mpz_divexact_ui(r[i][col].get_mpz_t(), acc.get_mpz_t(), static_cast<unsigned long>(p));
      }
    }
  return digits;
}

// The solution from its digits: combined modulo M = p^K, then each
// coordinate rationally reconstructed, the common denominator grown until
// every numerator is within sqrt(M / 2).
void reconstruct_solution(std::vector<std::vector<std::int32_t>> digits, u64 p, std::size_t K, ExactSolution& out) {
  const std::size_t n = out.numerator.size();
  // Powers p^(2^j) for combining.
  std::vector<mpz_class> pw{mpz_class(static_cast<unsigned long>(p))};
  while ((std::size_t(1) << pw.size()) < K) pw.push_back(pw.back() * pw.back());
  mpz_class M;
  mpz_ui_pow_ui(M.get_mpz_t(), static_cast<unsigned long>(p), K);
  mpz_class bound;
  mpz_sqrt(bound.get_mpz_t(), mpz_class(M / 2).get_mpz_t());
  std::vector<mpz_class> X(2 * n);
  for (std::size_t i = 0; i < 2 * n; ++i) X[i] = combine(digits[i], 0, K, pw);
  digits.clear();  // freed before the reconstruction's numbers grow
  // Denominator: grow it until every coordinate's numerator is in bounds.
  mpz_class D = 1, half = M / 2, num, den, t;
  for (std::size_t i = 0; i < 2 * n;) {
    t = X[i] * D;
    mpz_fdiv_r(t.get_mpz_t(), t.get_mpz_t(), M.get_mpz_t());
    if (t > half) t -= M;
    if (abs(t) <= bound) {
      out.numerator[i / 2][i % 2] = t;
      ++i;
      continue;
    }
    if (!reconstruct(X[i], M, bound, num, den))
      throw InternalError("solve_exact: rational reconstruction failed: the Hadamard bound is too small");
    mpz_class g;
    mpz_gcd(g.get_mpz_t(), D.get_mpz_t(), den.get_mpz_t());
    D = D / g * den;
    i = 0;  // numerators must be recomputed with the new denominator
  }
  out.denominator = D;
}

// The exact check: A * N == D * b.
void check_solution(const IntegerSystem& s, const ExactSolution& out) {
  const std::size_t n = s.n;
  const mpz_class& D = out.denominator;
  mpz_class acc;
  for (std::size_t i = 0; i < n; ++i)
    for (int col = 0; col < 2; ++col) {
      acc = 0;
      for (const auto& [c, a] : s.rows[i]) acc += a * out.numerator[c][col];
      if (acc != D * s.rhs[i][col])
        throw InternalError("solve_exact: the reconstructed solution fails row " + std::to_string(i) + " exactly");
    }
}

}  // namespace

ExactSolution solve_exact(const IntegerSystem& s, const std::vector<std::uint32_t>& order, double max_total_bits) {
  const std::size_t n = s.n;
  ExactSolution out;
  out.numerator.assign(n, {});
  out.denominator = 1;
  if (n == 0) return out;
  std::vector<std::uint32_t> pos(n);
  for (std::uint32_t k = 0; k < n; ++k) pos[order[k]] = k;
  const double log2h = log2_hadamard(s);
  if (static_cast<double>(n) * 2 * log2h > max_total_bits)
    throw Unsupported("solve_exact: the exact solution may need about " + std::to_string(static_cast<long>(2 * log2h)) +
                      " bits per coordinate for " + std::to_string(n) + " unknowns, beyond the limit of " +
                      std::to_string(static_cast<long>(max_total_bits)) + " bits in all");
  static const u64 primes[] = {2147483629ull, 2147483587ull, 2147483579ull, 2147483563ull,
                               2147483549ull, 2147483543ull, 2147483497ull, 2147483489ull};
  ModLU lu;
  lu.n = n;
  bool ok = false;
  for (u64 p : primes) {
    lu.p = p;
    if (lu.factor(s, pos)) {
      ok = true;
      break;
    }
  }
  if (!ok) throw InternalError("solve_exact: every prime divides a pivot");
  const u64 p = lu.p;
  out.prime = p;
  const std::size_t K = static_cast<std::size_t>(std::ceil((2 * log2h + 64) / std::log2(static_cast<double>(p)))) + 1;
  out.lifting_steps = K;

  reconstruct_solution(lift(s, lu, pos, K), p, K, out);
  check_solution(s, out);
  return out;
}

}  // namespace cutfold
