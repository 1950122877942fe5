// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: typed ids and the containers indexed by them.
#pragma once

#include <compare>
#include <cstdint>
#include <limits>
#include <vector>

namespace topomorph {

/// A small typed index: ids of different kinds (a part of the source, a group) cannot be mixed.
/// `Value` is 32-bit for elements of one shape or collection, 64-bit for units of distributed work.
template <typename Tag, typename Value = std::uint32_t>
struct StrongId {
  using value_type = Value;
  static constexpr Value kInvalid = std::numeric_limits<Value>::max();
  Value value = kInvalid;

  constexpr StrongId() = default;
  constexpr explicit StrongId(std::uint32_t v) : value(v) {}
  constexpr explicit StrongId(std::uint64_t v) : value(static_cast<Value>(v)) {}
  constexpr explicit StrongId(int v) : value(static_cast<Value>(v)) {}

  [[nodiscard]] constexpr bool is_valid() const { return value != kInvalid; }
  [[nodiscard]] constexpr std::size_t index() const { return static_cast<std::size_t>(value); }
  constexpr auto operator<=>(const StrongId&) const = default;
};

using PartId = StrongId<struct PartTag>;
using ContactId = StrongId<struct ContactTag>;
using GroupId = StrongId<struct GroupTag>;
using ShapeId = StrongId<struct ShapeTag>;
/// A unit of distributed work (an all-pairs pair, a blend path of a pair): 64-bit, since
/// pairs × paths of a 10⁴-shape collection exceed 2³².
using TaskId = StrongId<struct TaskTag, std::uint64_t>;
using ShardId = StrongId<struct ShardTag, std::uint64_t>;

/// A vector indexed only by its own id type (pmp's property arrays, geometry-central's containers).
template <typename Id, typename T>
class IdVector {
 public:
  using value_type = T;
  IdVector() = default;
  explicit IdVector(std::size_t n, const T& value = T{}) : items_(n, value) {}

  [[nodiscard]] T& operator[](Id id) { return items_[id.index()]; }
  [[nodiscard]] const T& operator[](Id id) const { return items_[id.index()]; }
  [[nodiscard]] std::size_t size() const { return items_.size(); }
  [[nodiscard]] bool empty() const { return items_.empty(); }
  [[nodiscard]] bool contains(Id id) const { return id.is_valid() && id.index() < items_.size(); }

  Id push_back(T value) {
    items_.push_back(std::move(value));
    return Id(items_.size() - 1);
  }
  void resize(std::size_t n, const T& value = T{}) { items_.resize(n, value); }
  void clear() { items_.clear(); }

  [[nodiscard]] auto begin() { return items_.begin(); }
  [[nodiscard]] auto end() { return items_.end(); }
  [[nodiscard]] auto begin() const { return items_.begin(); }
  [[nodiscard]] auto end() const { return items_.end(); }

  /// All ids in order 0..size-1.
  [[nodiscard]] std::vector<Id> ids() const {
    std::vector<Id> out;
    out.reserve(items_.size());
    for (std::size_t i = 0; i < items_.size(); ++i) out.emplace_back(i);
    return out;
  }
  [[nodiscard]] const std::vector<T>& raw() const { return items_; }

  bool operator==(const IdVector&) const = default;

 private:
  std::vector<T> items_;
};

}  // namespace topomorph
