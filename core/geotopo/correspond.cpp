// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the GeoTopo correspondence.
#include "core/geotopo/correspond.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <tuple>

#include "core/common/errors.h"
#include "core/geotopo/cover_unmatched.h"
#include "core/geotopo/expand_groups.h"

namespace topomorph {
namespace {

Affine3 turn_about_z(double angle) {
  Affine3 a = Affine3::Identity();
  a.rotate(Eigen::AngleAxisd(angle, Vec3::UnitZ()));
  return a;
}

ShapeSamplesOptions with_placement(const GeoTopoOptions& options, double angle) {
  ShapeSamplesOptions o = shape_samples_options(options);
  o.placement = turn_about_z(angle);
  return o;
}

// Coarse mode (thesis §3.6.1, Fig. 3.12): the groups holding the n largest-volume parts.
std::vector<SearchGroupId> coarse_groups(const ShapeSamples& s, std::size_t n) {
  std::vector<PartId> parts = s.graph().parts.ids();
  std::stable_sort(parts.begin(), parts.end(), [&](PartId a, PartId b) { return s.part_volume(a) > s.part_volume(b); });
  if (parts.size() > n) parts.resize(n);
  std::vector<SearchGroupId> out;
  for (PartId p : parts) out.push_back(s.group_of(p));
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

bool match_order(const PartMatch& a, const PartMatch& b) {
  return std::tie(a.source, a.target, a.origin) < std::tie(b.source, b.target, b.origin);
}

// Joins matches of one origin that share their whole source side (then their whole target side),
// so a split reads 1 → m and a merge k → 1; sorted. Matches of different origins stay apart (the
// stored provenance is per match). A join of several matches keeps no split structure beyond
// "clone": the pieces of one search split are never joined with anything (their keys are unique).
void merge_matches(std::vector<PartMatch>& matches) {
  auto merge_by = [](std::vector<PartMatch>& in, bool by_source) {
    std::map<std::pair<MatchOrigin, std::vector<PartId>>, std::vector<std::size_t>> grouped;
    for (std::size_t k = 0; k < in.size(); ++k) grouped[{in[k].origin, by_source ? in[k].source : in[k].target}].push_back(k);
    std::vector<PartMatch> out;
    for (auto& [key, members] : grouped) {
      if (members.size() == 1) {
        out.push_back(std::move(in[members.front()]));
        continue;
      }
      PartMatch m;
      m.origin = key.first;
      (by_source ? m.source : m.target) = key.second;
      auto& other = by_source ? m.target : m.source;
      for (std::size_t k : members) {
        const auto& add = by_source ? in[k].target : in[k].source;
        other.insert(other.end(), add.begin(), add.end());
      }
      std::sort(other.begin(), other.end());
      other.erase(std::unique(other.begin(), other.end()), other.end());
      if (m.source.size() == 1 && m.target.size() > 1) m.split = SplitForm::Clone;
      if (m.target.size() == 1 && m.source.size() > 1) m.split = SplitForm::Clone;
      out.push_back(std::move(m));
    }
    in = std::move(out);
  };
  merge_by(matches, true);
  merge_by(matches, false);
  std::sort(matches.begin(), matches.end(), match_order);
}

// Matches of the searched direction, expressed input source → input target (origin Search). A
// part fitted onto several targets is a split: a Cut when the search cut it into equal-length
// pieces (each target's piece recorded), else a Clone; reversed, it reads as a k → 1 merge whose
// single part is the input target part.
Correspondence build_correspondence(const ShapeSamples& searched_source, const DeformedShape& state, bool reversed) {
  std::vector<PartMatch> raw;
  for (PartId p : searched_source.graph().parts.ids()) {
    std::vector<std::pair<PartId, std::uint16_t>> fitted;  // (target, piece)
    bool cut = false;
    for (std::uint32_t i = static_cast<std::uint32_t>(p.index()); i != PartInstance::kNone; i = state.instance(i).next) {
      const PartInstance& inst = state.instance(i);
      if (!inst.target.is_valid()) continue;
      fitted.emplace_back(inst.target, inst.piece);
      cut = cut || inst.piece_count > 1;
    }
    if (fitted.empty()) continue;
    std::sort(fitted.begin(), fitted.end());
    fitted.erase(std::unique(fitted.begin(), fitted.end(), [](const auto& a, const auto& b) { return a.first == b.first; }),
                 fitted.end());
    PartMatch m{{p}, {}};
    for (const auto& [t, piece] : fitted) {
      m.target.push_back(t);
      if (cut) m.pieces.push_back(piece);
    }
    if (m.target.size() > 1) m.split = cut ? SplitForm::Cut : SplitForm::Clone;
    if (m.split != SplitForm::Cut) m.pieces.clear();
    if (reversed) std::swap(m.source, m.target);
    raw.push_back(std::move(m));
  }
  merge_matches(raw);
  return Correspondence{raw};
}

// Removes `drop` (sorted (source, target) pairs) from the matches: a match loses a target part all
// of whose pairs with its source parts are dropped, then a source part likewise; a match left
// without a side goes. Cut pieces follow their target parts.
void remove_pairs(Correspondence& c, const std::vector<std::pair<PartId, PartId>>& drop) {
  if (drop.empty()) return;
  const auto dropped = [&](PartId s, PartId t) { return std::binary_search(drop.begin(), drop.end(), std::pair{s, t}); };
  std::vector<PartMatch> kept;
  for (PartMatch& m : c.matches) {
    // A cut's pieces belong to its many side: the targets, or the sources of a reversed cut (a merge).
    const bool pieces_follow_source = !m.pieces.empty() && m.target.size() == 1 && m.source.size() > 1;
    PartMatch out = m;
    out.target.clear();
    out.source.clear();
    out.pieces.clear();
    for (std::size_t k = 0; k < m.target.size(); ++k) {
      const PartId t = m.target[k];
      if (std::all_of(m.source.begin(), m.source.end(), [&](PartId s) { return dropped(s, t); })) continue;
      out.target.push_back(t);
      if (!m.pieces.empty() && !pieces_follow_source) out.pieces.push_back(m.pieces[k]);
    }
    for (std::size_t k = 0; k < m.source.size(); ++k) {
      const PartId s = m.source[k];
      if (std::all_of(out.target.begin(), out.target.end(), [&](PartId t) { return dropped(s, t); })) continue;
      out.source.push_back(s);
      if (pieces_follow_source) out.pieces.push_back(m.pieces[k]);
    }
    if (out.source.empty() || out.target.empty()) continue;
    if (out.source.size() == 1 && out.target.size() == 1) {
      out.split = SplitForm::None;
      out.pieces.clear();
    }
    kept.push_back(std::move(out));
  }
  c.matches = std::move(kept);
}

StructureGraph build_deformed(const ShapeSamples& source, const ShapeSamples& target, const DeformedShape& state) {
  StructureGraph g = source.graph();
  for (PartId p : g.parts.ids()) {
    Part& part = g.parts[p];
    const auto c = state.controls(static_cast<std::uint32_t>(p.index()), part.control_count());
    std::copy(c.begin(), c.end(), part.controls().begin());
    part.mesh.reset();
    part.surface_samples.clear();
    part.mesh_path.clear();
  }
  for (PartId p : source.graph().parts.ids()) {
    std::size_t k = 1;
    for (std::uint32_t i = state.instance(static_cast<std::uint32_t>(p.index())).next; i != PartInstance::kNone;
         i = state.instance(i).next) {
      Part clone = g.parts[p];
      const auto c = state.controls(i, clone.control_count());
      std::copy(c.begin(), c.end(), clone.controls().begin());
      clone.name = source.graph().parts[p].name + "[" + std::to_string(k++) + "]";
      g.parts.push_back(std::move(clone));
    }
  }
  g.transform(target.to_prepared().inverse());
  return g;
}

// Mean nearest distance between the sample clouds of two prepared shapes, both ways (a chamfer
// distance in unit-height units); a subsample keeps it cheap.
double chamfer(const ShapeSamples& a, const ShapeSamples& b) {
  // Each shape is first stretched to the unit cube by its own box, so overall proportions (a longer
  // bed, a wider chair) do not drown the arrangement that tells front from back.
  auto cloud = [](const ShapeSamples& s) {
    std::vector<Vec3> out;
    const Box3 box = s.graph().bounding_box();
    Vec3 size = box.sizes();
    for (int k = 0; k < 3; ++k) size[k] = size[k] > 1e-9 ? size[k] : 1.0;
    for (PartId p : s.graph().parts.ids()) {
      const auto samples = s.original_samples(p);
      const std::size_t stride = samples.size() > 6 ? 5 : 1;
      for (std::size_t i = 0; i < samples.size(); i += stride) out.push_back((samples[i] - box.min()).cwiseQuotient(size));
    }
    return out;
  };
  const std::vector<Vec3> pa = cloud(a), pb = cloud(b);
  auto one_way = [](const std::vector<Vec3>& from, const std::vector<Vec3>& to) {
    double sum = 0.0;
    for (const Vec3& p : from) {
      double best = std::numeric_limits<double>::infinity();
      for (const Vec3& q : to) best = std::min(best, (p - q).squaredNorm());
      sum += std::sqrt(best);
    }
    return from.empty() ? 0.0 : sum / static_cast<double>(from.size());
  };
  return 0.5 * (one_way(pa, pb) + one_way(pb, pa));
}

// Silhouette-height profiles of a prepared shape (TurnTest::HeightProfile): the shape stretched to
// the unit cube by its own box, `bins` bins along x then `bins` along y, each the highest point in
// it (0 when empty). Parts are sampled twice as densely as there are bins: the energy's 6 samples
// per direction leave bins empty under a long base by chance, and those holes, not the shape,
// then decided the turn.
std::vector<double> height_profile(const ShapeSamples& s, std::size_t bins) {
  std::vector<double> out(2 * bins, 0.0);
  const Box3 box = s.graph().bounding_box();
  Vec3 size = box.sizes();
  for (int k = 0; k < 3; ++k) size[k] = size[k] > 1e-9 ? size[k] : 1.0;
  const double n = static_cast<double>(bins);
  for (PartId p : s.graph().parts.ids())
    for (const Vec3& x : s.graph().parts[p].sample(2 * bins + 1)) {
      const Vec3 u = (x - box.min()).cwiseQuotient(size);
      for (int k = 0; k < 2; ++k) {
        const auto b = static_cast<std::size_t>(std::clamp(u[k] * n, 0.0, n - 1.0));
        double& h = out[static_cast<std::size_t>(k) * bins + b];
        h = std::max(h, std::clamp(u.z(), 0.0, 1.0));
      }
    }
  return out;
}

// Mean absolute difference of two profiles (0 = same silhouettes).
double profile_distance(const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += std::abs(a[i] - b[i]);
  return a.empty() ? 0.0 : sum / static_cast<double>(a.size());
}

// Group-box distance of two prepared shapes (TurnTest::GroupBoxes): every search group (a symmetry
// group or a single part) as its box in the shape's box stretched to the unit cube, centre and
// sizes; each group of one shape is paired with the group of the other whose box is nearest (centre
// offset plus size difference), weighted by the size of its box, both ways. A spoked and a disc
// wheel, a panel and a bar board are the same box, however many parts or samples they hold.
double group_box_distance(const ShapeSamples& a, const ShapeSamples& b) {
  struct GroupBox {
    Vec3 centre, size;
  };
  auto boxes = [](const ShapeSamples& s) {
    const Box3 box = s.graph().bounding_box();
    Vec3 size = box.sizes();
    for (int k = 0; k < 3; ++k) size[k] = size[k] > 1e-9 ? size[k] : 1.0;
    std::vector<GroupBox> out;
    for (const SearchGroup& g : s.groups())
      out.push_back({(g.box.center() - box.min()).cwiseQuotient(size), g.box.sizes().cwiseQuotient(size)});
    return out;
  };
  const std::vector<GroupBox> ga = boxes(a), gb = boxes(b);
  auto one_way = [](const std::vector<GroupBox>& from, const std::vector<GroupBox>& to) {
    double sum = 0.0, weight = 0.0;
    for (const GroupBox& g : from) {
      double best = std::numeric_limits<double>::infinity();
      for (const GroupBox& h : to) best = std::min(best, (g.centre - h.centre).norm() + (g.size - h.size).norm());
      const double w = g.size.norm();
      sum += w * best;
      weight += w;
    }
    return weight > 0.0 ? sum / weight : 0.0;
  };
  return 0.5 * (one_way(ga, gb) + one_way(gb, ga));
}

// Distances of the upright and the turned alignment under one test (not ProfileThenChamfer).
std::pair<double, double> alignment_distances(const ShapeSamples& source, const ShapeSamples& up, const ShapeSamples& down,
                                              TurnTest test, std::size_t bins) {
  if (test == TurnTest::Chamfer) return {chamfer(source, up), chamfer(source, down)};
  if (test == TurnTest::GroupBoxes) return {group_box_distance(source, up), group_box_distance(source, down)};
  bins = std::max<std::size_t>(bins, 1);
  const std::vector<double> s = height_profile(source, bins);
  return {profile_distance(s, height_profile(up, bins)), profile_distance(s, height_profile(down, bins))};
}

// 0: both alignments plausible; +1: only the upright one; −1: only the turned one. An absolute
// margin (1 mm at unit height) keeps coincident shapes ambiguous (both searched).
int clear_alignment(double up, double down, double ambiguity) {
  if (down < ambiguity * up - 1e-3) return -1;
  if (up < ambiguity * down - 1e-3) return 1;
  return 0;
}

// Which alignment a test's distances lean to at all, beyond the same 1 mm margin: +1 upright, −1
// turned, 0 neither.
int leaning(double up, double down) {
  if (down < up - 1e-3) return -1;
  if (up < down - 1e-3) return 1;
  return 0;
}

struct Trial {
  const ShapeSamples* source;
  const ShapeSamples* target;
  bool reversed;
  bool turned;
  bool quarter;
};

}  // namespace

PreparedShape::PreparedShape(const StructureGraph& graph, const GeoTopoOptions& options)
    : input_(graph), upright_(graph, with_placement(options, 0.0)), turned_(graph, with_placement(options, std::numbers::pi)) {
  if (options.alignment.align_reflection_planes && upright_.mirror_axis() >= 0) {
    quarter_.emplace(graph, with_placement(options, 0.5 * std::numbers::pi));
    three_quarter_.emplace(graph, with_placement(options, 1.5 * std::numbers::pi));
  }
  for (Part& part : input_.parts) {
    part.mesh.reset();
    part.surface_samples = {};
  }
}

std::size_t PreparedShape::memory_bytes() const {
  std::size_t bytes = sizeof(*this) + graph_memory_bytes(input_) + upright_.memory_bytes() + turned_.memory_bytes();
  if (quarter_) bytes += quarter_->memory_bytes() + three_quarter_->memory_bytes();
  return bytes;
}

GeoTopoResult correspond(const StructureGraph& source, const StructureGraph& target, const GeoTopoOptions& options) {
  const PreparedShape s(source, options), t(target, options);
  return correspond(s, t, options);
}

GeoTopoResult correspond(const PreparedShape& source, const PreparedShape& target, const GeoTopoOptions& options) {
  TOPOMORPH_CHECK(options.samples_per_direction == source.upright().samples_per_direction() &&
                      options.samples_per_direction == target.upright().samples_per_direction(),
                  "GeoTopo: shapes were prepared with other sampling options");
  // Mirror-plane alignment (thesis §3.5 "Initial alignment"): when the two global mirror planes are
  // clear and perpendicular, the searched target is turned a quarter first.
  const int ax = source.upright().mirror_axis(), bx = target.upright().mirror_axis();
  const bool quarter = options.alignment.align_reflection_planes && ax >= 0 && bx >= 0 && ax != bx;
  TOPOMORPH_CHECK(!quarter || (source.has_quarter_turns() && target.has_quarter_turns()),
                  "GeoTopo: shapes were prepared without mirror-plane alignment");
  const ShapeSamples* q_target = quarter ? &target.quarter() : nullptr;
  const ShapeSamples* q_target_turned = quarter ? &target.three_quarter() : nullptr;
  const ShapeSamples* q_source = quarter ? &source.quarter() : nullptr;
  const ShapeSamples* q_source_turned = quarter ? &source.three_quarter() : nullptr;
  // Which alignments to search: both turns, or only the clearly better one (turn_by_alignment).
  bool search_upright = true, search_turned = options.alignment.try_turn;
  GeoTopoResult result;
  if (options.alignment.try_turn && options.alignment.turn_by_alignment) {
    const ShapeSamples& up_target = quarter ? *q_target : target.upright();
    const ShapeSamples& down_target = quarter ? *q_target_turned : target.turned();
    TurnTest test = options.alignment.turn_test;
    double up = 0.0, down = 0.0;
    int verdict = 0;
    if (test == TurnTest::GroupBoxesFirst) {
      // The group boxes decide when they are clear; else the silhouette, then the sample clouds.
      std::tie(up, down) =
          alignment_distances(source.upright(), up_target, down_target, TurnTest::GroupBoxes, options.alignment.profile_bins);
      verdict = clear_alignment(up, down, options.alignment.turn_ambiguity);
      test = TurnTest::ProfileThenChamfer;
    }
    if (verdict == 0) {
      const bool both_tests = test == TurnTest::ProfileThenChamfer || test == TurnTest::Consensus;
      const TurnTest first = both_tests ? TurnTest::HeightProfile : test;
      std::tie(up, down) = alignment_distances(source.upright(), up_target, down_target, first, options.alignment.profile_bins);
      verdict = clear_alignment(up, down, options.alignment.turn_ambiguity);
      if (both_tests && (verdict == 0 || test == TurnTest::Consensus)) {
        const auto [profile_up, profile_down] = std::pair{up, down};
        std::tie(up, down) =
            alignment_distances(source.upright(), up_target, down_target, TurnTest::Chamfer, options.alignment.profile_bins);
        if (verdict == 0) {
          verdict = clear_alignment(up, down, options.alignment.turn_ambiguity);
          // Consensus: a chamfer verdict needs a profile that does not lean the other way.
          if (test == TurnTest::Consensus && leaning(profile_up, profile_down) == -verdict) verdict = 0;
        } else {
          // Consensus: a profile verdict needs a chamfer that does not lean the other way.
          if (leaning(up, down) == -verdict) verdict = 0;
          std::tie(up, down) = std::pair{profile_up, profile_down};
        }
      }
    }
    result.trace.alignment_upright = up;
    result.trace.alignment_turned = down;
    if (verdict < 0) search_upright = false;
    if (verdict > 0) search_turned = false;
  }
  std::vector<Trial> trials;
  if (search_upright) trials.push_back({&source.upright(), quarter ? &*q_target : &target.upright(), false, false, quarter});
  if (search_turned) trials.push_back({&source.upright(), quarter ? &*q_target_turned : &target.turned(), false, true, quarter});
  if (options.both_directions) {
    if (search_upright) trials.push_back({&target.upright(), quarter ? &*q_source : &source.upright(), true, false, quarter});
    if (search_turned) trials.push_back({&target.upright(), quarter ? &*q_source_turned : &source.turned(), true, true, quarter});
  }

  // The answer: the best upright and the best turned run by the direction rule's key (near-ties,
  // rounding noise of symmetric shapes, keep the earlier run: forward before backward, so identity
  // stays the identity), then the turned one only when it is lower — by the margin when the
  // pre-test was ambiguous (AlignmentOptions::turn_energy_margin), else by rounding noise.
  const auto direction_key = [&](const SearchRun& run) {
    return options.direction_rule == DirectionRule::SummedEnergy ? run.terms.summed : run.energy;
  };
  std::optional<DirectedSearchResult> best_of[2];  // [turned]
  std::size_t index_of[2] = {0, 0};
  for (std::size_t i = 0; i < trials.size(); ++i) {
    const Trial& tr = trials[i];
    std::vector<SearchGroupId> only;
    if (options.coarse_part_count > 0) only = coarse_groups(*tr.source, options.coarse_part_count);
    DirectedSearchResult r = search_beam(*tr.source, *tr.target, options, only);
    r.run.reversed = tr.reversed;
    r.run.turned = tr.turned;
    r.run.quarter_turn = tr.quarter;
    TOPOMORPH_CHECK(std::isfinite(r.run.energy),
                    "GeoTopo: non-finite energy for shapes '" + source.input().name + "' and '" + target.input().name + "'");
    result.trace.runs.push_back(r.run);
    result.trace.energy_evaluations += r.run.energy_evaluations;
    result.trace.fallback_levels += r.run.fallback_levels;
    auto& slot = best_of[tr.turned ? 1 : 0];
    if (!slot || direction_key(r.run) < direction_key(slot->run) - 1e-12) {
      slot = std::move(r);
      index_of[tr.turned ? 1 : 0] = i;
    }
  }
  const bool ambiguous_turn =
      options.alignment.try_turn && options.alignment.turn_by_alignment && search_upright && search_turned;
  bool take_turned = !best_of[0].has_value();
  if (best_of[0] && best_of[1]) {
    const double up_key = direction_key(best_of[0]->run), turned_key = direction_key(best_of[1]->run);
    take_turned =
        ambiguous_turn ? turned_key < (1.0 - options.alignment.turn_energy_margin) * up_key - 1e-12 : turned_key < up_key - 1e-12;
  }
  std::optional<DirectedSearchResult>& best = best_of[take_turned ? 1 : 0];
  const std::size_t best_index = index_of[take_turned ? 1 : 0];
  // Energy per direction among the runs of the answer's alignment (the lowest key per direction).
  constexpr double kNone = std::numeric_limits<double>::infinity();
  std::pair<double, double> forward{kNone, kNone}, backward{kNone, kNone};
  for (const SearchRun& run : result.trace.runs) {
    if (run.turned != take_turned) continue;
    auto& [directed_key, directed] = run.reversed ? backward : forward;
    if (const double key = direction_key(run); key < directed_key - 1e-12) {
      directed_key = key;
      directed = run.energy;
    }
  }
  const Trial& win = trials[best_index];
  result.trace.winner = best_index;
  result.energy = best->run.energy;
  result.energy_forward = forward.second;
  result.energy_backward = options.both_directions ? backward.second : forward.second;
  result.reversed = win.reversed;
  result.turned = win.turned;
  {
    // The searched target was turned (quarter ? 90° : 0) + (turned ? 180° : 0) about +z; reversed,
    // the turned shape is the input source, which is the target turned the other way.
    const int quarters = (win.quarter ? 1 : 0) + (win.turned ? 2 : 0);
    result.target_quarter_turns = win.reversed ? (4 - quarters) % 4 : quarters;
  }
  result.terms = best->run.terms;
  result.correspondence = build_correspondence(*win.source, best->state, win.reversed);
  if (options.reporting.lone_part_array_reach > 0.0) {
    std::vector<std::pair<PartId, PartId>> drop =
        lone_part_array_pairs(*win.source, *win.target, best->state, options.reporting.lone_part_array_reach);
    if (win.reversed) {
      for (auto& [s, t] : drop) std::swap(s, t);
      std::sort(drop.begin(), drop.end());
    }
    remove_pairs(result.correspondence, drop);
  }
  if (options.reporting.expand_repeated_groups) {
    for (PartMatch& m : expansion_matches(*win.source, *win.target, best->state, result.correspondence, win.reversed,
                                          options.reporting.position_pairing_tolerance))
      result.correspondence.matches.push_back(std::move(m));
    merge_matches(result.correspondence.matches);
  }
  if (options.reporting.cover_distance > 0.0) {
    // The searched target's unmatched parts: input target parts, or input source parts when reversed.
    std::vector<PartId> open = win.reversed ? unmatched_source(result.correspondence, source.input())
                                            : unmatched_target(result.correspondence, target.input());
    for (auto [s, t] : cover_unmatched_targets(*win.source, *win.target, open, options.reporting.cover_distance)) {
      if (win.reversed) std::swap(s, t);
      result.correspondence.matches.push_back(PartMatch{{s}, {t}, MatchOrigin::Coverage});
    }
    merge_matches(result.correspondence.matches);
  }
  if (options.reporting.reflection_cover_distance > 0.0) {
    std::vector<PartId> open = win.reversed ? unmatched_source(result.correspondence, source.input())
                                            : unmatched_target(result.correspondence, target.input());
    for (auto [s, t] :
         cover_unmatched_by_reflection(*win.source, *win.target, open, options.reporting.reflection_cover_distance)) {
      if (win.reversed) std::swap(s, t);
      result.correspondence.matches.push_back(PartMatch{{s}, {t}, MatchOrigin::Coverage});
    }
    merge_matches(result.correspondence.matches);
  }
  if (options.reporting.drop_flat_pair_folds) {
    const ShapeSamples& in_source = win.reversed ? *win.target : *win.source;
    const ShapeSamples& in_target = win.reversed ? *win.source : *win.target;
    const std::vector<std::pair<PartId, PartId>> pairs = result.correspondence.pairs();
    remove_pairs(result.correspondence, flat_pair_folds(in_source, in_target, pairs));
  }
  result.unmatched_source = unmatched_source(result.correspondence, source.input());
  result.unmatched_target = unmatched_target(result.correspondence, target.input());
  if (options.keep_deformed) result.deformed = build_deformed(*win.source, *win.target, best->state);
  return result;
}

}  // namespace topomorph
