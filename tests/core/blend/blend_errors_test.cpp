// SPDX-License-Identifier: GPL-3.0-or-later
// Bad input gets a clear typed error naming what is wrong.
#include <gtest/gtest.h>

#include "core/blend/blend_order.h"
#include "core/blend/blend_path.h"
#include "core/blend/inbetween.h"
#include "core/blend/sample_blend_paths.h"
#include "core/common/errors.h"
#include "tests/core/blend/blend_fixtures.h"

namespace topomorph {
namespace {

template <typename Error, typename F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(BlendErrors, ACorrespondenceNamingMissingPartsIsNotFound) {
  const testing::BlendPair pair = testing::grow_pair();
  Correspondence bad = pair.correspondence;
  bad.matches.push_back({{PartId(12)}, {PartId(0)}});
  const std::string m = message_of<NotFound>([&] { (void)BlendPlan(pair.source, pair.target, bad); });
  EXPECT_NE(m.find("source part 12"), std::string::npos) << m;
  EXPECT_NE(m.find(pair.source.name), std::string::npos) << m;
  EXPECT_THROW((void)sample_blend_paths(pair.source, pair.target, bad, {}, 1), NotFound);
}

TEST(BlendErrors, TimesOutsideTheUnitIntervalAreInvalid) {
  const testing::BlendPair pair = testing::grow_pair();
  const BlendPlan plan(pair.source, pair.target, pair.correspondence);
  const BlendOrder order = default_blend_order(plan);
  for (double t : {-0.01, 1.5, std::numeric_limits<double>::quiet_NaN()}) {
    const std::string m = message_of<InvalidInput>([&] { (void)blend_at(plan, order, t); });
    EXPECT_NE(m.find("outside [0, 1]"), std::string::npos) << m;
  }
}

TEST(BlendErrors, MalformedOrdersAndGraphsAreRejected) {
  const testing::BlendPair pair = testing::grow_pair();
  const BlendPlan plan(pair.source, pair.target, pair.correspondence);
  EXPECT_THROW((void)blend_at(plan, BlendOrder{{{BlendOpId(40)}}}, 0.5), NotFound);
  EXPECT_THROW((void)blend_at(plan, BlendOrder{{{BlendOpId(0)}, {BlendOpId(0)}}}, 0.5), InvalidInput);
  EXPECT_THROW((void)blend_at(plan, BlendOrder{{{}}}, 0.5), InvalidInput);
  StructureGraph broken = pair.source;
  broken.parts[PartId(1)].name = broken.parts[PartId(0)].name;  // duplicate id
  const std::string m = message_of<InvalidInput>([&] { (void)BlendPlan(broken, pair.target, {}); });
  EXPECT_NE(m.find("not a valid graph"), std::string::npos) << m;
}

}  // namespace
}  // namespace topomorph
