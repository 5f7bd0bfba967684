#include "overlap_checker.hpp"

#include <algorithm>

namespace checker {
namespace {
using P = std::array<mpq_class, 2>;

mpq_class cross(const P& a, const P& b, const P& c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
}

// The closed triangle t (orientation s) intersected with polygon poly.
std::vector<P> clip(const std::vector<P>& poly, const std::array<P, 3>& t, int s) {
  std::vector<P> cur = poly;
  for (int e = 0; e < 3 && !cur.empty(); ++e) {
    const P &A = t[e], &B = t[(e + 1) % 3];
    std::vector<P> next;
    for (std::size_t i = 0; i < cur.size(); ++i) {
      const P &p = cur[i], &q = cur[(i + 1) % cur.size()];
      mpq_class sp = cross(A, B, p) * s, sq = cross(A, B, q) * s;
      if (sgn(sp) >= 0) next.push_back(p);
      if ((sgn(sp) > 0 && sgn(sq) < 0) || (sgn(sp) < 0 && sgn(sq) > 0)) {
        mpq_class lambda = sp / (sp - sq);
        next.push_back({p[0] + lambda * (q[0] - p[0]), p[1] + lambda * (q[1] - p[1])});
      }
    }
    cur.swap(next);
  }
  return cur;
}
}  // namespace

bool brute_force_injective(const SmallMap& m) {
  const std::size_t F = m.uv_faces.size();
  std::vector<int> orient(F);
  for (std::size_t f = 0; f < F; ++f) {
    const auto& t = m.uv_faces[f];
    orient[f] = sgn(cross(m.uv[t[0]], m.uv[t[1]], m.uv[t[2]]));
    if (orient[f] == 0) return false;
  }
  std::vector<int> v_of(m.uv.size(), -1);
  for (std::size_t f = 0; f < F; ++f)
    for (int k = 0; k < 3; ++k) {
      int t = m.uv_faces[f][k], v = m.v_faces[f][k];
      if (v_of[t] >= 0 && v_of[t] != v) return false;
      v_of[t] = v;
    }
  for (std::size_t f = 0; f < F; ++f)
    for (std::size_t g = f + 1; g < F; ++g) {
      std::array<P, 3> tf{m.uv[m.uv_faces[f][0]], m.uv[m.uv_faces[f][1]], m.uv[m.uv_faces[f][2]]};
      std::vector<P> tg{m.uv[m.uv_faces[g][0]], m.uv[m.uv_faces[g][1]], m.uv[m.uv_faces[g][2]]};
      std::vector<P> shared;
      int count = 0;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          if (m.v_faces[f][i] == m.v_faces[g][j] && tf[i] == tg[j]) {
            shared.push_back(tf[i]);
            ++count;
          }
      if (count == 3) return false;
      for (const P& p : clip(tg, tf, orient[f]))
        if (std::find(shared.begin(), shared.end(), p) == shared.end()) return false;
    }
  return true;
}

std::size_t brute_force_overlapping_pairs(const SmallMap& m) {
  const std::size_t F = m.uv_faces.size();
  std::vector<int> orient(F);
  for (std::size_t f = 0; f < F; ++f) {
    const auto& t = m.uv_faces[f];
    orient[f] = sgn(cross(m.uv[t[0]], m.uv[t[1]], m.uv[t[2]]));
  }
  std::size_t pairs = 0;
  for (std::size_t f = 0; f < F; ++f) {
    if (orient[f] == 0) continue;
    const std::array<P, 3> tf{m.uv[m.uv_faces[f][0]], m.uv[m.uv_faces[f][1]], m.uv[m.uv_faces[f][2]]};
    for (std::size_t g = f + 1; g < F; ++g) {
      if (orient[g] == 0) continue;
      const std::vector<P> tg{m.uv[m.uv_faces[g][0]], m.uv[m.uv_faces[g][1]], m.uv[m.uv_faces[g][2]]};
      const std::vector<P> c = clip(tg, tf, orient[f]);
      mpq_class twice_area = 0;
      for (std::size_t i = 0; i + 2 < c.size(); ++i) twice_area += cross(c[0], c[i + 1], c[i + 2]);
      if (sgn(twice_area) != 0) ++pairs;
    }
  }
  return pairs;
}

}  // namespace checker
