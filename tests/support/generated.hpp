// The generated families the property tests loop over.
#pragma once

#include <string>
#include <vector>

#include "cutfold/cut/open_along_cut.hpp"
#include "cutfold/mesh/generate.hpp"

struct GeneratedCase {
  cutfold::PlateOptions options;
  std::string label() const {
    return "genus " + std::to_string(options.genus) + " resolution " + std::to_string(options.resolution) +
           " seed " + std::to_string(options.seed);
  }
};

// Genus 0..6, two sizes, three seeds (0 is unshuffled; others relabel
// vertices, shuffle faces, flip diagonals, jitter positions).
inline std::vector<GeneratedCase> generated_cases() {
  std::vector<GeneratedCase> out;
  for (int g = 0; g <= 6; ++g)
    for (int r : {1, 2})
      for (std::uint64_t seed : {0u, 11u, 12345u}) {
        GeneratedCase c;
        c.options.genus = g;
        c.options.resolution = r;
        c.options.seed = seed;
        c.options.smoothing = seed % 2 ? 5 : 30;
        out.push_back(c);
      }
  return out;
}

// A generated plate, cut and opened into a disc (before chord splitting).
inline cutfold::Disc opened_plate(int genus, int resolution, std::uint64_t seed) {
  cutfold::PlateOptions o;
  o.genus = genus;
  o.resolution = resolution;
  o.seed = seed;
  cutfold::ClosedMesh m = cutfold::ClosedMesh::from(cutfold::build_surface(cutfold::generate_plate_surface(o)));
  return cutfold::open_along_cut(m, cutfold::find_cut(m));
}
