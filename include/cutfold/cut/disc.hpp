// Disc: a triangulated closed disc with a map back to the surface it was cut
// from. Only make_disc builds one, and it checks that it is a disc.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace cutfold {

struct DiscData {
  // Disc faces as disc vertex indices, counter-clockwise in the orientation
  // of the surface they came from.
  std::vector<std::array<std::uint32_t, 3>> triangles;
  // The boundary loop as disc vertices, with the disc on its left (so a
  // convex placement in this order is counter-clockwise).
  std::vector<std::uint32_t> boundary;
  // disc vertex -> surface vertex (index into `points`). Vertices on the cut
  // have one disc vertex per side.
  std::vector<std::uint32_t> surface_vertex;
  // The surface the disc covers: the closed mesh's vertices first (in mesh
  // order), then the midpoints that chord splitting added.
  std::vector<std::array<double, 3>> points;
  // points index -> index of the point in the input file; -1 for midpoints.
  std::vector<std::int64_t> input_vertex;
  // For each midpoint (points index >= mesh_vertices): the two points of the
  // edge it splits, in the order of the table.
  std::vector<std::array<std::uint32_t, 2>> midpoint_of;
  std::size_t mesh_vertices = 0;  // number of points that are mesh vertices
};

// Whether triangles on vertices 0 .. V-1 form a triangulated closed disc,
// from the triangles alone: every edge has one or two faces and two faces
// on an edge run it in opposite directions; the faces are connected; every
// vertex is used; V - E + F = 1; the edges with one face form exactly one
// loop. Returns "" and the loop (the disc on its left) in `loop` when they
// do, else the first problem found. Cost: O(F log F).
std::string disc_problem(const std::vector<std::array<std::uint32_t, 3>>& triangles, std::size_t vertices,
                         std::vector<std::uint32_t>* loop = nullptr);

class Disc {
 public:
  // Checks disc_problem on the triangles, that `boundary` walks the loop
  // in its direction, and that the tables have matching sizes. Throws InternalError naming what failed:
  // every disc is made by cutfold's own stages, so a failure is a bug.
  // Cost: O(F log F).
  static Disc make(DiscData data, const char* made_by);

  const DiscData& data() const { return d_; }
  std::size_t vertex_count() const { return d_.surface_vertex.size(); }
  const std::vector<std::array<std::uint32_t, 3>>& triangles() const { return d_.triangles; }
  const std::vector<std::uint32_t>& boundary() const { return d_.boundary; }

 private:
  explicit Disc(DiscData d) : d_(std::move(d)) {}
  DiscData d_;
};

}  // namespace cutfold
