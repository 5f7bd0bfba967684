#include "cutfold/graph/embedding.hpp"

#include "cutfold/graph/boost_skeleton.hpp"

#include <algorithm>
#include <boost/graph/planar_face_traversal.hpp>
#include <set>

namespace cutfold {
namespace {

struct FaceCollector : public boost::planar_face_traversal_visitor {
  std::vector<std::vector<std::uint32_t>> faces;
  void begin_face() { faces.emplace_back(); }
  template <class V>
  void next_vertex(V v) {
    faces.back().push_back(static_cast<std::uint32_t>(v));
  }
};

bool same_cycle(const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b) {
  if (a.size() != b.size() || a.empty()) return false;
  auto it = std::find(a.begin(), a.end(), b[0]);
  if (it == a.end()) return false;
  std::size_t s = static_cast<std::size_t>(it - a.begin()), n = a.size();
  bool fwd = true, bwd = true;
  for (std::size_t i = 0; i < n; ++i) {
    fwd &= a[(s + i) % n] == b[i];
    bwd &= a[(s + n - i) % n] == b[i];
  }
  return fwd || bwd;
}

}  // namespace

namespace {
// Checks traced faces (vertex cycles) against the skeleton: Euler's
// formula, every triangle once, the boundary once.
EmbeddingVerdict judge_faces(const Skeleton& s, const std::vector<std::vector<std::uint32_t>>& faces) {
  EmbeddingVerdict r;
  r.faces_traced = faces.size();
  const long chi = static_cast<long>(s.vertices) - static_cast<long>(s.edges.size()) + static_cast<long>(faces.size());
  if (chi != 2) {
    r.problem = "the rotation system traces " + std::to_string(faces.size()) + " faces: V - E + F = " +
                std::to_string(chi) + ", not 2, so it is no planar embedding";
    return r;
  }
  std::vector<std::array<std::uint32_t, 3>> tris;
  tris.reserve(s.triangles.size());
  for (auto t : s.triangles) {
    std::sort(t.begin(), t.end());
    tris.push_back(t);
  }
  std::sort(tris.begin(), tris.end());
  std::vector<char> used(tris.size(), 0);
  std::size_t outer = 0;
  for (const auto& f : faces) {
    if (f.size() == 3) {
      std::array<std::uint32_t, 3> t{f[0], f[1], f[2]};
      std::sort(t.begin(), t.end());
      auto it = std::lower_bound(tris.begin(), tris.end(), t);
      if (it != tris.end() && *it == t && !used[it - tris.begin()]) {
        used[it - tris.begin()] = 1;
        continue;
      }
    }
    if (outer == 0 && same_cycle(f, s.outer)) {
      ++outer;
      continue;
    }
    r.problem = "a traced face of " + std::to_string(f.size()) + " vertices (through vertex " + std::to_string(f[0]) +
                ") is neither a triangle of the disc nor its boundary";
    return r;
  }
  if (outer != 1 || std::count(used.begin(), used.end(), 0) != 0) {
    r.problem = "the traced faces are not the disc's triangles and its boundary once each";
    return r;
  }
  r.ok = true;
  return r;
}

bool rotation_lists_ok(const Skeleton& s, EmbeddingVerdict& r) {
  std::vector<std::uint32_t> deg(s.vertices, 0);
  for (const auto& e : s.edges) {
    ++deg[e[0]];
    ++deg[e[1]];
  }
  for (std::size_t v = 0; v < s.vertices; ++v) {
    if (s.rotation[v].size() != deg[v]) {
      r.problem = "vertex " + std::to_string(v) + ": the rotation lists " + std::to_string(s.rotation[v].size()) +
                  " edges but the vertex has " + std::to_string(deg[v]);
      return false;
    }
    for (auto e : s.rotation[v])
      if (e >= s.edges.size() || (s.edges[e][0] != v && s.edges[e][1] != v)) {
        r.problem = "vertex " + std::to_string(v) + ": its rotation lists edge " + std::to_string(e) + " not at it";
        return false;
      }
  }
  return true;
}
}  // namespace

EmbeddingVerdict verify_rotation_system(const Skeleton& s) {
  EmbeddingVerdict r;
  if (!rotation_lists_ok(s, r)) return r;
  // Darts: dart 2e + k leaves edges[e][k]. pos[2e + k] is its place in the
  // rotation of its tail. The face to the left of u->w continues at w with
  // the edge before e in w's counter-clockwise rotation.
  const std::size_t E = s.edges.size();
  std::vector<std::uint32_t> pos(2 * E, UINT32_MAX);
  for (std::uint32_t v = 0; v < s.vertices; ++v)
    for (std::uint32_t i = 0; i < s.rotation[v].size(); ++i) {
      std::uint32_t e = s.rotation[v][i];
      std::uint32_t dart = 2 * e + (s.edges[e][0] == v ? 0 : 1);
      if (pos[dart] != UINT32_MAX) {
        r.problem = "vertex " + std::to_string(v) + " lists edge " + std::to_string(e) + " twice";
        return r;
      }
      pos[dart] = i;
    }
  std::vector<char> seen(2 * E, 0);
  std::vector<std::vector<std::uint32_t>> faces;
  for (std::uint32_t d0 = 0; d0 < 2 * E; ++d0) {
    if (seen[d0]) continue;
    faces.emplace_back();
    std::uint32_t d = d0;
    while (!seen[d]) {
      seen[d] = 1;
      std::uint32_t e = d / 2, tail = s.edges[e][d % 2], head = s.edges[e][1 - d % 2];
      faces.back().push_back(tail);
      const auto& rot = s.rotation[head];
      std::uint32_t j = pos[2 * e + (1 - d % 2)];  // e's place at head
      std::uint32_t f = rot[(j + rot.size() - 1) % rot.size()];
      d = 2 * f + (s.edges[f][0] == head ? 0 : 1);
    }
    if (d != d0) {
      r.problem = "face tracing from edge " + std::to_string(d0 / 2) + " does not close";
      return r;
    }
  }
  return judge_faces(s, faces);
}

EmbeddingVerdict verify_rotation_system_boost(const Skeleton& s) {
  EmbeddingVerdict r;
  if (!rotation_lists_ok(s, r)) return r;
  BoostSkeleton b = boost_skeleton(s);
  FaceCollector fc;
  boost::planar_face_traversal(b.g, boost::make_iterator_property_map(b.embedding.begin(), boost::get(boost::vertex_index, b.g)),
                               fc, boost::get(boost::edge_index, b.g));
  return judge_faces(s, fc.faces);
}

}  // namespace cutfold
