#include "cutfold/draw/draw_disc.hpp"

#include <chrono>
#include <future>
#include <memory>
#include <sstream>

#include "cutfold/error.hpp"
#include "cutfold/quality/quality.hpp"

namespace cutfold {
namespace {
double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}
}  // namespace

const char* drawing_method_name(DrawingMethod m) {
  switch (m) {
    case DrawingMethod::Tutte: return "tutte";
    case DrawingMethod::Optimized: return "optimized";
    case DrawingMethod::Fpp: return "fpp";
    case DrawingMethod::Relax: return "relax";
    case DrawingMethod::Schnyder: return "schnyder";
    case DrawingMethod::WeightedSchnyder: return "weighted-schnyder";
    case DrawingMethod::Chiba: return "chiba";
    case DrawingMethod::Btt: return "btt";
  }
  return "tutte";
}

bool uses_placement(DrawingMethod m) {
  switch (m) {
    case DrawingMethod::Tutte:
    case DrawingMethod::Optimized:
    case DrawingMethod::Relax:
    case DrawingMethod::Chiba: return true;
    case DrawingMethod::Fpp:
    case DrawingMethod::Schnyder:
    case DrawingMethod::WeightedSchnyder:
    case DrawingMethod::Btt: return false;
  }
  return true;
}

namespace {
// The spring relaxation from r.drawing (judged bijective): every checkpoint
// judged, the last accepted kept, the start when none is.
void relax_drawing(const Disc& disc, const BoundaryPlacement& placement, const DrawOptions& options,
                   const DrawingJudge& judge, DrawResult& r) {
  if (options.progress) options.progress("drawing: spring relaxation (stiffness proportional to 3D length)");
  const auto t = std::chrono::steady_clock::now();
  TutteSolver springs(disc, placement, TutteWeights::Length);
  RelaxOptions ro = options.relax;
  ro.accept = [&](const Drawing& d) { return judge(d).bijective; };
  const std::string from = r.drawing.method;
  r.drawing = springs.relax(r.drawing, ro, &r.relaxation);
  r.relaxed = true;
  if (r.drawing.method == from) r.drawing.method = "relax/length refused, kept " + from;
  else r.drawing.method += " from " + from;
  const auto t2 = std::chrono::steady_clock::now();
  r.verdict = judge(r.drawing);  // the judge's last call may have been on a refused checkpoint
  r.judge_ms += ms_since(t2);
  r.optimize_ms = ms_since(t);
}
}  // namespace

DrawResult draw_disc(Disc& disc, const BoundaryPlacement& placement, const DrawOptions& options,
                     const DrawingJudge& judge) {
  if (options.method != DrawingMethod::Btt) return draw_disc(static_cast<const Disc&>(disc), placement, options, judge);
  if (options.progress) options.progress("drawing: Battista-Tamassia-Tollis visibility drawing");
  DrawResult r;
  auto t = std::chrono::steady_clock::now();
  BttDrawing b = btt_drawing(disc);
  disc = std::move(b.disc);
  r.drawing = std::move(b.drawing);
  r.btt = b.stats;
  r.solve_ms = ms_since(t);
  t = std::chrono::steady_clock::now();
  r.verdict = judge(r.drawing);
  r.judge_ms = ms_since(t);
  r.ladder = {{r.drawing.arithmetic, r.drawing.bits, 0, r.verdict.bijective, r.verdict.flipped, r.verdict.zero_area,
               r.solve_ms + r.judge_ms}};
  return r;
}

