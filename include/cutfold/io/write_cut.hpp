// The cut shown on the surface (the paper's Figure 5): files for `cutfold cut`.
#pragma once

#include <string>

#include "cutfold/cut/find_cut.hpp"

namespace cutfold {

struct CutResult {
  CutGraph cut;
  std::size_t polylines = 0;  // maximal paths of the cut between vertices of cut-degree other than 2, and closed loops
  std::string json{};         // what NAME.cut.json holds
  std::string cut_obj_path{}, disc_obj_path{}, picture_path{}, json_path{};
};

// Finds the cut and writes, in out_dir (all or nothing): NAME.cut.obj (the
// mesh's vertices and the cut as `l` polylines), NAME.disc.obj (the surface
// opened along the cut: a vertex on the cut once per side), NAME.cut.png
// (front and back views: faces with a cut edge dark red, faces touching the
// cut red, the rest grey) and NAME.cut.json (the cut's length in edges and
// in surface length after growing, after pruning and after switching).
// Throws IoError on write failures.
CutResult write_cut_report(const ConnectedMesh& mesh, const std::string& name, const std::string& out_dir,
                           const CutOptions& options = {}, int picture_size = 600);

}  // namespace cutfold
