// Metamorphosis: both maps, the overlay and refinement, the frames and the
// files of a morph run.
//
// Glossary:
//   r          the common refinement: vertices are overlay points, its
//              triangles are shared by modified-A, modified-B and every frame
//   first[v]   the corner after v in the first refinement triangle holding v
//              (the edge e of v's local basis)
#include "cutfold/morph/morph.hpp"
#include "cutfold/io/viewer.hpp"

#include <chrono>
#include <numeric>
#include <functional>
#include <future>
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <limits>
#include <mutex>
#include <sstream>
#include <cmath>
#include <nlohmann/json.hpp>

#include "cutfold/boundary/tree_placement.hpp"
#include "cutfold/cut/landmark_cut.hpp"
#include "cutfold/morph/consistent_cuts.hpp"
#include "cutfold/morph/frame_intersections.hpp"
#include "cutfold/error.hpp"
#include "cutfold/io/write_gltf.hpp"
#include "cutfold/io/write_texture.hpp"
#include "cutfold/render/image.hpp"
#include "cutfold/render/render.hpp"
#include "cutfold/topology/topology.hpp"

namespace cutfold {
namespace {

using Vec3 = std::array<double, 3>;

Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }
Vec3 scaled(const Vec3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
Vec3 add(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec3 unit(const Vec3& a) {
  const double l = norm(a);
  return l > 0 ? scaled(a, 1 / l) : Vec3{0, 0, 0};
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Per vertex of the triangles at positions p, the sum of the triangles'
// normals around it, each twice its area long (area weights).
std::vector<Vec3> normal_sums(const std::vector<std::array<std::uint32_t, 3>>& tris, const std::vector<Vec3>& p) {
  std::vector<Vec3> sum(p.size(), Vec3{0, 0, 0});
  for (const auto& t : tris) {
    const Vec3 c = cross(sub(p[t[1]], p[t[0]]), sub(p[t[2]], p[t[0]]));
    for (auto v : t) sum[v] = add(sum[v], c);
  }
  return sum;
}

// The local basis (e, b, n) of vertex v from its normal sum, or invalid
// where the average face normal vanishes or the edge to first[v] is
// parallel to it (only a valid basis's fields are used).
struct Basis {
  Vec3 e, b, n;
  bool valid = false;
};
Basis basis_at(std::size_t v, const std::vector<Vec3>& sum, const std::vector<std::uint32_t>& first,
               const std::vector<Vec3>& p) {
  Basis B;
  const double l = norm(sum[v]);
  if (!(l > 0) || first[v] == UINT32_MAX) return B;
  B.n = scaled(sum[v], 1 / l);
  const Vec3 e = sub(p[first[v]], p[v]);
  const Vec3 ep = sub(e, scaled(B.n, dot(e, B.n)));
  const double le = norm(ep);
  if (!(le > 1e-12 * norm(e))) return B;
  B.e = scaled(ep, 1 / le);
  B.b = cross(B.n, B.e);
  B.valid = true;
  return B;
}

// A frame's OBJ: v and vn per vertex of the frames' mesh; with `uv` (a
// seamless morph) also vt per refinement vertex, the square's point of the
// correspondence, and f v/vt/vn with the refinement's triangles
// `uv_tris` (the closed surface's seams are seams of the uv only).
void write_frame_obj(const std::string& path, const MorphFrame& f, const std::vector<std::array<std::uint32_t, 3>>& tris,
                     int k, double t, const std::vector<std::array<double, 2>>* uv = nullptr,
                     const std::vector<std::array<std::uint32_t, 3>>* uv_tris = nullptr) {
  TextWriter o(path);
  o.text("# cutfold morph frame ").integer(static_cast<std::uint64_t>(k)).text(" (t = ").real(t).text(")\n");
  for (const auto& p : f.points) o.text("v ").real(p[0]).put(' ').real(p[1]).put(' ').real(p[2]).put('\n');
  for (const auto& n : f.normals) o.text("vn ").real(n[0]).put(' ').real(n[1]).put(' ').real(n[2]).put('\n');
  if (uv)
    for (const auto& q : *uv) o.text("vt ").real(q[0]).put(' ').real(q[1]).put('\n');
  for (std::size_t i = 0; i < tris.size(); ++i) {
    o.text("f");
    for (int c = 0; c < 3; ++c) {
      const auto v = tris[i][c] + 1u;
      o.put(' ').integer(v).put('/');
      if (uv) o.integer((*uv_tris)[i][c] + 1u);
      o.put('/').integer(v);
    }
    o.put('\n');
  }
  o.close();
}

}  // namespace

std::vector<std::array<double, 3>> surface_normals_at(const Disc& disc, const std::vector<std::uint32_t>& face,
                                                      const std::vector<std::array<double, 3>>& bary) {
  const auto& d = disc.data();
  std::vector<Vec3> N(d.points.size(), Vec3{0, 0, 0});
  for (const auto& t : d.triangles) {
    const Vec3 &a = d.points[d.surface_vertex[t[0]]], &b = d.points[d.surface_vertex[t[1]]],
               &c = d.points[d.surface_vertex[t[2]]];
    const Vec3 n = cross(sub(b, a), sub(c, a));
    for (auto v : t) N[d.surface_vertex[v]] = add(N[d.surface_vertex[v]], n);
  }
  std::vector<Vec3> out(face.size());
  for (std::size_t i = 0; i < face.size(); ++i) {
    const auto& t = d.triangles[face[i]];
    Vec3 n{0, 0, 0};
    for (int k = 0; k < 3; ++k) n = add(n, scaled(unit(N[d.surface_vertex[t[k]]]), bary[i][k]));
    out[i] = unit(n);
  }
  return out;
}

namespace {

// What every frame's normals need from the two ends, made once per set of
// frames: the edge of each vertex's basis, whether both ends' bases are
// valid there, and each end's normal in its own basis.
struct NormalEnds {
  std::vector<std::uint32_t> first;
  std::vector<std::uint8_t> valid;
  std::vector<Vec3> ca, cb;
};

// With `policy` async, B's end is made on a second thread.
NormalEnds normal_ends(std::launch policy, const CommonRefinement& r, const std::vector<Vec3>& na,
                       const std::vector<Vec3>& nb) {
  NormalEnds e;
  const std::size_t nV = r.on_a.size();
  e.first.assign(nV, UINT32_MAX);
  for (const auto& t : r.triangles)
    for (int k = 0; k < 3; ++k)
      if (e.first[t[k]] == UINT32_MAX) e.first[t[k]] = t[(k + 1) % 3];
  // An end's normal coordinates, and whether its basis is valid, per vertex.
  auto end = [&](const std::vector<Vec3>& p, const std::vector<Vec3>& n, std::vector<Vec3>& c,
                 std::vector<std::uint8_t>& valid) {
    const std::vector<Vec3> sum = normal_sums(r.triangles, p);
    c.resize(nV);
    valid.assign(nV, 0);
    for (std::size_t v = 0; v < nV; ++v) {
      const Basis B = basis_at(v, sum, e.first, p);
      if (!B.valid) continue;
      c[v] = {dot(n[v], B.e), dot(n[v], B.b), dot(n[v], B.n)};
      valid[v] = 1;
    }
  };
  std::vector<std::uint8_t> valid_b;
  std::future<void> b = std::async(policy, [&] { end(r.on_b, nb, e.cb, valid_b); });
  end(r.on_a, na, e.ca, e.valid);
  b.get();
  for (std::size_t v = 0; v < nV; ++v) e.valid[v] &= valid_b[v];
  return e;
}

std::vector<Vec3> frame_points(const CommonRefinement& r, double t) {
  std::vector<Vec3> p(r.on_a.size());
  for (std::size_t v = 0; v < p.size(); ++v) p[v] = add(scaled(r.on_a[v], 1 - t), scaled(r.on_b[v], t));
  return p;
}

// The normals of the frame at t with positions p; `end` 0 or 1 for the
// first or last frame (the ends' own normals), -1 between. `ends` is used
// only for section 5.2's interpolation.
std::vector<Vec3> frame_normals(const CommonRefinement& r, const NormalEnds& ends, const std::vector<Vec3>& na,
                                const std::vector<Vec3>& nb, const std::vector<Vec3>& p, double t, int end,
                                NormalInterpolation how) {
  if (end == 0) return na;
  if (end == 1) return nb;
  const std::size_t nV = p.size();
  const bool frames = how == NormalInterpolation::Frames;
  const std::vector<Vec3> sum = frames ? normal_sums(r.triangles, p) : std::vector<Vec3>();
  std::vector<Vec3> out(nV);
  for (std::size_t v = 0; v < nV; ++v) {
    const Vec3 linear = unit(add(scaled(na[v], 1 - t), scaled(nb[v], t)));
    const Basis bt = frames ? basis_at(v, sum, ends.first, p) : Basis{};
    if (frames && ends.valid[v] && bt.valid) {
      const Vec3 c = add(scaled(ends.ca[v], 1 - t), scaled(ends.cb[v], t));
      const Vec3 n = unit(add(add(scaled(bt.e, c[0]), scaled(bt.b, c[1])), scaled(bt.n, c[2])));
      out[v] = norm(n) > 0 ? n : linear;
    } else {
      out[v] = norm(linear) > 0 ? linear : (bt.valid ? bt.n : Vec3{0, 0, 1});
    }
  }
  return out;
}

// Frames from .. to - 1 of `out` (out.size() frames in all).
void frames_between(const CommonRefinement& r, const NormalEnds& ends, const std::vector<Vec3>& na,
                    const std::vector<Vec3>& nb, NormalInterpolation how, int from, int to,
                    std::vector<MorphFrame>& out) {
  const int frames = static_cast<int>(out.size());
  for (int k = from; k < to; ++k) {
    const double t = static_cast<double>(k) / (frames - 1);
    out[k].points = frame_points(r, t);
    out[k].normals = frame_normals(r, ends, na, nb, out[k].points, t, k == 0 ? 0 : k == frames - 1 ? 1 : -1, how);
  }
}

// morph_frames from the ends, the second half of the frames on a second
// thread with `policy` async (the frames are independent once the ends are
// known).
std::vector<MorphFrame> frames_on(std::launch policy, const CommonRefinement& r, const NormalEnds& ends,
                                  const std::vector<Vec3>& na, const std::vector<Vec3>& nb, int frames,
                                  NormalInterpolation how) {
  std::vector<MorphFrame> out(frames);
  const int half = frames / 2;
  std::future<void> second =
      std::async(policy, [&] { frames_between(r, ends, na, nb, how, half, frames, out); });
  frames_between(r, ends, na, nb, how, 0, half, out);
  second.get();
  return out;
}

}  // namespace

std::vector<MorphFrame> morph_frames(const CommonRefinement& r, const std::vector<std::array<double, 3>>& na,
                                     const std::vector<std::array<double, 3>>& nb, int frames,
                                     NormalInterpolation how) {
  const std::launch one = std::launch::deferred;
  const NormalEnds ends = how == NormalInterpolation::Frames ? normal_ends(one, r, na, nb) : NormalEnds{};
  return frames_on(one, r, ends, na, nb, frames, how);
}

const char* alignment_name(Alignment a) {
  switch (a) {
    case Alignment::Auto: return "auto";
    case Alignment::Landmarks: return "landmarks";
    case Alignment::Box: return "box";
    case Alignment::None: return "none";
  }
  return "none";
}

std::vector<std::string> morph_files(const std::string& name) {
  std::vector<std::string> f;
  for (int k = 0; k < 200; ++k) f.push_back(name + ".frame-" + std::to_string(k) + ".obj");
  f.push_back(name + ".frames.png");
  f.push_back(name + ".normals.png");
  f.push_back(name + ".correspondence");
  f.push_back(name + ".glb");
  f.push_back(name + ".html");
  f.push_back(name + ".morph.json");
  return f;
}

namespace {

// Refuses what morph() cannot honour (before any work).
void check_morph_options(const MorphOptions& o) {
  if (o.seams != SeamMode::Independent && o.seams != SeamMode::Consistent)
    throw Unsupported("morph: unknown seam mode");
  if (o.frames < 2 || o.frames > 200)
    throw Unsupported("morph: " + std::to_string(o.frames) + " frames is outside 2 .. 200");
  if (o.threads < 1 || o.threads > 2)
    throw Unsupported("morph: " + std::to_string(o.threads) + " threads is outside 1 .. 2");
  if (!uses_placement(o.unfold.draw.method))
    throw Unsupported(std::string("morph: --drawing ") + drawing_method_name(o.unfold.draw.method) +
                      " draws each disc inside a polygon of its own, not on the unit square, so the two maps do not "
                      "cover one square to overlay; use tutte, optimized, chiba or relax");
}

void say(const Progress& progress, const std::string& line) {
  if (progress) progress(line);
}

// The largest valence of a disc's surface vertices and which (as the input
// file numbers its vertices), for the message below.
std::size_t largest_valence(const Disc& disc, std::size_t& vertex) {
  const auto& D = disc.data();
  std::vector<std::size_t> faces(D.points.size(), 0);
  for (const auto& t : D.triangles)
    for (auto v : t) ++faces[D.surface_vertex[v]];
  if (faces.empty()) return 0;
  const std::size_t p = static_cast<std::size_t>(std::max_element(faces.begin(), faces.end()) - faces.begin());
  vertex = p < D.input_vertex.size() ? D.input_vertex[p] : p;  // as the file numbers it
  return faces[p];
}

// MorphOptions::max_overlay_bits and max_refinement_growth, before the
// overlay: both bound work and output that nothing else would.
// The crossings above which max_refinement_growth refuses a morph of these
// maps; SIZE_MAX when nothing bounds them.
std::size_t crossing_bound(const UnfoldResult& a, const UnfoldResult& b, const MorphOptions& o) {
  if (!(o.max_refinement_growth > 0)) return SIZE_MAX;
  const std::size_t faces = a.disc.triangles().size() + b.disc.triangles().size();
  const std::size_t vertices = a.disc.vertex_count() + b.disc.vertex_count();
  const double limit = o.max_refinement_growth * static_cast<double>(faces) + 100000;
  // A refinement of V points has about 2 V triangles (a triangulated disc):
  // the bound in crossings is what leaves 2 (vA + vB + k) below the limit.
  const double room = limit / 2 - static_cast<double>(vertices);
  return room < 0 ? SIZE_MAX : static_cast<std::size_t>(room);
}

// MorphOptions::max_overlay_bits, and max_refinement_growth given the
// crossings' estimate k (estimate_crossings, stopped past `bound`), before
// the overlay: both bound work and output that nothing else would.
void check_overlay_bounds(const MorphResult& run, const MorphOptions& o, const std::string& name, std::size_t k,
                          std::size_t bound) {
  for (const UnfoldResult* u : {&run.a, &run.b}) {
    const char* which = u == &run.a ? "A" : "B";
    if (o.max_overlay_bits > 0 && !u->drawing.exact_uv.empty() &&
        static_cast<std::size_t>(u->drawing.bits) > o.max_overlay_bits)
      throw Unsupported("morph " + name + ": " + which + "'s map (" + u->drawing.method + ") holds only in " +
                        std::to_string(u->drawing.bits) + "-bit coordinates, beyond the overlay's limit of " +
                        std::to_string(o.max_overlay_bits) +
                        " bits (--max-overlay-bits): the exact overlay's cost grows with the coordinates' length; "
                        "the default drawing (optimized) holds in doubles");
  }
  if (bound == SIZE_MAX || k <= bound) return;
  const std::size_t faces = run.a.disc.triangles().size() + run.b.disc.triangles().size();
  const double limit = o.max_refinement_growth * static_cast<double>(faces) + 100000;
  std::size_t va = 0, vb = 0;
  const std::size_t vala = largest_valence(run.a.disc, va), valb = largest_valence(run.b.disc, vb);
  const bool a_worse = vala >= valb;
  std::ostringstream m;
  m.precision(3);
  m << "morph " << name << ": the two maps' edges cross more than " << bound << " times (counted in doubles), so "
    << "the common refinement, and every frame, would have more than " << limit / 1e6 << "M triangles: over "
    << o.max_refinement_growth << " times the maps' " << faces
    << " faces plus 100000 (--max-refinement-growth; 0: no bound). Long thin triangles of one map crossing many of "
       "the other's do this: "
    << (a_worse ? "A" : "B") << "'s vertex " << (a_worse ? va : vb) << " is in " << (a_worse ? vala : valb)
    << " faces";
  throw Unsupported(m.str());
}

// The centre and diagonal of the bounding box of p (not empty).
double bounding_box(const std::vector<Vec3>& p, Vec3& centre) {
  Vec3 lo = p.front(), hi = p.front();
  for (const Vec3& q : p)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], q[k]), hi[k] = std::max(hi[k], q[k]);
  for (int k = 0; k < 3; ++k) centre[k] = (lo[k] + hi[k]) / 2;
  return norm(sub(hi, lo));
}

nlohmann::json landmarks_json(const MorphResult& run, const ConnectedMesh& ma, const ConnectedMesh& mb) {
  nlohmann::json pairs = nlohmann::json::array();
  for (const auto& l : run.landmarks)
    pairs.push_back({ma.surface().input_vertex()[l[0]], mb.surface().input_vertex()[l[1]]});
  nlohmann::json rounds = nlohmann::json::array();
  for (const auto& r : run.augmentation)
    rounds.push_back({{"pair", {ma.surface().input_vertex()[r.pair[0]], mb.surface().input_vertex()[r.pair[1]]}},
                      {"found_on", r.from_a ? "A" : "B"}, {"starved_faces", r.starved}, {"l2_stretch", r.l2},
                      {"kept", r.kept}});
  std::size_t added = 0;
  for (char x : run.added_landmarks) added += x != 0;
  return {{"pairs", pairs},
          {"chosen", run.automatic_landmarks ? "automatic (extremities along the principal axes, B's axes signed to match A's)" : "given"},
          {"added_by_augmentation", added},
          {"rescue", run.rescue},
          {"augmentation", rounds},
          {"order", run.seamless ? "chain order" : "as given"},
          {"error_over_diagonal_of_b", run.landmark_error}};
}

nlohmann::json composed_optimization_json(const ComposedOptimization& c) {
  if (!c.ran) return {{"ran", false}};
  return {{"ran", true},
          {"of", "B's drawing against A's metric pulled back to the square, boundaries fixed, every kept iterate certified"},
          {"newton_iterations_kept", c.iterations},
          {"samples_per_face", c.samples_per_face},
          {"sampled_energy_before", c.start_energy},
          {"sampled_energy_after", c.energy},
          {"kept", c.kept},
          {"ms", c.ms}};
}

// What a morph glues and aligns by, decided before any map is drawn: the
// landmarks as mesh vertices (given, then those the consistent augmentation
// added), and with consistent seams both trees and the walk they share.
struct MorphPlan {
  std::vector<std::array<std::uint32_t, 2>> landmarks;
  bool automatic = false;
  bool consistent = false;
  std::string seamed_because;
  LandmarkTrees trees;
  TreeWalk walk;
  Alignment align = Alignment::None;
  std::vector<char> added;               // per landmark: added by the consistent augmentation
  std::vector<ConsistentRound> rounds;   // the augmentation's rounds
};

std::int64_t genus_of(const ConnectedMesh& m) { return topology_of(m.surface()).genus; }

MorphPlan plan_morph(const ConnectedMesh& ma, const ConnectedMesh& mb, const MorphOptions& o) {
  MorphPlan plan;
  const LandmarkFile& lf = o.landmarks;
  plan.landmarks = landmark_vertices(lf.pairs, ma, mb, lf.path.empty() ? nullptr : &lf);
  const std::string named = lf.path.empty() ? std::string("the landmarks") : quote_input(lf.path);
  const Location where{lf.path.empty() ? std::string("landmarks") : lf.path};
  const std::int64_t genus_a = genus_of(ma), genus_b = genus_of(mb);
  const bool genus0 = ma.closed() && mb.closed() && genus_a == 0 && genus_b == 0;
  if (o.seams == SeamMode::Consistent) {
    if (!genus0) {
      plan.seamed_because = std::string("consistent cuts are made for closed genus-0 surfaces; ") +
                            (ma.closed() && mb.closed()
                                 ? "the genera are " + std::to_string(genus_a) + " and " + std::to_string(genus_b)
                                 : std::string("a surface has boundary")) +
                            ", so each surface is cut on its own and the map is continuous away from the seams only";
    } else if (plan.landmarks.size() == 1) {
      throw ParseError("morph: " + named + " holds 1 landmark pair: a seamless genus-0 correspondence needs at least "
                           "2 (a tree of paths between them is the cut), or none for the automatic set",
                       where);
    } else {
      plan.consistent = true;
    }
  }
  const bool explicit_landmarks = o.align == Alignment::Landmarks;
  if (plan.consistent && plan.landmarks.empty()) {
    plan.landmarks = automatic_landmarks(ma, mb);
    plan.automatic = true;
    if (plan.landmarks.size() < 2) {
      plan.consistent = false;
      plan.seamed_because = "the automatic landmarks gave fewer than 2 distinct pairs";
    }
  }
  if (explicit_landmarks && plan.landmarks.size() < 2)
    throw ParseError("morph: --align landmarks needs at least 2 landmark pairs; " + named + " holds " +
                         std::to_string(plan.landmarks.size()),
                     where);
  auto decide_alignment = [&] {
    plan.align = o.align != Alignment::Auto ? o.align : plan.landmarks.size() >= 2 ? Alignment::Landmarks : Alignment::None;
  };
  decide_alignment();
  if (!plan.consistent) return plan;
  // Both trees (augmented alike) and the walk they share.
  try {
    // An automatic set the trees cannot be grown through loses its last
    // pairs until they can (at least two); a given set is kept as it is.
    auto grown = [&] {
      for (;;) {
        try {
          return consistent_cuts(ma, mb, plan.landmarks, o.consistent);
        } catch (const Unsupported&) {
          if (!plan.automatic || plan.landmarks.size() <= 2) throw;
          plan.landmarks.pop_back();
        }
      }
    };
    ConsistentCuts cc = grown();
    plan.landmarks = std::move(cc.landmarks);
    plan.added = std::move(cc.added);
    plan.rounds = std::move(cc.rounds);
    plan.trees = std::move(cc.trees);
    plan.walk = std::move(cc.walk);
  } catch (const Unsupported& e) {
    plan.consistent = false;
    plan.seamed_because = e.what();
  } catch (const InternalError& e) {
    // A broken invariant of the consistent cuts is reported, and the morph
    // falls back to the seamed one rather than failing.
    plan.consistent = false;
    plan.seamed_because = std::string("the consistent cuts failed a check (") + e.what() + "); please report it";
  }
  decide_alignment();  // with the pairs the augmentation added
  return plan;
}

// Per overlay point on the square's boundary (a boundary vertex of A's or
// B's disc: no crossing lies there, proofs/seamless_correspondence.md §4)
// the points glued to it by the seam map; `closed` the refinement with
// every glued class made one vertex (the lowest index's positions),
// vertices renumbered in order of first use. Throws InternalError when a
// glued point is missing or a triangle would lose a corner.
void weld_seams(MorphResult& run) {
  const Overlay& ov = run.overlay;
  const CommonRefinement& r = run.refinement;
  std::vector<char> bnd_a(run.a.disc.vertex_count(), 0), bnd_b(run.b.disc.vertex_count(), 0);
  for (auto v : run.a.disc.boundary()) bnd_a[v] = 1;
  for (auto v : run.b.disc.boundary()) bnd_b[v] = 1;
  std::map<std::int64_t, std::uint32_t> at;
  for (std::uint32_t p = 0; p < ov.origin.size(); ++p) {
    const auto& o = ov.origin[p];
    if (o.kind == OverlayPointOrigin::AVertex && bnd_a[o.a0]) at.emplace(uv_tick(run.a.drawing.uv[o.a0]), p);
    if (o.kind == OverlayPointOrigin::BVertex && bnd_b[o.b0]) at.emplace(uv_tick(run.b.drawing.uv[o.b0]), p);
  }
  std::vector<std::uint32_t> rep(ov.origin.size());
  std::iota(rep.begin(), rep.end(), 0u);
  std::function<std::uint32_t(std::uint32_t)> find = [&](std::uint32_t x) {
    while (rep[x] != x) x = rep[x] = rep[rep[x]];
    return x;
  };
  for (const auto& [t, p] : at)
    for (std::int64_t g : glued_ticks(run.seams, t)) {
      const auto twin = at.find(g);
      if (twin == at.end())
        throw InternalError("morph: the refinement's boundary point at tick " + std::to_string(t) +
                            " has no point where the seams glue it");
      const std::uint32_t x = find(p), y = find(twin->second);
      if (x != y) rep[std::max(x, y)] = std::min(x, y);
    }
  for (std::uint32_t p = 0; p < rep.size(); ++p) rep[p] = find(p);
  run.closed_vertex.assign(rep.size(), UINT32_MAX);
  run.closed = CommonRefinement{};
  std::uint32_t next = 0;
  for (const auto& t : r.triangles) {
    std::array<std::uint32_t, 3> c{};
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t q = rep[t[k]];
      if (run.closed_vertex[q] == UINT32_MAX) {
        run.closed_vertex[q] = next++;
        run.closed.on_a.push_back(r.on_a[q]);
        run.closed.on_b.push_back(r.on_b[q]);
      }
      c[k] = run.closed_vertex[q];
    }
    if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2])
      throw InternalError("morph: welding the seams collapses a refinement triangle");
    run.closed.triangles.push_back(c);
  }
  for (std::uint32_t p = 0; p < rep.size(); ++p) run.closed_vertex[p] = run.closed_vertex[rep[p]];
  run.closed.triangle_face = r.triangle_face;
}

