// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: `topomorph bench ingest [COLLECTION]` — ingestion measured against known abstractions:
// every shape of a labelled collection (or one generated in memory) is ingested from its part meshes
// alone and compared with its own graph (part kinds, contacts, groups, curve / sheet distance), the
// time per shape and per part is measured on one thread, and GeoTopo's fine / coarse P / R over all
// ordered pairs within each category is computed on the original and on the ingested graphs. With
// --chair-pair, the authors' CB1_CB2 pair is measured the same way against their correspondence.txt.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <array>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <set>

#include "core/common/errors.h"
#include "core/evaluation/ground_truth.h"
#include "core/evaluation/precision_recall.h"
#include "core/geotopo/correspond.h"
#include "core/ingest/ingest_agreement.h"
#include "core/ingest/ingest_shape.h"
#include "core/synthetic/collection.h"
#include "engine/cli/command.h"
#include "engine/cli/correspondence_runs.h"
#include "engine/cli/exit_codes.h"
#include "scheduler/local_executor.h"
#include "scheduler/progress.h"
#include "storage/correspondence_txt.h"
#include "storage/labelled_collection.h"
#include "storage/mesh_io.h"
#include "storage/shape_io.h"

namespace topomorph::engine {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

struct BenchIngestOptions {
  std::string collection;  ///< a labelled collection folder; empty = generate in memory
  std::string category = "all";
  std::size_t count = 15;  ///< generated shapes per category
  std::uint64_t seed = kDefaultSeed;
  bool no_turns = false;    ///< generated shapes keep their front at −y (no random 180° turns about z)
  std::size_t threads = 0;  ///< for the GeoTopo runs; ingestion is timed on one thread
  bool no_geotopo = false;
  bool no_skeleton = false;
  double contact_tolerance = IngestOptions{}.contacts.tolerance;
  std::string chair_pair;  ///< the authors' CB1_CB2 folder, measured when given
  bool details = false;    ///< print, per shape, what the ingested graph does differently
  // Ablations of the ingestion heuristics (defaults: IngestOptions{}).
  std::string sheet_frame = "longest";
  double frame_box_slack = FitSheetOptions{}.frame_box_slack;
  double sheet_outward = IngestOptions{}.sheet_outward;
  /// Diagnosis: what the ingested graphs take over from the originals (any of kinds, curves,
  /// sheets, contacts, groups), so the loss left shows which of ingestion's decisions cost it.
  std::vector<std::string> adopt;
  bool no_translated_pairs = false;  ///< ablation: keep wide self-mirrored pairs off the mirror plane
  bool keep_implied = false;         ///< ablation: keep near misses of two curves at a joint inside a third part
  bool reframe_originals = false;    ///< diagnosis: the originals' sheets in the ingested sheets' (u, v) frames
};

// Part meshes of a graph, named by part id: what ingestion gets to see.
std::vector<PartMesh> meshes_of(const StructureGraph& g) {
  std::vector<PartMesh> out;
  for (const Part& p : g.parts) {
    if (!p.mesh) throw InvalidInput("shape '" + g.name + "': part '" + p.name + "' has no mesh to ingest");
    out.push_back({p.name, g.name + "/" + p.name, *p.mesh});
  }
  return out;
}

// Labels of the ingested graph, by part name from the original's.
PartLabels labels_by_name(const StructureGraph& ingested, const StructureGraph& original, const PartLabels& labels) {
  PartLabels out(ingested.part_count());
  for (PartId p : ingested.parts.ids()) out[p] = labels[original.part_id(ingested.parts[p].name)];
  return out;
}

ordered_json agreement_json(const IngestAgreement& a) {
  return {{"parts", a.parts},
          {"kind_agreement", a.kind_rate()},
          {"curves", a.curves},
          {"curves_agree", a.curves_agree},
          {"sheets", a.sheets},
          {"sheets_agree", a.sheets_agree},
          {"contact_precision", a.contact_precision()},
          {"contact_recall", a.contact_recall()},
          {"contacts", {{"predicted", a.contacts_predicted}, {"truth", a.contacts_truth}, {"correct", a.contacts_correct}}},
          {"group_precision", a.group_precision()},
          {"group_recall", a.group_recall()},
          {"groups",
           {{"predicted", a.groups_predicted},
            {"truth", a.groups_truth},
            {"found", a.groups_found},
            {"same_kind", a.groups_same_kind}}},
          {"curve_distance", a.mean_curve_distance()},
          {"sheet_distance", a.mean_sheet_distance()}};
}

std::string agreement_row(const std::string& name, const IngestAgreement& a) {
  return fmt::format("{:<12} {:>5} {:>6.3f} {:>5}/{:<5} {:>5}/{:<5} {:>6.3f} {:>6.3f} {:>6.3f} {:>6.3f} {:>8.4f} {:>8.4f}\n",
                     name, a.parts, a.kind_rate(), a.curves_agree, a.curves, a.sheets_agree, a.sheets, a.contact_precision(),
                     a.contact_recall(), a.group_precision(), a.group_recall(), a.mean_curve_distance(), a.mean_sheet_distance());
}

constexpr const char* kAgreementHead =
    "category     parts  kinds curves      sheets      cont P cont R grp P  grp R  curve d  sheet d\n";

// What an ingested graph does differently from its reference, one line per difference: part kinds,
// contacts (extra "+", missing "-"), groups (by member names, with kinds).
// Which of the parameter square's eight symmetries maps sheet `q`'s frame closest onto `r`'s (by
// the distance of the four corners): q(u, v) ≈ r(u', v') with u' = fu ? 1 − u : u (then swapped).
struct SheetSymmetry {
  bool swap = false, flip_u = false, flip_v = false;
};
SheetSymmetry closest_symmetry(const Part& q, const Part& r) {
  const std::array<Vec2, 4> corners{Vec2(0, 0), Vec2(1, 0), Vec2(0, 1), Vec2(1, 1)};
  SheetSymmetry best;
  double best_d = std::numeric_limits<double>::infinity();
  for (int swap = 0; swap < 2; ++swap)
    for (int fu = 0; fu < 2; ++fu)
      for (int fv = 0; fv < 2; ++fv) {
        double d = 0.0;
        for (const Vec2& c : corners) {
          double u = fu ? 1 - c.x() : c.x(), v = fv ? 1 - c.y() : c.y();
          if (swap) std::swap(u, v);
          d += (q.point(c.x(), c.y()) - r.point(u, v)).norm();
        }
        if (d < best_d) {
          best_d = d;
          best = {swap != 0, fu != 0, fv != 0};
        }
      }
  return best;
}

std::string differences(const StructureGraph& ours, const StructureGraph& ref, const PartLabels& labels) {
  std::string out;
  std::map<std::string, std::string> label;
  for (PartId p : ref.parts.ids()) label[ref.parts[p].name] = ref.parts[p].name + "[" + labels[p] + "]";
  for (const Part& r : ref.parts)
    if (const auto id = ours.find_part(r.name); id && ours.parts[*id].is_curve() != r.is_curve())
      out += fmt::format("  kind  {} is a {} (reference: {})\n", label[r.name], ours.parts[*id].is_curve() ? "curve" : "sheet",
                         r.is_curve() ? "curve" : "sheet");
  // Parameterisation: a curve run the other way, a loop started elsewhere, a sheet whose (u, v)
  // frame is one of the square's other seven symmetries of the reference's.
  for (const Part& r : ref.parts) {
    const auto id = ours.find_part(r.name);
    if (!id || ours.parts[*id].is_curve() != r.is_curve()) continue;
    const Part& q = ours.parts[*id];
    const double size = std::max(1e-9, (r.bounding_box().max() - r.bounding_box().min()).norm());
    if (r.is_curve()) {
      const bool loop = (r.point(0, 0) - r.point(1, 0)).norm() < 0.05 * size;
      if (loop) {
        const double start = (q.point(0, 0) - r.point(0, 0)).norm() / size;
        const double u_at = r.curve().closest_parameter(q.point(0, 0));
        const double ahead = r.curve().closest_parameter(q.point(0.05, 0));
        const bool reversed = std::remainder(ahead - u_at, 1.0) < 0.0;
        if (start > 0.05 || reversed)
          out +=
              fmt::format("  param {} loop starts at reference u {:.2f}{}\n", label[r.name], u_at, reversed ? ", reversed" : "");
      } else {
        const double same = (q.point(0, 0) - r.point(0, 0)).norm() + (q.point(1, 0) - r.point(1, 0)).norm();
        const double other = (q.point(0, 0) - r.point(1, 0)).norm() + (q.point(1, 0) - r.point(0, 0)).norm();
        if (other < same) out += fmt::format("  param {} curve reversed\n", label[r.name]);
      }
    } else {
      const SheetSymmetry m = closest_symmetry(q, r);
      const std::string best = std::string(m.swap ? "u<->v " : "") + (m.flip_u ? "-u " : "") + (m.flip_v ? "-v " : "");
      if (!best.empty()) out += fmt::format("  param {} sheet frame {}\n", label[r.name], best);
    }
  }
  const auto contacts = [&](const StructureGraph& g) {
    std::map<std::pair<std::string, std::string>, std::vector<std::string>> m;
    for (const Contact& c : g.contacts)
      m[std::minmax(label[g.parts[c.a].name], label[g.parts[c.b].name])].push_back(c.kind == ContactKind::Line ? "line"
                                                                                                               : "point");
    return m;
  };
  const auto co = contacts(ours), cr = contacts(ref);
  for (const auto& [k, kinds] : co)
    if (!cr.count(k)) out += fmt::format("  +cont {} : {} ({})\n", k.first, k.second, fmt::join(kinds, ","));
  for (const auto& [k, kinds] : cr)
    if (!co.count(k)) out += fmt::format("  -cont {} : {} ({})\n", k.first, k.second, fmt::join(kinds, ","));
  for (const auto& [k, kinds] : co)
    if (cr.count(k) && cr.at(k) != kinds)
      out += fmt::format("  ~cont {} : {} ({} vs reference {})\n", k.first, k.second, fmt::join(kinds, ","),
                         fmt::join(cr.at(k), ","));
  const auto groups = [&](const StructureGraph& g) {
    std::map<std::vector<std::string>, std::string> m;
    for (const SymmetryGroup& grp : g.groups) {
      std::vector<std::string> names;
      for (PartId p : grp.members) names.push_back(label[g.parts[p].name]);
      std::sort(names.begin(), names.end());
      m[names] = to_string(grp.kind);
    }
    return m;
  };
  const auto go = groups(ours), gr = groups(ref);
  for (const auto& [k, kind] : go)
    if (!gr.count(k)) out += fmt::format("  +grp  {} {{{}}}\n", kind, fmt::join(k, ", "));
  for (const auto& [k, kind] : gr)
    if (!go.count(k)) out += fmt::format("  -grp  {} {{{}}}\n", kind, fmt::join(k, ", "));
  for (const auto& [k, kind] : go)
    if (gr.count(k) && gr.at(k) != kind)
      out += fmt::format("  ~grp  {} {{{}}} (reference {})\n", kind, fmt::join(k, ", "), gr.at(k));
  return out;
}

// Every touching place ingestion found, with its evidence: whether the reference lists the pair
// ("true") or not ("extra"), the verdict, the closest gap in tolerances, the samples inside the
// other mesh, the place's extent over the smaller part's, and the third part both touch there.
std::string place_evidence(const StructureGraph& ours, const StructureGraph& ref, const std::vector<ContactPlace>& places,
                           double tolerance) {
  std::set<std::pair<std::string, std::string>> truth;
  for (const Contact& c : ref.contacts) truth.insert(std::minmax(ref.parts[c.a].name, ref.parts[c.b].name));
  Box3 box;
  for (const Part& p : ours.parts) box.extend(p.mesh->bounding_box());
  const double tol = tolerance * (box.max() - box.min()).norm();
  std::string out;
  for (const ContactPlace& pl : places) {
    const std::string &a = ours.parts[pl.a].name, &b = ours.parts[pl.b].name;
    out += fmt::format(
        "  place {} : {} {} {} gap {:.2f} depth {:.2f} tol inside {}/{} extent {:.3f} via {} thick {:.4f} {:.4f} {:.4f} rel "
        "{:.3f} reach {:.2f} {:.2f} {:.2f}\n",
        a, b, truth.count(std::minmax(a, b)) ? "true " : "extra", to_string(pl.verdict), pl.gap / tol, pl.depth / tol, pl.inside,
        pl.samples, pl.extent / std::max(pl.smaller, 1e-12), pl.via ? ours.parts[*pl.via].name : "-", pl.thickness_a,
        pl.thickness_b, pl.thickness_via, pl.depth / std::max(1e-12, std::min(pl.thickness_a, pl.thickness_b)), pl.reach_a,
        pl.reach_b, pl.reach_via);
  }
  return out;
}

// Sheet `s` re-parameterised so that its new (u, v) is the old frame's image under `m`'s inverse:
// the same surface, its controls reordered (a swap exchanges the grid sizes).
BSplineSheet reoriented(const BSplineSheet& s, const SheetSymmetry& m) {
  const std::size_t nu = s.count_u(), nv = s.count_v();
  const std::size_t mu = m.swap ? nv : nu, mv = m.swap ? nu : nv;
  std::vector<Vec3> controls(nu * nv);
  for (std::size_t i = 0; i < mu; ++i)
    for (std::size_t j = 0; j < mv; ++j) {
      // New (i, j) is at reference-like (u', v'); old indices from the inverse of the symmetry.
      std::size_t a = m.swap ? j : i, b = m.swap ? i : j;
      if (m.flip_u) a = nu - 1 - a;
      if (m.flip_v) b = nv - 1 - b;
      controls[i * mv + j] = s.control(a, b);
    }
  return BSplineSheet(mu, mv, std::move(controls));
}

// A coordinate on `to` at the point `from` has at `c`.
PartCoord moved_coord(const Part& from, const PartCoord& c, const Part& to) {
  const Vec3 p = from.point(c.u, c.v);
  if (to.is_curve()) return {std::clamp(to.curve().closest_parameter(p), 0.0, 1.0), 0.0};
  const Vec2 uv = to.sheet().closest_parameter(p);
  return {uv.x(), uv.y()};
}

// The ingested graph with the named aspects of the original put in (parts correspond by id: the
// ingested graph keeps the input order). Contact coordinates follow the geometry they sit on.
void adopt_from(StructureGraph& ours, const StructureGraph& ref, const std::set<std::string>& what) {
  const StructureGraph before = ours;
  for (PartId p : ours.parts.ids()) {
    const Part& r = ref.parts[p];
    Part& o = ours.parts[p];
    const bool kind = what.count("kinds") && o.is_curve() != r.is_curve();
    if (kind || (what.count("curves") && r.is_curve() && o.is_curve()) ||
        (what.count("sheets") && !r.is_curve() && !o.is_curve()))
      o.geometry = r.geometry;
    else if (!r.is_curve() && !o.is_curve() && (what.count("sheet-frames") || what.count("sheet-order"))) {
      SheetSymmetry m = closest_symmetry(o, r);
      if (!what.count("sheet-frames")) m.flip_u = m.flip_v = false;
      o.geometry = reoriented(o.sheet(), m);
    }
  }
  if (what.count("contacts")) {
    ours.contacts = ref.contacts;
    for (Contact& c : ours.contacts) {
      for (PartCoord& x : c.coords_a) x = moved_coord(ref.parts[c.a], x, ours.parts[c.a]);
      for (PartCoord& x : c.coords_b) x = moved_coord(ref.parts[c.b], x, ours.parts[c.b]);
    }
  } else {
    for (Contact& c : ours.contacts) {
      for (PartCoord& x : c.coords_a) x = moved_coord(before.parts[c.a], x, ours.parts[c.a]);
      for (PartCoord& x : c.coords_b) x = moved_coord(before.parts[c.b], x, ours.parts[c.b]);
    }
  }
  if (what.count("groups")) ours.groups = ref.groups;
}

// Diagnosis (--reframe-originals): the reference graph's sheets re-parameterised onto the frames of
// the ingested graph's sheets (same surfaces, controls reordered; parts correspond by id), contact
// coordinates following; shows what the originals' (u, v) directions alone are worth to GeoTopo.
void reframe_like(StructureGraph& ref, const StructureGraph& ours) {
  const StructureGraph before = ref;
  for (PartId p : ref.parts.ids()) {
    Part& r = ref.parts[p];
    const Part& o = ours.parts[p];
    if (!r.is_curve() && !o.is_curve()) r.geometry = reoriented(r.sheet(), closest_symmetry(r, o));
  }
  for (Contact& c : ref.contacts) {
    for (PartCoord& x : c.coords_a) x = moved_coord(before.parts[c.a], x, ref.parts[c.a]);
    for (PartCoord& x : c.coords_b) x = moved_coord(before.parts[c.b], x, ref.parts[c.b]);
  }
}

struct ShapeRun {
  storage::LabelledShape ingested;
  IngestAgreement agreement;
  double seconds = 0.0;
  std::size_t fallbacks = 0;
  std::size_t loose = 0;  ///< parts the ingested graph leaves unconnected
};

int run_bench_ingest(const BenchIngestOptions& o, const GlobalOptions& global) {
  IngestOptions options;
  options.use_skeleton = !o.no_skeleton;
  options.groups.drop_translated_pairs = !o.no_translated_pairs;
  options.contacts.tolerance = o.contact_tolerance;
  options.contacts.drop_implied = !o.keep_implied;
  options.sheet.frame = o.sheet_frame == "upright" ? FitSheetOptions::Frame::Upright : FitSheetOptions::Frame::Longest;
  options.sheet.frame_box_slack = o.frame_box_slack;
  options.sheet_outward = o.sheet_outward;
  options.allow_disconnected = true;  // a loose part is counted (issues), not fatal to the run
  ordered_json report;

  // The authors' pair first: it is small and its figures are the headline.
  if (!o.chair_pair.empty()) {
    const fs::path dir = o.chair_pair;
    const StructureGraph source = storage::read_shape(dir / "Source" / "SimpleChair1.xml");
    const StructureGraph target = storage::read_shape(dir / "Target" / "shortChair01.xml");
    const auto t0 = std::chrono::steady_clock::now();
    const IngestResult s = ingest_shape(source.name, storage::read_part_meshes(dir / "Source" / "meshes"), options);
    const IngestResult t = ingest_shape(target.name, storage::read_part_meshes(dir / "Target" / "meshes"), options);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const IngestAgreement as = compare_to_reference(s.graph, source), at = compare_to_reference(t.graph, target);
    const auto truth_names = storage::read_correspondence_txt(dir / "correspondence.txt");
    ordered_json pair;
    pair["seconds"] = seconds;
    pair["source"] = agreement_json(as);
    pair["target"] = agreement_json(at);
    std::string text = fmt::format("authors' chair pair {} ({} + {} parts ingested in {:.3f} s)\n", dir.string(),
                                   s.graph.part_count(), t.graph.part_count(), seconds);
    text += std::string("shape        ") + (kAgreementHead + 13);
    text += agreement_row("source", as) + agreement_row("target", at);
    if (!o.no_geotopo) {
      for (const auto& [label, a, b] :
           {std::tuple{"authors' graphs", &source, &target}, std::tuple{"ingested graphs", &s.graph, &t.graph}}) {
        const GeoTopoResult r = correspond(*a, *b);
        const Correspondence truth = resolve_names(truth_names, *a, *b);
        const PairScore score = score_pairs(r.correspondence.pairs(), ground_truth_pairs(truth));
        pair[label] = {
            {"precision", score.precision}, {"recall", score.recall}, {"predicted", score.predicted}, {"truth", score.truth}};
        text += fmt::format("GeoTopo on the {}: P {:.3f} R {:.3f} ({} of {} correspondence.txt pairs, {} predicted)\n", label,
                            score.precision, score.recall, score.correct, score.truth, score.predicted);
      }
    }
    if (o.details && !global.json)
      for (const auto& [ours, ref, places] :
           {std::tuple{&s.graph, &source, &s.contact_places}, std::tuple{&t.graph, &target, &t.contact_places}}) {
        PartLabels names;
        for (const Part& p : ref->parts) names.push_back(p.name);
        text +=
            ref->name + "\n" + differences(*ours, *ref, names) + place_evidence(*ours, *ref, *places, options.contacts.tolerance);
      }
    report["chair_pair"] = pair;
    if (!global.json) std::cout << text << "\n";
  }

  // The labelled collection: read, or generated in memory with its meshes.
  std::vector<storage::LabelledShape> originals;
  if (!o.collection.empty()) {
    originals = storage::read_labelled_collection(o.collection);
  } else {
    CollectionSpec spec;
    if (o.category != "all") {
      const auto c = parse_category(o.category);
      if (!c) throw InvalidInput("--category: '" + o.category + "' is not chair, table, bed, velocipede, airplane or all");
      spec.categories = {*c};
    }
    spec.count = o.count;
    spec.seed = o.seed;
    spec.shape.random_turns = !o.no_turns;
    for (CollectionShape& s : generate_collection(spec))
      originals.push_back(
          {to_string(s.category), fs::path(s.name + ".xml"), std::move(s.shape.graph), std::move(s.shape.labels)});
  }
  if (originals.empty()) throw FormatError("bench ingest: no shapes");

  std::vector<ShapeRun> runs(originals.size());
  scheduler::ProgressReporter progress(originals.size(), 0,
                                       {.is_tty = scheduler::ProgressReporter::stderr_is_tty(), .quiet = global.json});
  for (std::size_t i = 0; i < originals.size(); ++i) {  // one thread: the per-shape time is a one-core figure
    const StructureGraph& g = originals[i].graph;
    const std::vector<PartMesh> parts = meshes_of(g);
    const auto start = std::chrono::steady_clock::now();
    IngestResult r = ingest_shape(g.name, parts, options);
    runs[i].seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    for (const PartReport& p : r.parts) runs[i].fallbacks += p.path == PathMethod::PrincipalAxis ? 1 : 0;
    runs[i].loose = r.issues.size();
    if (!o.adopt.empty()) adopt_from(r.graph, g, std::set<std::string>(o.adopt.begin(), o.adopt.end()));
    runs[i].agreement = compare_to_reference(r.graph, g);
    if (o.details && !global.json) {
      const std::string d = differences(r.graph, g, originals[i].labels);
      if (!d.empty()) std::cout << g.name << " (" << originals[i].category << ")\n" << d;
      std::cout << place_evidence(r.graph, g, r.contact_places, options.contacts.tolerance);
    }
    runs[i].ingested = {originals[i].category, originals[i].file, std::move(r.graph), {}};
    runs[i].ingested.labels = labels_by_name(runs[i].ingested.graph, g, originals[i].labels);
    if (o.reframe_originals) reframe_like(originals[i].graph, runs[i].ingested.graph);
    progress.update(i + 1);
  }
  progress.finish();

  // Per category: agreement pooled over shapes, times.
  std::vector<std::string> categories;
  std::map<std::string, IngestAgreement> pooled;
  std::map<std::string, std::vector<double>> shape_ms, part_ms;
  std::map<std::string, std::size_t> parts_of, fallbacks_of, loose_of;
  IngestAgreement all;
  std::vector<double> all_shape_ms, all_part_ms, twelve_ms;
  for (const ShapeRun& r : runs) {
    const std::string& c = r.ingested.category;
    if (!pooled.count(c)) categories.push_back(c);
    pooled[c].add(r.agreement);
    all.add(r.agreement);
    const double ms = 1000.0 * r.seconds;
    const std::size_t n = r.ingested.graph.part_count();
    shape_ms[c].push_back(ms);
    part_ms[c].push_back(ms / static_cast<double>(n));
    parts_of[c] += n;
    fallbacks_of[c] += r.fallbacks;
    loose_of[c] += r.loose;
    all_shape_ms.push_back(ms);
    all_part_ms.push_back(ms / static_cast<double>(n));
    if (n >= 10 && n <= 14) twelve_ms.push_back(ms);
  }

  std::string text =
      fmt::format("{} shapes ingested from their part meshes alone; agreement with their own graphs\n", runs.size());
  text += kAgreementHead;
  ordered_json cats = ordered_json::array();
  for (const std::string& c : categories) {
    text += agreement_row(c, pooled[c]);
    ordered_json row = agreement_json(pooled[c]);
    row["category"] = c;
    row["shape_ms_median"] = scheduler::percentile(shape_ms[c], 50);
    row["shape_ms_p90"] = scheduler::percentile(shape_ms[c], 90);
    row["part_ms_median"] = scheduler::percentile(part_ms[c], 50);
    row["parts"] = parts_of[c];
    row["principal_axis_fallbacks"] = fallbacks_of[c];
    row["loose_parts"] = loose_of[c];
    cats.push_back(row);
  }
  text += agreement_row("all", all);
  text += "\ntime on one thread      shape median   shape p90   part median   fallback paths  loose parts\n";
  for (const std::string& c : categories)
    text += fmt::format("{:<22} {:>10.1f} ms {:>8.1f} ms {:>10.2f} ms {:>8}/{:<6} {:>6}\n", c,
                        scheduler::percentile(shape_ms[c], 50), scheduler::percentile(shape_ms[c], 90),
                        scheduler::percentile(part_ms[c], 50), fallbacks_of[c], parts_of[c], loose_of[c]);
  text += fmt::format("{:<22} {:>10.1f} ms {:>8.1f} ms {:>10.2f} ms\n", "all", scheduler::percentile(all_shape_ms, 50),
                      scheduler::percentile(all_shape_ms, 90), scheduler::percentile(all_part_ms, 50));
  text += fmt::format("10-14 part shapes: {} of them, median {:.1f} ms, max {:.1f} ms\n", twelve_ms.size(),
                      scheduler::percentile(twelve_ms, 50), scheduler::percentile(twelve_ms, 100));
  report["categories"] = cats;
  report["all"] = agreement_json(all);
  report["shape_ms_median"] = scheduler::percentile(all_shape_ms, 50);
  report["part_ms_median"] = scheduler::percentile(all_part_ms, 50);
  report["twelve_part_ms_median"] = scheduler::percentile(twelve_ms, 50);
  report["twelve_part_ms_max"] = scheduler::percentile(twelve_ms, 100);

  if (!o.no_geotopo) {
    std::vector<storage::LabelledShape> ingested;
    for (ShapeRun& r : runs) ingested.push_back(r.ingested);
    const auto tasks = pairs_within_categories(originals);
    spdlog::info("bench ingest: GeoTopo on {} ordered pairs, original and ingested graphs", tasks.size());
    const workers::CorrespondenceParameters parameters;
    ordered_json geo = ordered_json::array();
    EvaluationTable tables[2];
    std::vector<ScoredPair> per_pair[2];
    for (int k = 0; k < 2; ++k) {
      const auto& shapes = k == 0 ? originals : ingested;
      const auto records = run_tasks(shapes, tasks, parameters, o.threads);
      std::vector<ScoredPair> scored;
      for (std::size_t t = 0; t < tasks.size(); ++t) {
        const auto& s = shapes[tasks[t].source.index()];
        const auto& d = shapes[tasks[t].target.index()];
        if (!records[t].ok) spdlog::warn("{}", records[t].error);
        scored.push_back(
            score(s, d, records[t].ok ? records[t].correspondence.pairs() : std::vector<PartPair>{}, !records[t].ok));
      }
      per_pair[k] = scored;
      tables[k] = tabulate(scored);
    }
    if (o.details) {  // the shapes whose pairs lose most: mean fine P / R loss over the pairs each is in
      std::vector<std::array<double, 3>> loss(originals.size(), {0.0, 0.0, 0.0});
      for (std::size_t t = 0; t < tasks.size(); ++t) {
        const auto& a = per_pair[0][t].evaluation.fine;
        const auto& b = per_pair[1][t].evaluation.fine;
        for (const std::size_t s : {tasks[t].source.index(), tasks[t].target.index()}) {
          loss[s][0] += a.precision - b.precision;
          loss[s][1] += a.recall - b.recall;
          loss[s][2] += 1.0;
        }
      }
      std::vector<std::size_t> order(originals.size());
      std::iota(order.begin(), order.end(), 0);
      std::stable_sort(order.begin(), order.end(),
                       [&](std::size_t x, std::size_t y) { return loss[x][0] + loss[x][1] > loss[y][0] + loss[y][1]; });
      text += "\nshapes by mean fine P + R loss over their pairs\n";
      for (std::size_t k = 0; k < std::min<std::size_t>(order.size(), 12); ++k) {
        const auto& l = loss[order[k]];
        std::set<std::string> kinds(originals[order[k]].labels.begin(), originals[order[k]].labels.end());
        if (l[2] > 0.0)
          text += fmt::format("  {:<16} {:<11} loss P {:>6.3f} R {:>6.3f}  {}\n", originals[order[k]].graph.name,
                              originals[order[k]].category, l[0] / l[2], l[1] / l[2], fmt::join(kinds, " "));
      }
    }
    text += "\nGeoTopo P / R over ordered pairs within each category: original graphs vs ingested\n";
    text +=
        "category      pairs  orig fine P  fine R  ingest fine P  fine R  loss P   loss R  | orig coarse P R  ingest coarse P "
        "R\n";
    const auto row = [&](const CategoryScore& a, const CategoryScore& b) {
      text += fmt::format(
          "{:<12} {:>6}  {:>11.3f} {:>7.3f} {:>14.3f} {:>7.3f} {:>7.3f} {:>7.3f}  | {:>7.3f} {:>6.3f} {:>10.3f} {:>6.3f}\n",
          a.category, a.pairs, a.fine.precision, a.fine.recall, b.fine.precision, b.fine.recall,
          a.fine.precision - b.fine.precision, a.fine.recall - b.fine.recall, a.coarse.precision, a.coarse.recall,
          b.coarse.precision, b.coarse.recall);
      geo.push_back(
          {{"category", a.category},
           {"pairs", a.pairs},
           {"original", {{"fine", {a.fine.precision, a.fine.recall}}, {"coarse", {a.coarse.precision, a.coarse.recall}}}},
           {"ingested", {{"fine", {b.fine.precision, b.fine.recall}}, {"coarse", {b.coarse.precision, b.coarse.recall}}}},
           {"failed", b.failed}});
    };
    for (std::size_t c = 0; c < tables[0].categories.size(); ++c) row(tables[0].categories[c], tables[1].categories[c]);
    row(tables[0].mean, tables[1].mean);
    report["geotopo"] = geo;
  }
  if (global.json)
    std::cout << report.dump() << "\n";
  else
    std::cout << text;
  return kExitOk;
}

}  // namespace

