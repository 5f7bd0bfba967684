// Landmarks of a morph: pairs of vertices of A and B that the
// correspondence must send onto each other, read from a file or given in
// code, checked against both meshes; the automatic set used when none are
// given; and the similarity that best fits B's landmarks onto A's.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "cutfold/mesh/surface.hpp"

namespace cutfold {

// A landmark pair as the files number their points (0-based).
using LandmarkPair = std::array<std::int64_t, 2>;

// Reads PAIRS.txt: one pair "IA IB" per line, '#' starts a comment, blank
// lines allowed. Throws IoError (cannot read) or ParseError naming the file
// and line (not two non-negative integers, a number beyond 2^63, a line of
// more than 4096 characters, more than 100000 pairs). The indices are
// checked against the meshes by landmark_vertices. Cost: linear in the file.
struct LandmarkFile {
  std::vector<LandmarkPair> pairs;
  std::vector<std::int64_t> lines;  // per pair: its 1-based line
  std::string path;
};
LandmarkFile read_landmarks(const std::string& path);

// The pairs as mesh vertices of A and B. Throws ParseError naming the pair
// (its line when `file` is given, else its 0-based position in `pairs` as
// "pair K" of `what`): an index beyond the file's points, a point that no
// face uses (dropped when the surface was built), the same vertex of A or
// of B in two pairs. Cost: O(V + n log n).
std::vector<std::array<std::uint32_t, 2>> landmark_vertices(const std::vector<LandmarkPair>& pairs,
                                                            const ConnectedMesh& a, const ConnectedMesh& b,
                                                            const LandmarkFile* file = nullptr,
                                                            const std::string& what = "landmarks");

// The automatic landmarks, when a morph is given none: both surfaces
// placed in their principal frames (the vertices' area-weighted centroid
// and covariance; axes by decreasing variance), B's frame turned by the one
// of the four proper sign choices of its axes that brings its vertices
// nearest A's (mean nearest-neighbour distance over at most 512 vertices
// of each, coordinates over each surface's root mean square radius); then
// for each direction +-e_k of an axis determined on both surfaces (its
// variance more than a tenth from each other axis's: the cross axes of a
// body of revolution are not), or of all three when none is, the vertex of
// A and the vertex of B farthest along it. A pair repeating a vertex of an
// earlier one is dropped, so 1 to 6 pairs. Deterministic. Cost: O(V) plus
// 4 * 512^2 distances.
std::vector<std::array<std::uint32_t, 2>> automatic_landmarks(const ConnectedMesh& a, const ConnectedMesh& b);

// The similarity q = scale * R p + t (R a rotation) minimizing the summed
// squared distances from the moved `from` points to `to` (Umeyama 1991, by
// Eigen::umeyama; reflections excluded). Needs at least 3 pairs; with
// collinear points the rotation about their line is not determined (then
// any minimizer). Throws Unsupported for fewer than 3 pairs or sizes that
// differ.
struct Similarity {
  double scale = 1;
  std::array<std::array<double, 3>, 3> rotation{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
  std::array<double, 3> translation{0, 0, 0};
  double rms_before = 0, rms_after = 0;  // root mean square distance of the pairs before and after moving
  std::array<double, 3> apply(const std::array<double, 3>& p) const;
};
Similarity fit_similarity(const std::vector<std::array<double, 3>>& from, const std::vector<std::array<double, 3>>& to);

}  // namespace cutfold
