// Generated shapes for the map-quality tests: an elongated capsule,
// plates opened by removing faces (surfaces with boundary), and a flat
// strip given as a disc.
#pragma once

#include <cmath>
#include <random>
#include <set>

#include "cutfold/cut/disc.hpp"
#include "cutfold/mesh/generate.hpp"
#include "cutfold/mesh/soup.hpp"

// A closed capsule along z: a cylinder of radius 1 and length `length`
// between two hemispheres, `seg` vertices per ring.
inline cutfold::PolygonSoup capsule_soup(double length, int seg = 24) {
  cutfold::PolygonSoup s;
  s.source = "capsule(length=" + std::to_string(length) + ")";
  const double pi = std::acos(-1.0);
  std::vector<std::pair<double, double>> rings;  // (z, radius)
  const int cap = seg / 4;
  for (int i = 1; i <= cap; ++i) {
    double a = -pi / 2 + pi / 2 * i / cap;
    rings.emplace_back(-length / 2 + std::sin(a), std::cos(a));
  }
  const int nz = static_cast<int>(length * seg / (2 * pi));
  for (int i = 1; i < nz; ++i) rings.emplace_back(-length / 2 + 1 + (length - 2) * i / nz, 1.0);
  for (int i = 0; i < cap; ++i) {
    double a = pi / 2 * i / cap;
    rings.emplace_back(length / 2 - 1 + std::sin(a), std::cos(a));
  }
  s.points.push_back({0, 0, -length / 2});
  for (auto [z, r] : rings)
    for (int k = 0; k < seg; ++k) s.points.push_back({r * std::cos(2 * pi * k / seg), r * std::sin(2 * pi * k / seg), z});
  s.points.push_back({0, 0, length / 2});
  auto tri = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    s.indices.insert(s.indices.end(), {a, b, c});
    s.offsets.push_back(static_cast<std::uint32_t>(s.indices.size()));
    s.polygon_line.push_back(-1);
  };
  const auto n = static_cast<std::uint32_t>(seg);
  for (std::uint32_t k = 0; k < n; ++k) tri(0, 1 + (k + 1) % n, 1 + k);
  for (std::uint32_t j = 0; j + 1 < rings.size(); ++j) {
    std::uint32_t a = 1 + j * n, b = 1 + (j + 1) * n;
    for (std::uint32_t k = 0; k < n; ++k) {
      std::uint32_t k1 = (k + 1) % n;
      tri(a + k, a + k1, b + k1);
      tri(a + k, b + k1, b + k);
    }
  }
  const auto top = static_cast<std::uint32_t>(s.points.size() - 1), last = 1 + static_cast<std::uint32_t>(rings.size() - 1) * n;
  for (std::uint32_t k = 0; k < n; ++k) tri(last + k, last + (k + 1) % n, top);
  s.point_line.assign(s.points.size(), -1);
  return s;
}

// A generated plate with `holes` faces removed whose vertex sets are
// pairwise disjoint, so each removal opens one boundary loop and every
// vertex stays a manifold vertex.
inline cutfold::PolygonSoup opened_plate_soup(int genus, int resolution, int holes, std::uint64_t seed) {
  cutfold::PlateOptions o;
  o.genus = genus;
  o.resolution = resolution;
  o.seed = seed;
  cutfold::PolygonSoup in = cutfold::generate_plate_surface(o), out;
  out.source = in.source + " with " + std::to_string(holes) + " holes";
  out.points = in.points;
  out.point_line = in.point_line;
  std::mt19937_64 rng(seed + 7);
  std::vector<std::size_t> order(in.polygon_count());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), rng);
  std::set<std::uint32_t> used;
  std::set<std::size_t> removed;
  for (std::size_t f : order) {
    if (static_cast<int>(removed.size()) == holes) break;
    bool free = true;
    for (auto k = in.offsets[f]; k < in.offsets[f + 1]; ++k) free = free && !used.count(in.indices[k]);
    if (!free) continue;
    removed.insert(f);
    for (auto k = in.offsets[f]; k < in.offsets[f + 1]; ++k) used.insert(in.indices[k]);
  }
  for (std::size_t f = 0; f < in.polygon_count(); ++f) {
    if (removed.count(f)) continue;
    for (auto k = in.offsets[f]; k < in.offsets[f + 1]; ++k) out.indices.push_back(in.indices[k]);
    out.offsets.push_back(static_cast<std::uint32_t>(out.indices.size()));
    out.polygon_line.push_back(-1);
  }
  return out;
}

// A flat strip of n x m square cells of side h (z = 0), each cut along a
// diagonal, its boundary counter-clockwise: a disc (not chord-split) whose
// boundary is 2 (n + m) h long around an area of n m h^2.
inline cutfold::Disc strip_disc(int n, int m, double h) {
  cutfold::DiscData d;
  auto id = [&](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j <= m; ++j)
    for (int i = 0; i <= n; ++i) d.points.push_back({i * h, j * h, 0});
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      d.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      d.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  for (int i = 0; i < n; ++i) d.boundary.push_back(id(i, 0));
  for (int j = 0; j < m; ++j) d.boundary.push_back(id(n, j));
  for (int i = n; i > 0; --i) d.boundary.push_back(id(i, m));
  for (int j = m; j > 0; --j) d.boundary.push_back(id(0, j));
  for (std::uint32_t v = 0; v < d.points.size(); ++v) {
    d.surface_vertex.push_back(v);
    d.input_vertex.push_back(v);
  }
  d.mesh_vertices = static_cast<std::uint32_t>(d.points.size());
  return cutfold::Disc::make(d, "strip");
}
