// SPDX-License-Identifier: GPL-3.0-or-later
// Ground-truth rules of core/evaluation/ground_truth.h on hand-built label sets.
#include "core/evaluation/ground_truth.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

namespace topomorph {
namespace {

PartLabels labels(std::initializer_list<const char*> items) {
  PartLabels out;
  for (const char* l : items) out.push_back(l);
  return out;
}

std::vector<PartPair> pairs(std::initializer_list<std::pair<int, int>> items) {
  std::vector<PartPair> out;
  for (auto [s, t] : items) out.emplace_back(PartId(s), PartId(t));
  std::sort(out.begin(), out.end());
  return out;
}

/// Target parts paired with one source part.
std::vector<int> partners_of_source(const std::vector<PartPair>& gt, int s) {
  std::vector<int> out;
  for (auto [a, b] : gt)
    if (a == PartId(s)) out.push_back(static_cast<int>(b.value));
  return out;
}

TEST(GroundTruth, LabelComponents) {
  EXPECT_EQ(label_components("leg.front.left"), (std::vector<std::string_view>{"leg", "front", "left"}));
  EXPECT_EQ(label_components("seat"), (std::vector<std::string_view>{"seat"}));
  EXPECT_EQ(label_components(""), (std::vector<std::string_view>{""}));
}

TEST(GroundTruth, FourLeggedChairsMatchLegForLeg) {
  const auto a = labels({"seat", "leg.front.left", "leg.front.right", "leg.back.left", "leg.back.right", "back"});
  const auto b = labels({"back", "leg.back.right", "leg.back.left", "leg.front.right", "leg.front.left", "seat"});
  EXPECT_EQ(ground_truth_pairs(a, b, LabelLevel::Fine), pairs({{0, 5}, {1, 4}, {2, 3}, {3, 2}, {4, 1}, {5, 0}}));
  // Coarse: every leg with every leg.
  const auto coarse = ground_truth_pairs(a, b, LabelLevel::Coarse);
  EXPECT_EQ(coarse.size(), 2u + 16u);
  EXPECT_EQ(partners_of_source(coarse, 1), (std::vector<int>{1, 2, 3, 4}));
}

TEST(GroundTruth, FourLegsAllMatchASwivelPostAndFeet) {
  const auto chair = labels({"seat", "leg.front.left", "leg.front.right", "leg.back.left", "leg.back.right"});
  const auto swivel = labels({"seat", "leg.post", "leg.foot", "leg.foot", "leg.foot", "leg.foot", "leg.foot"});
  const auto gt = ground_truth_pairs(chair, swivel, LabelLevel::Fine);
  for (int leg = 1; leg <= 4; ++leg) EXPECT_EQ(partners_of_source(gt, leg), (std::vector<int>{1, 2, 3, 4, 5, 6})) << leg;
  EXPECT_EQ(partners_of_source(gt, 0), (std::vector<int>{0}));
  EXPECT_EQ(gt.size(), 1u + 4u * 6u);
  // The rule is the same whichever shape is the source.
  auto swapped = ground_truth_pairs(swivel, chair, LabelLevel::Fine);
  for (auto& p : swapped) std::swap(p.first, p.second);
  std::sort(swapped.begin(), swapped.end());
  EXPECT_EQ(swapped, gt);
}

TEST(GroundTruth, BicycleRearWheelMatchesBothTricycleRearWheels) {
  const auto bicycle = labels({"wheel.front", "wheel.rear", "frame.top", "seat"});
  const auto tricycle = labels({"wheel.front", "wheel.rear.left", "wheel.rear.right", "frame", "seat"});
  const auto gt = ground_truth_pairs(bicycle, tricycle, LabelLevel::Fine);
  EXPECT_EQ(partners_of_source(gt, 0), (std::vector<int>{0}));
  EXPECT_EQ(partners_of_source(gt, 1), (std::vector<int>{1, 2}));
  // "frame.top" shares "frame" with the tricycle's single frame part.
  EXPECT_EQ(partners_of_source(gt, 2), (std::vector<int>{3}));
  EXPECT_EQ(partners_of_source(gt, 3), (std::vector<int>{4}));
}

TEST(GroundTruth, NoSharedFirstComponentIsUnmatched) {
  const auto a = labels({"seat", "armrest.left", "armrest.right", "back.slat"});
  const auto b = labels({"seat", "back"});
  const auto gt = ground_truth_pairs(a, b, LabelLevel::Fine);
  EXPECT_EQ(gt, pairs({{0, 0}, {3, 1}}));
  EXPECT_TRUE(partners_of_source(gt, 1).empty());
  EXPECT_TRUE(ground_truth_pairs(labels({"wing"}), labels({"wheel"}), LabelLevel::Fine).empty());
  EXPECT_TRUE(ground_truth_pairs(labels({"wing"}), labels({"wheel"}), LabelLevel::Coarse).empty());
}

TEST(GroundTruth, DeeperPartnerWinsOverShallowerOnes) {
  // leg.front.left's best partner is leg.front (2 components); the target's leg.back.left has no
  // deeper counterpart than "leg", so it pairs with the source's only leg too (union of both sides).
  const auto a = labels({"leg.front.left"});
  const auto b = labels({"leg.front", "leg.back.left"});
  EXPECT_EQ(ground_truth_pairs(a, b, LabelLevel::Fine), pairs({{0, 0}, {0, 1}}));
  const auto c = labels({"leg.front.left", "leg.back.left"});
  EXPECT_EQ(ground_truth_pairs(c, b, LabelLevel::Fine), pairs({{0, 0}, {1, 1}}));
}

TEST(GroundTruth, ComponentsCompareWhole) {
  // "leg" is not a prefix of "legrest": prefixes are whole components.
  EXPECT_TRUE(ground_truth_pairs(labels({"leg"}), labels({"legrest"}), LabelLevel::Fine).empty());
}

TEST(GroundTruth, FromReferenceCorrespondence) {
  Correspondence c;
  c.matches.push_back({.source = {PartId(2)}, .target = {PartId(0), PartId(1)}});
  c.matches.push_back({.source = {PartId(0)}, .target = {PartId(3)}});
  EXPECT_EQ(ground_truth_pairs(c), pairs({{0, 3}, {2, 0}, {2, 1}}));
}

}  // namespace
}  // namespace topomorph
