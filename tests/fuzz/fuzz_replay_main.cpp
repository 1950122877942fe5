// SPDX-License-Identifier: GPL-3.0-or-later
// The replay driver of a libFuzzer target in the normal build: links the target's
// LLVMFuzzerTestOneInput and feeds it every file of the folders (or files) on its command line, so
// each finding kept under tests/fuzz/regressions/TARGET/ stays a test without clang or libFuzzer.
// A reader that lets anything but a typed error escape terminates the process: the test fails.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {
std::vector<std::filesystem::path> inputs_of(const std::filesystem::path& arg) {
  if (!std::filesystem::is_directory(arg)) return {arg};
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(arg))
    if (entry.is_regular_file()) files.push_back(entry.path());
  return files;
}
}  // namespace

int main(int argc, char** argv) {
  std::size_t replayed = 0;
  for (int i = 1; i < argc; ++i) {
    for (const auto& file : inputs_of(argv[i])) {
      std::ifstream in(file, std::ios::binary);
      if (!in) {
        std::fprintf(stderr, "fuzz replay: cannot open %s\n", file.c_str());
        return 66;
      }
      const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      std::fprintf(stderr, "fuzz replay: %s (%zu bytes)\n", file.c_str(), bytes.size());
      LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
      ++replayed;
    }
  }
  if (replayed == 0) {
    std::fprintf(stderr, "fuzz replay: no inputs\n");
    return 66;
  }
  std::fprintf(stderr, "fuzz replay: %zu input(s), every one rejected with a typed error or accepted\n", replayed);
  return 0;
}
