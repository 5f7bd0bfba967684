// make_atlas: charts by recursive bisection, each drawn with a free
// boundary, packed, and the whole certified (atlas.hpp).
//
// Glossary:
//   region    a set of mesh faces, edge-connected: a chart once it is a disc
//             and drawn.
//   proxy     a region's representative in Variational Shape Approximation:
//             a unit normal and a centroid; a face's error against it is its
//             area times |n_f - N|^2 + kCompactness |c_f - C|^2 / R^2
//             (R: the region's box diagonal), so that flat regions split
//             into compact halves.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <future>
#include <numeric>
#include <optional>
#include <map>
#include <queue>
#include <set>
#include <sstream>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <unordered_map>

#include "cutfold/atlas/atlas.hpp"

#include "chart_disc.hpp"
#include "line_split.hpp"
#include "cutfold/boundary/place_boundary.hpp"
#include "cutfold/certify/certify.hpp"
#include "cutfold/core/union_find.hpp"
#include "cutfold/cut/disc.hpp"
#include "cutfold/cut/find_cut.hpp"
#include "cutfold/cut/open_along_cut.hpp"
#include "cutfold/draw/draw_disc.hpp"
#include "cutfold/error.hpp"
#include "cutfold/mesh/surface.hpp"

namespace cutfold {
namespace {

using namespace detail;

constexpr double kCompactness = 0.1;
constexpr double kTinyShare = 1e-6;  // of the surface's area: a chart drawn round (round_chart)
// An earlier state of the packing splits is packed at full resolution only
// where its estimate comes within this of the last best's: over CGAL's
// meshes, of 110 with earlier states, one further below won (anchor.off, by
// 0.1 point of coverage, its estimate 3 points below); docs/decisions.md.
constexpr double kEarlierMargin = 0.01;
constexpr int kLloydIterations = 6;
constexpr double kLeastHalf = 0.05;  // of a region's area: a bisection's smaller half at least (Segmenter::split)

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

struct Proxy {
  Vec3 normal{}, centroid{};
};

// The certified drawing of a chart split for stretch, on a disc with one
// vertex per mesh vertex, by mesh vertex: where its pieces' drawings start.
using Start = std::unordered_map<std::uint32_t, std::array<double, 2>>;

struct Region {
  std::vector<std::uint32_t> faces;
  double radius2 = 1;  // squared box diagonal, the compactness term's scale
  std::uint64_t id = 0;
  std::shared_ptr<const Start> start;  // of the chart it was split from, when there is one
};

// A face's deviation from a proxy per unit area, and its error (times its
// area); `normals` 0: the compactness term alone.
double deviation(const Faces& f, std::uint32_t t, const Proxy& p, double radius2, double normals = 1) {
  const Vec3 dn = sub(f.normal[t], p.normal), dc = sub(f.centroid[t], p.centroid);
  return normals * dot(dn, dn) + kCompactness * dot(dc, dc) / radius2;
}
double error_of(const Faces& f, std::uint32_t t, const Proxy& p, double radius2, double normals = 1) {
  return f.area[t] * deviation(f, t, p, radius2, normals);
}

Proxy fit_proxy(const Faces& f, const std::vector<std::uint32_t>& faces, const Proxy& previous) {
  Vec3 n{0, 0, 0}, c{0, 0, 0};
  double a = 0;
  for (std::uint32_t t : faces)
    for (int k = 0; k < 3; ++k) n[k] += f.area[t] * f.normal[t][k], c[k] += f.area[t] * f.centroid[t][k], a += k == 0 ? f.area[t] : 0;
  Proxy p = previous;
  const double len = norm(n);
  if (len > 0) p.normal = {n[0] / len, n[1] / len, n[2] / len};
  if (a > 0) p.centroid = {c[0] / a, c[1] / a, c[2] / a};
  return p;
}

// Grows two labels from their seeds over the region (faces marked `tag`
// in `mark`), each face to the proxy it is reached from at least error
// (Variational Shape Approximation's flooding).
void flood(const Faces& f, const Region& r, const std::vector<std::uint32_t>& mark, std::uint32_t tag,
           const std::array<std::uint32_t, 2>& seed, const std::array<Proxy, 2>& proxy, std::vector<int>& label,
           double normals) {
  using Entry = std::pair<double, std::pair<std::uint32_t, int>>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  for (std::uint32_t t : r.faces) label[t] = -1;
  for (int i = 0; i < 2; ++i) label[seed[i]] = i;
  for (int i = 0; i < 2; ++i)
    for (std::uint32_t nb : f.across[seed[i]])
      if (nb != kNone && mark[nb] == tag && label[nb] < 0) queue.push({error_of(f, nb, proxy[i], r.radius2, normals), {nb, i}});
  while (!queue.empty()) {
    const auto [t, i] = queue.top().second;
    queue.pop();
    if (label[t] >= 0) continue;
    label[t] = i;
    for (std::uint32_t nb : f.across[t])
      if (nb != kNone && mark[nb] == tag && label[nb] < 0) queue.push({error_of(f, nb, proxy[i], r.radius2, normals), {nb, i}});
  }
}

// The flooded border between the two labels, straightened: a face with
// two of its neighbours in the region on the other side (a tooth of the
// border) changes sides, round after round until none does (at most 20
// rounds; the seeds stay). Each change shortens the border by the tooth's
// two edges against its one.
void straighten(const Faces& f, const Region& r, const std::vector<std::uint32_t>& mark, std::uint32_t tag,
                const std::array<std::uint32_t, 2>& seed, std::vector<int>& label) {
  for (int round = 0; round < 20; ++round) {
    bool changed = false;
    for (std::uint32_t t : r.faces) {
      if (t == seed[0] || t == seed[1]) continue;
      int other = 0, same = 0;
      for (std::uint32_t nb : f.across[t]) {
        if (nb == kNone || mark[nb] != tag) continue;
        (label[nb] == label[t] ? same : other) += 1;
      }
      if (other >= 2 && same <= 1) label[t] = 1 - label[t], changed = true;
    }
    if (!changed) break;
  }
}

// Splits a region of two faces or more in two by two-proxy Lloyd
// iterations: seeds at the face farthest (in the proxy error) from the
// region's own proxy and the face farthest from that one's. normals 0:
// by the compactness term alone (two compact halves, whatever the normals).
std::array<Region, 2> bisect(const Faces& f, const Region& r, std::vector<std::uint32_t>& mark, std::uint32_t tag,
                             std::vector<int>& label, double normals = 1) {
  for (std::uint32_t t : r.faces) mark[t] = tag;
  const Proxy whole = fit_proxy(f, r.faces, Proxy{{0, 0, 1}, f.centroid[r.faces[0]]});
  auto farthest = [&](const Proxy& p, std::uint32_t other) {
    std::uint32_t best = r.faces[0] == other ? r.faces[1] : r.faces[0];
    double e = -1;
    for (std::uint32_t t : r.faces) {
      const double d = deviation(f, t, p, r.radius2, normals);
      if (t != other && d > e) e = d, best = t;
    }
    return best;
  };
  std::array<std::uint32_t, 2> seed{};
  seed[0] = farthest(whole, kNone);
  seed[1] = farthest(Proxy{f.normal[seed[0]], f.centroid[seed[0]]}, seed[0]);
  std::array<Proxy, 2> proxy{Proxy{f.normal[seed[0]], f.centroid[seed[0]]}, Proxy{f.normal[seed[1]], f.centroid[seed[1]]}};
  std::array<Region, 2> out;
  for (int it = 0;; ++it) {
    flood(f, r, mark, tag, seed, proxy, label, normals);
    for (auto& o : out) o.faces.clear();
    for (std::uint32_t t : r.faces) out[label[t]].faces.push_back(t);
    if (it + 1 == kLloydIterations) break;
    for (int i = 0; i < 2; ++i) {
      proxy[i] = fit_proxy(f, out[i].faces, proxy[i]);
      double e = INFINITY;
      for (std::uint32_t t : out[i].faces) {
        const double d = deviation(f, t, proxy[i], r.radius2, normals);
        if (d < e) e = d, seed[i] = t;
      }
    }
  }
  straighten(f, r, mark, tag, seed, label);
  for (auto& o : out) o.faces.clear();
  for (std::uint32_t t : r.faces) out[label[t]].faces.push_back(t);
  for (std::uint32_t t : r.faces) mark[t] = kNone;
  return out;
}

double radius2_of(const Faces& f, const std::vector<std::uint32_t>& faces) {
  Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  for (std::uint32_t t : faces)
    for (std::uint32_t v : f.tri[t])
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], f.points[v][k]), hi[k] = std::max(hi[k], f.points[v][k]);
  const Vec3 d = sub(hi, lo);
  return std::max(dot(d, d), 1e-300);
}

