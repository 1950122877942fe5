// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a benchmark collection.
#include "core/synthetic/collection.h"

#include <algorithm>
#include <cstdio>

#include "core/common/errors.h"
#include "core/common/rng.h"
#include "core/synthetic/generators.h"

namespace topomorph {

const char* to_string(Category category) {
  switch (category) {
    case Category::Chair:
      return "chair";
    case Category::Table:
      return "table";
    case Category::Bed:
      return "bed";
    case Category::Velocipede:
      return "velocipede";
    case Category::Airplane:
      return "airplane";
  }
  return "unknown";
}

std::optional<Category> parse_category(std::string_view name) {
  for (Category c : kAllCategories)
    if (name == to_string(c)) return c;
  return std::nullopt;
}

GeneratedShape generate_shape(Category category, const ShapeOptions& options, std::uint64_t seed) {
  switch (category) {
    case Category::Chair:
      return generate_chair(options, seed);
    case Category::Table:
      return generate_table(options, seed);
    case Category::Bed:
      return generate_bed(options, seed);
    case Category::Velocipede:
      return generate_velocipede(options, seed);
    case Category::Airplane:
      return generate_airplane(options, seed);
  }
  throw InvalidInput("generate_shape: unknown category");
}

std::uint64_t shape_seed(std::uint64_t seed, Category category, std::size_t index) {
  return task_seed(task_seed(seed, stable_hash(to_string(category))), index);
}

std::string shape_name(Category category, std::size_t index) {
  char digits[32];
  std::snprintf(digits, sizeof digits, "%03zu", index);
  return std::string(to_string(category)) + "_" + digits;
}

std::vector<CollectionShape> generate_collection(const CollectionSpec& spec) {
  TOPOMORPH_CHECK(!spec.categories.empty(), "generate_collection: no categories");
  for (std::size_t i = 0; i < spec.categories.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      TOPOMORPH_CHECK(spec.categories[i] != spec.categories[j],
                      std::string("generate_collection: category '") + to_string(spec.categories[i]) + "' is listed twice");
  std::vector<CollectionShape> out;
  out.reserve(spec.categories.size() * spec.count);
  for (Category c : spec.categories)
    for (std::size_t i = 0; i < spec.count; ++i) {
      CollectionShape s{.category = c,
                        .index = i,
                        .name = shape_name(c, i),
                        .shape = generate_shape(c, spec.shape, shape_seed(spec.seed, c, i))};
      s.shape.graph.name = s.name;
      out.push_back(std::move(s));
    }
  return out;
}

std::vector<CategorySummary> summarize_collection(const std::vector<CollectionShape>& shapes) {
  std::vector<CategorySummary> out;
  std::vector<std::vector<std::size_t>> parts;
  for (const CollectionShape& s : shapes) {
    auto it = std::find_if(out.begin(), out.end(), [&](const CategorySummary& c) { return c.category == s.category; });
    if (it == out.end()) {
      out.push_back({.category = s.category});
      parts.emplace_back();
      it = out.end() - 1;
    }
    CategorySummary& c = *it;
    const StructureGraph& g = s.shape.graph;
    ++c.shapes;
    parts[static_cast<std::size_t>(it - out.begin())].push_back(g.part_count());
    c.contacts += g.contacts.size();
    for (const SymmetryGroup& group : g.groups) {
      if (group.kind == SymmetryKind::Reflection) ++c.reflection_groups;
      if (group.kind == SymmetryKind::Rotation) ++c.rotation_groups;
      if (group.kind == SymmetryKind::Translation) ++c.translation_groups;
    }
    if (s.shape.turned) ++c.turned;
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    std::vector<std::size_t>& p = parts[i];
    std::sort(p.begin(), p.end());
    out[i].parts_min = p.front();
    out[i].parts_max = p.back();
    out[i].parts_median = p[(p.size() - 1) / 2];
  }
  return out;
}

}  // namespace topomorph
