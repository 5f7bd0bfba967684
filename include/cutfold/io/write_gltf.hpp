// glTF 2.0 binary (.glb) with a morph target: the morph's modified-A as the
// base mesh and modified-B as one morph target, so a standard viewer plays
// the morph (Khronos glTF 2.0 specification, sections "Binary glTF Layout"
// and "Morph Targets").
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace cutfold {

struct MorphMesh {
  std::vector<std::array<double, 3>> positions_a, normals_a;  // the base (t = 0)
  std::vector<std::array<double, 3>> positions_b, normals_b;  // the target (t = 1), same vertices
  std::vector<std::array<std::uint32_t, 3>> triangles;        // shared by both
  // Optional: per vertex its point of the square (OBJ convention, v up),
  // written as TEXCOORD_0 (v flipped, glTF's convention) with a material
  // whose base colour is `texture_png`, embedded.
  std::vector<std::array<double, 2>> uv;
  std::string texture_png;
};

// The .glb bytes: one scene, one node, one mesh of one triangle primitive
// with POSITION and NORMAL (float32) and uint32 indices, one morph target
// holding B - A for positions and normals (float32 displacements, as the
// specification defines targets), mesh weights [0], and an animation that
// runs the weight from 0 to 1 over `seconds`. Every accessor carries min
// and max where the specification requires them (POSITION, and the
// target's POSITION, the animation's input), every buffer view is 4-byte
// aligned, the JSON chunk is padded with spaces and the binary chunk with
// zeros. Throws Unsupported when the sizes disagree or a triangle names a
// missing vertex. Cost: linear in the mesh.
std::string glb_morph(const MorphMesh& mesh, double seconds = 2.0);

}  // namespace cutfold