// What splitting a drawn chart may save: area x (L2^2 - 1).
double excess_of(const Faces& f, const std::vector<std::uint32_t>& faces, double l2) {
  return std::isfinite(l2) ? area_of(f, faces) * (l2 * l2 - 1) : INFINITY;
}

// A region on its way: made a disc and drawn, or to be split.
struct Node {
  Region region;
  std::optional<ChartDisc> disc;
  ChartDrawing drawing;
  double excess = 0;  // area x (L2^2 - 1): what splitting it may save
};


// A node's drawing: where it was split from a drawn chart and is a disc
// on the surface, from that chart's drawing restricted to it (a sub-disc
// of an injective drawing, so injective: proofs/atlas_gutter.md, "A piece
// of a chart"), optimized on; otherwise, or where that does not certify,
// from Tutte's onto a circle.
ChartDrawing draw_node(const Node& n) {
  const Region& r = n.region;
  if (r.start && !n.disc->opened) {
    std::vector<std::array<double, 2>> uv;
    uv.reserve(n.disc->mesh_vertex.size());
    for (std::uint32_t m : n.disc->mesh_vertex) {
      const auto it = r.start->find(m);
      if (it == r.start->end()) break;
      uv.push_back(it->second);
    }
    if (uv.size() == n.disc->mesh_vertex.size()) {
      ChartDrawing d = redraw_chart(n.disc->disc, std::move(uv));
      if (d.certified) return d;
    }
  }
  return draw_chart(n.disc->disc);
}

// Draws every node of `nodes` that is a disc, `threads` at a time: the
// largest first, each thread taking the next as it finishes (a batch of
// two waited for its larger chart: refined_elephant.off's first charts,
// 25k and 8k faces side by side, left a core idle for a quarter of a
// second). Each drawing is its node's alone, whatever the order.
void draw_all(std::vector<Node*>& nodes, int threads) {
  std::vector<Node*> order = nodes;
  std::stable_sort(order.begin(), order.end(),
                   [](const Node* a, const Node* b) { return a->region.faces.size() > b->region.faces.size(); });
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i; (i = next++) < order.size();) order[i]->drawing = draw_node(*order[i]);
  };
  std::vector<std::future<void>> helpers;
  for (int t = 1; t < std::min<int>(std::max(1, threads), static_cast<int>(order.size())); ++t)
    helpers.push_back(std::async(std::launch::async, work));
  work();
  for (auto& h : helpers) h.get();
}

struct Segmentation {
  std::vector<Node> charts;
  int splits = 0, disc_splits = 0, merges = 0, merges_tried = 0, opened = 0, compact_splits = 0;
  int line_splits = 0;  // of the compact splits, along a line of the chart's drawing
  // When the packing splits made any: the last two earlier states the
  // search took as its best, the latest first, then the charts before the
  // splits. The packing at full resolution chooses among them and `charts`
  // (the splits were judged at a quarter of it), each with its estimate
  // (the coverage packed at a quarter of the resolution).
  struct Stage {
    std::vector<Node> charts;
    int compact_splits = 0, line_splits = 0;
    double estimate = 0;
  };
  double estimate = 0;  // of `charts`, when there are earlier states
  std::vector<Stage> earlier;
  // The packing at full resolution of `charts` as they are, when the search
  // made it (it found them covering what it aims at).
  std::optional<PackResult> packed;
  std::uint64_t next_id = 1;  // of regions (the whole surface is 0)
  double merge_ms = 0;
  // Pairs of region ids whose union is known to stretch above the target:
  // the halves of a chart split for stretch (their union is that chart).
  std::set<std::pair<std::uint64_t, std::uint64_t>> known_unions;
};

std::pair<std::uint64_t, std::uint64_t> id_pair(std::uint64_t a, std::uint64_t b) { return {std::min(a, b), std::max(a, b)}; }



std::vector<PackInput> pack_inputs(const Faces& f, const std::vector<Node>& charts) {
  std::vector<PackInput> in;
  for (const Node& n : charts) in.push_back(PackInput{n.drawing.uv, n.disc->disc.triangles(), area_of(f, n.region.faces)});
  return in;
}

