// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a benchmark collection — N seeded shapes per category, named chair_000, chair_001, ...
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/synthetic/generated_shape.h"

namespace topomorph {

enum class Category { Chair, Table, Bed, Velocipede, Airplane };

/// Every category, in the canonical order collections use.
inline constexpr std::array<Category, 5> kAllCategories{Category::Chair, Category::Table, Category::Bed, Category::Velocipede,
                                                        Category::Airplane};

/// "chair", "table", "bed", "velocipede", "airplane".
[[nodiscard]] const char* to_string(Category category);
/// The category of a name as to_string() spells it; nullopt otherwise.
[[nodiscard]] std::optional<Category> parse_category(std::string_view name);

/// Runs the category's generator (see generators.h).
[[nodiscard]] GeneratedShape generate_shape(Category category, const ShapeOptions& options, std::uint64_t seed);

/// What to generate. Shape i of a category depends only on (seed, category, i, exact): asking for
/// more shapes or other categories never changes it.
struct CollectionSpec {
  std::vector<Category> categories{kAllCategories.begin(), kAllCategories.end()};
  std::size_t count = 15;  ///< shapes per category
  std::uint64_t seed = 2026;
  ShapeOptions shape;  ///< exact, noise, random_turns
};

/// The seed of shape `index` of `category`: task_seed(task_seed(seed, stable_hash(name)), index).
[[nodiscard]] std::uint64_t shape_seed(std::uint64_t seed, Category category, std::size_t index);

/// The name of shape `index` of `category`: "chair_000" (three digits, more when needed).
[[nodiscard]] std::string shape_name(Category category, std::size_t index);

struct CollectionShape {
  Category category = Category::Chair;
  std::size_t index = 0;
  std::string name;  ///< also graph.name
  GeneratedShape shape;
};

/// Every shape of the spec, category by category in spec order, index ascending. Deterministic.
/// \throw InvalidInput when the spec has no categories or a repeated one.
[[nodiscard]] std::vector<CollectionShape> generate_collection(const CollectionSpec& spec);

/// Per-category figures of a collection (what `topomorph generate` prints).
struct CategorySummary {
  Category category = Category::Chair;
  std::size_t shapes = 0;
  std::size_t parts_min = 0, parts_median = 0, parts_max = 0;
  std::size_t contacts = 0;                                                        ///< total over the category's shapes
  std::size_t reflection_groups = 0, rotation_groups = 0, translation_groups = 0;  ///< totals
  std::size_t turned = 0;                                                          ///< shapes given the random 180° turn
};

/// One summary per category present, in order of first appearance. The median of an even count is
/// the lower middle value.
[[nodiscard]] std::vector<CategorySummary> summarize_collection(const std::vector<CollectionShape>& shapes);

}  // namespace topomorph
