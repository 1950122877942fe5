// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of engine/cli/bench_launch.h: how `bench allpairs` and `bench blends` launch their runs.
#include "engine/cli/bench_launch.h"

#include <gtest/gtest.h>

#include "core/common/errors.h"

namespace topomorph::engine {
namespace {

TEST(BenchLaunch, ReadsTheJsonSummaryAndToleratesOnlyTheGivenExitCode) {
  const LaunchResult ok = launch_json(R"(printf '{"paths_done": 3, "rate": 1.5}')", 2);
  EXPECT_EQ(ok.exit_code, 0);
  EXPECT_EQ(ok.summary.at("paths_done").get<int>(), 3);
  EXPECT_GE(ok.wall_seconds, 0.0);
  EXPECT_GE(ok.cpu_seconds, 0.0);
  const LaunchResult some_failed = launch_json(R"(printf '{"x": 1}'; exit 2)", 2);
  EXPECT_EQ(some_failed.exit_code, 2);
  EXPECT_EQ(some_failed.summary.at("x").get<int>(), 1);
  EXPECT_THROW((void)launch_json(R"(printf '{"x": 1}'; exit 3)", 2), Error);
  EXPECT_THROW((void)launch_json("printf 'not json'", 2), Error);
}

TEST(BenchLaunch, CountsTheCpuOfTheLaunchedProcesses) {
  // A child that counts to 100,000 in sh (≈ 0.25 s of CPU here): its CPU is the launch's.
  const LaunchResult r = launch_json(R"(i=0; while [ $i -lt 100000 ]; do i=$((i+1)); done; printf '{}')", 0);
  EXPECT_GE(r.cpu_seconds, 0.05);
  EXPECT_GE(r.wall_seconds, r.cpu_seconds * 0.5);
}

TEST(BenchLaunch, MpirunPrefixUnboundRanksOrNothingForAPlainProcess) {
  EXPECT_EQ(mpirun_prefix(0), "");
  const std::string two = mpirun_prefix(2);
  EXPECT_EQ(two.rfind("mpirun ", 0), 0u);
  EXPECT_NE(two.find("--bind-to none"), std::string::npos);
  EXPECT_NE(two.find("-np 2 "), std::string::npos);
  EXPECT_EQ(shell_quote("/a b/c"), "'/a b/c'");
  EXPECT_FALSE(self_binary().empty());
}

}  // namespace
}  // namespace topomorph::engine