// Merging after the bisection (as D-Charts and Iso-charts merge): pairs of
// adjacent charts, most shared seam per face of the union first, become one
// chart where the union is a disc (or opens into one along a cut shorter
// than the border it removes) whose certified drawing stretches at most
// max_stretch. Bisection made discs of regions that were not by splitting
// blindly, and stretch splits overshoot, so many neighbours can be joined
// again. Rounds of disjoint pairs, drawn `threads` at a time, until no pair
// is left untried or the unions drawn hold merge_budget times the
// surface's faces; a pair is tried once, and the two halves of a stretch
// split never (their union is the chart that was split).
// down_to > 0 (--charts N): any union whose drawing certifies is taken,
// regions with handles opened along their cut too, until down_to charts
// remain, with no budget.
void merge_charts(const Faces& f, const std::vector<std::uint32_t>& input_vertex, const AtlasOptions& o,
                  Segmentation& s, std::size_t down_to, const Progress& progress,
                  const std::function<void(const Segmentation&)>& observe = {}) {
  const bool forced = down_to > 0;
  std::set<std::pair<std::uint64_t, std::uint64_t>> tried;
  if (!forced) tried = s.known_unions;
  const double budget = forced ? INFINITY : o.merge_budget * static_cast<double>(f.tri.size());
  double drawn = 0;
  std::vector<std::uint32_t> chart_of(f.tri.size());
  while (!forced || s.charts.size() > down_to) {
    for (std::size_t c = 0; c < s.charts.size(); ++c)
      for (std::uint32_t t : s.charts[c].region.faces) chart_of[t] = static_cast<std::uint32_t>(c);
    std::map<std::pair<std::uint32_t, std::uint32_t>, double> shared;
    for (std::size_t t = 0; t < f.tri.size(); ++t)
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t nb = f.across[t][k];
        if (nb == kNone || chart_of[nb] <= chart_of[t]) continue;
        shared[{chart_of[t], chart_of[nb]}] += norm(sub(f.points[f.tri[t][(k + 1) % 3]], f.points[f.tri[t][k]]));
      }
    auto id_of = [&](std::uint32_t c) { return s.charts[c].region.id; };
    std::vector<std::pair<double, std::pair<std::uint32_t, std::uint32_t>>> pairs;
    for (const auto& [ab, len] : shared)
      if (!tried.count(id_pair(id_of(ab.first), id_of(ab.second))))
        pairs.push_back({len / static_cast<double>(s.charts[ab.first].region.faces.size() +
                                                   s.charts[ab.second].region.faces.size()), ab});
    if (pairs.empty() || drawn > budget) return;
    std::sort(pairs.begin(), pairs.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
    std::vector<char> busy(s.charts.size(), 0);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> round;
    std::vector<Node> unions;
    // Forced: a quarter of the merges still wanted per round (at least
    // one), the least stretched of twice as many unions (and two more).
    const std::size_t wanted = forced ? std::max<std::size_t>(1, (s.charts.size() - down_to) / 4) : SIZE_MAX;
    const std::size_t most = forced ? 2 * wanted + 2 : SIZE_MAX;
    for (const auto& [gain, ab] : pairs) {
      if (unions.size() >= most) break;
      if (busy[ab.first] || busy[ab.second]) continue;
      tried.insert(id_pair(id_of(ab.first), id_of(ab.second)));
      Region r;
      r.faces = s.charts[ab.first].region.faces;
      r.faces.insert(r.faces.end(), s.charts[ab.second].region.faces.begin(), s.charts[ab.second].region.faces.end());
      std::optional<ChartDisc> d = embedded_disc(f, r.faces, input_vertex);
      if (!d) d = opened_disc(f, r.faces, input_vertex, !forced);
      const double slits = s.charts[ab.first].disc->slit_length + s.charts[ab.second].disc->slit_length;
      if (!d || (!forced && !(d->slit_length < slits + shared[ab]))) continue;
      busy[ab.first] = busy[ab.second] = 1;
      round.push_back(ab);
      drawn += r.faces.size();
      r.radius2 = radius2_of(f, r.faces);
      unions.push_back(Node{std::move(r), std::move(d), {}, 0});
    }
    if (unions.empty()) continue;  // every pair was tried: the next round has fewer
    s.merges_tried += static_cast<int>(unions.size());
    if (progress) progress("atlas: trying " + std::to_string(unions.size()) + " merges of " + std::to_string(s.charts.size()) + " charts");
    std::vector<Node*> to_draw;
    for (Node& n : unions) to_draw.push_back(&n);
    draw_all(to_draw, o.threads);
    std::vector<char> gone(s.charts.size(), 0);
    std::vector<Node> kept;
    std::vector<std::size_t> order(unions.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return unions[x].drawing.l2 < unions[y].drawing.l2; });
    std::size_t taken = 0;
    for (std::size_t i : order) {
      Node& n = unions[i];
      if (!n.drawing.certified || (!forced && !(n.drawing.l2 <= o.max_stretch)) || taken >= wanted) continue;
      ++taken;
      gone[round[i].first] = gone[round[i].second] = 1;
      n.excess = excess_of(f, n.region.faces, n.drawing.l2);
      n.region.id = s.next_id++;
      kept.push_back(std::move(n));
      ++s.merges;
    }
    for (std::size_t c = 0; c < s.charts.size(); ++c)
      if (!gone[c]) kept.push_back(std::move(s.charts[c]));
    s.charts = std::move(kept);
    if (observe && taken > 0) observe(s);
  }
}

// What the packing splits' search reads of a chart, computed once while
// the chart stands (a function of its faces and drawing, compared in full
// on each lookup): the share of its least bounding rectangle it fills, and
// its line split (made on first use; its candidates are tried side by
// side, hence the lock). Without it each step of the search drew the same
// 28 lines again across every chart it kept (bunny00.off: 180 ms a step
// for one 38k-face chart).
struct ChartFacts {
  std::vector<std::uint32_t> faces;
  std::vector<std::array<double, 2>> uv;
  double fill = 1;
  mutable std::mutex mutex;
  mutable bool line_tried = false;
  mutable std::optional<LineSplit> line;
};

class KnownCharts {
 public:
  const ChartFacts& of(const Node& n) {
    auto& at = facts_[n.region.id];
    if (!at || at->faces != n.region.faces || at->uv != n.drawing.uv) {
      at = std::make_unique<ChartFacts>();
      at->faces = n.region.faces;
      at->uv = n.drawing.uv;
      at->fill = rectangle_fill(PackInput{n.drawing.uv, n.disc->disc.triangles(), 0}, &n.disc->disc.boundary());
    }
    return *at;
  }

 private:
  std::map<std::uint64_t, std::unique_ptr<ChartFacts>> facts_;
};

// The recursive bisection: regions that are not discs on the surface are
// opened along their cut (genus 0 with boundary) or split; charts whose
// drawing did not certify in doubles are split; then the charts above the
// target (at most auto_chart_cap such splits), then merging. With --charts
// N, fit_count then brings the count to at most N.
class Segmenter {
 public:
  // pack_cache: for the packings the search estimates coverage by.
  Segmenter(const Faces& f, const std::vector<std::uint32_t>& input_vertex, const AtlasOptions& o,
            const Progress& progress, PackCache& pack_cache)
      : f_(f), input_vertex_(input_vertex), o_(o), progress_(progress), pack_cache_(pack_cache), mark_(f.tri.size(), kNone),
        label_(f.tri.size(), -1) {}

