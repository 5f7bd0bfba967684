// One fuzz input through a reader and everything after it. Shared by the
// deterministic mutation driver (test_fuzz.cpp, in the test suite) and the
// libFuzzer targets (fuzz_target.cpp, built with -DCUTFOLD_FUZZ=ON and clang).
#pragma once

#include <string>

namespace fuzz {

enum class Kind { Off, Obj, Ply, Stl, UvObj, SideFile, Correspondence, Landmarks, BatchList, BatchResults };

const char* extension(Kind kind);

// Runs the bytes as a file of this kind: for meshes, the reader, the
// surface checks and, on small surfaces, the whole default pipeline; for a
// uv OBJ, read_uv_map and certify_uv_map; for a side file, read_exact_uv
// on the seed atlas (5 vt) and certify_uv_map; for a correspondence file,
// read_correspondence and verify_correspondence against a tetrahedron and
// an octahedron (the seed's meshes), the areas summed too; for a landmark
// file, read_landmarks and landmark_vertices against the same two meshes;
// for a batch list, its inputs in every shard of 3 (each input in exactly
// one shard, in order); for a batch results.jsonl, the resume's reading
// (done_inputs) for a texture run. Returns an empty string when
// the run ended in a result or in one cutfold::Error of a documented kind
// whose message is one printable line of at most 400 characters; otherwise
// what went wrong (an internal error, another exception, a bad message).
std::string run_one(Kind kind, const std::string& bytes);

}  // namespace fuzz
