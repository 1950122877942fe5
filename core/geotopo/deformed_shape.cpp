// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the source shape as a search state deforms it.
#include "core/geotopo/deformed_shape.h"

#include <algorithm>

namespace topomorph {

DeformedShape::DeformedShape(const ShapeSamples& shape) {
  const std::size_t n = shape.part_count();
  instances_.resize(n);
  controls_.resize(shape.total_controls());
  samples_.resize(shape.total_samples());
  fixed_.resize(n, 0);
  moved_.resize(n, 0);
  group_target_.resize(shape.groups().size());
  for (PartId p : shape.graph().parts.ids()) {
    PartInstance& inst = instances_[p.index()];
    inst.part = p;
    inst.control_offset = shape.control_offset(p);
    inst.sample_offset = shape.sample_offset(p);
    const auto& c = shape.graph().parts[p].controls();
    std::copy(c.begin(), c.end(), controls_.begin() + inst.control_offset);
    const auto s = shape.original_samples(p);
    std::copy(s.begin(), s.end(), samples_.begin() + inst.sample_offset);
  }
  rod_similarity.resize(shape.contacts().size());
  shortest.resize(shape.contacts().size());
  for (ContactId c : shape.contacts().ids()) {
    const ContactRods& r = shape.contacts()[c];
    // Undeformed: every rod keeps its direction (zero-length rods count as kept, see energy.cpp).
    rod_similarity[c] = static_cast<double>(r.n_a) * static_cast<double>(r.n_b);
    shortest[c] = r.shortest;
  }
}

std::uint32_t DeformedShape::copies(PartId p) const {
  std::uint32_t n = 0;
  for (std::uint32_t i = static_cast<std::uint32_t>(p.index()); i != PartInstance::kNone; i = instances_[i].next) ++n;
  return n;
}

std::uint32_t DeformedShape::add_instance(const ShapeSamples& shape, PartId p) {
  std::uint32_t last = static_cast<std::uint32_t>(p.index());
  while (instances_[last].next != PartInstance::kNone) last = instances_[last].next;
  PartInstance inst;
  inst.part = p;
  inst.control_offset = static_cast<std::uint32_t>(controls_.size());
  inst.sample_offset = static_cast<std::uint32_t>(samples_.size());
  const std::size_t nc = shape.control_count(p), ns = shape.sample_count(p);
  const PartInstance& primary = instances_[p.index()];
  // Copy through indices: the insert may reallocate.
  const std::size_t pc = primary.control_offset, ps = primary.sample_offset;
  controls_.resize(controls_.size() + nc);
  samples_.resize(samples_.size() + ns);
  std::copy_n(controls_.begin() + static_cast<std::ptrdiff_t>(pc), nc, controls_.begin() + inst.control_offset);
  std::copy_n(samples_.begin() + static_cast<std::ptrdiff_t>(ps), ns, samples_.begin() + inst.sample_offset);
  const auto index = static_cast<std::uint32_t>(instances_.size());
  instances_.push_back(inst);
  instances_[last].next = index;
  moved_[p] = 1;
  return index;
}

std::size_t DeformedShape::assigned_groups() const {
  return static_cast<std::size_t>(
      std::count_if(group_target_.begin(), group_target_.end(), [](SearchGroupId g) { return g.is_valid(); }));
}

}  // namespace topomorph