// Edges of triangles with one triangle on them.
std::size_t open_edges_of(const std::vector<std::array<std::uint32_t, 3>>& tris) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> count;
  for (const auto& t : tris)
    for (int k = 0; k < 3; ++k) ++count[std::minmax(t[k], t[(k + 1) % 3])];
  std::size_t open = 0;
  for (const auto& [e, n] : count) open += n == 1;
  return open;
}

// The composed map's L2 stretch and symmetric Dirichlet energy over A's
// area, B scaled to A's area. On a refinement triangle both maps are
// affine, so the map A -> B is J_B J_A^-1 with J the Jacobian (square ->
// surface) of the disc triangle holding it; its squared singular values
// are the eigenvalues of G_A^-1 G_B, G = J^T J. Weights: the triangle's
// area on A (its area in the square times sqrt(det G_A)).
void composed_distortion(MorphResult& run) {
  // Per disc triangle, once: G (3 entries) and its area in the square
  // (drawing_metrics); the surfaces' areas.
  const auto& ov = run.overlay;
  const DrawingMetrics ma = drawing_metrics(run.a.disc, run.a.drawing), mb = drawing_metrics(run.b.disc, run.b.drawing);
  const std::vector<std::array<double, 4>>& GA = ma.face;
  const std::vector<std::array<double, 4>>& GB = mb.face;
  const double area_a = ma.surface_area, area_b = mb.surface_area;
  const double to_a = area_b > 0 ? area_a / area_b : 1;
  double w_sum = 0, l2 = 0, sd = 0;
  for (std::size_t t = 0; t < run.refinement.triangles.size(); ++t) {
    const auto& face = ov.faces[run.refinement.triangle_face[t]];
    const auto &ga = GA[face.face_a], &gb = GB[face.face_b];
    const double det_a = ga[0] * ga[2] - ga[1] * ga[1];
    if (!(det_a > 0)) continue;
    const auto& tri = run.refinement.triangles[t];
    const auto &q0 = ov.uv[tri[0]], &q1 = ov.uv[tri[1]], &q2 = ov.uv[tri[2]];
    const double square_area = std::fabs((q1[0] - q0[0]) * (q2[1] - q0[1]) - (q2[0] - q0[0]) * (q1[1] - q0[1])) / 2;
    const double w = square_area * std::sqrt(det_a);
    // G_A^-1 G_B: trace and determinant give the two eigenvalues' sum and product.
    const double i0 = ga[2] / det_a, i1 = -ga[1] / det_a, i2 = ga[0] / det_a;
    const double m00 = i0 * gb[0] + i1 * gb[1], m01 = i0 * gb[1] + i1 * gb[2];
    const double m10 = i1 * gb[0] + i2 * gb[1], m11 = i1 * gb[1] + i2 * gb[2];
    const double tr = (m00 + m11) * to_a, dt = (m00 * m11 - m01 * m10) * to_a * to_a;
    w_sum += w;
    l2 += w * tr / 2;
    sd += w * (dt > 0 ? tr + tr / dt : INFINITY);
  }
  run.composed_l2 = w_sum > 0 ? std::sqrt(l2 / w_sum) : 0;
  run.composed_dirichlet = w_sum > 0 ? sd / w_sum : 0;
}

