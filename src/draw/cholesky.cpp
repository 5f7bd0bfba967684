// Cholesky: CHOLMOD's factorization, its refactorizations on two threads.
//
// Glossary (make_schedule, on the first numeric factor L, n rows):
//   parent[i]  the elimination tree: the row of column i's first entry
//              below the diagonal (CHOLMOD's own reading of it), or -1.
//   cost[k]    the work of row k: for each entry L(k, i), the entries of
//              column i above row k (what the up-looking row solve reads).
//   sub[r]     the cost of r's subtree; first[r], size[r] its lowest row
//              and its number of rows (contiguous iff r - first + 1 = size).
//   frontier   roots of subtrees not yet opened, a max-heap by sub; every
//              row is in a frontier subtree or among the opened rows
//              (`top`), which are ancestors of the frontier.
// Invariant of the split: each thread's subtrees are disjoint and closed
// under descendants, and every top row comes after all of its descendants.
#include "cutfold/draw/detail/cholesky.hpp"

#include <algorithm>
#include <future>
#include <optional>
#include <queue>
#include <utility>

namespace cutfold::detail {

Cholesky::Cholesky() = default;

Cholesky::~Cholesky() {
  if (second_) cholmod_finish(second_.get());
}

Cholesky::Split Cholesky::split() const { return schedule_ ? schedule_->shares : Split{}; }

namespace {
// The elimination tree of a simplicial factor and its costs (see the
// glossary); nothing when it is not one (a parent before its child).
struct EliminationTree {
  std::size_t n = 0;
  std::vector<long> parent, head, next;  // the tree, and its children lists
  std::vector<double> cost, sub;
  std::vector<std::size_t> first, size;
  double total = 0;
};

std::optional<EliminationTree> elimination_tree(const cholmod_factor* L) {
  EliminationTree t;
  const auto n = t.n = static_cast<std::size_t>(L->n);
  const int* Lp = static_cast<const int*>(L->p);
  const int* Li = static_cast<const int*>(L->i);
  const int* Lnz = static_cast<const int*>(L->nz);
  std::vector<long>& parent = t.parent;
  std::vector<double>& cost = t.cost;
  parent.assign(n, -1);
  cost.assign(n, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (Lnz[i] > 1) parent[i] = Li[Lp[i] + 1];
    for (int j = 1; j < Lnz[i]; ++j) cost[static_cast<std::size_t>(Li[Lp[i] + j])] += j;
  }
  t.sub = cost;
  std::vector<double>& sub = t.sub;
  std::vector<std::size_t>& first = t.first;
  std::vector<std::size_t>& size = t.size;
  first.resize(n);
  size.assign(n, 1);
  for (std::size_t i = 0; i < n; ++i) first[i] = i;
  // Children lists (head/next), and the subtrees bottom-up: a parent's row
  // is always after its children's.
  std::vector<long>& head = t.head;
  std::vector<long>& next = t.next;
  head.assign(n, -1);
  next.assign(n, -1);
  for (std::size_t i = n; i-- > 0;) {
    if (parent[i] < 0) continue;
    const auto p = static_cast<std::size_t>(parent[i]);
    if (p <= i) return std::nullopt;  // not an elimination tree: no split
    next[i] = head[p];
    head[p] = static_cast<long>(i);
  }
  for (std::size_t i = 0; i < n; ++i)
    if (parent[i] >= 0) {
      const auto p = static_cast<std::size_t>(parent[i]);
      sub[p] += sub[i];
      size[p] += size[i];
      first[p] = std::min(first[p], first[i]);
    }
  for (double c : cost) t.total += c;

  return t;
}

// The openings of the most expensive subtrees, root first, and how many of
// them give the best estimated time (`best`).
struct Opening {
  std::vector<std::size_t> opened;
  std::size_t best_opened = 0;
  double best = 0;
};

// Open the most expensive subtree, root first, while the estimated time
// (the top rows, then the larger of the two threads' shares) can still
// fall. A share is estimated by dealing the frontier's largest subtrees
// out, largest first, to the lighter thread, and the rest as if it could
// be cut anywhere.
Opening best_opening(const EliminationTree& t) {
  const std::size_t n = t.n;
  const auto &parent = t.parent, &head = t.head, &next = t.next;
  const auto &cost = t.cost, &sub = t.sub;
  const double total = t.total;
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry> frontier;
  double frontier_cost = total, top_cost = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (parent[i] < 0) frontier.push({sub[i], i});
  auto estimated_share = [&] {
    constexpr std::size_t kDealt = 32;
    std::vector<Entry> largest;
    std::priority_queue<Entry> rest = frontier;
    for (std::size_t k = 0; k < kDealt && !rest.empty(); ++k) {
      largest.push_back(rest.top());
      rest.pop();
    }
    double bin[2] = {0, 0}, dealt = 0;
    for (const auto& e : largest) {
      bin[bin[0] <= bin[1] ? 0 : 1] += e.first;
      dealt += e.first;
    }
    const double remainder = std::max(frontier_cost - dealt, 0.0);
    const double hi = std::max(bin[0], bin[1]), lo = std::min(bin[0], bin[1]);
    return remainder <= hi - lo ? hi : (hi + lo + remainder) / 2;
  };
  Opening o;
  std::vector<std::size_t>& opened = o.opened;
  double& best = o.best;
  best = total;
  std::size_t& best_opened = o.best_opened;
  while (!frontier.empty() && top_cost < best) {
    const double estimate = top_cost + estimated_share();
    if (estimate < best) {
      best = estimate;
      best_opened = opened.size();
    }
    const std::size_t r = frontier.top().second;
    frontier.pop();
    opened.push_back(r);
    top_cost += cost[r];
    frontier_cost -= cost[r];
    for (long c = head[r]; c >= 0; c = next[static_cast<std::size_t>(c)])
      frontier.push({sub[static_cast<std::size_t>(c)], static_cast<std::size_t>(c)});
  }
  return o;
}
}  // namespace

void Cholesky::make_schedule() {
  schedule_ = std::make_unique<Schedule>();
  const cholmod_factor* L = this->m_cholmodFactor;
  if (!L || L->is_super || L->xtype == CHOLMOD_PATTERN || L->itype != CHOLMOD_INT || L->n < 2) return;
  const std::optional<EliminationTree> tree = elimination_tree(L);
  if (!tree) return;
  const std::size_t n = tree->n;
  const std::vector<long>& parent = tree->parent;
  const std::vector<double>& sub = tree->sub;
  const std::vector<std::size_t> &first = tree->first, &size = tree->size;
  const double total = tree->total;
  using Entry = std::pair<double, std::size_t>;
  const Opening o = best_opening(*tree);
  const double best = o.best;
  const std::size_t best_opened = o.best_opened;
  const std::vector<std::size_t>& opened = o.opened;
  // Worth a second thread only when it saves a sixth of the work.
  if (best > total * 5 / 6) return;

  // Replay the openings up to the best, then share the frontier out,
  // largest first, to the lighter thread.
  std::vector<char> is_top(n, 0);
  for (std::size_t k = 0; k < best_opened; ++k) is_top[opened[k]] = 1;
  std::vector<Entry> roots;
  for (std::size_t i = 0; i < n; ++i)
    if (!is_top[i] && (parent[i] < 0 || is_top[static_cast<std::size_t>(parent[i])])) roots.push_back({sub[i], i});
  std::sort(roots.begin(), roots.end(), [](const Entry& a, const Entry& b) { return a.first > b.first; });
  Schedule s;
  double share[2] = {0, 0};
  for (const auto& [c, r] : roots) {
    if (r + 1 - first[r] != size[r]) return;  // not postordered: its rows are not one range
    const int t = share[0] <= share[1] ? 0 : 1;
    share[t] += c;
    (t == 0 ? s.first : s.second).push_back(Rows{first[r], r + 1});
  }
  auto merged = [](std::vector<Rows> rows) {
    std::sort(rows.begin(), rows.end(), [](const Rows& a, const Rows& b) { return a.begin < b.begin; });
    std::vector<Rows> out;
    for (const Rows& r : rows)
      if (!out.empty() && out.back().end == r.begin)
        out.back().end = r.end;
      else
        out.push_back(r);
    return out;
  };
  s.first = merged(std::move(s.first));
  s.second = merged(std::move(s.second));
  std::vector<Rows> top;
  for (std::size_t k = 0; k < best_opened; ++k) top.push_back(Rows{opened[k], opened[k] + 1});
  s.top = merged(std::move(top));
  s.used = true;
  s.shares = Split{true, share[0] / total, share[1] / total, (total - share[0] - share[1]) / total};
  *schedule_ = std::move(s);
}

void Cholesky::factorize(const Eigen::SparseMatrix<double>& upper) {
  cholmod_factor* L = this->m_cholmodFactor;
  const bool refactor = L && !L->is_super && L->xtype != CHOLMOD_PATTERN;
  if (threads_ < 2 || !refactor) {
    Base::factorize(upper);
    return;
  }
  if (!schedule_) make_schedule();
  if (!schedule_->used) {
    Base::factorize(upper);
    return;
  }
  if (!second_) {
    second_ = std::make_unique<cholmod_common>();
    cholmod_start(second_.get());
    second_->print = 0;  // the library never prints: a failure is reported by info()
  }
  cholmod_sparse A = Eigen::viewAsCholmod(upper.selfadjointView<Eigen::Upper>());
  // As cholmod_rowfac's own restart of a whole refactorization: every
  // column holds its diagonal only, and no row has failed yet.
  L->minor = L->n;
  int* Lnz = static_cast<int*>(L->nz);
  std::fill(Lnz, Lnz + L->n, 1);
  double* beta = this->m_shiftOffset;
  auto rows = [&](const std::vector<Rows>& ranges, cholmod_factor* factor, cholmod_common* common) {
    for (const Rows& r : ranges) cholmod_rowfac(&A, nullptr, beta, r.begin, r.end, factor, common);
  };
  // The second thread works through a copy of L's header: the same arrays
  // (written at other columns; a packed factor of this pattern never grows
  // a column, so they never move), its own `minor`, which a row that finds
  // the matrix not positive definite sets and every later row reads.
  cholmod_factor L2 = *L;
  std::future<void> other = std::async(std::launch::async, [&] { rows(schedule_->second, &L2, second_.get()); });
  rows(schedule_->first, L, &this->cholmod());
  other.get();
  L->minor = std::min(L->minor, L2.minor);
  rows(schedule_->top, L, &this->cholmod());
  this->m_info = L->minor == L->n ? Eigen::Success : Eigen::NumericalIssue;
  this->m_factorizationIsOk = true;
}

}  // namespace cutfold::detail
