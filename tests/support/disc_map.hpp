// A drawing of a disc as the independent checker's input (its uv as exact
// rationals, faces by disc vertex for uv and by surface vertex for 3D), so
// in-memory drawings are judged without writing files.
#pragma once

#include "cutfold/cut/disc.hpp"
#include "cutfold/draw/drawing.hpp"
#include "independent_checker.hpp"
#include "overlap_checker.hpp"

inline checker::ObjMap obj_map(const cutfold::Disc& disc, const cutfold::Drawing& d) {
  checker::ObjMap map;
  const auto& dd = disc.data();
  for (const auto& p : dd.points) map.v.push_back(p);
  for (const auto& uv : d.uv) map.vt.push_back({mpq_class(uv[0]), mpq_class(uv[1])});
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
  for (const auto& p : d.uv) m.uv.push_back({mpq_class(p[0]), mpq_class(p[1])});
  for (const auto& t : disc.triangles()) {
    m.uv_faces.push_back({static_cast<int>(t[0]), static_cast<int>(t[1]), static_cast<int>(t[2])});
    const auto& sv = disc.data().surface_vertex;
    m.v_faces.push_back({static_cast<int>(sv[t[0]]), static_cast<int>(sv[t[1]]), static_cast<int>(sv[t[2]])});
  }
  return m;
}