  Segmentation run() {
    pass(o_.max_stretch);
    if (o_.charts > 0) fit_count(static_cast<std::size_t>(o_.charts));
    else compact();
    s_.merge_ms = merge_ms_;
    return std::move(s_);
  }

 private:
  // for_stretch: r was drawn and stretched above the target (or did not
  // certify), so its halves are not to be merged back.
  void split(const Region& r, std::vector<Region>& into, bool for_stretch) {
    ++s_.splits;
    std::array<Region, 2> halves = bisect(f_, r, mark_, tag_++, label_);
    // auto: a half of under kLeastHalf of the area (a fillet or a small
    // face of another normal peeled off a CAD part, again and again) is no
    // bisection: the region is split into two compact halves instead.
    // (--charts N keeps the first: from compact halves, elephant.off at 2
    // charts ended at 5, L2 2.17 against 1.27, its unions not certifying.)
    const double a0 = area_of(f_, halves[0].faces), a1 = area_of(f_, halves[1].faces);
    if (o_.charts == 0 && std::min(a0, a1) < kLeastHalf * (a0 + a1)) halves = bisect(f_, r, mark_, tag_++, label_, 0);
    for (Region& half : halves) {
      half.radius2 = radius2_of(f_, half.faces);
      half.id = s_.next_id++;
      half.start = r.start;
    }
    if (for_stretch) s_.known_unions.insert(id_pair(halves[0].id, halves[1].id));
    for (Region& half : halves) into.push_back(std::move(half));
  }

  // Makes discs of the pending regions and draws them; those whose
  // drawing does not certify in doubles are split and go round again.
  void settle() {
    while (!pending_.empty()) {
      std::vector<Node> fresh;
      while (!pending_.empty()) {
        std::vector<Region> next;
        for (Region& r : pending_) {
          if (r.radius2 == 1) r.radius2 = radius2_of(f_, r.faces);
          std::optional<ChartDisc> d = embedded_disc(f_, r.faces, input_vertex_);
          if (!d && (d = opened_disc(f_, r.faces, input_vertex_, true))) ++s_.opened;
          if (d) fresh.push_back(Node{std::move(r), std::move(d), {}, 0});
          else ++s_.disc_splits, split(r, next, false);
        }
        pending_ = std::move(next);
      }
      std::vector<Node*> to_draw;
      for (Node& n : fresh)
        if (tiny(n)) n.drawing = round_chart(n.disc->disc);
        else to_draw.push_back(&n);
      if (progress_) progress_("atlas: drawing " + std::to_string(fresh.size()) + " charts (" +
                               std::to_string(s_.charts.size() + fresh.size()) + " in all)");
      draw_all(to_draw, o_.threads);
      for (Node& n : fresh) {
        if (!n.drawing.certified && n.region.faces.size() > 1) {
          split(n.region, pending_, true);
          continue;
        }
        n.excess = excess_of(f_, n.region.faces, n.drawing.l2);
        s_.charts.push_back(std::move(n));
      }
    }
  }

  // A chart of next to no surface area (kTinyShare): drawn round and not
  // split for stretch, which its slivers would drive down to single faces
  // (a CSG solid's needle faces stretch without bound however drawn, and
  // weigh nothing in the atlas's L2).
  bool tiny(const Node& n) const { return area_of(f_, n.region.faces) < kTinyShare * f_.total_area; }

  // Splits the charts named (indices into the charts) and settles the
  // halves; false when none is named.
  bool split_chosen(std::vector<std::size_t> chosen) {
    if (chosen.empty()) return false;
    std::sort(chosen.begin(), chosen.end());
    for (std::size_t k = chosen.size(); k-- > 0;) {
      Node& c = s_.charts[chosen[k]];
      // (auto only: with --charts N, from halves drawn so, elk.off at 2
      // charts ended at 5, L2 2.01 against 1.44.)
      if (o_.charts == 0 && c.drawing.certified && !c.disc->opened) {
        auto start = std::make_shared<Start>();
        for (std::size_t v = 0; v < c.disc->mesh_vertex.size(); ++v) start->emplace(c.disc->mesh_vertex[v], c.drawing.uv[v]);
        c.region.start = std::move(start);
      }
      split(c.region, pending_, true);
      s_.charts.erase(s_.charts.begin() + static_cast<std::ptrdiff_t>(chosen[k]));
    }
    settle();
    return true;
  }

