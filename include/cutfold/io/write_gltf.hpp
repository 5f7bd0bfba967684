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

// A texture map as glTF: per vertex its position (rounded to float32) and
// its uv, written as float32 TEXCOORD_0 exactly as given, with no flip:
// callers give float32 values (a certified map's float32 uv are then the
// very numbers in the file), and the texture is embedded upside down
// instead (glTF's image origin is its top left, the OBJ's uv origin the
// image's bottom left), so a viewer shows what the OBJ shows. `texture_png`
// must be that flipped image's PNG (texture_for_gltf). One scene, node,
// mesh and primitive; POSITION with min and max; uint32 indices; a
// double-sided material with the embedded base colour texture. Throws
// Unsupported when the sizes disagree, a triangle names a missing vertex,
// or a uv is not a float32 value. Cost: linear in the mesh.
struct TexturedGlb {
  std::vector<std::array<double, 3>> positions;
  std::vector<std::array<double, 2>> uv;  // float32 values, OBJ convention (v up)
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::string texture_png;               // flipped vertically: row 0 is v = 0
  std::string generator = "cutfold texture";
};
std::string glb_textured(const TexturedGlb& mesh);

}  // namespace cutfold
