// SPDX-License-Identifier: GPL-3.0-or-later
// GeoTopo quality and speed on the procedural benchmark (issue 4 "Quality"): every ordered pair within
// each category, fine / coarse precision and recall of the baseline, GeoTopo without symmetry and
// GeoTopo, in the layout of thesis Table 3.3, then per-pair time percentiles of GeoTopo.
// Usage: topomorph_geotopo_quality [shapes per category = 15] [seed = 2026] [--exact] [--category NAME]
//        [--no-ablation] [--direction-study] [--wrong-pairs N] [every GeoTopo flag of the CLI, --preset]
// (--help lists them; they are the CLI's own, engine/cli/geotopo_flags.h).
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/baseline/correspond_baseline.h"
#include "core/evaluation/evaluation_table.h"
#include "core/evaluation/precision_recall.h"
#include "core/geotopo/beam_search.h"
#include "core/geotopo/correspond.h"
#include "core/geotopo/energy.h"
#include "core/synthetic/collection.h"
#include "engine/cli/geotopo_flags.h"

int main(int argc, char** argv) {
  using namespace topomorph;
  CollectionSpec spec;
  GeoTopoOptions with_sym{};
  std::string only_category;           // empty: every category
  bool ablation = true;                // also run GeoTopo without symmetry
  bool direction_study = false;        // also score each direction alone and the better of the two
  std::size_t wrong_pair_listing = 0;  // list the most frequent wrong (source label, target label) pairs
  bool turn_study = false;             // print both turn pre-tests' distances of every pair
  bool alignment_study = false;        // print per pair both alignments' searched keys and scores
  bool pair_study = false;             // print per pair the answer's turn, scores and wrong label pairs
  bool swap_study = false;             // replay each wrong search pair's group onto its same-label counterpart
  std::map<std::pair<std::string, std::string>, std::size_t> wrong_pairs, missed_pairs;
  CLI::App app{"GeoTopo quality and speed on the procedural benchmark (thesis Table 3.3 layout)"};
  std::size_t count = spec.count;
  std::uint64_t seed = spec.seed;
  app.add_option("count", count, "Shapes per category")->capture_default_str();
  app.add_option("seed", seed, "Collection seed")->capture_default_str();
  app.add_flag("--exact", spec.shape.exact, "Exact shapes (no 1 mm noise)");
  app.add_option("--category", only_category, "Only this category");
  app.add_flag(
      "--no-ablation", [&ablation](std::int64_t) { ablation = false; }, "Skip GeoTopo without symmetry");
  app.add_flag("--direction-study", direction_study, "Score each direction alone and the better of the two");
  app.add_flag("--turn-study", turn_study,
               "Print per pair 'turn-study CATEGORY up down (height profile) up down (chamfer) TRUTH_TURNED'");
  app.add_flag(
      "--alignment-study", alignment_study,
      "Print per pair 'alignment-study CATEGORY profile-up profile-down chamfer-up chamfer-down TRUTH_TURNED "
      "key-up P-up R-up key-turned P-turned R-turned SOURCE TARGET group-boxes-up group-boxes-down' (each alignment searched "
      "alone, both directions)");
  app.add_flag("--pair-study", pair_study,
               "Print per pair 'pair-study CATEGORY SOURCE TARGET TRUTH_TURNED TURNED P R | source-label>target-label "
               "...:STEP' (the wrong pairs of the answer, each with the step that added it: S search, E expansion, C "
               "coverage, R reflection completion)");
  app.add_flag("--swap-study", swap_study,
               "Print per wrong search pair whose searched target has a part of the source part's label 'swap-study "
               "CATEGORY SOURCE TARGET SRC-LABEL>WRONG-LABEL E-winner E-replayed E-swapped (Ed Ec Es of both)': the "
               "winning assignment replayed, and replayed with that source group moved to the counterpart's group");
  app.add_option("--wrong-pairs", wrong_pair_listing, "List the N most frequent wrong (source label, target label) pairs");
  engine::add_geotopo_flags(&app, with_sym);
  CLI11_PARSE(app, argc, argv);
  spec.count = count;
  spec.seed = seed;
  const std::vector<CollectionShape> shapes = generate_collection(spec);

  GeoTopoOptions no_sym = with_sym;
  no_sym.use_symmetry = false;
  std::vector<PreparedShape> prepared, prepared_nosym, prepared_turned;
  std::vector<BaselineShape> baseline;
  for (const CollectionShape& s : shapes) {
    prepared.emplace_back(s.shape.graph, with_sym);
    if (alignment_study) {
      StructureGraph turned = s.shape.graph;
      Affine3 half = Affine3::Identity();
      half.rotate(Eigen::AngleAxisd(3.14159265358979323846, Vec3::UnitZ()));
      turned.transform(half);
      prepared_turned.emplace_back(turned, with_sym);
    }
    prepared_nosym.emplace_back(s.shape.graph, no_sym);
    baseline.push_back(prepare_baseline_shape(s.shape.graph));
  }
  std::vector<ScoredPair> base_scores, geo_scores, nosym_scores, forward_scores, backward_scores, best_direction_scores,
      agreement_scores;
  std::vector<double> millis;
  std::size_t evaluations = 0, fallbacks = 0, reversed = 0;
  double total_seconds = 0.0;
  int debug_printed = 0;
  std::map<std::string, std::pair<std::size_t, std::size_t>> turn_stats;
  // Both pre-tests' distances (silhouette upright, turned; chamfer upright, turned). Only the
  // pre-test matters: a one-group, one-beam, one-direction search keeps it cheap.
  const auto pretest_distances = [&](const PreparedShape& a, const PreparedShape& b) {
    GeoTopoOptions probe = with_sym;
    probe.search.local_width = probe.search.global_width = 1;
    probe.coarse_part_count = 1;
    probe.both_directions = false;
    probe.alignment.try_turn = probe.alignment.turn_by_alignment = true;
    std::array<double, 6> d{};
    for (int k = 0; k < 3; ++k) {
      probe.alignment.turn_test =
          std::array{TurnTest::HeightProfile, TurnTest::Chamfer, TurnTest::GroupBoxes}[static_cast<std::size_t>(k)];
      const GeoTopoResult g = correspond(a, b, probe);
      d[static_cast<std::size_t>(2 * k)] = g.trace.alignment_upright;
      d[static_cast<std::size_t>(2 * k + 1)] = g.trace.alignment_turned;
    }
    return d;
  };
  for (std::size_t i = 0; i < shapes.size(); ++i)
    for (std::size_t j = 0; j < shapes.size(); ++j) {
      if (i == j || shapes[i].category != shapes[j].category) continue;
      const std::string cat = to_string(shapes[i].category);
      if (!only_category.empty() && cat != only_category) continue;
      const auto& li = shapes[i].shape.labels;
      const auto& lj = shapes[j].shape.labels;
      if (turn_study) {
        const std::array<double, 6> d = pretest_distances(prepared[i], prepared[j]);
        std::printf("turn-study %s %.6f %.6f %.6f %.6f %d\n", cat.c_str(), d[0], d[1], d[2], d[3],
                    shapes[i].shape.turned != shapes[j].shape.turned ? 1 : 0);
        continue;
      }
      if (alignment_study) {
        // The pre-tests' distances, then each alignment searched alone (the target turned in its input).
        const std::array<double, 6> d = pretest_distances(prepared[i], prepared[j]);
        GeoTopoOptions fixed = with_sym;
        fixed.alignment.try_turn = false;
        std::printf("alignment-study %s %.6f %.6f %.6f %.6f %d", cat.c_str(), d[0], d[1], d[2], d[3],
                    shapes[i].shape.turned != shapes[j].shape.turned ? 1 : 0);
        for (const PreparedShape* t : {&prepared[j], &prepared_turned[j]}) {
          const GeoTopoResult g = correspond(prepared[i], *t, fixed);
          double key = std::numeric_limits<double>::infinity();
          for (const SearchRun& run : g.trace.runs)
            key = std::min(key, fixed.direction_rule == DirectionRule::SummedEnergy ? run.terms.summed : run.energy);
          const PairEvaluation e = evaluate_pair(g.correspondence.pairs(), li, lj);
          std::printf(" %.6f %.4f %.4f", key, e.fine.precision, e.fine.recall);
        }
        std::printf(" %s %s %.6f %.6f\n", shapes[i].name.c_str(), shapes[j].name.c_str(), d[4], d[5]);
        continue;
      }
      const BaselineResult b = correspond_baseline(baseline[i], baseline[j]);
      base_scores.push_back({cat, evaluate_pair(b.correspondence.pairs(), li, lj), false});
      const auto t0 = std::chrono::steady_clock::now();
      const GeoTopoResult g = correspond(prepared[i], prepared[j], with_sym);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      millis.push_back(1e3 * s);
      total_seconds += s;
      evaluations += g.trace.energy_evaluations;
      fallbacks += g.trace.fallback_levels;
      reversed += g.reversed ? 1 : 0;
      geo_scores.push_back({cat, evaluate_pair(g.correspondence.pairs(), li, lj), false});
      if (pair_study) {
        const std::vector<PartPair> truth = ground_truth_pairs(li, lj, LabelLevel::Fine);
        const PairEvaluation e = geo_scores.back().evaluation;
        std::printf("pair-study %s %s %s %d %d %.4f %.4f |", cat.c_str(), shapes[i].name.c_str(), shapes[j].name.c_str(),
                    shapes[i].shape.turned != shapes[j].shape.turned ? 1 : 0, g.turned ? 1 : 0, e.fine.precision, e.fine.recall);
        // Each wrong pair tagged with the step that added it: S search, E expansion, C coverage,
        // R reflection completion (a Coverage pair absent when reflection completion is off).
        GeoTopoOptions no_reflection = with_sym;
        no_reflection.reporting.reflection_cover_distance = 0.0;
        const std::vector<PartPair> without_reflection =
            correspond(prepared[i], prepared[j], no_reflection).correspondence.pairs();
        for (const PartPair& p : g.correspondence.pairs())
          if (!std::binary_search(truth.begin(), truth.end(), p)) {
            char step = '?';
            for (const PartMatch& m : g.correspondence.matches)
              if (std::find(m.source.begin(), m.source.end(), p.first) != m.source.end() &&
                  std::find(m.target.begin(), m.target.end(), p.second) != m.target.end())
                step = m.origin == MatchOrigin::Search                                               ? 'S'
                       : m.origin == MatchOrigin::Expansion                                          ? 'E'
                       : std::binary_search(without_reflection.begin(), without_reflection.end(), p) ? 'C'
                                                                                                     : 'R';
            std::printf(" %s>%s:%c", li[p.first].c_str(), lj[p.second].c_str(), step);
          }
        std::printf("\n");
      }
      if (swap_study && !g.trace.runs[g.trace.winner].quarter_turn) {
        // The winner's searched shapes; the search is deterministic, so running it again gives its state.
        const SearchRun& won = g.trace.runs[g.trace.winner];
        const PreparedShape& ps = won.reversed ? prepared[j] : prepared[i];
        const PreparedShape& pt = won.reversed ? prepared[i] : prepared[j];
        const ShapeSamples& ss = ps.upright();
        const ShapeSamples& st = won.turned ? pt.turned() : pt.upright();
        const auto& ls = won.reversed ? lj : li;
        const auto& lt = won.reversed ? li : lj;
        const DirectedSearchResult best = search_beam(ss, st, with_sym);
        const EnergyContext context{&ss, &st, with_sym.weights, with_sym.energy_form};
        // Replays the winner's group assignments in search order, `moved` sent to `onto` instead.
        const auto replay = [&](SearchGroupId moved, SearchGroupId onto) {
          DeformedShape state(ss);
          for (const SearchGroupId sg : ss.search_order()) {
            const SearchGroupId tg = sg == moved ? onto : best.state.group_target(sg);
            if (!tg.is_valid()) continue;
            bool cut = false;
            for (const PartId m : ss.groups()[sg].members)
              cut = cut || best.state.instance(static_cast<std::uint32_t>(m.index())).piece_count > 1;
            apply_assignment(ss, st, {sg, tg, cut && sg != moved ? SplitMode::EqualLengthCut : SplitMode::Clone}, state,
                             with_sym.use_symmetry);
          }
          return evaluate_energy_full(context, state);
        };
        const std::vector<PartPair> truth = ground_truth_pairs(li, lj, LabelLevel::Fine);
        const CorrespondenceEnergy as_won = replay(SearchGroupId{}, SearchGroupId{});
        std::vector<std::pair<SearchGroupId, SearchGroupId>> done;
        for (const PartMatch& m : g.correspondence.matches) {
          if (m.origin != MatchOrigin::Search) continue;
          for (const PartId a : m.source)
            for (const PartId b : m.target) {
              if (std::binary_search(truth.begin(), truth.end(), PartPair{a, b})) continue;
              const PartId sp = won.reversed ? b : a, tp = won.reversed ? a : b;
              const SearchGroupId sg = ss.group_of(sp);
              SearchGroupId counterpart;
              for (const PartId q : st.graph().parts.ids())
                if (lt[q] == ls[sp]) {
                  counterpart = st.group_of(q);
                  break;
                }
              if (!counterpart.is_valid() || counterpart == best.state.group_target(sg)) continue;
              if (std::find(done.begin(), done.end(), std::pair{sg, counterpart}) != done.end()) continue;
              done.emplace_back(sg, counterpart);
              const CorrespondenceEnergy swapped = replay(sg, counterpart);
              std::printf(
                  "swap-study %s %s %s %s%s>%s E %.4f replayed %.4f (Ed %.4f Ec %.4f Es %.4f) swapped %.4f (Ed %.4f Ec "
                  "%.4f Es %.4f)\n",
                  cat.c_str(), shapes[i].name.c_str(), shapes[j].name.c_str(), won.reversed ? "[reversed] " : "", ls[sp].c_str(),
                  lt[tp].c_str(), won.energy, as_won.total, as_won.deformation, as_won.connectivity, as_won.split, swapped.total,
                  swapped.deformation, swapped.connectivity, swapped.split);
            }
        }
      }
      if (wrong_pair_listing > 0) {
        const std::vector<PartPair> truth = ground_truth_pairs(li, lj, LabelLevel::Fine);
        const std::vector<PartPair> predicted = g.correspondence.pairs();
        for (const PartPair& p : predicted)
          if (!std::binary_search(truth.begin(), truth.end(), p)) {
            ++wrong_pairs[{cat + ": " + li[p.first], lj[p.second]}];
            const bool source_has_partner =
                std::any_of(truth.begin(), truth.end(), [&](const PartPair& x) { return x.first == p.first; });
            const bool target_has_partner =
                std::any_of(truth.begin(), truth.end(), [&](const PartPair& x) { return x.second == p.second; });
            ++wrong_pairs[{"~" + cat + ": wrong pairs whose parts have partners (source, target)",
                           std::to_string(int(source_has_partner)) + std::to_string(int(target_has_partner))}];
          }
        for (const PartPair& p : truth)
          if (std::find(predicted.begin(), predicted.end(), p) == predicted.end())
            ++missed_pairs[{cat + ": " + li[p.first], lj[p.second]}];
      }
      // Diagnostics only (the matcher never sees it): did the winning run use the generator's turn?
      auto& [right_turn, pairs_seen] = turn_stats[cat];
      right_turn += (g.turned == (shapes[i].shape.turned != shapes[j].shape.turned)) ? 1 : 0;
      ++pairs_seen;
      const bool wrong_turn = g.turned != (shapes[i].shape.turned != shapes[j].shape.turned);
      if (const char* dbg = std::getenv("GEOTOPO_QUALITY_DEBUG");
          dbg != nullptr && cat == dbg && (std::getenv("GEOTOPO_QUALITY_DEBUG_WRONG_TURN") == nullptr || wrong_turn) &&
          geo_scores.back().evaluation.fine.precision <
              std::atof(std::getenv("GEOTOPO_QUALITY_DEBUG_MAXP") ? std::getenv("GEOTOPO_QUALITY_DEBUG_MAXP") : "2") &&
          debug_printed++ <
              std::atoi(std::getenv("GEOTOPO_QUALITY_DEBUG_COUNT") ? std::getenv("GEOTOPO_QUALITY_DEBUG_COUNT") : "6")) {
        const PairEvaluation e = geo_scores.back().evaluation;
        std::printf("%s -> %s: E %.4f (fwd %.4f bwd %.4f) %s%s P %.2f R %.2f (baseline P %.2f R %.2f)\n", shapes[i].name.c_str(),
                    shapes[j].name.c_str(), g.energy, g.energy_forward, g.energy_backward, g.reversed ? "reversed" : "forward",
                    g.turned ? " turned" : "", e.fine.precision, e.fine.recall, base_scores.back().evaluation.fine.precision,
                    base_scores.back().evaluation.fine.recall);
        std::printf("   alignment upright %.4f turned %.4f (truth turned %d)\n", g.trace.alignment_upright,
                    g.trace.alignment_turned, shapes[i].shape.turned != shapes[j].shape.turned ? 1 : 0);
        for (const SearchRun& run : g.trace.runs)
          std::printf("   run %s%s%s: E %.4f (Ed %.4f Ec %.4f Es %.4f)\n", run.reversed ? "backward" : "forward",
                      run.turned ? " turned" : "", run.quarter_turn ? " quarter" : "", run.energy, run.terms.deformation,
                      run.terms.connectivity, run.terms.split);
        for (const auto& [a, b] : g.correspondence.pairs()) std::printf("   %s -> %s\n", li[a].c_str(), lj[b].c_str());
        for (const PartId u : g.unmatched_source) std::printf("   %s -> (none)\n", li[u].c_str());
        for (const PartId u : g.unmatched_target) std::printf("   (none) -> %s\n", lj[u].c_str());
      }
      if (direction_study) {
        GeoTopoOptions one_way = with_sym;
        one_way.both_directions = false;
        const GeoTopoResult f = correspond(prepared[i], prepared[j], one_way);
        const GeoTopoResult r = correspond(prepared[j], prepared[i], one_way);
        std::vector<PartPair> swapped;
        for (const auto& [a, b] : r.correspondence.pairs()) swapped.emplace_back(b, a);
        const PairEvaluation ef = evaluate_pair(f.correspondence.pairs(), li, lj), er = evaluate_pair(swapped, li, lj);
        forward_scores.push_back({cat, ef, false});
        backward_scores.push_back({cat, er, false});
        const auto f1 = [](const PairScore& x) { return x.precision + x.recall; };
        best_direction_scores.push_back({cat, f1(ef.fine) >= f1(er.fine) ? ef : er, false});
        {
          const std::vector<PartPair> fp = f.correspondence.pairs();
          std::vector<PartPair> rp = swapped;
          std::sort(rp.begin(), rp.end());
          std::vector<PartPair> common;
          std::set_intersection(fp.begin(), fp.end(), rp.begin(), rp.end(), std::back_inserter(common));
          const double af = fp.empty() ? 0 : double(common.size()) / double(fp.size());
          const double ar = rp.empty() ? 0 : double(common.size()) / double(rp.size());
          const double margin = std::atof(std::getenv("AGREE_MARGIN") ? std::getenv("AGREE_MARGIN") : "0");
          bool pick_forward = f.energy <= r.energy;
          if (af > ar + margin) pick_forward = true;
          if (ar > af + margin) pick_forward = false;
          agreement_scores.push_back({cat, pick_forward ? ef : er, false});
        }
        if (std::getenv("GEOTOPO_QUALITY_DIRECTION_DEBUG") != nullptr && std::abs(ef.fine.precision - er.fine.precision) > 0.05 &&
            (ef.fine.precision > er.fine.precision) != (f.energy < r.energy))
          std::printf(
              "direction miss %s -> %s: forward E %.4f P %.2f R %.2f (unmatched target %zu) | backward E %.4f P %.2f R %.2f "
              "(unmatched target %zu) | parts %zu %zu\n",
              shapes[i].name.c_str(), shapes[j].name.c_str(), f.energy, ef.fine.precision, ef.fine.recall,
              f.unmatched_target.size(), r.energy, er.fine.precision, er.fine.recall, r.unmatched_target.size(),
              shapes[i].shape.graph.part_count(), shapes[j].shape.graph.part_count());
      }
      if (ablation) {
        const GeoTopoResult n = correspond(prepared_nosym[i], prepared_nosym[j], no_sym);
        nosym_scores.push_back({cat, evaluate_pair(n.correspondence.pairs(), li, lj), false});
      } else {
        nosym_scores.push_back(geo_scores.back());
      }
    }
  const EvaluationTable tb = tabulate(base_scores), tg = tabulate(geo_scores), tn = tabulate(nosym_scores);
  std::printf("fine level (coarse in brackets), %zu shapes per category, seed %llu%s\n", spec.count,
              static_cast<unsigned long long>(spec.seed), spec.shape.exact ? ", exact" : "");
  std::printf("%-11s %5s | %-25s | %-25s | %-25s\n", "category", "pairs", "baseline P R", "GeoTopo no-sym P R", "GeoTopo P R");
  auto row = [](const CategoryScore& b, const CategoryScore& n, const CategoryScore& g) {
    std::printf("%-11s %5zu | %.3f %.3f (%.3f %.3f) | %.3f %.3f (%.3f %.3f) | %.3f %.3f (%.3f %.3f)%s\n", g.category.c_str(),
                g.pairs, b.fine.precision, b.fine.recall, b.coarse.precision, b.coarse.recall, n.fine.precision, n.fine.recall,
                n.coarse.precision, n.coarse.recall, g.fine.precision, g.fine.recall, g.coarse.precision, g.coarse.recall,
                (g.fine.precision > b.fine.precision && g.fine.recall > b.fine.recall) ? "" : "  <-- not above baseline");
  };
  for (std::size_t k = 0; k < tg.categories.size(); ++k) row(tb.categories[k], tn.categories[k], tg.categories[k]);
  row(tb.mean, tn.mean, tg.mean);
  std::printf("GeoTopo minus baseline, fine P / R:");
  for (std::size_t k = 0; k < tg.categories.size(); ++k)
    std::printf(" %s %+.4f / %+.4f", tg.categories[k].category.c_str(),
                tg.categories[k].fine.precision - tb.categories[k].fine.precision,
                tg.categories[k].fine.recall - tb.categories[k].fine.recall);
  std::printf("\n");
  const auto list_most_frequent = [&](const char* title, const auto& counts) {
    std::vector<std::pair<std::size_t, std::pair<std::string, std::string>>> sorted;
    for (const auto& [k, n] : counts) sorted.emplace_back(n, k);
    std::sort(sorted.rbegin(), sorted.rend());
    std::printf("%s\n", title);
    for (std::size_t k = 0; k < std::min(wrong_pair_listing, sorted.size()); ++k)
      std::printf("  %5zu  %s -> %s\n", sorted[k].first, sorted[k].second.first.c_str(), sorted[k].second.second.c_str());
  };
  if (wrong_pair_listing > 0) {
    list_most_frequent("most frequent wrong pairs (count, source label -> target label)", wrong_pairs);
    list_most_frequent("most frequent missed truth pairs", missed_pairs);
  }
  if (direction_study) {
    const EvaluationTable f = tabulate(forward_scores), r = tabulate(backward_scores), o = tabulate(best_direction_scores),
                          a = tabulate(agreement_scores);
    std::printf(
        "direction study (fine P R): forward only | backward only | better of the two by P+R | more agreed with the other\n");
    for (std::size_t k = 0; k < f.categories.size(); ++k)
      std::printf("%-11s | %.3f %.3f | %.3f %.3f | %.3f %.3f | %.3f %.3f\n", f.categories[k].category.c_str(),
                  f.categories[k].fine.precision, f.categories[k].fine.recall, r.categories[k].fine.precision,
                  r.categories[k].fine.recall, o.categories[k].fine.precision, o.categories[k].fine.recall,
                  a.categories[k].fine.precision, a.categories[k].fine.recall);
  }
  std::printf("winning run turned as the generator did:");
  for (const auto& [cat, st] : turn_stats) std::printf(" %s %zu/%zu", cat.c_str(), st.first, st.second);
  std::printf("\n");
  std::sort(millis.begin(), millis.end());
  auto pct = [&](double q) {
    return millis.empty() ? 0.0
                          : millis[std::min(millis.size() - 1, static_cast<std::size_t>(q * static_cast<double>(millis.size())))];
  };
  std::printf(
      "GeoTopo per pair (4 searches, 1 thread): p50 %.2f ms, p90 %.2f ms, p99 %.2f ms, max %.2f ms; %.0f energy evaluations/s; "
      "%zu fallback levels; %zu of %zu pairs won by the reverse direction\n",
      pct(0.5), pct(0.9), pct(0.99), millis.empty() ? 0.0 : millis.back(),
      total_seconds > 0 ? static_cast<double>(evaluations) / total_seconds : 0.0, fallbacks, reversed, millis.size());
  return 0;
}