  std::vector<std::size_t> by_excess() const {
    std::vector<std::size_t> order(s_.charts.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return s_.charts[a].excess > s_.charts[b].excess; });
    return order;
  }

  void merge(Segmentation& g, const AtlasOptions& o, std::size_t down_to,
             const std::function<void(const Segmentation&)>& observe = {}) {
    const auto t0 = std::chrono::steady_clock::now();
    merge_charts(f_, input_vertex_, o, g, down_to, progress_, observe);
    merge_ms_ += ms_since(t0);
  }

  // Splits every chart above the target, round after round, until none is
  // (or a pass has made auto_chart_cap such splits).
  void split_over(double target) {
    for (;;) {
      std::vector<std::size_t> chosen;
      for (std::size_t i : by_excess())
        if (s_.charts[i].region.faces.size() > 1 && s_.charts[i].drawing.l2 > target && !tiny(s_.charts[i]) &&
            stretch_splits_ + static_cast<int>(chosen.size()) < o_.auto_chart_cap)
          chosen.push_back(i);
      stretch_splits_ += static_cast<int>(chosen.size());
      if (!split_chosen(std::move(chosen))) break;
    }
  }

  // One pass at a stretch target, from the whole surface (the counts of
  // earlier passes kept).
  void pass(double target) {
    Segmentation fresh;
    fresh.splits = s_.splits, fresh.disc_splits = s_.disc_splits, fresh.merges = s_.merges;
    fresh.merges_tried = s_.merges_tried, fresh.opened = s_.opened;
    s_ = std::move(fresh);
    pending_.assign(1, Region{});
    pending_[0].faces.resize(f_.tri.size());
    std::iota(pending_[0].faces.begin(), pending_[0].faces.end(), 0u);
    settle();
    stretch_splits_ = 0;
    split_over(target);
    AtlasOptions at = o_;
    at.max_stretch = target;
    if (o_.charts > 0) at.merge_budget = o_.count_merge_budget;
    merge(s_, at, 0);
  }

  // For the packing (auto): while the charts cover less than kAim of the
  // square (estimated by packing on a raster a quarter as fine; covered()),
  // one of the charts whose least bounding rectangles are the largest at
  // one texel density (they bound the scale every chart packs at: a star
  // of limbs, or one of two long halves side by side) is split, along a
  // line of its drawing (the best of the kLineCandidates largest, where
  // that raises the estimate by kLineGain) or bisected (the largest; a
  // bisection whose halves, split again for stretch, go beyond the caps
  // below is undone), and its pieces where above the target. The
  // charts as they were at the best estimate are kept: the search ends
  // after kLookahead splits in a row that did not raise it by
  // kCoverageGain (two long halves need a split each before either helps),
  // or after kCompactSplits splits. A state is taken only while its seams
  // stay within kSeamCap sqrt(area), or kSeamGrowth times the seams before
  // where those were longer: bisected halves whose drawings stretch are
  // split again and again, and took man.off from 34 charts to 102 (seams
  // 11.1 to 24.4 sqrt(area)) for 67% coverage; within the cap, 47 charts,
  // seams 16.6, 59%. Beyond the cap, a state is taken where it raises the
  // estimate by kSeamWorth per sqrt(area) of seam it adds to the best
  // state's (blade.off, a thin plate open at its two ends, drawn as one
  // strip six times as long as wide, covered 15% of the square alone and
  // 59% cut in two along its length, seams 2.5 to 11.2 sqrt(area);
  // man.off's states beyond the cap gained about 1 point per sqrt(area)).
  // The values: docs/decisions.md, "Atlases".
  static constexpr double kAim = 0.7, kCoverage = 0.75, kEstimateLow = 0.05;
  static constexpr double kCoverageGain = 0.005, kLineGain = 0.02, kSeamCap = 10, kSeamGrowth = 1.5;
  static constexpr double kSeamWorth = 0.02;
  static constexpr int kCompactSplits = 16, kLookahead = 4;
  static constexpr std::size_t kLineCandidates = 5, kEarlierBests = 2;

  // Chart c replaced by the pieces of its line split, each drawn as the
  // chart's drawing restricted to it (line_split.hpp), optimized on where
  // that stretches beyond the target; false (nothing changed) when a piece
  // still does.
  // (On `s`, a copy of the state: the candidates are tried side by side.)
  bool take_line_split(Segmentation& s, std::size_t c, LineSplit&& line) const {
    std::vector<Node> pieces;
    for (ChartPiece& p : line.pieces) {
      Node m;
      m.region.faces = std::move(p.faces);
      m.region.radius2 = radius2_of(f_, m.region.faces);
      m.region.id = s.next_id++;
      const QualityReport q = measure_quality(p.disc.disc, p.uv);
      m.drawing.certified = true;
      m.drawing.l2 = q.l2_stretch, m.drawing.linf = q.linf_stretch;
      // A piece above the target is optimized on from its restricted drawing.
      if (m.drawing.l2 > o_.max_stretch) {
        ChartDrawing again = redraw_chart(p.disc.disc, p.uv);
        if (again.certified && again.l2 < m.drawing.l2) m.drawing = std::move(again);
        if (m.drawing.l2 > o_.max_stretch) return false;
      }
      if (m.drawing.uv.empty()) m.drawing.uv = std::move(p.uv);
      m.disc = std::move(p.disc);
      m.excess = excess_of(f_, m.region.faces, m.drawing.l2);
      pieces.push_back(std::move(m));
    }
    ++s.splits, ++s.line_splits;
    s.charts.erase(s.charts.begin() + static_cast<std::ptrdiff_t>(c));
    for (Node& m : pieces) s.charts.push_back(std::move(m));
    return true;
  }
  // threads: for the packing's orders (1 where the caller runs estimates side by side).
  double estimated_coverage() const { return estimated_coverage(s_, o_.threads); }
  double estimated_coverage(const Segmentation& s, int threads) const {
    const std::vector<PackInput> in = pack_inputs(f_, s.charts);
    return pack_charts(in, estimate_gutter(), estimate_size(), &pack_cache_, threads).coverage;
  }
  // Whether the estimate's packing places the charts at `coverage` (one
  // attempt, not the search for the largest scale).
  bool estimate_fits(const Segmentation& s, double coverage, int threads) const {
    return charts_fit(pack_inputs(f_, s.charts), coverage, estimate_gutter(), estimate_size(), &pack_cache_, threads);
  }
  int estimate_size() const { return std::max(8, o_.texture_size / 4); }
  int estimate_gutter() const { return static_cast<int>(std::ceil(o_.gutter / 4)); }
  // Whether the charts cover what the packing splits aim at: kAim of the
  // square at full resolution. The estimate reads low (its one-cell gutter
  // is twice the default's): at kCoverage it is taken at its word, and
  // from kAim - kEstimateLow up the packing at full resolution decides,
  // kept in s.packed when it says yes (the search then ends at s).
  bool covered(double estimate, Segmentation& s) const {
    if (estimate >= kCoverage) return true;
    if (estimate < kAim - kEstimateLow) return false;
    PackResult p = pack_charts(pack_inputs(f_, s.charts), static_cast<int>(std::ceil(o_.gutter)), o_.texture_size,
                               &pack_cache_, o_.threads);
    if (p.coverage < kAim) return false;
    s.packed = std::move(p);
    return true;
  }
  void compact() {
    double best_coverage = estimated_coverage(), current = best_coverage;
    if (covered(best_coverage, s_)) return;
    std::vector<Node> initial = s_.charts;
    const double initial_estimate = best_coverage;
    Segmentation best = s_;
    int best_splits = 0;
    // A state is taken only while no chart stretches beyond the target (or
    // beyond the worst chart before, where that was above it: a split whose
    // halves could not all be brought within the target is no gain).
    auto worst = [&] {
      double w = 0;
      for (const Node& n : s_.charts) w = std::max(w, n.drawing.l2);
      return w;
    };
    const double allowed = std::max(o_.max_stretch, worst());
    // The seams: each edge between two charts once, and each chart's slits.
    auto seams = [&] {
      std::vector<std::uint32_t> chart_of(f_.tri.size());
      double length = 0;
      for (std::size_t c = 0; c < s_.charts.size(); ++c) {
        for (std::uint32_t t : s_.charts[c].region.faces) chart_of[t] = static_cast<std::uint32_t>(c);
        length += s_.charts[c].disc->slit_length;
      }
      for (std::size_t t = 0; t < f_.tri.size(); ++t)
        for (int k = 0; k < 3; ++k) {
          const std::uint32_t nb = f_.across[t][k];
          if (nb != kNone && nb > t && chart_of[nb] != chart_of[t])
            length += norm(sub(f_.points[f_.tri[t][(k + 1) % 3]], f_.points[f_.tri[t][k]]));
        }
      return length / std::sqrt(std::max(f_.total_area, 1e-300));
    };
    const double seam_allowed = std::max(kSeamCap, kSeamGrowth * seams());
    double best_seams = seams();
    std::set<std::uint64_t> barred;  // charts (region ids) whose bisection went beyond the caps
    KnownCharts known;
    std::vector<Segmentation::Stage> taken;  // the last kEarlierBests bests before `best`, the earliest first
    for (int k = 1, misses = 0; k <= kCompactSplits && misses < kLookahead; ++k) {
      // The charts by their least rectangle at one texel density, largest first.
      std::vector<std::pair<double, std::size_t>> by_rectangle;
      std::vector<const ChartFacts*> facts_of(s_.charts.size(), nullptr);
      for (std::size_t c = 0; c < s_.charts.size(); ++c) {
        const Node& n = s_.charts[c];
        if (n.region.faces.size() < 2) continue;
        facts_of[c] = &known.of(n);
        by_rectangle.push_back({area_of(f_, n.region.faces) / std::max(facts_of[c]->fill, 1e-12), c});
      }
      if (by_rectangle.empty()) break;
      std::sort(by_rectangle.begin(), by_rectangle.end(), std::greater<>());
      // Of the kLineCandidates largest, the line split whose packing is
      // estimated best, where that gains kLineGain; else the largest
      // bisected.
      // The candidates are split and estimated o_.threads at a time, each
      // on its own copy of the state, and judged in order below: the same
      // choice as one after another.
      const Segmentation before = s_;
      const std::size_t candidates = std::min(by_rectangle.size(), kLineCandidates);
      std::vector<std::optional<std::pair<double, Segmentation>>> tried(candidates);
      // (threads: for the estimate's packing, o_.threads where it runs alone.)
      const auto attempt = [&](std::size_t i, int threads) -> std::optional<std::pair<double, Segmentation>> {
        const std::size_t c = by_rectangle[i].second;
        const Node& n = before.charts[c];
        const ChartFacts& facts = *facts_of[c];
        {
          std::lock_guard<std::mutex> lock(facts.mutex);
          if (!facts.line_tried) facts.line = line_split(f_, n.region.faces, *n.disc, n.drawing.uv), facts.line_tried = true;
        }
        std::optional<LineSplit> l = facts.line;
        if (!l) return std::nullopt;
        Segmentation s = before;
        if (!take_line_split(s, c, std::move(*l))) return std::nullopt;
        // Only a split whose charts pack at the gain asked for is estimated
        // in full (most do not, and a full estimate is about ten such
        // attempts); a split that packs there covers at least that much.
        if (!estimate_fits(s, current + kLineGain, threads)) return std::nullopt;
        const double e = std::max(estimated_coverage(s, threads), current + kLineGain);
        return std::make_pair(e, std::move(s));
      };
      const std::size_t threads = static_cast<std::size_t>(std::max(1, o_.threads));
      for (std::size_t i = 0; i < candidates; i += threads) {
        std::vector<std::future<std::optional<std::pair<double, Segmentation>>>> running;
        const std::size_t end = std::min(candidates, i + threads);
        for (std::size_t j = i + 1; j < end; ++j) running.push_back(std::async(std::launch::async, attempt, j, 1));
        tried[i] = attempt(i, end == i + 1 ? o_.threads : 1);
        for (std::size_t j = i + 1; j < end; ++j) tried[j] = running[j - i - 1].get();
      }
      std::optional<Segmentation> lined;
      double lined_coverage = current + kLineGain;
      for (auto& t : tried)
        if (t && t->first >= lined_coverage) lined_coverage = t->first, lined = std::move(t->second);
      std::optional<std::uint64_t> bisected;
      if (lined) {
        s_ = std::move(*lined);
      } else {
        // The largest not barred below.
        std::size_t c = s_.charts.size();
        for (const auto& [size, i] : by_rectangle)
          if (!barred.count(s_.charts[i].region.id)) {
            c = i;
            break;
          }
        if (c == s_.charts.size()) break;
        bisected = s_.charts[c].region.id;
        if (!split_chosen({c})) break;
      }
      split_over(o_.max_stretch);  // its halves, where above the target
      if (bisected && (worst() > allowed || seams() > seam_allowed)) {
        // Beyond the caps (halves split again and again for stretch: man.off
        // from 37 charts to 79, seams 13.1 to 20.8 sqrt(area)): undone, and
        // that chart is not bisected again; a miss.
        s_ = before;
        barred.insert(*bisected);
        ++misses;
        continue;
      }
      const double now = estimated_coverage();
      current = now;
      const double seams_now = seams();
      const bool seams_pay = seams_now <= seam_allowed || now - best_coverage >= kSeamWorth * (seams_now - best_seams);
      if (now > best_coverage + kCoverageGain && worst() <= allowed && seams_pay) {
        if (best_splits > 0) {
          if (taken.size() == kEarlierBests) taken.erase(taken.begin());
          taken.push_back({std::move(best.charts), best_splits, best.line_splits, best_coverage});
        }
        best_coverage = now, best = s_, best_splits = k, misses = 0, best_seams = seams_now;
        if (covered(now, best)) break;
      } else {
        ++misses;
      }
    }
    const int splits = s_.splits;
    best.estimate = best_coverage;
    s_ = std::move(best);
    s_.splits = splits;
    s_.compact_splits = best_splits;
    if (best_splits > 0) {
      // (Each costs a packing at full resolution.)
      s_.earlier.assign(std::make_move_iterator(taken.rbegin()), std::make_move_iterator(taken.rend()));
      s_.earlier.push_back({std::move(initial), 0, 0, initial_estimate});
    }
  }

  // The charts' area-weighted mean of L2^2: the atlas's L2^2.
  double stretch(const Segmentation& g) const {
    double e = 0, a = 0;
    for (const Node& c : g.charts) {
      const double w = area_of(f_, c.region.faces);
      e += w * c.drawing.l2 * c.drawing.l2, a += w;
    }
    return a > 0 ? e / a : INFINITY;
  }

  // --charts N. Too many charts: both roads, the one of less stretch kept:
  // merging the pass's charts on below N, whatever certifies, keeping the
  // state of least stretch with at most N charts (good for few charts:
  // elk.off at 2, L2 1.44 against 2.17), and passes at targets twice as
  // far from 1 each time, at most six, then merging down to N (good for
  // more: at 8, 1.30 against 2.24). Too few: the chart of most excess
  // split until there are N.
  void fit_count(std::size_t n) {
    if (s_.charts.size() > n) {
      std::optional<Segmentation> best;
      Segmentation merging = s_;
      const int merges0 = s_.merges, tried0 = s_.merges_tried;
      merge(merging, o_, 1, [&](const Segmentation& g) {
        if (g.charts.size() <= n && (!best || stretch(g) < stretch(*best))) best = g;
      });
      for (double t = o_.max_stretch, k = 0; s_.charts.size() > n && k < 6; ++k) pass(t = 1 + 2 * (t - 1));
      if (s_.charts.size() > n) merge(s_, o_, n);
      // The counts are of both roads' work.
      const int merges = s_.merges + merging.merges - merges0;
      const int tried = s_.merges_tried + merging.merges_tried - tried0;
      if (best && stretch(*best) <= stretch(s_)) {
        best->splits = s_.splits, best->disc_splits = s_.disc_splits, best->opened = s_.opened;
        s_ = std::move(*best);
      }
      s_.merges = merges, s_.merges_tried = tried;
    }
    while (s_.charts.size() < n) {
      std::vector<std::size_t> chosen;
      for (std::size_t i : by_excess())
        if (s_.charts[i].region.faces.size() > 1 && s_.charts[i].drawing.l2 > 1.001) {
          chosen.push_back(i);
          break;
        }
      if (!split_chosen(std::move(chosen))) break;
    }
  }

  const Faces& f_;
  const std::vector<std::uint32_t>& input_vertex_;
  const AtlasOptions& o_;
  const Progress& progress_;
  PackCache& pack_cache_;
  Segmentation s_;
  std::vector<std::uint32_t> mark_;
  std::vector<int> label_;
  std::uint32_t tag_ = 0;
  std::vector<Region> pending_;
  double merge_ms_ = 0;
  int stretch_splits_ = 0;  // in the current pass
};

