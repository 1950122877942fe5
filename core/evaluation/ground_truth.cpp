// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: ground-truth part pairs.
#include "core/evaluation/ground_truth.h"

#include <algorithm>

namespace topomorph {
namespace {

using Components = std::vector<std::string_view>;

/// Number of leading components two labels share.
std::size_t common_prefix(const Components& a, const Components& b) {
  std::size_t n = 0;
  while (n < a.size() && n < b.size() && a[n] == b[n]) ++n;
  return n;
}

IdVector<PartId, Components> split_all(const PartLabels& labels, LabelLevel level) {
  IdVector<PartId, Components> out(labels.size());
  for (PartId p : labels.ids()) {
    out[p] = label_components(labels[p]);
    if (level == LabelLevel::Coarse) out[p].resize(1);  // the first component only
  }
  return out;
}

}  // namespace

const char* to_string(LabelLevel level) { return level == LabelLevel::Fine ? "fine" : "coarse"; }

std::vector<std::string_view> label_components(std::string_view label) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t dot = label.find('.', start);
    out.push_back(label.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start));
    if (dot == std::string_view::npos) return out;
    start = dot + 1;
  }
}

std::vector<PartPair> ground_truth_pairs(const PartLabels& source, const PartLabels& target, LabelLevel level) {
  const auto s = split_all(source, level);
  const auto t = split_all(target, level);
  // prefix[i][j]: shared leading components of source part i and target part j. A part's
  // partners are the parts of the other shape that reach its best (longest) shared prefix: being
  // "under the longest prefix the other shape has" is exactly sharing that many components.
  std::vector<std::vector<std::size_t>> prefix(s.size(), std::vector<std::size_t>(t.size(), 0));
  std::vector<std::size_t> best_s(s.size(), 0), best_t(t.size(), 0);
  for (PartId i : s.ids())
    for (PartId j : t.ids()) {
      const std::size_t n = common_prefix(s[i], t[j]);
      prefix[i.index()][j.index()] = n;
      best_s[i.index()] = std::max(best_s[i.index()], n);
      best_t[j.index()] = std::max(best_t[j.index()], n);
    }
  std::vector<PartPair> out;
  for (PartId i : s.ids())
    for (PartId j : t.ids()) {
      const std::size_t n = prefix[i.index()][j.index()];
      if (n > 0 && (n == best_s[i.index()] || n == best_t[j.index()])) out.emplace_back(i, j);
    }
  return out;  // generated in ascending (source, target) order, each pair once
}

std::vector<PartPair> ground_truth_pairs(const Correspondence& reference) { return reference.pairs(); }

}  // namespace topomorph
