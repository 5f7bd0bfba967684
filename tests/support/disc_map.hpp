// A drawing of a disc as the independent checker's input (its uv as exact
// rationals: the exact dyadics when the drawing has them, else its doubles;
// faces by disc vertex for uv and by surface vertex for 3D), so
// in-memory drawings are judged without writing files.
#pragma once

#include "cutfold/cut/disc.hpp"
#include "cutfold/core/drawing.hpp"
#include "independent_checker.hpp"
#include "overlap_checker.hpp"

// The exact value of a drawing's coordinate: its dyadic when it has one.
inline mpq_class exact_coordinate(const cutfold::Drawing& d, std::size_t v, int k) {
  if (d.exact_uv.empty()) return mpq_class(d.uv[v][k]);
  const cutfold::Dyadic& q = d.exact_uv[v][k];
  mpq_class r(q.mantissa);
  if (q.exponent >= 0) mpq_mul_2exp(r.get_mpq_t(), r.get_mpq_t(), static_cast<mp_bitcnt_t>(q.exponent));
  else mpq_div_2exp(r.get_mpq_t(), r.get_mpq_t(), static_cast<mp_bitcnt_t>(-q.exponent));
  return r;
}

inline checker::ObjMap obj_map(const cutfold::Disc& disc, const cutfold::Drawing& d) {
  checker::ObjMap map;
  const auto& dd = disc.data();
  for (const auto& p : dd.points) map.v.push_back(p);
  for (std::size_t v = 0; v < d.uv.size(); ++v) map.vt.push_back({exact_coordinate(d, v, 0), exact_coordinate(d, v, 1)});
  for (const auto& t : dd.triangles) {
    map.ft.push_back({static_cast<int>(t[0]), static_cast<int>(t[1]), static_cast<int>(t[2])});
    map.fv.push_back({static_cast<int>(dd.surface_vertex[t[0]]), static_cast<int>(dd.surface_vertex[t[1]]),
                      static_cast<int>(dd.surface_vertex[t[2]])});
  }
  return map;
}

// The same drawing as the brute-force overlap checker takes it.
inline checker::SmallMap small_map(const cutfold::Disc& disc, const cutfold::Drawing& d) {
  checker::SmallMap m;
  for (std::size_t v = 0; v < d.uv.size(); ++v) m.uv.push_back({exact_coordinate(d, v, 0), exact_coordinate(d, v, 1)});
  for (const auto& t : disc.triangles()) {
    m.uv_faces.push_back({static_cast<int>(t[0]), static_cast<int>(t[1]), static_cast<int>(t[2])});
    const auto& sv = disc.data().surface_vertex;
    m.v_faces.push_back({static_cast<int>(sv[t[0]]), static_cast<int>(sv[t[1]]), static_cast<int>(sv[t[2]])});
  }
  return m;
}