// Each coordinate to its nearest float32 value. Written over the doubles as
// a flat array: GCC 12.2 at -O2 and above compiles the same loop written
// over the std::array elements (for (double& x : p) x = (double)(float)x)
// to nothing (its forward propagation folds the round trip away; Debian
// 12's compiler, -fno-tree-forwprop restores it).
void round_to_float32_values(std::vector<std::array<double, 2>>& uv) {
  double* x = uv.empty() ? nullptr : uv.front().data();
  for (std::size_t k = 0; k < 2 * uv.size(); ++k) x[k] = static_cast<double>(static_cast<float>(x[k]));
}

// The map as a file holds it (v the mesh's vertices, vt each chart's, one
// triangle per mesh face), charts packed, and the exact verdicts on it:
// the packing is redone with a gutter one cell wider (at most twice) when
// the check finds the doubles' rounding closed it.
// `packed`: the packing at the asked gutter, when already made.
void pack_and_judge(const ConnectedMesh& mesh, const Faces& f, const Segmentation& seg, const AtlasOptions& o,
                    Atlas& a, std::vector<PackInput>& input, std::vector<int>& rotation,
                    std::optional<PackResult> packed_first, PackCache& pack_cache, UvMap& m32) {
  a.map.source = mesh.source();
  a.map.positions = f.points;
  a.chart_of_face.assign(f.tri.size(), kNone);
  std::vector<std::uint32_t> first_vt(seg.charts.size());
  for (std::size_t c = 0; c < seg.charts.size(); ++c) {
    const Node& n = seg.charts[c];
    input[c].uv = n.drawing.uv;
    input[c].triangles = n.disc->disc.triangles();
    for (std::uint32_t t : n.region.faces) input[c].surface_area += f.area[t], a.chart_of_face[t] = static_cast<std::uint32_t>(c);
  }
  const int gutter_cells = static_cast<int>(std::ceil(o.gutter));
  for (int extra = 0; extra < 3; ++extra) {
    const auto tp = std::chrono::steady_clock::now();
    const PackResult packed = extra == 0 && packed_first ? std::move(*packed_first)
                                                         : pack_charts(input, gutter_cells + extra, o.texture_size,
                                                                       &pack_cache, o.threads);
    a.pack_ms += ms_since(tp);
    a.pack_attempts += packed.attempts;
    a.coverage = packed.coverage;
    a.gutter_texels_packed = gutter_cells + extra;
    UvMap& m = a.map;
    m.uv.clear();
    m.uv_line.clear();
    m.polygon_offsets = {0};
    m.corner_v.clear(), m.corner_vt.clear(), m.polygon_line.clear();
    for (std::size_t c = 0; c < seg.charts.size(); ++c) {
      first_vt[c] = static_cast<std::uint32_t>(m.uv.size());
      const auto& e = packed.charts[c].affine;
      for (const auto& p : input[c].uv) m.uv.push_back({e[0] * p[0] + e[1] * p[1] + e[2], e[3] * p[0] + e[4] * p[1] + e[5]});
      rotation[c] = packed.charts[c].rotation;
    }
    m.uv_line.assign(m.uv.size(), -1);
    // Each mesh face's corners: its chart's local vertices, in the disc's order.
    std::vector<std::uint32_t> local_face(f.tri.size());
    for (std::size_t c = 0; c < seg.charts.size(); ++c)
      for (std::size_t k = 0; k < seg.charts[c].region.faces.size(); ++k)
        local_face[seg.charts[c].region.faces[k]] = static_cast<std::uint32_t>(k);
    for (std::size_t t = 0; t < f.tri.size(); ++t) {
      const std::uint32_t c = a.chart_of_face[t];
      const auto& lt = seg.charts[c].disc->disc.triangles()[local_face[t]];
      m.add_polygon({f.tri[t][0], f.tri[t][1], f.tri[t][2]},
                    {first_vt[c] + lt[0], first_vt[c] + lt[1], first_vt[c] + lt[2]},
                    mesh.surface().input_line()[t]);
    }
    // The verdicts on the doubles, and beside them (a second thread) on
    // their float32 rounding: each judges its own numbers alone.
    const auto tc = std::chrono::steady_clock::now();
    m32 = m;
    round_to_float32_values(m32.uv);
    auto judge32 = std::async(o.threads > 1 ? std::launch::async : std::launch::deferred, [&] {
      a.verdict_float32 = certify_uv_map(m32);
      a.gutter_float32 = check_gutter(m32, a.verdict_float32, o.gutter, o.texture_size);
    });
    a.verdict = certify_uv_map(m);
    a.gutter = check_gutter(m, a.verdict, o.gutter, o.texture_size);
    judge32.get();
    a.certify_ms += ms_since(tc);
    if (!a.verdict.injective || a.gutter.ok) break;
  }
}