// The landmarks' error: the largest distance, over B's diagonal, from B's
// landmark to the point of B the correspondence gives A's landmark (at
// every disc copy of it). Before any alignment moves B.
double landmark_error(const MorphResult& run) {
  if (run.landmarks.empty()) return 0;
  const auto& da = run.a.disc.data();
  std::map<std::uint32_t, std::size_t> pair_of;  // A's mesh vertex -> landmark
  for (std::size_t k = 0; k < run.landmarks.size(); ++k) pair_of[run.landmarks[k][0]] = k;
  double worst = 0;
  for (std::uint32_t p = 0; p < run.overlay.origin.size(); ++p) {
    const auto& o = run.overlay.origin[p];
    if (o.kind != OverlayPointOrigin::AVertex) continue;
    const auto it = pair_of.find(da.surface_vertex[o.a0]);
    if (it == pair_of.end()) continue;
    const auto& target = run.b.disc.data().points[run.landmarks[it->second][1]];
    worst = std::max(worst, norm(sub(run.refinement.on_b[p], target)));
  }
  return run.diagonal_b > 0 ? worst / run.diagonal_b : worst;
}

// Moves B (refinement.on_b) by the plan's alignment; records it.
void align_b(MorphResult& run, Alignment how) {
  run.aligned_by = how;
  Similarity s;
  if (how == Alignment::Box) {
    s.scale = run.diagonal_b > 0 ? run.diagonal_a / run.diagonal_b : 1;
    for (int k = 0; k < 3; ++k) s.translation[k] = run.box_a[k] - s.scale * run.box_b[k];
  } else if (how == Alignment::Landmarks) {
    std::vector<Vec3> from, to;
    for (const auto& l : run.landmarks) {
      to.push_back(run.a.disc.data().points[l[0]]);
      from.push_back(run.b.disc.data().points[l[1]]);
    }
    // Two pairs leave the fit free to turn about their line and to slide:
    // the bounding boxes' centres are a third pair (for a body of
    // revolution and its two ends, all a similarity can fix).
    if (from.size() == 2) to.push_back(run.box_a), from.push_back(run.box_b);
    s = fit_similarity(from, to);
  }
  run.alignment = s;
  if (how == Alignment::None) return;
  for (Vec3& q : run.refinement.on_b) q = s.apply(q);
}