DrawResult draw_disc(const Disc& disc, const BoundaryPlacement& placement, const DrawOptions& options,
                     const DrawingJudge& judge) {
  if (options.method == DrawingMethod::Btt)
    throw InternalError("draw_disc: the btt drawing refines the disc; call the overload taking Disc&");
  using clock = std::chrono::steady_clock;
  auto say = [&](const std::string& s) {
    if (options.progress) options.progress(s);
  };
  DrawResult r;
  auto judged = [&](const Drawing& d) {
    auto t = clock::now();
    DrawVerdict v = judge(d);
    r.judge_ms += ms_since(t);
    return v;
  };
  // The untangler's options for one of its two uses ("untangling" refused
  // doubles, "polishing" a start the optimizer stalled on): the judge
  // accepts, and each round is reported.
  auto untangler = [&](const char* what) {
    UntangleOptions uo = options.untangling;
    uo.threads = options.threads;
    uo.accept = [&](const Drawing& d) { return judge(d).bijective; };
    if (options.progress)
      uo.progress = [&say, what](int round, int steps, std::size_t bad) {
        say(std::string("drawing: ") + what + " round " + std::to_string(round) + ", " + std::to_string(steps) +
            " Newton steps, " + std::to_string(bad) + " triangles not yet positive");
      };
    return uo;
  };
  if (options.method == DrawingMethod::Fpp || options.method == DrawingMethod::Schnyder ||
      options.method == DrawingMethod::WeightedSchnyder) {
    // A lattice drawing: exact by construction, judged like any other.
    auto t = clock::now();
    if (options.method == DrawingMethod::Fpp) {
      say("drawing: de Fraysseix-Pach-Pollack on the integer lattice");
      r.drawing = fpp_drawing(disc, &r.lattice);
    } else {
      const bool area = options.method == DrawingMethod::WeightedSchnyder;
      say(area ? "drawing: Schnyder, faces weighted by area" : "drawing: Schnyder on the integer lattice");
      r.drawing = schnyder_drawing(disc, area ? SchnyderWeights::Area : SchnyderWeights::Vertices, &r.lattice);
    }
    r.solve_ms = ms_since(t);
    r.verdict = judged(r.drawing);
    r.ladder = {{r.drawing.arithmetic, r.drawing.bits, 0, r.verdict.bijective, r.verdict.flipped, r.verdict.zero_area,
                 r.solve_ms + r.judge_ms}};
    return r;
  }
  if (options.method == DrawingMethod::Chiba ||
      (options.method == DrawingMethod::Relax && options.relax_start == RelaxStart::Chiba)) {
    // Exact by construction (dyadic), judged like any other.
    say("drawing: Chiba, Yamanouchi and Nishizeki's convex drawing");
    auto t = clock::now();
    r.drawing = chiba_drawing(disc, placement, &r.chiba);
    r.solve_ms = ms_since(t);
    r.verdict = judged(r.drawing);
    r.ladder = {{r.drawing.arithmetic, r.drawing.bits, 0, r.verdict.bijective, r.verdict.flipped, r.verdict.zero_area,
                 r.solve_ms + r.judge_ms}};
    if (options.method == DrawingMethod::Chiba || !r.verdict.bijective) return r;
    relax_drawing(disc, placement, options, judge, r);
    return r;
  }

  r.weights = options.method == DrawingMethod::Relax ? TutteWeights::Uniform : options.weights;
  // The optimizer's system depends on the disc and the placement, not on
  // the start: with two threads it is prepared while the start is drawn.
  OptimizeOptions oo = options.optimize;
  oo.threads = options.threads;
  std::future<OptimizerSystem> system;
  if (options.method == DrawingMethod::Optimized)
    system = std::async(options.threads > 1 ? std::launch::async : std::launch::deferred,
                        [&disc, &placement, settings = oo] { return prepare_optimizer(disc, placement, settings); });
  say("drawing: Tutte (" + std::string(weights_name(r.weights)) + " weights)");
  auto t = clock::now();
  std::unique_ptr<TutteSolver> solver;
  const bool may_fall_back = options.method == DrawingMethod::Optimized && r.weights != TutteWeights::Uniform;
  try {
    solver = std::make_unique<TutteSolver>(disc, placement, r.weights);
    r.drawing = solver->solve_double(&r.stats);
    r.verdict = judged(r.drawing);
  } catch (const Unsupported&) {
    if (!may_fall_back) throw;  // the weights asked for are degenerate on this surface
    r.verdict = DrawVerdict{};  // singular geometric weights: go on with uniform ones
  }
  r.solve_ms = ms_since(t);
  Drawing first;  // the drawing with the weights asked for, when it was solved and refused
  DrawVerdict first_verdict;
  if (!r.verdict.bijective && may_fall_back) {
    first = std::move(r.drawing);
    first_verdict = r.verdict;
    // The optimizer needs a certified double start; uniform weights are the
    // best conditioned Tutte system, and the ladder climbs on them if
    // they do not certify either.
    t = clock::now();
    r.weights = TutteWeights::Uniform;
    solver = std::make_unique<TutteSolver>(disc, placement, r.weights);
    r.drawing = solver->solve_double(&r.stats);
    r.solve_ms += ms_since(t);
    r.verdict = judged(r.drawing);
  }
  r.ladder.push_back({"double", 53, 0, r.verdict.bijective, r.verdict.flipped, r.verdict.zero_area,
                      r.solve_ms + r.judge_ms});
  if (!r.verdict.bijective && options.method == DrawingMethod::Optimized && options.untangle) {
    // The optimizer needs a certified double start: unfold the refused
    // doubles (the solve with fewer bad triangles) rather than climb to big
    // floats, which the optimizer cannot start from.
    const bool from_first =
        !first.uv.empty() && first_verdict.flipped + first_verdict.zero_area < r.verdict.flipped + r.verdict.zero_area;
    say("drawing: untangling the double Tutte drawing (" +
        std::to_string(from_first ? first_verdict.flipped : r.verdict.flipped) + " flipped, " +
        std::to_string(from_first ? first_verdict.zero_area : r.verdict.zero_area) + " zero-area)");
    const UntangleOptions uo = untangler("untangling");
    const auto t_untangle = clock::now();
    r.untangling = untangle_drawing(disc, placement, from_first ? first : r.drawing, uo);
    r.untangle_ms = ms_since(t_untangle);
    r.untangle_ran = true;
    if (r.untangling.untangled) {
      if (from_first) r.weights = options.weights;
      r.drawing = std::move(r.untangling.drawing);
      r.untangling.drawing = Drawing{};
      r.drawing.method = "untangled " + r.drawing.method;
      r.verdict = judged(r.drawing);
    }
  }
  for (int bits = 128; !r.verdict.bijective && bits <= options.max_bits; bits *= 2) {
    t = clock::now();
    RefineStats rs;
    say("drawing: precision ladder, " + std::to_string(bits) + " bits");
    r.drawing = solver->refine(r.drawing, bits, &rs);
    r.verdict = judged(r.drawing);
    r.ladder.push_back({"bigfloat", bits, rs.iterations, r.verdict.bijective, r.verdict.flipped, r.verdict.zero_area,
                        ms_since(t)});
  }
  if (!r.verdict.bijective && options.exact_rung) {
    t = clock::now();
    std::size_t steps = 0;
    bool held = true;
    try {
      say("drawing: exact rung");
      r.drawing = solver->exact_drawing(&steps);
    } catch (const Unsupported&) {
      held = false;  // the exact answer would be too large to hold: stay uncertified
    }
    if (held) r.verdict = judged(r.drawing);
    r.ladder.push_back({"rational", r.drawing.bits, static_cast<int>(steps), held && r.verdict.bijective,
                        r.verdict.flipped, r.verdict.zero_area, ms_since(t)});
  }
  if (options.method == DrawingMethod::Relax && r.verdict.bijective) relax_drawing(disc, placement, options, judge, r);
  if (options.method == DrawingMethod::Optimized && r.verdict.bijective && r.drawing.exact_uv.empty()) {
    t = clock::now();
    oo.accept = [&](const Drawing& d) { return judge(d).bijective; };  // timed by the optimizer
    if (options.progress)
      oo.progress = [&](int it, double e) {
        std::ostringstream s;
        s << "drawing: optimizer iteration " << it << ", energy " << e << " (4 = isometric), certified";
        options.progress(s.str());
      };
    r.optimization = optimize_drawing(disc, placement, r.drawing, oo, system.get());
    r.optimized = true;
    std::string from = std::string(r.untangling.untangled ? "untangled " : "") + "tutte/" + weights_name(r.weights);
    if (options.untangle && !r.untangle_ran && r.optimization.energy > options.retry_energy &&
        r.optimization.start_energy > options.retry_start_energy) {
      // SLIM stalled on a degenerate start: the untangler's regularized
      // energy lets the tiny faces grow; its polished result starts SLIM again.
      say("drawing: the optimizer stalled at energy " + std::to_string(r.optimization.energy) +
          "; polishing the Tutte drawing with the untangler's energy");
      UntangleOptions uo = untangler("polishing");
      uo.polish_rounds = options.retry_polish_rounds;
      UntangleResult polished = untangle_drawing(disc, placement, r.drawing, uo);
      r.retried = true;
      if (polished.untangled) {
        OptimizeResult second = optimize_drawing(disc, placement, polished.drawing, oo);
        if (second.energy < r.optimization.energy) {
          r.optimization = std::move(second);
          r.retry_kept = true;
          from = "polished " + from;
        }
      }
      polished.drawing = Drawing{};
      r.untangling = std::move(polished);
      r.untangle_ran = true;
    }
    // Starved faces left in the map kept (the quality report's count):
    // starvation rounds, whose result is kept when it has fewer starved
    // faces for at most 10% more L2 stretch (OptimizeOptions::starved_rounds).
    if (oo.starved_rounds > 0) {
      const QualityReport q = measure_quality(disc, r.optimization.drawing.uv);
      if (q.starved_faces > 0 && q.degenerate_faces == 0) {
        say("drawing: " + std::to_string(q.starved_faces) + " starved faces; starvation rounds");
        OptimizeOptions feed = oo;
        if (options.progress)
          feed.progress = [&](int it, double) {
            options.progress("drawing: starvation rounds, iteration " + std::to_string(it) + ", certified");
          };
        OptimizeResult fed = feed_starved_faces(disc, placement, r.optimization.drawing, feed);
        const QualityReport qf = measure_quality(disc, fed.drawing.uv);
        OptimizeResult& kept = r.optimization;
        kept.rejected += fed.rejected;
        kept.assemble_ms += fed.assemble_ms;
        kept.factor_ms += fed.factor_ms;
        kept.solve_ms += fed.solve_ms;
        kept.certify_ms += fed.certify_ms;
        kept.starved_rounds = fed.starved_rounds;
        if (qf.starved_faces < q.starved_faces && qf.l2_stretch <= 1.1 * q.l2_stretch) {
          kept.drawing = std::move(fed.drawing);
          kept.energy = fed.energy;
          kept.iterations += fed.iterations;
          kept.newton_iterations += fed.newton_iterations;
          kept.starved_faces_fed = q.starved_faces - qf.starved_faces;
        }
      }
    }
    r.drawing = std::move(r.optimization.drawing);
    r.optimization.drawing = Drawing{};
    r.drawing.method = "optimized/symmetric-dirichlet from " + from;
    // The judge's last call may have been on a refused candidate.
    r.verdict = judged(r.drawing);
    r.optimize_ms = ms_since(t);
  }
  return r;
}

}  // namespace cutfold