// Per chart its stretch, areas and seam; the atlas's seam (each border
// edge once, each chart's slits once).
void report(const Faces& f, const Segmentation& seg, const std::vector<PackInput>& input,
            const std::vector<int>& rotation, Atlas& a) {
  a.quality = measure_quality(a.map);
  a.surface_area = f.total_area;
  a.charts.resize(seg.charts.size());
  for (std::size_t c = 0; c < seg.charts.size(); ++c) {
    const Node& n = seg.charts[c];
    AtlasChart& r = a.charts[c];
    r.faces = n.region.faces.size();
    r.l2_stretch = n.drawing.l2, r.linf_stretch = n.drawing.linf;
    r.area_share = input[c].surface_area / std::max(f.total_area, 1e-300);
    r.iterations = n.drawing.iterations;
    r.rotation = rotation[c];
  }
  for (std::size_t t = 0; t < f.tri.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t nb = f.across[t][k];
      if (nb == kNone || a.chart_of_face[nb] == a.chart_of_face[t]) continue;
      const double len = norm(sub(f.points[f.tri[t][(k + 1) % 3]], f.points[f.tri[t][k]]));
      a.charts[a.chart_of_face[t]].seam_length += len;
      if (t < nb) a.seam_length += len;
    }
  for (std::size_t c = 0; c < seg.charts.size(); ++c) {
    a.charts[c].seam_length += 2 * seg.charts[c].disc->slit_length;  // both sides of its own cut
    a.seam_length += seg.charts[c].disc->slit_length;
    a.opened_charts += seg.charts[c].disc->opened ? 1 : 0;
  }
  for (std::size_t t = 0; t < f.tri.size(); ++t) {
    const auto& p = a.map.uv;
    const std::uint32_t* vt = &a.map.corner_vt[a.map.polygon_offsets[t]];
    const double ar = ((p[vt[1]][0] - p[vt[0]][0]) * (p[vt[2]][1] - p[vt[0]][1]) -
                       (p[vt[1]][1] - p[vt[0]][1]) * (p[vt[2]][0] - p[vt[0]][0])) / 2;
    a.charts[a.chart_of_face[t]].uv_share += ar;
  }
}

}  // namespace

