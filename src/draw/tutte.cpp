#include "cutfold/draw/tutte.hpp"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>

#include "cutfold/error.hpp"

namespace cutfold {

const char* weights_name(TutteWeights w) {
  switch (w) {
    case TutteWeights::Uniform: return "uniform";
    case TutteWeights::Length: return "length";
  }
  return "uniform";
}

Drawing tutte_drawing(const Disc& disc, const BoundaryPlacement& placement, TutteWeights weights,
                      TutteStats* stats) {
  const auto& d = disc.data();
  const std::size_t V = disc.vertex_count();
  constexpr std::uint32_t kNone = UINT32_MAX;
  Drawing out;
  out.method = std::string("tutte/") + weights_name(weights);
  out.uv.assign(V, {0.0, 0.0});
  std::vector<std::uint32_t> unknown(V, kNone);
  for (std::size_t i = 0; i < d.boundary.size(); ++i) out.uv[d.boundary[i]] = placement.uv[i];
  std::vector<char> fixed(V, 0);
  for (auto b : d.boundary) fixed[b] = 1;
  std::uint32_t n = 0;
  for (std::size_t v = 0; v < V; ++v)
    if (!fixed[v]) unknown[v] = n++;

  // Undirected edges, each once (the side a->b with a < b, or a boundary
  // side, which has no twin).
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  edges.reserve(3 * d.triangles.size() / 2 + d.boundary.size());
  for (const auto& t : d.triangles)
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = t[k], b = t[(k + 1) % 3];
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());

  std::vector<double> w(edges.size(), 1.0);
  if (weights == TutteWeights::Length) {
    double mean = 0;
    for (std::size_t e = 0; e < edges.size(); ++e) {
      const auto& p = d.points[d.surface_vertex[edges[e].first]];
      const auto& q = d.points[d.surface_vertex[edges[e].second]];
      w[e] = std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
      mean += w[e];
    }
    mean /= std::max<std::size_t>(1, edges.size());
    const double lo = mean > 0 ? 1e-12 * mean : 1.0;
    for (double& x : w) x = std::max(x, lo);
  }

  if (n > 0) {
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(4 * edges.size() + n);
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n, 2);
    std::vector<double> diag(n, 0.0);
    for (std::size_t e = 0; e < edges.size(); ++e) {
      auto [a, b] = edges[e];
      std::uint32_t ia = unknown[a], ib = unknown[b];
      if (ia != kNone) diag[ia] += w[e];
      if (ib != kNone) diag[ib] += w[e];
      if (ia != kNone && ib != kNone) {
        trip.emplace_back(ia, ib, -w[e]);
        trip.emplace_back(ib, ia, -w[e]);
      } else if (ia != kNone) {
        rhs(ia, 0) += w[e] * out.uv[b][0];
        rhs(ia, 1) += w[e] * out.uv[b][1];
      } else if (ib != kNone) {
        rhs(ib, 0) += w[e] * out.uv[a][0];
        rhs(ib, 1) += w[e] * out.uv[a][1];
      }
    }
    for (std::uint32_t i = 0; i < n; ++i) trip.emplace_back(i, i, diag[i]);
    Eigen::SparseMatrix<double> L(n, n);
    L.setFromTriplets(trip.begin(), trip.end());
    Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> solver;
    solver.compute(L);
    if (solver.info() != Eigen::Success)
      throw InternalError("tutte_drawing: the Cholesky factorization of the " + std::to_string(n) +
                          "x" + std::to_string(n) + " Laplacian failed");
    Eigen::MatrixXd x = solver.solve(rhs);
    for (std::size_t v = 0; v < V; ++v)
      if (unknown[v] != kNone) out.uv[v] = {x(unknown[v], 0), x(unknown[v], 1)};
    if (stats) {
      stats->interior_vertices = n;
      stats->nonzeros = static_cast<std::size_t>(L.nonZeros());
      Eigen::MatrixXd r = L * x - rhs;
      double worst = 0;
      for (std::uint32_t i = 0; i < n; ++i) worst = std::max(worst, std::max(std::abs(r(i, 0)), std::abs(r(i, 1))) / diag[i]);
      stats->max_residual = worst;
    }
  }
  return out;
}

}  // namespace cutfold
