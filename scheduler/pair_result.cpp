// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a worker's correspondence record in the result store's terms.
#include "scheduler/pair_result.h"

namespace topomorph::scheduler {

storage::PairResult to_pair_result(const workers::CorrespondenceRecord& record) {
  using storage::schema::MatchKind;
  storage::PairResult r;
  r.source = record.source.value;
  r.target = record.target.value;
  r.ok = record.ok;
  r.error = record.error;
  r.seconds = record.seconds;
  if (!record.ok) return r;  // a failed pair keeps NaN energies and no correspondence
  r.reversed = record.reversed;
  r.energy = record.energy;
  r.energy_forward = record.energy_forward;
  r.energy_backward = record.energy_backward;
  r.deformation = record.terms.deformation;
  r.connectivity = record.terms.connectivity;
  r.split = record.terms.split;
  const auto& matches = record.correspondence.matches;
  for (std::size_t m = 0; m < matches.size(); ++m) {
    const PartMatch& match = matches[m];
    const std::size_t k = match.source.size(), t = match.target.size();
    const MatchKind kind = (k == 0 || t == 0)   ? MatchKind::ToNothing
                           : (k == 1 && t == 1) ? MatchKind::OneToOne
                           : k == 1             ? MatchKind::Split
                           : t == 1             ? MatchKind::Merge
                                                : MatchKind::ManyToMany;
    const std::vector<PartId> none{PartId()};  // PartId() is invalid: kNoPart on disk
    for (const PartId& s : k == 0 ? none : match.source)
      for (const PartId& p : t == 0 ? none : match.target)
        r.part_pairs.push_back({static_cast<std::uint32_t>(m), s.is_valid() ? s.value : storage::schema::kNoPart,
                                p.is_valid() ? p.value : storage::schema::kNoPart, static_cast<std::uint8_t>(kind)});
  }
  for (const PartId& p : record.unmatched_source) r.unmatched.push_back({0, p.value});
  for (const PartId& p : record.unmatched_target) r.unmatched.push_back({1, p.value});
  return r;
}

}  // namespace topomorph::scheduler
