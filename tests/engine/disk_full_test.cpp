// SPDX-License-Identifier: GPL-3.0-or-later
// Faults: the disk fills up in the middle of an all-pairs run. The run must stop with a clear error
// naming the file (exit 74), leave its committed batches and journal intact, and a --resume after
// space is freed must finish byte-identical to a run that never ran out of space. The test mounts a
// small tmpfs itself (root in the CI container); where it cannot, it is skipped with the reason.
#include <gtest/gtest.h>
#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>

#include "tests/support/shared_data.h"
#include "tests/support/temp_dir.h"

namespace topomorph {
namespace {

using namespace topomorph::testing;
namespace fs = std::filesystem;

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }
CommandResult topomorph(const std::string& args) { return run_command(q(topomorph_binary()) + " " + args); }

/// Bytes a folder's files occupy on tmpfs (whole 4 KiB pages per file).
std::uintmax_t pages_bytes(const fs::path& dir) {
  std::uintmax_t total = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) total += (e.file_size() + 4095) / 4096 * 4096;
  return total;
}

/// A tmpfs of a given size, unmounted when the test ends.
class SmallDisk {
 public:
  SmallDisk(fs::path at, std::uintmax_t bytes) : at_(std::move(at)) {
    fs::create_directories(at_);
    const std::string options = "size=" + std::to_string(bytes);
    if (::mount("tmpfs", at_.c_str(), "tmpfs", 0, options.c_str()) == 0)
      mounted_ = true;
    else
      reason_ = std::string("mount -t tmpfs failed: ") + std::strerror(errno) + " (needs root or CAP_SYS_ADMIN)";
  }
  ~SmallDisk() {
    if (mounted_) (void)::umount2(at_.c_str(), MNT_DETACH);
  }
  SmallDisk(const SmallDisk&) = delete;
  SmallDisk& operator=(const SmallDisk&) = delete;
  [[nodiscard]] bool mounted() const { return mounted_; }
  [[nodiscard]] const std::string& reason() const { return reason_; }
  bool resize(std::uintmax_t bytes) const {
    const std::string options = "size=" + std::to_string(bytes);
    return ::mount("tmpfs", at_.c_str(), "tmpfs", MS_REMOUNT, options.c_str()) == 0;
  }

 private:
  fs::path at_;
  bool mounted_ = false;
  std::string reason_;
};

TEST(DiskFull, RunStopsNamingTheFileAndResumeFinishesByteIdentical) {
  const TempDir tmp;
  // Six chairs, 15 pairs, one pair per batch: many small commits to fail in the middle of.
  ASSERT_EQ(topomorph("--log-level warn generate --category chair --count 6 --out " + q(tmp / "chairs")).exit_code, 0);
  const std::string run =
      "--log-level warn allpairs --collection " + q(tmp / "chairs") + " --method baseline --threads 1 --batch-pairs 1 --out ";
  const auto reference = topomorph(run + q(tmp / "reference"));
  ASSERT_EQ(reference.exit_code, 0) << reference.err;

  // Room for everything but the last batches and the consolidated results.h5.
  const std::uintmax_t all = pages_bytes(tmp / "reference");
  const std::uintmax_t results = pages_bytes(tmp / "reference") - pages_bytes(tmp / "reference" / "batches") -
                                 (fs::file_size(tmp / "reference" / "manifest.json") + 4095) / 4096 * 4096;
  const std::uintmax_t size = all - results / 2 - pages_bytes(tmp / "reference" / "batches") / 3;
  const SmallDisk disk(tmp / "disk", size);
  if (!disk.mounted()) GTEST_SKIP() << disk.reason();

  const fs::path store = tmp / "disk" / "store";
  const auto full = topomorph(run + q(store));
  EXPECT_EQ(full.exit_code, 74) << full.err;
  EXPECT_NE(full.err.find(store.string()), std::string::npos) << full.err;  // names the file
  EXPECT_NE(full.err.find("No space left"), std::string::npos) << full.err;
  // What was committed is intact: the journal parses and every journaled batch matches its hash.
  const auto check = topomorph("store check " + q(store));
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
  EXPECT_NE(check.out.find("consistent"), std::string::npos) << check.out;
  const auto info = topomorph("--json store info " + q(store));
  EXPECT_EQ(info.exit_code, 0) << info.err;

  ASSERT_TRUE(disk.resize(64u << 20)) << std::strerror(errno);
  const auto resumed = topomorph(run + q(store) + " --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(read_text(store / "results.h5"), read_text(tmp / "reference" / "results.h5"));
}

}  // namespace
}  // namespace topomorph
