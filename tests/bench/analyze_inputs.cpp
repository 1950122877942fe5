// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph bench: computing and caching the per-pair inputs of the collection analyses.
#include "tests/bench/analyze_inputs.h"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/baseline/correspond_baseline.h"
#include "core/geotopo/correspond.h"

namespace topomorph::bench {
namespace {

constexpr const char* kMagic = "topomorph-analyze-inputs-v1";

std::filesystem::path cache_path(const CollectionSpec& spec, const std::filesystem::path& dir) {
  std::string name = "analyze_inputs_seed" + std::to_string(spec.seed) + "_n" + std::to_string(spec.count);
  if (spec.shape.exact) name += "_exact";
  return dir / (name + ".txt");
}

void write_ids(std::ostream& out, const std::vector<PartId>& ids) {
  out << ' ' << ids.size();
  for (PartId p : ids) out << ' ' << p.value;
}

void write_pair(std::ostream& out, const char* tag, const PairInputs& p) {
  out << tag << ' ' << p.source << ' ' << p.target << ' ' << p.energy << ' ' << p.energy_forward << ' ' << p.energy_backward
      << ' ' << (p.reversed ? 1 : 0) << ' ' << p.pairs.size();
  for (const auto& [s, t] : p.pairs) out << ' ' << s.value << ' ' << t.value;
  write_ids(out, p.unmatched_source);
  write_ids(out, p.unmatched_target);
  out << '\n';
}

std::vector<PartId> read_ids(std::istream& in) {
  std::size_t n = 0;
  in >> n;
  std::vector<PartId> ids(n);
  for (auto& p : ids) in >> p.value;
  return ids;
}

PairInputs read_pair(std::istream& in) {
  PairInputs p;
  int reversed = 0;
  std::size_t n = 0;
  in >> p.source >> p.target >> p.energy >> p.energy_forward >> p.energy_backward >> reversed >> n;
  p.reversed = reversed != 0;
  p.pairs.resize(n);
  for (auto& [s, t] : p.pairs) in >> s.value >> t.value;
  p.unmatched_source = read_ids(in);
  p.unmatched_target = read_ids(in);
  if (!in) throw std::runtime_error("analyze inputs cache: truncated pair line");
  return p;
}

bool read_cache(const std::filesystem::path& path, CollectionInputs& inputs) {
  std::ifstream in(path);
  if (!in) return false;
  std::string magic;
  std::size_t shapes = 0;
  in >> magic >> shapes;
  if (magic != kMagic || shapes != inputs.shapes.size()) return false;
  for (const CollectionShape& s : inputs.shapes) {
    std::string name;
    std::size_t parts = 0;
    in >> name >> parts;
    if (name != s.name || parts != s.shape.graph.part_count()) return false;
  }
  std::string tag;
  while (in >> tag) {
    if (tag == "g")
      inputs.geotopo.push_back(read_pair(in));
    else if (tag == "b")
      inputs.baseline.push_back(read_pair(in));
    else
      return false;
  }
  const std::size_t n = inputs.shapes.size();
  return inputs.geotopo.size() == n * (n - 1) / 2;
}

PairInputs from_geotopo(std::uint32_t i, std::uint32_t j, const GeoTopoResult& r) {
  return {.source = i,
          .target = j,
          .energy = r.energy,
          .energy_forward = r.energy_forward,
          .energy_backward = r.energy_backward,
          .reversed = r.reversed,
          .pairs = r.correspondence.pairs(),
          .unmatched_source = r.unmatched_source,
          .unmatched_target = r.unmatched_target};
}

}  // namespace

std::size_t CollectionInputs::geotopo_index(std::size_t i, std::size_t j) const {
  const std::size_t n = shapes.size();
  return i * n - i * (i + 1) / 2 + (j - i - 1);
}

CollectionInputs load_or_compute_inputs(const CollectionSpec& spec, const std::filesystem::path& cache_dir, bool fresh,
                                        bool verbose) {
  CollectionInputs inputs;
  inputs.spec = spec;
  inputs.shapes = generate_collection(spec);
  const std::filesystem::path path = cache_path(spec, cache_dir);
  if (!fresh && read_cache(path, inputs)) {
    if (verbose) std::fprintf(stderr, "read %s\n", path.c_str());
    return inputs;
  }
  inputs.geotopo.clear();
  inputs.baseline.clear();
  const std::size_t n = inputs.shapes.size();
  const GeoTopoOptions options{.keep_deformed = false};
  std::vector<PreparedShape> prepared;
  std::vector<BaselineShape> baseline;
  for (const CollectionShape& s : inputs.shapes) {
    prepared.emplace_back(s.shape.graph, options);
    baseline.push_back(prepare_baseline_shape(s.shape.graph));
  }
  const auto t0 = std::chrono::steady_clock::now();
  for (std::uint32_t i = 0; i < n; ++i) {
    for (std::uint32_t j = i + 1; j < n; ++j) {
      inputs.geotopo.push_back(from_geotopo(i, j, correspond(prepared[i], prepared[j], options)));
      if (inputs.shapes[i].category == inputs.shapes[j].category) {
        const BaselineResult b = correspond_baseline(baseline[i], baseline[j]);
        inputs.baseline.push_back({.source = i,
                                   .target = j,
                                   .energy = b.energy,
                                   .energy_forward = b.energy,
                                   .energy_backward = b.energy,
                                   .pairs = b.correspondence.pairs(),
                                   .unmatched_source = unmatched_source(b.correspondence, inputs.shapes[i].shape.graph),
                                   .unmatched_target = unmatched_target(b.correspondence, inputs.shapes[j].shape.graph)});
      }
    }
    if (verbose)
      std::fprintf(stderr, "\rGeoTopo all pairs: shape %u/%zu, %.0f s", i + 1, n,
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  if (verbose) std::fprintf(stderr, "\n");
  std::filesystem::create_directories(cache_dir);
  const std::filesystem::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out.precision(17);
    out << kMagic << ' ' << n << '\n';
    for (const CollectionShape& s : inputs.shapes) out << s.name << ' ' << s.shape.graph.part_count() << '\n';
    for (const PairInputs& p : inputs.geotopo) write_pair(out, "g", p);
    for (const PairInputs& p : inputs.baseline) write_pair(out, "b", p);
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  std::filesystem::rename(tmp, path);
  if (verbose) std::fprintf(stderr, "wrote %s\n", path.c_str());
  return inputs;
}

}  // namespace topomorph::bench
