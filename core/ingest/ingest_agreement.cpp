// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: agreement of an ingested graph with a reference.
#include "core/ingest/ingest_agreement.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <utility>

namespace topomorph {
namespace {

std::vector<Vec3> dense_samples(const Part& part) { return part.is_curve() ? part.sample(64) : part.sample(16); }

double mean_nearest(const std::vector<Vec3>& from, const std::vector<Vec3>& to) {
  double sum = 0.0;
  for (const Vec3& p : from) {
    double best = std::numeric_limits<double>::infinity();
    for (const Vec3& q : to) best = std::min(best, (p - q).squaredNorm());
    sum += std::sqrt(best);
  }
  return sum / static_cast<double>(from.size());
}

std::set<std::pair<std::string, std::string>> contact_pairs(const StructureGraph& g) {
  std::set<std::pair<std::string, std::string>> out;
  for (const Contact& c : g.contacts) out.insert(std::minmax(g.parts[c.a].name, g.parts[c.b].name));
  return out;
}

std::vector<std::pair<std::set<std::string>, SymmetryKind>> group_sets(const StructureGraph& g) {
  std::vector<std::pair<std::set<std::string>, SymmetryKind>> out;
  for (const SymmetryGroup& grp : g.groups) {
    std::set<std::string> names;
    for (PartId p : grp.members) names.insert(g.parts[p].name);
    out.emplace_back(std::move(names), grp.kind);
  }
  return out;
}

double rate(std::size_t num, std::size_t den) { return den == 0 ? 1.0 : static_cast<double>(num) / static_cast<double>(den); }

}  // namespace

void IngestAgreement::add(const IngestAgreement& o) {
  parts += o.parts;
  missing += o.missing;
  curves += o.curves;
  sheets += o.sheets;
  curves_agree += o.curves_agree;
  sheets_agree += o.sheets_agree;
  contacts_predicted += o.contacts_predicted;
  contacts_truth += o.contacts_truth;
  contacts_correct += o.contacts_correct;
  groups_predicted += o.groups_predicted;
  groups_truth += o.groups_truth;
  groups_found += o.groups_found;
  groups_same_kind += o.groups_same_kind;
  curve_distance += o.curve_distance;
  sheet_distance += o.sheet_distance;
}

double IngestAgreement::kind_rate() const { return rate(curves_agree + sheets_agree, parts); }
double IngestAgreement::contact_precision() const { return rate(contacts_correct, contacts_predicted); }
double IngestAgreement::contact_recall() const { return rate(contacts_correct, contacts_truth); }
double IngestAgreement::group_precision() const { return rate(groups_found, groups_predicted); }
double IngestAgreement::group_recall() const { return rate(groups_found, groups_truth); }
double IngestAgreement::mean_curve_distance() const { return curves == 0 ? 0.0 : curve_distance / static_cast<double>(curves); }
double IngestAgreement::mean_sheet_distance() const { return sheets == 0 ? 0.0 : sheet_distance / static_cast<double>(sheets); }

IngestAgreement compare_to_reference(const StructureGraph& ingested, const StructureGraph& reference) {
  IngestAgreement a;
  const Box3 box = reference.bounding_box();
  const double diagonal = box.isEmpty() ? 1.0 : std::max((box.max() - box.min()).norm(), 1e-12);
  for (const Part& ref : reference.parts) {
    const auto id = ingested.find_part(ref.name);
    if (!id) {
      ++a.missing;
      continue;
    }
    const Part& ours = ingested.parts[*id];
    ++a.parts;
    const std::vector<Vec3> x = dense_samples(ours), y = dense_samples(ref);
    const double d = 0.5 * (mean_nearest(x, y) + mean_nearest(y, x)) / diagonal;
    if (ref.is_curve()) {
      ++a.curves;
      a.curves_agree += ours.is_curve() ? 1 : 0;
      a.curve_distance += d;
    } else {
      ++a.sheets;
      a.sheets_agree += ours.is_curve() ? 0 : 1;
      a.sheet_distance += d;
    }
  }
  const auto ours_c = contact_pairs(ingested), ref_c = contact_pairs(reference);
  a.contacts_predicted = ours_c.size();
  a.contacts_truth = ref_c.size();
  for (const auto& c : ours_c) a.contacts_correct += ref_c.count(c);
  const auto ours_g = group_sets(ingested), ref_g = group_sets(reference);
  a.groups_predicted = ours_g.size();
  a.groups_truth = ref_g.size();
  for (const auto& [members, kind] : ours_g)
    for (const auto& [ref_members, ref_kind] : ref_g)
      if (members == ref_members) {
        ++a.groups_found;
        a.groups_same_kind += kind == ref_kind ? 1 : 0;
      }
  return a;
}

}  // namespace topomorph