// The stages' times, for the report.
struct MorphTimes {
  double unfold = 0, refine = 0, frames = 0, correspondence = 0;
};

// Both maps, B on a second thread while A is drawn (the library keeps no
// shared mutable state; GMP, MPFR, CHOLMOD and CGAL's predicates are
// reentrant), along the plan's consistent cuts when it has them. Progress
// lines of both go through one lock, each prefixed with its object.
class TwoMaps {
 public:
  TwoMaps(const ConnectedMesh& ma, const ConnectedMesh& mb, const MorphOptions& o, const Progress& progress)
      : ma_(ma), mb_(mb), u_(o.unfold), progress_(progress),
        policy_(o.threads > 1 ? std::launch::async : std::launch::deferred) {
    if (o.threads > 1) u_.draw.threads = 1;  // the two maps are already the two threads
  }
  std::pair<UnfoldResult, UnfoldResult> map(const MorphPlan& plan) {
    const Progress pa = with_prefix("A: "), pb = with_prefix("B: ");
    // (A future of std::async waits for its thread when destroyed, so a
    // throw from A's map leaves only once B's thread, which uses mb, is
    // done. With one thread the deferred task runs in get(), or never.)
    std::future<UnfoldResult> second = std::async(policy_, [&] { return map_one(plan, mb_, pb, plan.trees.b); });
    UnfoldResult first = map_one(plan, ma_, pa, plan.trees.a);
    return {std::move(first), second.get()};
  }

