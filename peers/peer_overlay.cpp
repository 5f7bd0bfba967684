#include "peer_overlay.hpp"

#include <CGAL/Arr_default_overlay_traits.h>
#include <CGAL/Arr_extended_dcel.h>
#include <CGAL/Arr_overlay_2.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace peer {
namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using Traits = CGAL::Arr_segment_traits_2<K>;
using Arr = CGAL::Arrangement_2<Traits, CGAL::Arr_face_extended_dcel<Traits, int>>;
using Res = CGAL::Arrangement_2<Traits, CGAL::Arr_face_extended_dcel<Traits, std::pair<int, int>>>;
struct Combine {
  std::pair<int, int> operator()(int a, int b) const { return {a, b}; }
};
using OverlayTraits = CGAL::Arr_face_overlay_traits<Arr, Arr, Res, Combine>;

template <typename E>
mpq_class to_mpq(const E& x) {
  if constexpr (std::is_same_v<E, mpq_class>)
    return x;
  else
    return mpq_class(x.mpq());
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void build(const cutfold::Disc& d, const cutfold::Drawing& dr, Arr& arr) {
  if (!dr.exact_uv.empty()) throw std::runtime_error("cgal_overlay: big-float drawings are not supported");
  std::vector<Traits::X_monotone_curve_2> segs;
  std::map<std::pair<std::uint32_t, std::uint32_t>, bool> seen;
  for (const auto& t : d.triangles())
    for (int k = 0; k < 3; ++k) {
      std::uint32_t u = t[k], v = t[(k + 1) % 3];
      if (!seen.emplace(std::minmax(u, v), true).second) continue;
      segs.emplace_back(K::Point_2(dr.uv[u][0], dr.uv[u][1]), K::Point_2(dr.uv[v][0], dr.uv[v][1]));
    }
  CGAL::insert_non_intersecting_curves(arr, segs.begin(), segs.end());
  // Each bounded face is one triangle: find it by its three corners.
  std::map<std::pair<double, double>, std::uint32_t> vertex;
  for (std::uint32_t i = 0; i < dr.uv.size(); ++i) vertex.emplace(std::make_pair(dr.uv[i][0], dr.uv[i][1]), i);
  std::map<std::array<std::uint32_t, 3>, int> triangle;
  for (std::size_t f = 0; f < d.triangles().size(); ++f) {
    auto key = d.triangles()[f];
    std::sort(key.begin(), key.end());
    triangle.emplace(key, static_cast<int>(f));
  }
  for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f) {
    f->set_data(-1);
    if (f->is_unbounded()) continue;
    std::vector<std::uint32_t> corners;
    auto h = f->outer_ccb();
    do {
      const auto& p = h->source()->point();
      corners.push_back(vertex.at({CGAL::to_double(p.x()), CGAL::to_double(p.y())}));
    } while (++h != f->outer_ccb());
    if (corners.size() != 3) throw std::runtime_error("cgal_overlay: a face of a drawing is not a triangle");
    std::array<std::uint32_t, 3> key{corners[0], corners[1], corners[2]};
    std::sort(key.begin(), key.end());
    f->set_data(triangle.at(key));
  }
}

}  // namespace

CgalOverlay cgal_overlay(const cutfold::Disc& a, const cutfold::Drawing& da, const cutfold::Disc& b,
                         const cutfold::Drawing& db, bool collect) {
  CgalOverlay out;
  auto t0 = std::chrono::steady_clock::now();
  Arr arr_a, arr_b;
  build(a, da, arr_a);
  build(b, db, arr_b);
  out.build_ms = ms_since(t0);
  t0 = std::chrono::steady_clock::now();
  Res res;
  OverlayTraits traits;
  CGAL::overlay(arr_a, arr_b, res, traits);
  out.overlay_ms = ms_since(t0);
  out.edges = res.number_of_edges();
  out.vertices = res.number_of_vertices();
  for (auto f = res.faces_begin(); f != res.faces_end(); ++f) {
    if (f->is_unbounded()) continue;
    ++out.faces;
    if (collect)
      out.face_pairs.push_back({static_cast<std::uint32_t>(f->data().first), static_cast<std::uint32_t>(f->data().second)});
  }
  if (collect) {
    for (auto v = res.vertices_begin(); v != res.vertices_end(); ++v)
      out.points.push_back({to_mpq(CGAL::exact(v->point().x())), to_mpq(CGAL::exact(v->point().y()))});
    std::sort(out.face_pairs.begin(), out.face_pairs.end());
    std::sort(out.points.begin(), out.points.end());
  }
  return out;
}

}  // namespace peer
