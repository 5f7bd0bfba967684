#include "cutfold/augment/augment_cut.hpp"

#include <algorithm>
#include <future>
#include <sstream>

#include "cutfold/boundary/place_disc.hpp"
#include "cutfold/draw/growing_cut_tutte.hpp"
#include "cutfold/quality/quality.hpp"

namespace cutfold {
namespace {

// The augmentation's measure of a cut: its Tutte drawing's starved faces
// (texture density 100x below average, the faces without positive area
// among them), then its L2 stretch, which is infinite as soon as one face
// is degenerate in doubles (smaller is better).
struct CutScore {
  std::size_t starved = 0, degenerate = 0;
  double l2 = 0;
  bool better_than(const CutScore& o, double margin) const {
    if (static_cast<double>(starved) < static_cast<double>(o.starved) * (1 - margin)) return true;
    if (starved > o.starved) return false;
    return l2 < o.l2 * (1 - margin);
  }
};

// Scores cuts one after another, carrying what the next needs: the paths
// from each mesh vertex to the cut last scored, and the factorization of
// the discs' Tutte system.
class CutScorer {
 public:
  CutScorer(const ConnectedMesh& mesh, const AugmentPlacement& placement, const AugmentOptions& options, int threads)
      : mesh_(mesh), placement_(placement), options_(options), threads_(threads) {}

  // The score of `cut`; with `worst`, per mesh vertex the largest stretch
  // of its disc copies where it is an extremity as seen from the cut, -1
  // elsewhere (and the paths to the cut are searched for the next round).
  CutScore score(const CutGraph& cut, std::vector<double>* worst) {
    // The paths to the cut (a Dijkstra over the mesh) do not depend on the
    // drawing: on a second thread while the disc is opened and drawn.
    std::future<PathsToCut> searched;
    if (worst)
      searched = std::async(threads_ > 1 ? std::launch::async : std::launch::deferred,
                            [&] { return paths_to_cut(mesh_, cut); });
    PlacedDisc pd = place_disc(mesh_, cut, placement_.shape, placement_.corners_for_chords,
                               placement_.drawing_keeps_chords);
    Drawing d = options_.weights == TutteWeights::Uniform
                    ? growing_.draw(pd.disc, pd.placement)
                    : tutte_drawing(pd.disc, pd.placement, options_.weights, nullptr, &order_);
    // The score and the extremities' stretch read the drawing alone: the
    // score on the second thread (its search is done by now).
    std::future<QualityReport> measured =
        std::async(worst && threads_ > 1 ? std::launch::async : std::launch::deferred,
                   [&] { return measure_quality(pd.disc, d.uv); });
    if (worst) {
      paths_ = searched.get();
      *worst = extremity_stretch(mesh_, pd.disc, d.uv, paths_.distance);
    }
    const QualityReport q = measured.get();
    return CutScore{q.starved_faces, q.degenerate_faces, q.l2_stretch};
  }
  PathsToCut& paths() { return paths_; }

 private:
  const ConnectedMesh& mesh_;
  AugmentPlacement placement_;
  const AugmentOptions& options_;
  int threads_;
  PathsToCut paths_;  // from each mesh vertex to the cut last scored
  // Uniform weights (the default): the first disc's factorization, its
  // rows deleted as paths are cut open (GrowingCutTutte). Others: the
  // first disc's elimination order, carried to the others.
  GrowingCutTutte growing_;
  TutteOrder order_;
};

}  // namespace

std::vector<double> extremity_stretch(const ConnectedMesh& mesh, const Disc& disc,
                                      const std::vector<std::array<double, 2>>& uv,
                                      const std::vector<double>& distance) {
  // Per mesh vertex off the cut: the largest stretch of its disc copies.
  const auto& dd = disc.data();
  const std::vector<double> vs = vertex_stretch(disc, uv);
  const SurfaceMesh& m = mesh.mesh();
  std::vector<double> worst(m.number_of_vertices(), 0.0);
  for (std::size_t v = 0; v < vs.size(); ++v) {
    const auto p = dd.surface_vertex[v];
    if (p < dd.mesh_vertices) worst[p] = std::max(worst[p], vs[v]);
  }
  // Candidates are the surface's extremities as seen from the cut: the
  // local maxima of the distance to it (a slit's tip, where Tutte's
  // drawing is also squeezed, is never one).
  for (auto v : m.vertices()) {
    bool peak = distance[v.idx()] > 0;
    for (auto h : CGAL::halfedges_around_target(v, m)) peak = peak && distance[m.source(h).idx()] <= distance[v.idx()];
    if (!peak) worst[v.idx()] = -1;
  }
  return worst;
}

std::uint32_t worst_extremity(const std::vector<double>& worst, const std::vector<double>& distance) {
  // The worst stretch, then among the vertices within kStretchTie of it
  // the farthest from the cut, then the first: which of two symmetric
  // extremities goes first does not hang on the drawing's last bits.
  double top = -1;
  for (double w : worst) top = std::max(top, std::min(w, kHopelessStretch));
  std::uint32_t from = 0;
  bool found = false;
  for (std::uint32_t v = 0; v < worst.size(); ++v) {
    if (!(std::min(worst[v], kHopelessStretch) >= top * (1 - kStretchTie))) continue;
    if (!found || distance[v] > distance[from]) from = v;
    found = true;
  }
  return from;
}

CutGraph augment_cut(const ConnectedMesh& mesh, CutGraph cut, const AugmentPlacement& placement,
                     const AugmentOptions& o, int threads, std::vector<AugmentRound>& rounds,
                     const Progress& progress) {
  CutScorer scorer(mesh, placement, o, threads);
  std::vector<double> worst;
  CutScore best = scorer.score(cut, &worst), last = best;
  CutGraph best_cut = cut;
  int since_best = 0;
  for (int round = 0; round < o.max_paths && since_best < std::max(1, o.patience); ++round) {
    const std::uint32_t from = worst_extremity(worst, scorer.paths().distance);
    if (worst.empty() || !(worst[from] > 0)) break;
    cut = extend_cut(mesh, cut, from, &scorer.paths());
    last = scorer.score(cut, &worst);
    AugmentRound r{static_cast<std::uint32_t>(mesh.surface().input_vertex()[from]), cut.final_cut.edges,
                   cut.final_cut.length, last.l2, last.degenerate, last.better_than(best, o.margin), last.starved};
    if (r.kept) {
      // Paths tried since the best cut, and this one, are kept with it.
      for (std::size_t k = rounds.size() - static_cast<std::size_t>(since_best); k < rounds.size(); ++k)
        rounds[k].kept = true;
      best = last;
      best_cut = cut;
      since_best = 0;
    } else {
      ++since_best;
    }
    rounds.push_back(r);
    if (progress) {
      std::ostringstream s;
      s << "cut: path " << round + 1 << " from vertex " << r.from_vertex << ", Tutte: " << last.starved
        << " starved faces, L2 " << last.l2 << (r.kept ? " (gain)" : " (no gain)");
      progress(s.str());
    }
  }
  return best_cut;
}

}  // namespace cutfold
