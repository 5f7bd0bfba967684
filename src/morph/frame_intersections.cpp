// frame_self_intersections: CGAL's self-intersection test on one frame.
// (Its own translation unit: Polygon_mesh_processing is heavy to compile.)
#include "cutfold/morph/frame_intersections.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <chrono>
#include <iterator>

namespace cutfold {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
using Face = Mesh::Face_index;

// Counts pairs written to it, and stops the search (by throwing) past `most`.
struct Counter {
  std::size_t* count;
  std::size_t most;
  struct Full {};
  Counter& operator*() { return *this; }
  Counter& operator++() { return *this; }
  Counter operator++(int) { return *this; }
  Counter& operator=(const std::pair<Face, Face>&) {
    if (++*count >= most) throw Full{};
    return *this;
  }
  using iterator_category = std::output_iterator_tag;
  using value_type = void;
  using difference_type = std::ptrdiff_t;
  using pointer = void;
  using reference = void;
};

}  // namespace

FrameIntersections frame_self_intersections(const std::vector<std::array<double, 3>>& points,
                                            const std::vector<std::array<std::uint32_t, 3>>& triangles,
                                            std::size_t most) {
  const auto t0 = std::chrono::steady_clock::now();
  Mesh m;
  m.reserve(static_cast<Mesh::size_type>(points.size()), static_cast<Mesh::size_type>(3 * triangles.size() / 2),
            static_cast<Mesh::size_type>(triangles.size()));
  for (const auto& p : points) m.add_vertex(K::Point_3(p[0], p[1], p[2]));
  for (const auto& t : triangles)
    m.add_face(Mesh::Vertex_index(t[0]), Mesh::Vertex_index(t[1]), Mesh::Vertex_index(t[2]));
  FrameIntersections r;
  try {
    CGAL::Polygon_mesh_processing::self_intersections(m, Counter{&r.pairs, most});
  } catch (const Counter::Full&) {
    r.capped = true;
  }
  r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace cutfold
