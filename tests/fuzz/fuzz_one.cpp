#include "fuzz_one.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "cutfold/certify/uv_map.hpp"
#include "cutfold/error.hpp"
#include "cutfold/io/read_uv_map.hpp"
#include "cutfold/mesh/surface.hpp"
#include "cutfold/morph/correspondence.hpp"
#include "cutfold/morph/landmarks.hpp"
#include "batch.hpp"  // the command's list and resume readers (src/cli, built into this target)
#include "cutfold/pipeline.hpp"

namespace fuzz {
namespace {

const char* kSeedAtlas =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 1\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\n"
    "f 1/1 2/2 3/3 4/4\nf 1/1 2/2 5/5\nf 2/2 3/3 5/5\n";

std::string temp_file(const std::string& tag, const std::string& bytes) {
  static int counter = 0;
  std::filesystem::path p = std::filesystem::temp_directory_path() /
                            ("cutfold-fuzz-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + tag);
  std::ofstream(p, std::ios::binary) << bytes;
  return p.string();
}

std::string judge(const cutfold::Error& e) {
  if (e.kind() == cutfold::ErrorKind::Internal) return std::string("internal error: ") + e.what();
  const std::string m = e.what();
  if (m.size() > 400) return "message of " + std::to_string(m.size()) + " characters";
  for (unsigned char c : m)
    if (c < 0x20 || c == 0x7f) return "message with a control byte: " + cutfold::quote_input(m, 200);
  return "";
}

const cutfold::ConnectedMesh& tetra() {
  static const cutfold::ConnectedMesh a = cutfold::ConnectedMesh::from(cutfold::build_surface(
      cutfold::parse_polygon_soup("tetra.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n"
                                               "3 1 2 3\n3 0 3 2\n")));
  return a;
}
const cutfold::ConnectedMesh& octa() {
  static const cutfold::ConnectedMesh b = cutfold::ConnectedMesh::from(cutfold::build_surface(
      cutfold::parse_polygon_soup("octa.off", "OFF\n6 8 0\n1 0 0\n-1 0 0\n0 1 0\n0 -1 0\n0 0 1\n0 0 -1\n"
                                              "3 0 2 4\n3 2 1 4\n3 1 3 4\n3 3 0 4\n3 2 0 5\n3 1 2 5\n"
                                              "3 3 1 5\n3 0 3 5\n")));
  return b;
}

}  // namespace

const char* extension(Kind kind) {
  switch (kind) {
    case Kind::Off: return ".off";
    case Kind::Obj: return ".obj";
    case Kind::Ply: return ".ply";
    case Kind::Stl: return ".stl";
    case Kind::UvObj: return ".obj";
    case Kind::SideFile: return ".txt";
    case Kind::Correspondence: return ".correspondence";
    case Kind::Landmarks: return ".landmarks.txt";
    case Kind::BatchList: return ".list";
    case Kind::BatchResults: return ".jsonl";
  }
  return ".bin";
}

std::string run_one(Kind kind, const std::string& bytes) {
  try {
    switch (kind) {
      case Kind::Off:
      case Kind::Obj:
      case Kind::Ply:
      case Kind::Stl: {
        cutfold::Surface s = cutfold::build_surface(cutfold::parse_polygon_soup(std::string("fuzz") + extension(kind), bytes));
        cutfold::ConnectedMesh m = cutfold::ConnectedMesh::from(std::move(s));
        if (m.mesh().number_of_faces() <= 200) {
          cutfold::UnfoldResult r = cutfold::unfold(m);
          if (!r.certificate.bijective) return "unfold returned an uncertified map without an error";
        }
        return "";
      }
      case Kind::UvObj: {
        const std::string path = temp_file(".obj", bytes);
        std::string verdict;
        try {
          cutfold::certify_uv_map(cutfold::read_uv_map(path));
        } catch (...) {
          std::filesystem::remove(path);
          throw;
        }
        std::filesystem::remove(path);
        return verdict;
      }
      case Kind::SideFile: {
        const std::string obj = temp_file(".obj", kSeedAtlas), side = temp_file(".txt", bytes);
        try {
          cutfold::UvMap map = cutfold::read_uv_map(obj);
          cutfold::read_exact_uv(side, map);
          cutfold::certify_uv_map(map);
        } catch (...) {
          std::filesystem::remove(obj);
          std::filesystem::remove(side);
          throw;
        }
        std::filesystem::remove(obj);
        std::filesystem::remove(side);
        return "";
      }
      case Kind::Landmarks: {
        const std::string path = temp_file(".txt", bytes);
        try {
          const cutfold::LandmarkFile f = cutfold::read_landmarks(path);
          cutfold::landmark_vertices(f.pairs, tetra(), octa(), &f);
        } catch (...) {
          std::filesystem::remove(path);
          throw;
        }
        std::filesystem::remove(path);
        return "";
      }
      case Kind::BatchList: {
        // Every input in exactly one of 3 shards, and in list order.
        const auto all = cutfold::cli::list_inputs(bytes, 1, 1);
        std::size_t total = 0;
        for (int k = 1; k <= 3; ++k) {
          const auto part = cutfold::cli::list_inputs(bytes, k, 3);
          total += part.size();
          for (const auto& [index, file] : part)
            if (index < 1 || index > all.size() || all[index - 1].second != file || (index - k) % 3 != 0)
              return "shard " + std::to_string(k) + "/3 holds input " + std::to_string(index) + " wrongly";
        }
        for (std::size_t i = 0; i < all.size(); ++i)
          if (all[i].first != i + 1) return "the list's inputs are not numbered 1, 2, ...";
        return total == all.size() ? "" : "the shards do not partition the list";
      }
      case Kind::BatchResults: {
        try {
          cutfold::cli::done_inputs(bytes, "results.jsonl", "texture", {"--drawing", "tutte"});
        } catch (const cutfold::cli::UsageError& e) {
          const std::string m = e.what();
          if (m.size() > 600) return "usage message of " + std::to_string(m.size()) + " characters";
          for (unsigned char c : m)
            if (c < 0x20 || c == 0x7f) return "usage message with a control byte: " + cutfold::quote_input(m, 200);
        }
        return "";
      }
      case Kind::Correspondence: {
        const cutfold::ConnectedMesh& a = tetra();
        const cutfold::ConnectedMesh& b = octa();
        const std::string path = temp_file(".correspondence", bytes);
        try {
          cutfold::verify_correspondence(a, b, cutfold::read_correspondence(path), true);
        } catch (...) {
          std::filesystem::remove(path);
          throw;
        }
        std::filesystem::remove(path);
        return "";
      }
    }
  } catch (const cutfold::Error& e) {
    return judge(e);
  } catch (const std::bad_alloc&) {
    return "out of memory on a small input";
  } catch (const std::exception& e) {
    return std::string("not a cutfold::Error: ") + e.what();
  }
  return "";
}

}  // namespace fuzz