Atlas make_atlas(const ConnectedMesh& mesh, const AtlasOptions& o, const Progress& progress) {
  if (o.charts < 0) throw std::invalid_argument("atlas: a negative chart count");
  if (!(o.max_stretch >= 1)) throw std::invalid_argument("atlas: a stretch target below 1");
  if (!(o.gutter >= 0) || !std::isfinite(o.gutter)) throw std::invalid_argument("atlas: a negative or non-finite gutter");
  if (o.texture_size < 8) throw std::invalid_argument("atlas: a texture size below 8 pixels");
  Atlas a;
  auto t0 = std::chrono::steady_clock::now();
  const Faces f = faces_of(mesh.mesh());
  std::vector<std::uint32_t> input_vertex(f.points.size());
  for (auto v : mesh.mesh().vertices()) input_vertex[v.idx()] = mesh.surface().input_vertex()[v.idx()];
  PackCache pack_cache;
  Segmentation seg = Segmenter(f, input_vertex, o, progress, pack_cache).run();
  // A chart of next to no surface area (a lone sliver face of a CSG solid)
  // packs at a few texels whatever its share (pack_charts); drawn round,
  // not along its slivers, so that those texels hold a triangle and not a
  // needle hundreds of texels long.
  std::vector<std::vector<Node>*> states{&seg.charts};
  for (Segmentation::Stage& e : seg.earlier) states.push_back(&e.charts);
  for (std::vector<Node>* charts : states)
    for (Node& n : *charts)
      if (area_of(f, n.region.faces) < kTinyShare * f.total_area) {
        ChartDrawing round = round_chart(n.disc->disc);
        if (!round.certified) continue;
        n.drawing = std::move(round);
        if (charts == &seg.charts) seg.packed.reset();  // packed with the drawing it had
      }
  // The state of the best packing at full resolution, with the packing
  // splits or at an earlier best of their search or without them (it is
  // then the first packing tried below); on a tie the later state. An
  // earlier state whose estimate is more than kEarlierMargin below is not
  // packed.
  std::optional<PackResult> packed = std::move(seg.packed);
  if (!seg.earlier.empty()) {
    const int cells = static_cast<int>(std::ceil(o.gutter));
    const auto tp = std::chrono::steady_clock::now();
    if (!packed) packed = pack_charts(pack_inputs(f, seg.charts), cells, o.texture_size, &pack_cache, o.threads);
    a.pack_attempts += packed->attempts;
    for (Segmentation::Stage& e : seg.earlier) {
      if (e.estimate < seg.estimate - kEarlierMargin) continue;
      PackResult p = pack_charts(pack_inputs(f, e.charts), cells, o.texture_size, &pack_cache, o.threads);
      a.pack_attempts += p.attempts;
      if (p.coverage > packed->coverage) {
        seg.charts = std::move(e.charts);
        seg.compact_splits = e.compact_splits, seg.line_splits = e.line_splits;
        packed = std::move(p);
      }
    }
    packed->attempts = 0;  // counted above
    a.pack_ms += ms_since(tp);
  }
  a.splits = seg.splits, a.disc_splits = seg.disc_splits, a.merges = seg.merges, a.merges_tried = seg.merges_tried;
  a.packing_splits = seg.compact_splits, a.line_splits = seg.line_splits;
  a.merge_ms = seg.merge_ms;
  a.draw_ms = ms_since(t0) - a.merge_ms;  // bisections and the charts' drawings, interleaved
  t0 = std::chrono::steady_clock::now();

  std::vector<PackInput> input(seg.charts.size());
  std::vector<int> rotation(seg.charts.size(), 0);
  UvMap m32;  // a.map's uv rounded to float32, judged in pack_and_judge
  pack_and_judge(mesh, f, seg, o, a, input, rotation, std::move(packed), pack_cache, m32);
  auto holds = [&](const UvMapVerdict& v, const GutterVerdict& g) {
    bool all_ccw = true;
    for (const auto& c : v.charts) all_ccw = all_ccw && c.counter_clockwise && c.flipped == 0;
    return v.injective && all_ccw && v.charts.size() == seg.charts.size() && g.ok;
  };
  a.certified = holds(a.verdict, a.gutter);
  // The float32 rounding, where it holds too, is what is returned: then the
  // doubles written are float32 values and both readings are one certified map.
  if (o.float32 && a.certified && holds(a.verdict_float32, a.gutter_float32)) {
    a.map = std::move(m32);
    a.verdict = a.verdict_float32;
    a.gutter = a.gutter_float32;
    a.float32_written = true;
  }

  report(f, seg, input, rotation, a);
  return a;
}

}  // namespace cutfold
