#include "cutfold/io/write_cut.hpp"
#include "cutfold/io/cut_json.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cutfold/cut/open_along_cut.hpp"
#include "cutfold/error.hpp"
#include "cutfold/io/output_set.hpp"
#include "cutfold/io/write_texture.hpp"
#include "cutfold/render/image.hpp"
#include "cutfold/render/render.hpp"
#include "cutfold/topology/topology.hpp"

namespace cutfold {
namespace {

using H = SurfaceMesh::Halfedge_index;

// The cut's edges chained into polylines (1-based OBJ vertex numbers).
std::vector<std::vector<std::uint32_t>> polylines(const SurfaceMesh& m, const CutGraph& cut) {
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> adj(m.number_of_vertices());  // (neighbour, edge)
  for (auto e : m.edges()) {
    if (!cut.in_cut[e.idx()]) continue;
    H h = m.halfedge(e);
    auto a = static_cast<std::uint32_t>(m.source(h).idx()), b = static_cast<std::uint32_t>(m.target(h).idx());
    adj[a].emplace_back(b, static_cast<std::uint32_t>(e.idx()));
    adj[b].emplace_back(a, static_cast<std::uint32_t>(e.idx()));
  }
  std::vector<char> used(m.number_of_edges(), 0);
  std::vector<std::vector<std::uint32_t>> out;
  auto walk_from = [&](std::uint32_t v, std::uint32_t via_n, std::uint32_t via_e) {
    std::vector<std::uint32_t> line{v};
    std::uint32_t cur = v, n = via_n, e = via_e;
    for (;;) {
      used[e] = 1;
      line.push_back(n);
      cur = n;
      if (adj[cur].size() != 2) break;
      auto next = adj[cur][0].second == e ? adj[cur][1] : adj[cur][0];
      if (used[next.second]) break;
      n = next.first;
      e = next.second;
    }
    (void)cur;
    out.push_back(line);
  };
  for (std::uint32_t v = 0; v < adj.size(); ++v)
    if (adj[v].size() != 2 && !adj[v].empty())
      for (auto [n, e] : adj[v])
        if (!used[e]) walk_from(v, n, e);
  for (std::uint32_t v = 0; v < adj.size(); ++v)  // closed loops through degree-2 vertices only
    for (auto [n, e] : adj[v])
      if (!used[e]) walk_from(v, n, e);
  return out;
}

// The cut's picture: the mesh with the faces on a cut edge dark red, the
// faces touching the cut red, the others grey (colours through a
// three-band texture).
Image cut_picture(const SurfaceMesh& m, const CutGraph& cut, int picture_size) {
  Image tex;
  tex.width = 48;
  tex.height = 4;
  tex.rgb.resize(3 * 48 * 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 48; ++x) {
      std::uint8_t* p = tex.at(x, y);
      if (x < 16) p[0] = 150, p[1] = 10, p[2] = 10;
      else if (x < 32) p[0] = 235, p[1] = 70, p[2] = 60;
      else p[0] = 205, p[1] = 205, p[2] = 200;
    }
  std::vector<char> on_cut(m.number_of_vertices(), 0);
  for (auto h : cut.walk) on_cut[m.target(H(h)).idx()] = 1;
  TexturedMesh tm;
  for (auto v : m.vertices()) {
    const auto& p = m.point(v);
    tm.positions.push_back({p.x(), p.y(), p.z()});
  }
  tm.uv = {{1.0 / 6, 0.5}, {0.5, 0.5}, {5.0 / 6, 0.5}};
  for (auto f : m.faces()) {
    std::array<std::uint32_t, 3> t{};
    int k = 0;
    bool cut_edge = false, touches = false;
    for (auto h : CGAL::halfedges_around_face(m.halfedge(f), m)) {
      t[k++] = static_cast<std::uint32_t>(m.target(h).idx());
      cut_edge |= cut.in_cut[m.edge(h).idx()] != 0;
      touches |= on_cut[m.target(h).idx()] != 0;
    }
    std::uint32_t c = cut_edge ? 0 : touches ? 1 : 2;
    tm.position_faces.push_back(t);
    tm.uv_faces.push_back({c, c, c});
  }
  RenderOptions ro;
  ro.view_size = picture_size;
  return render_front_back(tm, tex, ro);
}

}  // namespace

CutResult write_cut_report(const ConnectedMesh& mesh, const std::string& name, const std::string& out_dir,
                           const CutOptions& options, int picture_size) {
  const SurfaceMesh& m = mesh.mesh();
  OutputSet out(out_dir, name, {name + ".cut.obj", name + ".disc.obj", name + ".cut.png", name + ".cut.json"},
                OutputSetOptions{{mesh.source()}, {}});
  CutResult r{find_cut(mesh, options)};
  Disc disc = open_along_cut(mesh, r.cut);

  std::string verts;
  for (auto v : m.vertices()) {
    const auto& p = m.point(v);
    verts += "v " + format_double(p.x()) + " " + format_double(p.y()) + " " + format_double(p.z()) + "\n";
  }
  {
    std::string text = "# cut of " + mesh.source() + ": " + std::to_string(r.cut.final_cut.edges) + " edges\n" + verts;
    auto lines = polylines(m, r.cut);
    r.polylines = lines.size();
    for (const auto& l : lines) {
      text += "l";
      for (auto v : l) text += " " + std::to_string(v + 1);
      text += "\n";
    }
    r.cut_obj_path = out.final_path(name + ".cut.obj");
    write_text_file(out.stage(name + ".cut.obj"), text);
  }
  {
    const auto& d = disc.data();
    std::string text = "# " + mesh.source() + " opened along its cut into a disc\n";
    for (std::size_t v = 0; v < disc.vertex_count(); ++v) {
      const auto& p = d.points[d.surface_vertex[v]];
      text += "v " + format_double(p[0]) + " " + format_double(p[1]) + " " + format_double(p[2]) + "\n";
    }
    for (const auto& t : d.triangles)
      text += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " + std::to_string(t[2] + 1) + "\n";
    r.disc_obj_path = out.final_path(name + ".disc.obj");
    write_text_file(out.stage(name + ".disc.obj"), text);
  }
  r.picture_path = out.final_path(name + ".cut.png");
  write_png(out.stage(name + ".cut.png"), cut_picture(m, r.cut, picture_size));
  const Topology topo = topology_of(mesh.surface());
  nlohmann::json j;
  j["file"] = mesh.source();
  j["genus"] = topo.genus;
  j["faces"] = topo.faces;
  j["cut"] = {{"after_growing", cut_length_json(r.cut.after_growing)},
              {"after_pruning", cut_length_json(r.cut.after_pruning)},
              {"after_switching", cut_length_json(r.cut.after_switching)},
              {"final", cut_length_json(r.cut.final_cut)},
              {"pruned_edges", r.cut.pruned_edges},
              {"switched_faces", r.cut.switched_faces},
              {"genus_zero_slit", r.cut.genus_zero_slit},
              {"polylines", r.polylines}};
  j["disc"] = {{"vertices", disc.vertex_count()}, {"faces", disc.triangles().size()}, {"boundary", disc.boundary().size()}};
  r.json = j.dump(2) + "\n";
  r.json_path = out.final_path(name + ".cut.json");
  write_text_file(out.stage(name + ".cut.json"), r.json);
  out.commit(name + ".cut.json");
  return r;
}

}  // namespace cutfold