 private:
  Progress with_prefix(const char* which) {
    if (!progress_) return {};
    return [this, which](const std::string& line) {
      std::lock_guard<std::mutex> hold(lock_);
      progress_(std::string(which) + line);
    };
  }
  UnfoldResult map_one(const MorphPlan& plan, const ConnectedMesh& m, const Progress& p, const LandmarkTree& tree) const {
    if (!plan.consistent) return unfold(m, u_, p);
    const DiscPlacer placer = [&tree, &plan](const Disc& disc) { return place_along_tree(disc, tree, plan.walk); };
    return unfold_along_cut(m, tree.cut, placer, u_, p);
  }
  const ConnectedMesh &ma_, &mb_;
  UnfoldOptions u_;
  const Progress& progress_;
  std::mutex lock_;
  const std::launch policy_;
};

// Starved faces of a map, for the rescue's comparison (a map not certified
// counts as hopeless).
std::size_t starved_of(const UnfoldResult& u) {
  return u.certificate.bijective ? u.quality.starved_faces : std::numeric_limits<std::size_t>::max() / 4;
}

// The rescue: where the given landmarks' trees leave a map with starved
// faces (an extremity left uncut squeezes in every drawing), the
// consistent augmentation adds pairs and both are drawn again; the maps
// with fewer starved faces are kept (and their plan). Returns what it did.
std::string rescue_starved_maps(const ConnectedMesh& ma, const ConnectedMesh& mb, const MorphOptions& o, MorphPlan& plan,
                                TwoMaps& maps, UnfoldResult& first, UnfoldResult& second) {
  std::string rescue = plan.consistent ? "not needed" : "not run (seamed)";
  if (!(plan.consistent && o.consistent.max_added == 0 && o.consistent.rescue > 0 &&
        starved_of(first) + starved_of(second) > 0))
    return rescue;
  rescue = "tried: no pair could be added";
  MorphOptions more = o;
  more.consistent.max_added = o.consistent.rescue;
  MorphPlan again = plan_morph(ma, mb, more);
  if (!(again.consistent && again.landmarks.size() > plan.landmarks.size())) return rescue;
  std::swap(plan, again);
  auto [a2, b2] = maps.map(plan);
  rescue = "tried: " + std::to_string(starved_of(first) + starved_of(second)) + " starved faces before, " +
           std::to_string(starved_of(a2) + starved_of(b2)) + " after adding " +
           std::to_string(plan.landmarks.size() - again.landmarks.size()) + " pairs";
  if (starved_of(a2) + starved_of(b2) < starved_of(first) + starved_of(second)) {
    first = std::move(a2);
    second = std::move(b2);
    rescue += ", kept";
  } else {
    std::swap(plan, again);
    rescue += ", not kept";
  }
  return rescue;
}

// The crossings of the two maps' edges, estimated in doubles for
// MorphOptions::max_refinement_growth (0 when there is no bound). On this
// thread: on a second one, beside the composed optimization, it saved
// 0.2 s of 10 on a 50k-face pair but raised the peak by 60 MB (the second
// thread's allocator arena).
std::size_t estimated_crossings(const UnfoldResult& first, const UnfoldResult& second, std::size_t bound,
                                const Progress& progress) {
  if (bound == SIZE_MAX || !first.certificate.bijective || !second.certificate.bijective) return 0;
  say(progress, "overlay: estimating the crossings");
  return estimate_crossings(first.disc, first.drawing, second.disc, second.drawing, bound);
}

// The composed map's distortion lowered: B's drawing against A's metric,
// the boundaries (and so the seams) fixed. Only over the optimized drawing
// of a seamless morph: a drawing method asked for by name, Tutte's say, is
// what the user gets.
ComposedOptimization compose(const MorphPlan& plan, const MorphOptions& o, const UnfoldResult& first,
                             UnfoldResult& second, const Progress& progress) {
  if (!(plan.consistent && o.unfold.draw.method == DrawingMethod::Optimized && first.certificate.bijective &&
        second.certificate.bijective))
    return {};
  UnfoldOptions both = o.unfold;
  both.draw.threads = o.threads;
  say(progress, "composed map: B's drawing against A's metric");
  return lower_composed_distortion(first, second, o.composed, both);
}

// What the plan decided, recorded in the run.
void take_plan(MorphResult& run, const MorphPlan& plan) {
  run.seamless = plan.consistent;
  run.seamed_because = plan.seamed_because;
  run.landmarks = plan.landmarks;
  run.seams = plan.walk.seams;
  run.automatic_landmarks = plan.automatic;
  run.added_landmarks = plan.added;
  run.augmentation = plan.rounds;
}

// The frames' triangulation: the refinement with each seam vertex welded
// to its twin when the morph is seamless, else the refinement itself.
void close_frames(MorphResult& run) {
  if (run.seamless) {
    weld_seams(run);
  } else {
    run.closed.triangles = run.refinement.triangles;
    run.closed.triangle_face = run.refinement.triangle_face;
    run.closed.on_a = run.refinement.on_a;
    run.closed.on_b = run.refinement.on_b;
    run.closed_vertex.resize(run.refinement.on_a.size());
    for (std::uint32_t v = 0; v < run.closed_vertex.size(); ++v) run.closed_vertex[v] = v;
  }
}

