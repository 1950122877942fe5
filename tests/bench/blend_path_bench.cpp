// SPDX-License-Identifier: GPL-3.0-or-later
// Blending speed micro-benchmark (issue 10 "Speed"): filtered paths (b* in-betweens, filters, kept ones
// described) on generated pairs of 12-24 parts, for profiling under callgrind. Pairs are consecutive
// shapes of one category (no all-pairs GeoTopo search, so the set-up stays cheap under valgrind); the
// measured section is only blend_path (between the markers printed on stderr). A digest of every kept
// in-between (graph text, controls, placements, scores, descriptor) is printed, so two builds can be
// checked to produce the same paths; it comes from a second, untimed run (--digest 0 skips it).
// Usage: topomorph_blend_path_bench [--count N = 8] [--seed S = 2026] [--category C|all = all]
//        [--pairs P = 4] [--paths N = 20] [--inbetweens B = 20] [--repeat R = 1] [--digest 1|0]
// Profile: valgrind --tool=callgrind
//   --toggle-collect='topomorph::blend_path(topomorph::BlendPlan const&, topomorph::BlendOrder const&*'
//   topomorph_blend_path_bench --digest 0
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <exception>
#include <string>
#include <vector>

#include "core/blend/sample_blend_paths.h"
#include "core/geotopo/correspond.h"
#include "core/synthetic/collection.h"
#include "storage/native_graph.h"

namespace {

struct Digest {
  std::uint64_t h = 1469598103934665603ull;
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 1099511628211ull;
  }
  void number(double x) { bytes(&x, sizeof x); }
};

}  // namespace

int main(int argc, char** argv) {
  using namespace topomorph;
  std::size_t count = 8, pairs_wanted = 4, paths = 20, inbetweens = 20, repeat = 1;
  bool with_digest = true;
  std::uint64_t seed = 2026;
  std::string category = "all";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    const char* value = argv[i + 1];
    if (flag == "--count")
      count = std::strtoull(value, nullptr, 10);
    else if (flag == "--seed")
      seed = std::strtoull(value, nullptr, 10);
    else if (flag == "--category")
      category = value;
    else if (flag == "--pairs")
      pairs_wanted = std::strtoull(value, nullptr, 10);
    else if (flag == "--paths")
      paths = std::strtoull(value, nullptr, 10);
    else if (flag == "--inbetweens")
      inbetweens = std::strtoull(value, nullptr, 10);
    else if (flag == "--digest")
      with_digest = std::strtoull(value, nullptr, 10) != 0;
    else if (flag == "--repeat")
      repeat = std::strtoull(value, nullptr, 10);
    else {
      std::fprintf(stderr, "unknown flag %s\n", flag.c_str());
      return 64;
    }
  }
  try {
    // Each named category (or all five): its consecutive 12-24-part shapes in pairs.
    std::vector<Category> categories;
    if (category == "all") {
      categories = CollectionSpec{}.categories;
    } else {
      const auto c = parse_category(category);
      if (!c) {
        std::fprintf(stderr, "unknown category %s\n", category.c_str());
        return 64;
      }
      categories = {*c};
    }
    std::vector<std::shared_ptr<const BlendPlan>> plans;
    for (const Category cat : categories) {
      CollectionSpec spec;
      spec.count = count;
      spec.seed = seed;
      spec.categories = {cat};
      const std::vector<CollectionShape> shapes = generate_collection(spec);
      std::vector<std::size_t> mid;
      for (std::size_t i = 0; i < shapes.size(); ++i) {
        const std::size_t parts = shapes[i].shape.graph.part_count();
        if (parts >= 12 && parts <= 24) mid.push_back(i);
      }
      const std::size_t first = plans.size();
      for (std::size_t k = 0; k + 1 < mid.size() && plans.size() - first < pairs_wanted; ++k) {
        const StructureGraph& a = shapes[mid[k]].shape.graph;
        const StructureGraph& b = shapes[mid[k + 1]].shape.graph;
        plans.push_back(prepare_blend(a, b, correspond(a, b).correspondence));
        std::printf("pair %zu: %s (%zu parts) -> %s (%zu parts), %zu nodes\n", plans.size() - 1, a.name.c_str(), a.part_count(),
                    b.name.c_str(), b.part_count(), plans.back()->graph().nodes.size());
      }
    }
    BlendOptions options;
    options.paths = paths;
    options.inbetweens = inbetweens;
    options.distinct = 0;
    options.describe = true;
    Digest digest;
    std::size_t kept = 0, sampled = 0;
    std::fprintf(stderr, "-- measured section --\n");
    const auto cpu = [] {
      timespec ts{};
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
      return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
    };
    const double c0 = cpu();
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t r = 0; r < repeat; ++r)
      for (const auto& plan : plans)
        for (std::size_t p = 0; p < paths; ++p) (void)blend_path(*plan, p, path_seed(seed, p), options);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double c = cpu() - c0;
    std::fprintf(stderr, "-- end of measured section --\n");
    // The digest, outside the timing (another run of each path: they are deterministic).
    for (const auto& plan : plans)
      for (std::size_t p = 0; p < paths && with_digest; ++p) {
        const BlendPath path = blend_path(*plan, p, path_seed(seed, p), options);
        sampled += path.sampled;
        kept += path.kept;
        digest.number(path.score);
        for (const InBetween& ib : path.inbetweens) {
          const std::string text = storage::format_native_graph(ib.graph);
          digest.bytes(text.data(), text.size());
          for (const Part& part : ib.graph.parts) digest.bytes(part.controls().data(), sizeof(Vec3) * part.controls().size());
          digest.number(ib.scores.global_symmetry);
          digest.number(ib.scores.group_symmetry);
          digest.number(ib.scores.contact);
          for (const Affine3& a : ib.placement) digest.bytes(a.data(), sizeof(double) * 16);
          if (ib.descriptor) {
            digest.bytes(ib.descriptor->d2.data(), sizeof(float) * ib.descriptor->d2.size());
            digest.bytes(ib.descriptor->spectrum.data(), sizeof(float) * ib.descriptor->spectrum.size());
          }
        }
      }
    const double units = static_cast<double>(plans.size() * paths * repeat);
    std::printf(
        "%zu pairs x %zu paths x %zu in-betweens, repeat %zu: %.3f s wall (%.1f paths/s), %.3f s CPU (%.1f paths/s per core); "
        "sampled %zu, kept %zu, digest %016llx\n",
        plans.size(), paths, inbetweens, repeat, s, units / s, c, units / c, sampled, kept,
        static_cast<unsigned long long>(digest.h));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 70;
  }
  return 0;
}