void add_bench_ingest_command(CLI::App& bench, const GlobalOptions& global, CommandAction& action) {
  auto o = std::make_shared<BenchIngestOptions>();
  CLI::App* cmd =
      bench.add_subcommand("ingest", "Ingest shapes from their part meshes; agreement with their graphs, time, GeoTopo P/R loss");
  cmd->add_option("--collection", o->collection, "A labelled collection (topomorph generate); default: generate one in memory");
  cmd->add_option("--category", o->category, "Generated categories: chair, table, bed, velocipede, airplane or all")
      ->capture_default_str();
  cmd->add_option("--count", o->count, "Generated shapes per category")->capture_default_str()->check(CLI::Range(1, 1000));
  cmd->add_option("--seed", o->seed, "Generator seed")->capture_default_str();
  cmd->add_flag("--no-turns", o->no_turns, "Generated shapes without the random 180° turns about z");
  cmd->add_option("--threads", o->threads, "Threads for the GeoTopo runs (ingestion is timed on one)")->check(thread_count());
  cmd->add_flag("--no-geotopo", o->no_geotopo, "Skip the GeoTopo P/R comparison");
  cmd->add_flag("--no-skeleton", o->no_skeleton, "Principal-axis paths only (no mean-curvature-flow skeleton)");
  cmd->add_option("--contact-tolerance", o->contact_tolerance, "Parts touch within this fraction of the shape's diagonal")
      ->capture_default_str()
      ->check(finite_in(0.0, 0.2));
  cmd->add_option("--sheet-frame", o->sheet_frame,
                  "Ablation: sheet u along the longer axis (longest) or upright (v climbs, u closest to x)")
      ->capture_default_str()
      ->check(CLI::IsMember({"upright", "longest"}));
  cmd->add_option("--frame-box-slack", o->frame_box_slack,
                  "Ablation: smallest-box sheet frame when the principal box is this factor larger (0 = principal always)")
      ->capture_default_str()
      ->check(finite_in(0.0, 10.0));
  cmd->add_option(
         "--sheet-outward", o->sheet_outward,
         "Ablation: sheet axes point away from the shape's centre beyond this fraction of the diagonal (0 = world signs)")
      ->capture_default_str()
      ->check(finite_in(0.0, 1.0));
  cmd->add_option("--adopt", o->adopt,
                  "Diagnosis: the ingested graphs take these from the originals (kinds, curves, sheets, contacts, groups; "
                  "sheet-frames: our sheets' geometry in the originals' (u, v) frames; sheet-order: only their u/v order)")
      ->check(CLI::IsMember({"kinds", "curves", "sheets", "contacts", "groups", "sheet-frames", "sheet-order"}));
  cmd->add_flag("--keep-translated-pairs", o->no_translated_pairs,
                "Ablation: keep mirror pairs off the mirror plane whose members mirror onto themselves (equal wheels in a row)");
  cmd->add_flag("--keep-implied-contacts", o->keep_implied,
                "Ablation: keep near misses of two curves at a joint lying inside a third part they both touch");
  cmd->add_flag("--reframe-originals", o->reframe_originals,
                "Diagnosis: re-parameterise the original graphs' sheets onto the ingested sheets' (u, v) frames");
  cmd->add_flag("--details", o->details, "Print, per shape, the kinds, contacts and groups that differ from its graph");
  cmd->add_option("--chair-pair", o->chair_pair,
                  "Also measure the authors' CB1_CB2 folder (its meshes, XML and correspondence.txt)");
  cmd->footer(examples({"topomorph bench ingest --chair-pair ../shared/data/topoblend-CB1_CB2",
                        "topomorph bench ingest --count 15 --seed 7 --threads 2",
                        "topomorph bench ingest --collection bench/ --no-geotopo"}));
  cmd->callback([o, &global, &action] { action = [o, &global] { return run_bench_ingest(*o, global); }; });
}

}  // namespace topomorph::engine