// Per vertex of `closed` (twins are one surface point, so either's normal
// is the same): the surface normals on A and B.
void frame_normals(MorphResult& run) {
  const auto& rv = run.refinement.vertices;
  std::vector<std::uint32_t> fa(rv.size()), fb(rv.size());
  std::vector<Vec3> wa(rv.size()), wb(rv.size());
  for (std::size_t v = 0; v < rv.size(); ++v) {
    fa[v] = rv[v].face_a;
    fb[v] = rv[v].face_b;
    for (int k = 0; k < 3; ++k) wa[v][k] = rv[v].bary_a[k].get_d(), wb[v][k] = rv[v].bary_b[k].get_d();
  }
  const std::vector<Vec3> na = surface_normals_at(run.a.disc, fa, wa), nb = surface_normals_at(run.b.disc, fb, wb);
  run.normals_a.assign(run.closed.on_a.size(), Vec3{0, 0, 0});
  run.normals_b.assign(run.closed.on_a.size(), Vec3{0, 0, 0});
  for (std::size_t v = 0; v < na.size(); ++v)
    if (run.closed_vertex[v] != UINT32_MAX) run.normals_a[run.closed_vertex[v]] = na[v], run.normals_b[run.closed_vertex[v]] = nb[v];
}

// The middle frame's self-intersections, as information (a closed frame
// only: CGAL's test needs a manifold mesh).
void middle_frame_self_intersections(MorphResult& run, const MorphOptions& o) {
  if (run.open_edges == 0 && o.self_intersections_up_to > 0 &&
      run.closed.triangles.size() <= o.self_intersections_up_to) {
    const FrameIntersections fi =
        frame_self_intersections(frame_points(run.closed, 0.5), run.closed.triangles, 1000000);
    run.middle_self_intersections = static_cast<std::int64_t>(fi.pairs);
    run.self_intersections_capped = fi.capped;
    run.self_intersections_ms = fi.ms;
  }
}

// The correspondence as checked by the independent verifier.
struct CheckedCorrespondence {
  Correspondence corr;
  CorrespondenceVerdict verdict;
  double ms = 0;
};

// The correspondence file's data, checked by the independent verifier
// before anything is written (a run that cannot prove it writes nothing),
// on a second thread while this one calls `while_checking` (morph()
// renders its pictures there). The refinement's vertices (exact
// rationals, the largest table) are lent to the correspondence rather than
// copied, and returned. NotCertified when it does not hold. Returns the
// check's time.
double check_correspondence(MorphResult& run, const ConnectedMesh& ma, const ConnectedMesh& mb, const std::string& name,
                          std::launch policy, const std::function<void(const MorphResult&, const NormalEnds&)>& while_checking,
                          const NormalEnds& ends) {
  std::vector<RefinementVertex> lent = std::move(run.refinement.vertices);
  run.refinement.vertices.clear();
  std::future<CheckedCorrespondence> checking = std::async(policy, [&] {
    const auto c0 = std::chrono::steady_clock::now();
    CheckedCorrespondence c{make_correspondence(run.a, ma.mesh().number_of_faces(), run.b, mb.mesh().number_of_faces(), run.overlay,
                                  run.refinement),
              {}};
    c.corr.vertices = std::move(lent);
    if (run.seamless) {
      c.corr.seamless = true;
      auto ticks = [](std::int64_t t) {
        mpq_class q(static_cast<long>(t), static_cast<unsigned long>(kSideTicks));
        q.canonicalize();
        return q;
      };
      for (const SeamInterval& si : run.seams) c.corr.seams.push_back({ticks(si.forward), ticks(si.backward), ticks(si.length)});
      for (const auto& l : run.landmarks)
        c.corr.landmarks.push_back({static_cast<std::int64_t>(ma.surface().input_vertex()[l[0]]),
                                    static_cast<std::int64_t>(mb.surface().input_vertex()[l[1]])});
    }
    c.verdict = verify_correspondence(ma, mb, c.corr);
    c.ms = ms_since(c0);
    return c;
  });  // (waited for when destroyed, also on a throw below; deferred with one thread: run by get())
  if (while_checking) while_checking(run, ends);
  CheckedCorrespondence checked = checking.get();
#ifdef __GLIBC__
  malloc_trim(0);  // what the checking thread freed (its own arena)
#endif
  run.correspondence = std::move(checked.verdict);
  if (!run.correspondence.holds)
    throw NotCertified("morph: the correspondence of " + name + " does not verify: " + run.correspondence.problem);
  run.refinement.vertices = std::move(checked.corr.vertices);
  checked.corr.vertices.clear();
  run.correspondence_file = std::move(checked.corr);
  return checked.ms;
}

// NAME.morph.json's text for a finished run.
std::string morph_json(const MorphResult& run, const ConnectedMesh& ma, const ConnectedMesh& mb, const MorphOptions& o,
                       const std::string& name, const MorphTimes& times) {
  nlohmann::json claims = nlohmann::json::object();
  for (const auto& [what, held] : run.correspondence.claims) claims[what] = held;

  nlohmann::json j{
      {"a", {{"bijective", run.a.certificate.bijective}, {"faces", run.a.disc.triangles().size()},
             {"drawing", run.a.drawing.method}, {"arithmetic", run.a.drawing.arithmetic}}},
      {"b", {{"bijective", run.b.certificate.bijective}, {"faces", run.b.disc.triangles().size()},
             {"drawing", run.b.drawing.method}, {"arithmetic", run.b.drawing.arithmetic}}},
      {"overlay", {{"method", "simultaneous traversal of both triangulations, clipping on symbolic points, crossings exact in rationals"},
                   {"crossings", run.overlay.crossings},
                   {"orientations_decided_by_doubles", run.overlay.filtered_orientations},
                   {"orientations_decided_by_rationals", run.overlay.exact_orientations},
                   {"faces", run.overlay.faces.size()},
                   {"points", run.overlay.uv.size()},
                   {"candidate_pairs", run.overlay.candidate_pairs},
                   {"max_bits_per_crossing_parameter", run.overlay.max_weight_bits}}},
      {"refinement", {{"triangles", run.refinement.triangles.size()}, {"vertices", run.refinement.vertices.size()}}},
      {"correspondence", {{"file", name + ".correspondence"},
                          {"holds", run.correspondence.holds},
                          {"claims", claims},
                          {"derived", run.correspondence.derived},
                          {"vertices", run.correspondence.vertices},
                          {"triangles", run.correspondence.triangles},
                          {"orientations_decided_by_doubles", run.correspondence.filtered_orientations},
                          {"orientations_decided_by_rationals", run.correspondence.exact_orientations},
                          {"verify_ms", run.correspondence.ms}}},
      {"frames", o.frames},
      {"normals", o.normals == NormalInterpolation::Frames ? "frames (section 5.2)" : "linear"},
      {"seams", {{"mode", o.seams == SeamMode::Consistent ? "consistent" : "independent"},
                 {"seamless", run.seamless},
                 {"seamed_because", run.seamless ? nlohmann::json(nullptr) : nlohmann::json(run.seamed_because)},
                 {"cut", run.seamless ? "a tree of shortest paths through the landmarks, grown alike on A and B; "
                                        "both boundaries glued by the same seam map"
                                      : "each surface's own cut (section 5)"},
                 {"tree_edges", run.seams.size()},
                 {"open_edges_per_frame", run.open_edges},
                 {"middle_frame_self_intersecting_face_pairs",
                  run.middle_self_intersections < 0 ? nlohmann::json(nullptr) : nlohmann::json(run.middle_self_intersections)},
                 {"self_intersections_at_least", run.self_intersections_capped},
                 {"frame_vertices", run.closed.on_a.size()}}},
      {"landmarks", landmarks_json(run, ma, mb)},
      {"alignment", {{"by", alignment_name(run.aligned_by)},
                     {"scale", run.alignment.scale},
                     {"rotation", run.alignment.rotation},
                     {"translation", run.alignment.translation},
                     {"landmark_rms_before", run.aligned_by == Alignment::Landmarks ? nlohmann::json(run.alignment.rms_before) : nlohmann::json(nullptr)},
                     {"landmark_rms_after", run.aligned_by == Alignment::Landmarks ? nlohmann::json(run.alignment.rms_after) : nlohmann::json(nullptr)}}},
      {"composed_map", {{"l2_stretch", run.composed_l2},
                        {"symmetric_dirichlet", std::isfinite(run.composed_dirichlet) ? nlohmann::json(run.composed_dirichlet) : nlohmann::json("infinite")},
                        {"measured_on", "the common refinement, B scaled to A's area, weighted by A's area"},
                        {"optimization", composed_optimization_json(run.composed_optimization)}}},
      {"timings_ms", {{"unfold_both", times.unfold}, {"overlay", run.overlay.ms}, {"refine", times.refine},
                      {"frames", times.frames}, {"correspondence", times.correspondence},
                      {"middle_frame_self_intersections", run.self_intersections_ms}}}};
  return j.dump(2) + "\n";
}

// make_morph, with `while_checking` called on this thread with the run
// (and the ends' bases, which section 5.2's normals of any frame need)
// while the correspondence is being checked on the other (morph() renders
// its pictures and writes its frames there, one frame at a time, when
// `keep_frames` is off; they are staged, and committed only after the
// check holds).
MorphResult run_morph(const ConnectedMesh& ma, const ConnectedMesh& mb, const MorphOptions& o, const std::string& name,
                   const Progress& progress,
                   const std::function<void(const MorphResult&, const NormalEnds&)>& while_checking,
                   bool keep_frames = true) {
  check_morph_options(o);
  MorphPlan plan = plan_morph(ma, mb, o);
  auto t0 = std::chrono::steady_clock::now();
  const std::launch policy = o.threads > 1 ? std::launch::async : std::launch::deferred;
  TwoMaps maps(ma, mb, o, progress);
  auto [first, second] = maps.map(plan);
  const std::string rescue = rescue_starved_maps(ma, mb, o, plan, maps, first, second);
  // The crossings' estimate before B's drawing is optimized (which moves
  // B's interior only: an estimate in doubles either way), so that a morph
  // refused spends nothing on it.
  const std::size_t bound = crossing_bound(first, second, o);
  const std::size_t crossings_estimate = estimated_crossings(first, second, bound, progress);
  const ComposedOptimization composed = compose(plan, o, first, second, progress);
  MorphResult run{std::move(first), std::move(second)};
  run.composed_optimization = composed;
  run.rescue = rescue;
  take_plan(run, plan);
  MorphTimes times;
  times.unfold = ms_since(t0);
  if (!run.a.certificate.bijective || !run.b.certificate.bijective)
    throw NotCertified("morph: a map of " + name + " is not certified; no morph is written");
  check_overlay_bounds(run, o, name, crossings_estimate, bound);
  say(progress, "overlay: the exact overlay of the two maps");
  run.overlay = overlay_drawings(run.a.disc, run.a.drawing, run.b.disc, run.b.drawing, false);
  say(progress, "common refinement: " + std::to_string(run.overlay.faces.size()) + " overlay faces");
  t0 = std::chrono::steady_clock::now();
  run.refinement = common_refinement(run.overlay, run.a.disc, run.a.drawing, run.b.disc, run.b.drawing, o.threads);
  times.refine = ms_since(t0);
  // The refinement holds every vertex of both surfaces, so these are the
  // surfaces' bounding boxes.
  run.diagonal_a = bounding_box(run.refinement.on_a, run.box_a);
  run.diagonal_b = bounding_box(run.refinement.on_b, run.box_b);
  run.landmark_error = landmark_error(run);
  composed_distortion(run);
  align_b(run, plan.align);
  close_frames(run);
  run.open_edges = open_edges_of(run.closed.triangles);
  // The frames, half of them on a second thread.
  say(progress, "frames: " + std::to_string(o.frames) + " of " + std::to_string(run.closed.triangles.size()) + " triangles");
  t0 = std::chrono::steady_clock::now();
  frame_normals(run);
  // (Made for section 5.2's normals also when the frames' are linear: the
  // normals picture shows both.)
  const NormalEnds ends = normal_ends(policy, run.closed, run.normals_a, run.normals_b);
  if (keep_frames) run.frames = frames_on(policy, run.closed, ends, run.normals_a, run.normals_b, o.frames, o.normals);
  times.frames = ms_since(t0);
  middle_frame_self_intersections(run, o);
  times.correspondence = check_correspondence(run, ma, mb, name, policy, while_checking, ends);
  run.json = morph_json(run, ma, mb, o, name, times);
  return run;
}

}  // namespace

MorphResult make_morph(const ConnectedMesh& ma, const ConnectedMesh& mb, const MorphOptions& o, const std::string& name,
                    const Progress& progress) {
  return run_morph(ma, mb, o, name, progress, nullptr);
}

// The frames strip: every frame from one camera, the square's
// checkerboard on each so the correspondence shows.
void write_frames_strip(const std::string& path, const MorphResult& r, const TexturedMesh& shape, const MorphOptions& o,
                        const RenderOptions& ro) {
  std::vector<std::vector<Vec3>> at(static_cast<std::size_t>(o.frames));
  std::vector<FrameView> strip;
  for (int k = 0; k < o.frames; ++k) {
    at[static_cast<std::size_t>(k)] = frame_points(r.closed, static_cast<double>(k) / (o.frames - 1));
    strip.push_back({&at[static_cast<std::size_t>(k)], nullptr});
  }
  write_png(path, render_frames(shape, strip, default_texture(), ro));
}

// The normals picture: five frames shaded by their vertex normals on a
// plain material, the section 5.2 interpolation above, the linear one below.
void write_normals_picture(const std::string& path, const MorphResult& r, const NormalEnds& ends,
                           const TexturedMesh& shape, const RenderOptions& ro) {
  Image plain;
  plain.width = plain.height = 1;
  plain.rgb = {230, 230, 230};
  // Both rows share the five frames' positions and the ends' bases; a row's
  // normals are made, drawn and dropped in turn, the ends' own normals not
  // copied.
  std::vector<std::vector<Vec3>> points;
  for (int k = 0; k < 5; ++k) points.push_back(frame_points(r.closed, k / 4.0));
  std::vector<Image> rows;
  for (NormalInterpolation how : {NormalInterpolation::Frames, NormalInterpolation::Linear}) {
    std::vector<std::vector<Vec3>> between;
    for (int k = 1; k < 4; ++k)
      between.push_back(frame_normals(r.closed, ends, r.normals_a, r.normals_b, points[k], k / 4.0, -1, how));
    std::vector<FrameView> shaded{{&points[0], &r.normals_a}};
    for (int k = 1; k < 4; ++k) shaded.push_back({&points[k], &between[k - 1]});
    shaded.push_back({&points[4], &r.normals_b});
    rows.push_back(render_frames(shape, shaded, plain, ro));
  }
  write_png(path, stack_vertically(rows));
}

// Every frame's OBJ, each made, written and dropped in turn.
void write_frame_objs(const std::vector<std::string>& paths, const MorphResult& r, const NormalEnds& ends,
                      const MorphOptions& o) {
  for (int k = 0; k < o.frames; ++k) {
    const double t = static_cast<double>(k) / (o.frames - 1);
    MorphFrame f;
    f.points = frame_points(r.closed, t);
    f.normals = frame_normals(r.closed, ends, r.normals_a, r.normals_b, f.points, t,
                              k == 0 ? 0 : k == o.frames - 1 ? 1 : -1, o.normals);
    write_frame_obj(paths[static_cast<std::size_t>(k)], f, r.closed.triangles, k, t,
                    r.seamless ? &r.overlay.uv : nullptr, &r.refinement.triangles);
  }
}

// NAME.glb: the refinement's vertices, each with its point of the square
// (the two sides of a seam are two glTF vertices with equal positions and
// normals, as glTF splits vertices where the uv does), the checkerboard as
// material, B as the morph target.
void write_morph_glb(const std::string& path, const MorphResult& r) {
  MorphMesh gl;
  const std::size_t nv = r.closed_vertex.size();
  gl.positions_a.resize(nv);
  gl.positions_b.resize(nv);
  gl.normals_a.resize(nv);
  gl.normals_b.resize(nv);
  for (std::size_t v = 0; v < nv; ++v) {
    const std::uint32_t c = r.closed_vertex[v];
    gl.positions_a[v] = r.closed.on_a[c];
    gl.positions_b[v] = r.closed.on_b[c];
    gl.normals_a[v] = r.normals_a[c];
    gl.normals_b[v] = r.normals_b[c];
  }
  gl.triangles = r.refinement.triangles;
  gl.uv = r.overlay.uv;
  gl.texture_png = png_bytes(default_texture(512));
  write_text_file(path, glb_morph(gl));
}

// NAME.html: the slider from A to B, the normals of five frames in both
// modes, the landmarks (B's moved as B is).
void write_morph_page(const std::string& path, const std::string& name, const MorphResult& r, const NormalEnds& ends,
                      const ConnectedMesh& ma, const ConnectedMesh& mb, const MorphOptions& o) {
  MorphView v;
  v.title = name + ": morph through the certified correspondence";
  std::ostringstream l2;
  l2.precision(4);
  l2 << r.composed_l2;
  v.legend = {{"seams", r.seamless ? "seamless: every frame closed" : "seamed: " + std::to_string(r.open_edges) + " open edges"},
              {"common refinement", std::to_string(r.refinement.triangles.size()) + " triangles"},
              {"composed map L2", l2.str()},
              {"landmarks", std::to_string(r.landmarks.size()) + (r.automatic_landmarks ? " (automatic)" : "")},
              {"alignment", alignment_name(r.aligned_by)}};
  v.a = &r.closed.on_a;
  std::vector<Vec3> both = r.closed.on_a;
  both.insert(both.end(), r.closed.on_b.begin(), r.closed.on_b.end());
  v.camera = picture_view(both);
  v.b = &r.closed.on_b;
  v.triangles = &r.closed.triangles;
  v.normal_times = {0, 0.25, 0.5, 0.75, 1};
  for (NormalInterpolation how : {NormalInterpolation::Frames, NormalInterpolation::Linear}) {
    std::vector<std::vector<Vec3>> per_time;
    for (std::size_t k = 0; k < v.normal_times.size(); ++k) {
      const double t = v.normal_times[k];
      per_time.push_back(frame_normals(r.closed, ends, r.normals_a, r.normals_b, frame_points(r.closed, t), t,
                                       k == 0 ? 0 : k + 1 == v.normal_times.size() ? 1 : -1, how));
    }
    v.normals.emplace_back(how == NormalInterpolation::Frames ? "frames" : "linear", std::move(per_time));
  }
  v.normal_mode = o.normals == NormalInterpolation::Frames ? "frames" : "linear";
  auto point = [](const ConnectedMesh& m, std::uint32_t i) {
    const auto& p = m.mesh().point(SurfaceMesh::Vertex_index(i));
    return Vec3{CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
  };
  for (const auto& [ia, ib] : r.landmarks) {
    const Vec3 pa = point(ma, ia), pb = r.alignment.apply(point(mb, ib));
    v.landmarks.push_back({pa[0], pa[1], pa[2], pb[0], pb[1], pb[2]});
  }
  write_text_file(path, viewer_page(v));
}

MorphResult morph(const ConnectedMesh& ma, const ConnectedMesh& mb, const std::string& name, const std::string& out_dir,
               const MorphOptions& o, const Progress& progress) {
  check_morph_options(o);
  if (o.viewer)
    if (const std::string problem = viewer_library_problem(); !problem.empty()) throw Unsupported(problem);
  OutputSet out(out_dir, name, morph_files(name), o.output);  // every target checked before any work
  // Every target staged here (the OutputSet is used from this thread only).
  std::vector<std::string> frame_paths;
  for (int k = 0; k < o.frames; ++k) frame_paths.push_back(out.stage(name + ".frame-" + std::to_string(k) + ".obj"));
  const std::string correspondence_path = out.stage(name + ".correspondence"), glb_path = out.stage(name + ".glb");
  const std::string strip_path = out.stage(name + ".frames.png"), normals_path = out.stage(name + ".normals.png");
  const std::string viewer_path = o.viewer ? out.stage(name + ".html") : std::string();
  // The pictures render and the frames are written while the
  // correspondence is checked (staged: they are moved into place only once
  // it holds). Each frame is made, written and dropped in turn rather than
  // all kept (on a 50k-face pair the frames alone held 290 MB).
  double pictures_ms = 0, frames_ms = 0;
  auto pictures_and_frames = [&](const MorphResult& r, const NormalEnds& ends) {
    const auto p0 = std::chrono::steady_clock::now();
    TexturedMesh shape;
    shape.uv = r.overlay.uv;
    shape.position_faces = r.closed.triangles;
    shape.uv_faces = r.refinement.triangles;
    RenderOptions ro;
    ro.view_size = o.picture_size;
    write_frames_strip(strip_path, r, shape, o, ro);
    write_normals_picture(normals_path, r, ends, shape, ro);
    pictures_ms = ms_since(p0);
    const auto f0 = std::chrono::steady_clock::now();
    write_frame_objs(frame_paths, r, ends, o);
    write_morph_glb(glb_path, r);
    if (o.viewer) write_morph_page(viewer_path, name, r, ends, ma, mb, o);
    frames_ms = ms_since(f0);
  };
  MorphResult run = run_morph(ma, mb, o, name, progress, pictures_and_frames, false);
  nlohmann::json j = nlohmann::json::parse(run.json);
  // The correspondence file lends the refinement's exact vertices (the
  // largest table) rather than copying them.
  const auto t0 = std::chrono::steady_clock::now();
  run.correspondence_file.vertices = std::move(run.refinement.vertices);
  run.refinement.vertices.clear();
  write_correspondence(correspondence_path, run.correspondence_file);
  run.refinement.vertices = std::move(run.correspondence_file.vertices);
  run.correspondence_file.vertices.clear();
  j["timings_ms"]["frames_and_glb_while_checking"] = frames_ms;
  j["timings_ms"]["pictures_while_checking"] = pictures_ms;
  j["timings_ms"]["write_files"] = ms_since(t0);
  run.json = j.dump(2) + "\n";
  write_text_file(out.stage(name + ".morph.json"), run.json);
  out.commit(name + ".morph.json");
  const std::string dir = out_dir.empty() ? "." : out_dir;
  for (int k = 0; k < o.frames; ++k) run.frame_paths.push_back(dir + "/" + name + ".frame-" + std::to_string(k) + ".obj");
  run.strip_path = dir + "/" + name + ".frames.png";
  run.json_path = dir + "/" + name + ".morph.json";
  run.correspondence_path = dir + "/" + name + ".correspondence";
  run.glb_path = dir + "/" + name + ".glb";
  if (o.viewer) run.viewer_path = dir + "/" + name + ".html";
  return run;
}

}  // namespace cutfold
