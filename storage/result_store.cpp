// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the HDF5 result store — manifest, journaled immutable batches, consolidation, checks.
#include "storage/result_store.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/common/errors.h"
#include "core/common/rng.h"
#include "storage/file_util.h"
#include "storage/hdf5_file.h"
#include "storage/hdf5_library.h"

namespace topomorph::storage {
namespace fs = std::filesystem;
using detail::H5File;
using nlohmann::json;

std::pair<std::uint32_t, std::uint32_t> pair_at(std::uint64_t index, std::uint64_t n) {
  // Largest i with pair_index(i, i + 1) <= index.
  std::uint64_t lo = 0, hi = n - 1;
  while (hi - lo > 1) {
    const std::uint64_t mid = (lo + hi) / 2;
    if (pair_index(mid, mid + 1, n) <= index)
      lo = mid;
    else
      hi = mid;
  }
  const std::uint64_t j = index - pair_index(lo, lo + 1, n) + lo + 1;
  return {static_cast<std::uint32_t>(lo), static_cast<std::uint32_t>(j)};
}

std::string RunManifest::fingerprint() const {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  auto feed = [&h](std::string_view text) {
    for (char c : text) {
      h ^= static_cast<unsigned char>(c);
      h *= 0x100000001b3ULL;
    }
    h ^= 0xffu;  // separator, so ("ab","c") and ("a","bc") differ
    h *= 0x100000001b3ULL;
  };
  feed(std::to_string(shapes.size()));
  for (const StoreShape& s : shapes) {
    feed(s.name);
    feed(s.graph_json);
  }
  return fmt::format("{:016x}", h);
}

namespace {

// ---- manifest -----------------------------------------------------------------------------------

/// The lines of a RunManifest::parameters text, without their '\n'.
std::vector<std::string> parameter_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    const std::size_t end = nl == std::string::npos ? text.size() : nl;
    lines.push_back(text.substr(pos, end - pos));
    pos = end + 1;
  }
  return lines;
}

/// "key=value" → (key, value); a line without '=' is all key.
std::pair<std::string, std::string> split_parameter(const std::string& line) {
  const std::size_t eq = line.find('=');
  if (eq == std::string::npos) return {line, ""};
  return {line.substr(0, eq), line.substr(eq + 1)};
}

/// Why `stored` and `wanted` (both parameter texts) differ, naming the first differing key in key
/// order with both values; empty when equal.
std::string parameter_mismatch(const fs::path& dir, const RunManifest& stored, const RunManifest& wanted) {
  if (stored.parameters == wanted.parameters) return {};
  if (stored.parameters.empty())
    return fmt::format(
        "store {} was made by topomorph {} before matcher parameters were recorded in its {}, so this run's "
        "parameters cannot be shown to match",
        dir.string(), stored.tool_version.empty() ? "(unknown version)" : stored.tool_version, schema::kManifestFile);
  if (wanted.parameters.empty())
    return fmt::format("store {} records its matcher parameters but this run gives none", dir.string());
  std::map<std::string, std::string> a, b;
  for (const std::string& line : parameter_lines(stored.parameters)) a.insert(split_parameter(line));
  for (const std::string& line : parameter_lines(wanted.parameters)) b.insert(split_parameter(line));
  auto ia = a.begin();
  auto ib = b.begin();
  while (ia != a.end() || ib != b.end()) {
    if (ib == b.end() || (ia != a.end() && ia->first < ib->first))
      return fmt::format("store {} was made with {}={}, this run does not have {}", dir.string(), ia->first, ia->second,
                         ia->first);
    if (ia == a.end() || ib->first < ia->first)
      return fmt::format("store {} was made without {}, this run has {}={}", dir.string(), ib->first, ib->first, ib->second);
    if (ia->second != ib->second)
      return fmt::format("store {} was made with {}={}, this run has {}", dir.string(), ia->first, ia->second, ib->second);
    ++ia;
    ++ib;
  }
  // Same keys and values, different bytes (order or duplicate lines): still not the same record.
  return fmt::format("store {} records its matcher parameters in another form than this run", dir.string());
}

json manifest_json(const RunManifest& m) {
  json j;
  j["format"] = schema::kFormatName;
  j["schema_version"] = schema::kVersion;
  j["collection_fingerprint"] = m.fingerprint();
  j["method"] = m.method;
  j["seed"] = m.seed;
  j["topomorph_version"] = m.tool_version;
  if (!m.parameters.empty()) j[schema::kManifestParameters] = parameter_lines(m.parameters);
  j["shapes"] = json::array();
  for (const StoreShape& s : m.shapes)
    j["shapes"].push_back({{"name", s.name}, {"path", s.source_path}, {"parts", s.part_count}, {"graph", s.graph_json}});
  j["skipped"] = json::array();
  for (const SkippedShape& s : m.skipped) j["skipped"].push_back({{"path", s.path}, {"reason", s.reason}});
  return j;
}

RunManifest read_manifest(const fs::path& dir) {
  const fs::path path = dir / schema::kManifestFile;
  std::error_code ec;
  if (!fs::exists(path, ec))
    throw MissingInput(dir.string() + ": not a topomorph result store (no " + schema::kManifestFile + ")");
  json j;
  try {
    j = json::parse(read_file(path));
  } catch (const json::exception& e) {
    throw StoreError(path.string() + ": unreadable manifest (" + e.what() + ")");
  }
  if (j.value("format", "") != schema::kFormatName) throw StoreError(path.string() + ": not a topomorph result store manifest");
  if (j.value("schema_version", 0) != schema::kVersion)
    throw StoreError(fmt::format("{}: schema version {} but this topomorph reads version {}", path.string(),
                                 j.value("schema_version", 0), schema::kVersion));
  RunManifest m;
  try {
    m.method = j.at("method").get<std::string>();
    m.seed = j.at("seed").get<std::uint64_t>();
    m.tool_version = j.value("topomorph_version", "");
    if (j.contains(schema::kManifestParameters))
      for (const json& line : j.at(schema::kManifestParameters)) m.parameters += line.get<std::string>() + "\n";
    for (const json& s : j.at("shapes"))
      m.shapes.push_back({s.at("name").get<std::string>(), s.at("path").get<std::string>(), s.at("graph").get<std::string>(),
                          s.at("parts").get<std::uint32_t>()});
    for (const json& s : j.at("skipped"))
      m.skipped.push_back({s.at("path").get<std::string>(), s.at("reason").get<std::string>()});
  } catch (const json::exception& e) {
    throw StoreError(path.string() + ": malformed manifest (" + e.what() + ")");
  }
  if (m.fingerprint() != j.value("collection_fingerprint", ""))
    throw StoreError(path.string() + ": manifest fingerprint does not match its shapes (edited or damaged)");
  return m;
}

// ---- journal ------------------------------------------------------------------------------------

struct JournalEntry {
  std::uint64_t seq = 0;
  std::string file;
  std::uint64_t pairs = 0;
  std::string hash;
};

/// Whole lines only: a torn last line (kill -9 during the append) never counts.
std::vector<JournalEntry> read_journal(const fs::path& dir, std::size_t* whole_bytes = nullptr) {
  const fs::path path = dir / schema::kJournalFile;
  std::vector<JournalEntry> out;
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    if (whole_bytes != nullptr) *whole_bytes = 0;
    return out;
  }
  const std::string text = read_file(path);
  std::size_t pos = 0, line_no = 0;
  while (true) {
    const std::size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) break;
    ++line_no;
    std::istringstream line(text.substr(pos, nl - pos));
    std::string word;
    JournalEntry e;
    if (!(line >> word >> e.seq >> e.file >> e.pairs >> e.hash) || word != schema::kJournalCommit)
      throw StoreError(fmt::format("{}:{}: malformed journal line", path.string(), line_no));
    out.push_back(e);
    pos = nl + 1;
  }
  if (whole_bytes != nullptr) *whole_bytes = pos;
  return out;
}

void append_journal(const fs::path& dir, const std::string& line) {
  const fs::path path = dir / schema::kJournalFile;
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError(path.string() + ": cannot open journal (" + std::strerror(errno) + ")");
  std::size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(fd, line.data() + done, line.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const std::string why = std::strerror(errno);
      ::close(fd);
      throw IoError(path.string() + ": journal write failed (" + why + ")");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    throw IoError(path.string() + ": journal fsync failed (" + why + ")");
  }
  ::close(fd);
}

std::string file_hash(const fs::path& path) { return fmt::format("{:016x}", stable_hash(read_file(path))); }

// ---- batch files --------------------------------------------------------------------------------

struct BatchData {
  std::vector<schema::PairRow> pairs;
  std::vector<schema::PartPairRow> part_pairs;
  std::vector<schema::UnmatchedRow> unmatched;
  std::vector<schema::ErrorRow> errors;
  std::vector<double> seconds;
};

schema::ErrorRow error_row(std::uint64_t row, const std::string& message) {
  schema::ErrorRow e;
  e.pair_row = row;
  std::memset(e.message, 0, sizeof e.message);
  std::memcpy(e.message, message.data(), std::min(message.size(), sizeof e.message - 1));
  return e;
}

BatchData to_batch(std::vector<PairResult> results) {
  std::sort(results.begin(), results.end(), [](const PairResult& a, const PairResult& b) {
    return std::pair(a.source, a.target) < std::pair(b.source, b.target);
  });
  BatchData b;
  for (const PairResult& r : results) {
    schema::PairRow row;
    row.source = r.source;
    row.target = r.target;
    row.status = static_cast<std::uint8_t>(r.ok ? schema::PairStatus::Ok : schema::PairStatus::Failed);
    row.reversed = r.reversed ? 1 : 0;
    row.energy = r.energy;
    row.energy_forward = r.energy_forward;
    row.energy_backward = r.energy_backward;
    row.deformation = r.deformation;
    row.connectivity = r.connectivity;
    row.split = r.split;
    row.part_pair_begin = b.part_pairs.size();
    row.part_pair_count = static_cast<std::uint32_t>(r.part_pairs.size());
    row.unmatched_begin = b.unmatched.size();
    row.unmatched_count = static_cast<std::uint32_t>(r.unmatched.size());
    if (!r.ok) b.errors.push_back(error_row(b.pairs.size(), r.error));
    b.pairs.push_back(row);
    b.part_pairs.insert(b.part_pairs.end(), r.part_pairs.begin(), r.part_pairs.end());
    b.unmatched.insert(b.unmatched.end(), r.unmatched.begin(), r.unmatched.end());
    b.seconds.push_back(r.seconds);
  }
  return b;
}

void write_tables(H5File& f, const BatchData& b) {
  f.create_group(schema::kCorrGroup);
  const auto pt = detail::pair_row_type(), ppt = detail::part_pair_row_type(), ut = detail::unmatched_row_type(),
             et = detail::error_row_type();
  f.write_array(schema::kCorrPairs, pt.get(), b.pairs.data(), b.pairs.size(), sizeof(schema::PairRow));
  f.write_array(schema::kCorrPartPairs, ppt.get(), b.part_pairs.data(), b.part_pairs.size(), sizeof(schema::PartPairRow));
  f.write_array(schema::kCorrUnmatched, ut.get(), b.unmatched.data(), b.unmatched.size(), sizeof(schema::UnmatchedRow));
  f.write_array(schema::kCorrErrors, et.get(), b.errors.data(), b.errors.size(), sizeof(schema::ErrorRow));
}

BatchData read_tables(const H5File& f, bool with_seconds) {
  BatchData b;
  const auto pt = detail::pair_row_type(), ppt = detail::part_pair_row_type(), ut = detail::unmatched_row_type(),
             et = detail::error_row_type();
  b.pairs = f.read_vector<schema::PairRow>(schema::kCorrPairs, pt.get());
  b.part_pairs = f.read_vector<schema::PartPairRow>(schema::kCorrPartPairs, ppt.get());
  b.unmatched = f.read_vector<schema::UnmatchedRow>(schema::kCorrUnmatched, ut.get());
  b.errors = f.read_vector<schema::ErrorRow>(schema::kCorrErrors, et.get());
  if (with_seconds) b.seconds = f.read_vector<double>(schema::kBatchSeconds, H5T_NATIVE_DOUBLE);
  return b;
}

/// Publishes an HDF5 file written at `tmp` as `final`: fsync, rename, fsync the folder.
void publish(const fs::path& tmp, const fs::path& final_path) {
  detail::sync_file(tmp);
  if (::rename(tmp.c_str(), final_path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw IoError(final_path.string() + ": cannot rename into place (" + why + ")");
  }
  detail::sync_dir(final_path.parent_path());
}

void write_batch_file(const fs::path& path, const BatchData& b, const RunManifest& m, std::uint64_t seq) {
  const fs::path tmp = path.parent_path() / ("." + path.filename().string() + ".tmp");
  try {
    H5File f = H5File::create(tmp);
    f.attr_string("/", schema::kAttrFormat, std::string(schema::kFormatName) + "-batch");
    f.attr_u64("/", schema::kAttrVersion, schema::kVersion);
    f.attr_string("/", schema::kAttrFingerprint, m.fingerprint());
    f.attr_u64("/", "batch", seq);
    write_tables(f, b);
    f.write_array(schema::kBatchSeconds, H5T_NATIVE_DOUBLE, b.seconds.data(), b.seconds.size(), sizeof(double));
    f.close();
  } catch (const Error& e) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw IoError(std::string("cannot write batch file: ") + e.what());
  }
  publish(tmp, path);
}

std::string batch_name(std::uint64_t seq) { return fmt::format("{}{:08d}.h5", schema::kBatchPrefix, seq); }

fs::path batch_path(const fs::path& dir, const std::string& name) { return dir / schema::kBatchDir / name; }

bool is_empty_dir(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(dir, ec) && fs::directory_iterator(dir, ec) == fs::directory_iterator();
}

std::string store_description(const RunManifest& m) {
  return fmt::format("{} shapes, method {}, seed {}, fingerprint {}", m.shapes.size(), m.method, m.seed, m.fingerprint());
}

}  // namespace

// ---- ResultStore --------------------------------------------------------------------------------

ResultStore ResultStore::open(const fs::path& dir, RunManifest manifest, bool resume) {
  ResultStore store;
  store.dir_ = dir;
  std::error_code ec;
  const bool exists = fs::exists(dir / schema::kManifestFile, ec);
  if (!exists) {
    if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) throw CannotCreate(dir.string() + ": exists and is not a folder");
    if (fs::exists(dir, ec) && !is_empty_dir(dir))
      throw StoreError(dir.string() + ": folder is not empty and is not a topomorph result store; choose another --out");
    fs::create_directories(dir / schema::kBatchDir, ec);
    if (ec) throw CannotCreate(dir.string() + ": cannot create store folder (" + ec.message() + ")");
    write_file_atomically(dir / schema::kManifestFile, manifest_json(manifest).dump(1) + "\n");
    detail::sync_dir(dir);
  } else {
    const RunManifest old = read_manifest(dir);
    if (old.fingerprint() != manifest.fingerprint())
      throw StoreError(
          fmt::format("{}: refusing to mix runs: the store holds another collection ({}) but this run has {}; "
                      "use a new --out folder",
                      dir.string(), store_description(old), store_description(manifest)));
    if (old.method != manifest.method || old.seed != manifest.seed)
      throw StoreError(
          fmt::format("{}: refusing to mix runs: the store was computed with method {} and seed {}, this run asks for "
                      "method {} and seed {}; use a new --out folder",
                      dir.string(), old.method, old.seed, manifest.method, manifest.seed));
    if (const std::string why = parameter_mismatch(dir, old, manifest); !why.empty())
      throw StoreError(
          fmt::format("refusing to mix runs: {}; use a new --out folder, or rerun with the store's "
                      "parameters (`topomorph --json store info {}` lists them)",
                      why, dir.string()));
    if (!resume)
      throw StoreError(dir.string() +
                       ": already holds this run; pass --resume to continue it (committed pairs are skipped), "
                       "or choose another --out folder");
    // The store's record stays as first written (same names and graphs; paths and skipped files
    // as the first run saw them), so a resume from a moved collection changes no byte.
    manifest = old;
    fs::create_directories(dir / schema::kBatchDir, ec);
  }
  store.manifest_ = std::move(manifest);
  store.committed_.assign(store.pair_total(), false);

  // Cut a torn last journal line (kill -9 during an append) so the next append starts clean.
  std::size_t whole = 0;
  const std::vector<JournalEntry> journal = read_journal(dir, &whole);
  const fs::path journal_path = dir / schema::kJournalFile;
  if (fs::exists(journal_path, ec) && fs::file_size(journal_path, ec) != whole) {
    if (::truncate(journal_path.c_str(), static_cast<off_t>(whole)) != 0)
      throw IoError(journal_path.string() + ": cannot cut torn last line (" + std::strerror(errno) + ")");
  }
  const std::uint64_t n = store.manifest_.shapes.size();
  for (const JournalEntry& e : journal) {
    const H5File f = H5File::open_read(batch_path(dir, e.file));
    const auto pt = detail::pair_row_type();
    const auto rows = f.read_vector<schema::PairRow>(schema::kCorrPairs, pt.get());
    for (const schema::PairRow& r : rows) {
      const std::uint32_t s = r.source, t = r.target;
      if (!(s < t && t < n)) throw StoreError(fmt::format("{}: pair ({}, {}) out of range", e.file, s, t));
      const std::uint64_t k = pair_index(s, t, n);
      if (store.committed_[k]) throw StoreError(fmt::format("{}: pair ({}, {}) committed twice", e.file, s, t));
      store.committed_[k] = true;
      ++store.committed_count_;
    }
    store.batches_.push_back(e.file);
    store.next_seq_ = std::max(store.next_seq_, e.seq + 1);
  }
  return store;
}

void ResultStore::commit(std::vector<PairResult> batch) {
  if (batch.empty()) return;
  const std::uint64_t n = manifest_.shapes.size();
  for (const PairResult& r : batch) {
    TOPOMORPH_CHECK(r.source < r.target && r.target < n, fmt::format("pair ({}, {}) out of range", r.source, r.target));
    TOPOMORPH_CHECK(!committed_[pair_index(r.source, r.target, n)],
                    fmt::format("pair ({}, {}) already committed", r.source, r.target));
  }
  const BatchData data = to_batch(std::move(batch));
  const std::string name = batch_name(next_seq_);
  const fs::path path = batch_path(dir_, name);
  write_batch_file(path, data, manifest_, next_seq_);
  append_journal(dir_,
                 fmt::format("{} {} {} {} {}\n", schema::kJournalCommit, next_seq_, name, data.pairs.size(), file_hash(path)));
  for (const schema::PairRow& r : data.pairs) committed_[pair_index(r.source, r.target, n)] = true;
  committed_count_ += data.pairs.size();
  batches_.push_back(name);
  ++next_seq_;
}

namespace {

/// Where a committed pair's rows are: batch file and row within it.
struct PairRef {
  std::uint64_t pair;
  std::uint32_t batch;
  std::uint32_t row;
};

/// Canonical pairs merged per window: the batches are read once per window, so rank 0 holds the
/// pair index (16 bytes per pair) and one window's rows, never every correspondence at once.
constexpr std::size_t kConsolidateWindowPairs = std::size_t{1} << 20;

}  // namespace

void ResultStore::consolidate(const RunTiming& timing, std::size_t window_pairs) const {
  const std::uint64_t n = manifest_.shapes.size();
  const std::size_t window = window_pairs == 0 ? kConsolidateWindowPairs : window_pairs;

  // Pass 1: the pair rows of every batch → the pair index, matrices, table sizes, row offsets.
  std::vector<PairRef> refs;
  std::vector<double> distance(n * n, std::numeric_limits<double>::quiet_NaN());
  std::vector<double> directed(n * n, std::numeric_limits<double>::quiet_NaN());
  for (std::uint64_t i = 0; i < n; ++i) distance[i * n + i] = directed[i * n + i] = 0.0;
  std::vector<std::uint64_t> row_offsets(n + 1, 0);
  std::uint64_t part_pair_total = 0, unmatched_total = 0, error_total = 0;
  {
    const auto pt = detail::pair_row_type();
    for (std::size_t b = 0; b < batches_.size(); ++b) {
      const H5File f = H5File::open_read(batch_path(dir_, batches_[b]));
      const auto rows = f.read_vector<schema::PairRow>(schema::kCorrPairs, pt.get());
      for (std::size_t r = 0; r < rows.size(); ++r) {
        const schema::PairRow& row = rows[r];
        refs.push_back({pair_index(row.source, row.target, n), static_cast<std::uint32_t>(b), static_cast<std::uint32_t>(r)});
        row_offsets[row.source + 1]++;
        part_pair_total += row.part_pair_count;
        unmatched_total += row.unmatched_count;
        if (row.status != static_cast<std::uint8_t>(schema::PairStatus::Ok)) {
          ++error_total;
          continue;
        }
        distance[row.source * n + row.target] = distance[row.target * n + row.source] = row.energy;
        directed[row.source * n + row.target] = row.energy_forward;
        directed[row.target * n + row.source] = row.energy_backward;
      }
    }
  }
  std::sort(refs.begin(), refs.end(), [](const PairRef& a, const PairRef& b) { return a.pair < b.pair; });
  for (std::uint64_t i = 0; i < n; ++i) row_offsets[i + 1] += row_offsets[i];

  const fs::path final_path = dir_ / schema::kResultsFile;
  const fs::path tmp = dir_ / (std::string(".") + schema::kResultsFile + ".tmp");
  const fs::path timing_path = dir_ / schema::kTimingFile;
  const fs::path timing_tmp = dir_ / (std::string(".") + schema::kTimingFile + ".tmp");
  try {
    H5File f = H5File::create(tmp);
    f.attr_string("/", schema::kAttrFormat, schema::kFormatName);
    f.attr_u64("/", schema::kAttrVersion, schema::kVersion);
    f.attr_string("/", schema::kAttrFingerprint, manifest_.fingerprint());
    f.attr_string("/", schema::kAttrMethod, manifest_.method);
    f.attr_u64("/", schema::kAttrSeed, manifest_.seed);
    f.attr_u64("/", schema::kAttrShapeCount, n);
    f.attr_u64("/", schema::kAttrPairCount, pair_count(n));
    f.attr_u64("/", schema::kAttrPairsCommitted, refs.size());
    f.attr_u64("/", schema::kAttrComplete, refs.size() == pair_count(n) ? 1 : 0);
    f.attr_string("/", schema::kAttrParameters,
                  json({{"method", manifest_.method},
                        {"seed", manifest_.seed},
                        {schema::kManifestParameters, parameter_lines(manifest_.parameters)}})
                      .dump());
    f.attr_string("/", schema::kAttrToolVersion, manifest_.tool_version);
    f.attr_string("/", schema::kAttrHdf5Version, hdf5_version());

    f.create_group(schema::kShapesGroup);
    std::vector<std::string> names, paths;
    std::vector<std::uint32_t> parts;
    std::string graphs;
    std::vector<std::uint64_t> graph_offsets{0};
    for (const StoreShape& s : manifest_.shapes) {
      names.push_back(s.name);
      paths.push_back(s.source_path);
      parts.push_back(s.part_count);
      graphs += s.graph_json;
      graph_offsets.push_back(graphs.size());
    }
    f.write_strings(schema::kShapeNames, names);
    f.write_strings(schema::kShapePaths, paths);
    f.write_array(schema::kShapePartCounts, H5T_NATIVE_UINT32, parts.data(), parts.size(), sizeof(std::uint32_t));
    f.write_array(schema::kShapeGraphBytes, H5T_NATIVE_UINT8, graphs.data(), graphs.size(), 1);
    f.write_array(schema::kShapeGraphOffsets, H5T_NATIVE_UINT64, graph_offsets.data(), graph_offsets.size(),
                  sizeof(std::uint64_t));

    f.create_group(schema::kSkippedGroup);
    std::vector<std::string> skipped_paths, skipped_reasons;
    for (const SkippedShape& s : manifest_.skipped) {
      skipped_paths.push_back(s.path);
      skipped_reasons.push_back(s.reason);
    }
    f.write_strings(schema::kSkippedPaths, skipped_paths);
    f.write_strings(schema::kSkippedReasons, skipped_reasons);

    f.create_group(schema::kMatricesGroup);
    f.write_matrix(schema::kDirectedEnergy, directed.data(), n, n);
    f.write_matrix(schema::kDistance, distance.data(), n, n);
    distance = {};
    directed = {};

    // Pass 2: the tables in canonical pair order, window by window.
    f.create_group(schema::kCorrGroup);
    const auto pt = detail::pair_row_type(), ppt = detail::part_pair_row_type(), ut = detail::unmatched_row_type(),
               et = detail::error_row_type();
    H5File t = H5File::create(timing_tmp);
    {
      detail::RowWriter pairs(f, schema::kCorrPairs, pt.get(), refs.size(), sizeof(schema::PairRow));
      detail::RowWriter part_pairs(f, schema::kCorrPartPairs, ppt.get(), part_pair_total, sizeof(schema::PartPairRow));
      detail::RowWriter unmatched(f, schema::kCorrUnmatched, ut.get(), unmatched_total, sizeof(schema::UnmatchedRow));
      detail::RowWriter errors(f, schema::kCorrErrors, et.get(), error_total, sizeof(schema::ErrorRow));
      detail::RowWriter seconds(t, schema::kTimingSeconds, H5T_NATIVE_DOUBLE, refs.size(), sizeof(double));
      std::uint64_t pp = 0, um = 0, out_row = 0;
      for (std::size_t w = 0; w < refs.size(); w += window) {
        const std::size_t w_end = std::min(refs.size(), w + window);
        std::vector<std::uint32_t> needed;
        for (std::size_t k = w; k < w_end; ++k) needed.push_back(refs[k].batch);
        std::sort(needed.begin(), needed.end());
        needed.erase(std::unique(needed.begin(), needed.end()), needed.end());
        std::map<std::uint32_t, BatchData> loaded;
        for (std::uint32_t b : needed) loaded.emplace(b, read_tables(H5File::open_read(batch_path(dir_, batches_[b])), true));
        for (std::size_t k = w; k < w_end; ++k) {
          const BatchData& src = loaded.at(refs[k].batch);
          const std::uint32_t r = refs[k].row;
          schema::PairRow row = src.pairs[r];
          for (std::uint64_t q = row.part_pair_begin; q < row.part_pair_begin + row.part_pair_count; ++q)
            part_pairs.push(&src.part_pairs[q]);
          for (std::uint64_t q = row.unmatched_begin; q < row.unmatched_begin + row.unmatched_count; ++q)
            unmatched.push(&src.unmatched[q]);
          if (row.status != static_cast<std::uint8_t>(schema::PairStatus::Ok)) {
            schema::ErrorRow e = error_row(out_row, "(no message)");
            for (const schema::ErrorRow& candidate : src.errors)
              if (candidate.pair_row == r) {
                e = candidate;
                e.pair_row = out_row;
              }
            errors.push(&e);
          }
          row.part_pair_begin = pp;
          row.unmatched_begin = um;
          pp += row.part_pair_count;
          um += row.unmatched_count;
          pairs.push(&row);
          const double sec = r < src.seconds.size() ? src.seconds[r] : 0.0;
          seconds.push(&sec);
          ++out_row;
        }
      }
      pairs.finish();
      part_pairs.finish();
      unmatched.finish();
      errors.finish();
      seconds.finish();
    }
    f.write_array(schema::kCorrRowOffsets, H5T_NATIVE_UINT64, row_offsets.data(), row_offsets.size(), sizeof(std::uint64_t));
    f.close();
    t.attr_f64("/", schema::kAttrWallSeconds, timing.wall_seconds);
    t.attr_u64("/", schema::kAttrRanks, timing.ranks);
    t.attr_u64("/", schema::kAttrThreads, timing.threads_per_rank);
    t.close();
  } catch (const Error& e) {
    std::error_code ec;
    fs::remove(tmp, ec);
    fs::remove(timing_tmp, ec);
    throw IoError(std::string("cannot write consolidated results: ") + e.what());
  }
  publish(tmp, final_path);
  publish(timing_tmp, timing_path);
}

// ---- readers --------------------------------------------------------------------------------------

StoreInfo read_store_info(const fs::path& dir) {
  StoreInfo info;
  info.manifest = read_manifest(dir);
  info.fingerprint = info.manifest.fingerprint();
  const std::uint64_t n = info.manifest.shapes.size();
  info.pair_total = pair_count(n);
  for (const JournalEntry& e : read_journal(dir)) {
    ++info.batches;
    info.pairs_committed += e.pairs;
    const H5File f = H5File::open_read(batch_path(dir, e.file));
    const auto pt = detail::pair_row_type();
    for (const schema::PairRow& r : f.read_vector<schema::PairRow>(schema::kCorrPairs, pt.get()))
      if (r.status != static_cast<std::uint8_t>(schema::PairStatus::Ok)) ++info.pairs_failed;
  }
  std::error_code ec;
  if (fs::exists(dir / schema::kResultsFile, ec)) {
    info.has_results = true;
    const H5File f = H5File::open_read(dir / schema::kResultsFile);
    info.results_pairs = f.read_attr_u64("/", schema::kAttrPairsCommitted);
  }
  if (fs::exists(dir / schema::kTimingFile, ec)) {
    const H5File t = H5File::open_read(dir / schema::kTimingFile);
    info.timing = RunTiming{t.read_attr_f64("/", schema::kAttrWallSeconds),
                            static_cast<std::uint32_t>(t.read_attr_u64("/", schema::kAttrRanks)),
                            static_cast<std::uint32_t>(t.read_attr_u64("/", schema::kAttrThreads))};
  }
  return info;
}

namespace {

bool same_double(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

/// Problems of one table set (a batch or results.h5): CSR ranges, statuses, energies.
void check_tables(const BatchData& b, std::uint64_t n, const std::vector<std::uint32_t>& part_counts, const std::string& where,
                  std::vector<std::string>& problems) {
  std::uint64_t pp = 0, um = 0;
  std::set<std::uint64_t> failed_rows;
  for (const schema::ErrorRow& e : b.errors) failed_rows.insert(e.pair_row);
  for (std::size_t k = 0; k < b.pairs.size(); ++k) {
    const schema::PairRow& r = b.pairs[k];
    const std::uint32_t s = r.source, t = r.target;
    const std::string pair = fmt::format("{}: pair ({}, {})", where, s, t);
    if (!(s < t && t < n)) {
      problems.push_back(pair + " out of range");
      continue;
    }
    if (r.part_pair_begin != pp || r.unmatched_begin != um) problems.push_back(pair + ": correspondence rows are not contiguous");
    pp = r.part_pair_begin + r.part_pair_count;
    um = r.unmatched_begin + r.unmatched_count;
    if (pp > b.part_pairs.size() || um > b.unmatched.size()) {
      problems.push_back(pair + ": correspondence rows past the end of the table");
      return;
    }
    if (r.status == static_cast<std::uint8_t>(schema::PairStatus::Ok)) {
      if (!std::isfinite(r.energy)) problems.push_back(pair + ": ok but energy is not finite");
      if (r.part_pair_count == 0 && r.unmatched_count == 0) problems.push_back(pair + ": ok but has no correspondence");
      for (std::uint64_t q = r.part_pair_begin; q < pp; ++q) {
        const schema::PartPairRow& m = b.part_pairs[q];
        const std::uint32_t sp = m.source_part, tp = m.target_part;
        if ((sp != schema::kNoPart && sp >= part_counts[s]) || (tp != schema::kNoPart && tp >= part_counts[t])) {
          problems.push_back(pair + fmt::format(": part pair ({}, {}) names a part the shapes do not have", sp, tp));
          break;
        }
      }
    } else if (!failed_rows.contains(k)) {
      problems.push_back(pair + ": failed but has no error message");
    }
  }
  if (pp != b.part_pairs.size() || um != b.unmatched.size())
    problems.push_back(where + ": correspondence tables hold rows no pair owns");
}

}  // namespace

StoreCheck check_store(const fs::path& dir) {
  StoreCheck check;
  const RunManifest m = read_manifest(dir);
  const std::uint64_t n = m.shapes.size();
  std::vector<std::uint32_t> part_counts;
  for (const StoreShape& s : m.shapes) part_counts.push_back(s.part_count);

  std::vector<bool> seen(pair_count(n), false);
  std::set<std::string> journaled;
  std::vector<std::string> batch_files;
  for (const JournalEntry& e : read_journal(dir)) {
    const fs::path path = batch_path(dir, e.file);
    journaled.insert(e.file);
    batch_files.push_back(e.file);
    ++check.batches_checked;
    std::error_code ec;
    if (!fs::exists(path, ec)) {
      check.problems.push_back(e.file + ": journaled but missing");
      continue;
    }
    if (file_hash(path) != e.hash) {
      check.problems.push_back(e.file + ": content differs from the journal's hash (modified or damaged)");
      continue;
    }
    try {
      const H5File f = H5File::open_read(path);
      if (f.read_attr_string("/", schema::kAttrFingerprint) != m.fingerprint())
        check.problems.push_back(e.file + ": belongs to another collection");
      const BatchData b = read_tables(f, true);
      if (b.pairs.size() != e.pairs)
        check.problems.push_back(fmt::format("{}: {} pairs but the journal says {}", e.file, b.pairs.size(), e.pairs));
      check_tables(b, n, part_counts, e.file, check.problems);
      for (const schema::PairRow& r : b.pairs) {
        if (!(r.source < r.target && r.target < n)) continue;
        const std::uint64_t k = pair_index(r.source, r.target, n);
        if (seen[k]) check.problems.push_back(fmt::format("{}: pair ({}, {}) is committed twice", e.file, r.source, r.target));
        seen[k] = true;
        ++check.pairs_checked;
      }
    } catch (const Error& err) {
      check.problems.push_back(err.what());
    }
  }
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir / schema::kBatchDir, ec)) {
    const std::string name = entry.path().filename().string();
    if (!journaled.contains(name))
      check.notes.push_back(name + ": not in the journal (a batch in flight when a run stopped); ignored");
  }

  const fs::path results = dir / schema::kResultsFile;
  if (!fs::exists(results, ec)) {
    check.notes.push_back(std::string(schema::kResultsFile) +
                          " not written yet (run allpairs --resume to finish and consolidate)");
    return check;
  }
  try {
    const H5File f = H5File::open_read(results);
    if (f.read_attr_string("/", schema::kAttrFingerprint) != m.fingerprint())
      check.problems.push_back("results.h5: belongs to another collection");
    const BatchData b = read_tables(f, false);
    const std::uint64_t committed = check.pairs_checked;
    if (b.pairs.size() != committed) {
      check.notes.push_back(fmt::format("results.h5 holds {} pairs, the journal {}: consolidate with allpairs --resume",
                                        b.pairs.size(), committed));
    }
    check_tables(b, n, part_counts, "results.h5", check.problems);
    const auto offsets = f.read_vector<std::uint64_t>(schema::kCorrRowOffsets, H5T_NATIVE_UINT64);
    if (offsets.size() != n + 1 || offsets.back() != b.pairs.size())
      check.problems.push_back("results.h5: row_offsets do not cover the pairs");
    const auto dist = f.read_vector<double>(schema::kDistance, H5T_NATIVE_DOUBLE);
    const auto directed = f.read_vector<double>(schema::kDirectedEnergy, H5T_NATIVE_DOUBLE);
    if (dist.size() != n * n || directed.size() != n * n) {
      check.problems.push_back("results.h5: matrices are not n × n");
      return check;
    }
    std::vector<bool> in_results(pair_count(n), false);
    std::uint64_t prev = 0;
    for (std::size_t k = 0; k < b.pairs.size(); ++k) {
      const schema::PairRow& r = b.pairs[k];
      if (!(r.source < r.target && r.target < n)) continue;
      const std::uint64_t idx = pair_index(r.source, r.target, n);
      if (k > 0 && idx <= prev)
        check.problems.push_back(fmt::format("results.h5: pair ({}, {}) out of canonical order", r.source, r.target));
      prev = idx;
      in_results[idx] = true;
      if (!(offsets[r.source] <= k && k < offsets[r.source + 1]))
        check.problems.push_back(fmt::format("results.h5: row_offsets miss pair ({}, {})", r.source, r.target));
      const bool ok = r.status == static_cast<std::uint8_t>(schema::PairStatus::Ok);
      const double nan = std::numeric_limits<double>::quiet_NaN();
      if (!same_double(dist[r.source * n + r.target], ok ? r.energy : nan) ||
          !same_double(dist[r.target * n + r.source], ok ? r.energy : nan) ||
          !same_double(directed[r.source * n + r.target], ok ? r.energy_forward : nan) ||
          !same_double(directed[r.target * n + r.source], ok ? r.energy_backward : nan))
        check.problems.push_back(
            fmt::format("results.h5: matrices disagree with the record of pair ({}, {})", r.source, r.target));
    }
    for (std::uint64_t i = 0; i < n; ++i)
      for (std::uint64_t j = i + 1; j < n; ++j) {
        const std::uint64_t idx = pair_index(i, j, n);
        if (!in_results[idx] && !(std::isnan(dist[i * n + j]) && std::isnan(dist[j * n + i])))
          check.problems.push_back(fmt::format("results.h5: distance ({}, {}) set but the pair has no record", i, j));
        if (seen[idx] && !in_results[idx] && b.pairs.size() == committed)
          check.problems.push_back(fmt::format("results.h5: committed pair ({}, {}) is missing", i, j));
      }
  } catch (const Error& err) {
    check.problems.push_back(err.what());
  }
  return check;
}

DistanceTable read_distances(const fs::path& dir) {
  const H5File f = H5File::open_read(dir / schema::kResultsFile);
  DistanceTable t;
  t.names = f.read_strings(schema::kShapeNames);
  t.distance = f.read_vector<double>(schema::kDistance, H5T_NATIVE_DOUBLE);
  t.directed_energy = f.read_vector<double>(schema::kDirectedEnergy, H5T_NATIVE_DOUBLE);
  return t;
}

std::optional<PairResult> read_pair(const fs::path& dir, std::uint32_t i, std::uint32_t j) {
  if (i == j) return std::nullopt;
  if (i > j) std::swap(i, j);
  const H5File f = H5File::open_read(dir / schema::kResultsFile);
  const auto offsets = f.read_vector<std::uint64_t>(schema::kCorrRowOffsets, H5T_NATIVE_UINT64);
  if (j + 1 >= offsets.size()) throw NotFound(fmt::format("{}: no shape {}", dir.string(), j));
  const std::uint64_t begin = offsets[i], count = offsets[i + 1] - offsets[i];
  const auto pt = detail::pair_row_type();
  std::vector<schema::PairRow> rows(count);
  f.read_rows(schema::kCorrPairs, pt.get(), rows.data(), begin, count);
  const auto it =
      std::lower_bound(rows.begin(), rows.end(), j, [](const schema::PairRow& r, std::uint32_t t) { return r.target < t; });
  if (it == rows.end() || it->target != j) return std::nullopt;
  const schema::PairRow row = *it;
  PairResult out;
  out.source = row.source;
  out.target = row.target;
  out.ok = row.status == static_cast<std::uint8_t>(schema::PairStatus::Ok);
  out.reversed = row.reversed != 0;
  out.energy = row.energy;
  out.energy_forward = row.energy_forward;
  out.energy_backward = row.energy_backward;
  out.deformation = row.deformation;
  out.connectivity = row.connectivity;
  out.split = row.split;
  const auto ppt = detail::part_pair_row_type(), ut = detail::unmatched_row_type();
  out.part_pairs.resize(row.part_pair_count);
  f.read_rows(schema::kCorrPartPairs, ppt.get(), out.part_pairs.data(), row.part_pair_begin, row.part_pair_count);
  out.unmatched.resize(row.unmatched_count);
  f.read_rows(schema::kCorrUnmatched, ut.get(), out.unmatched.data(), row.unmatched_begin, row.unmatched_count);
  if (!out.ok) {
    const auto et = detail::error_row_type();
    const std::uint64_t row_index = begin + static_cast<std::uint64_t>(it - rows.begin());
    for (const schema::ErrorRow& e : f.read_vector<schema::ErrorRow>(schema::kCorrErrors, et.get()))
      if (e.pair_row == row_index) out.error.assign(e.message, strnlen(e.message, sizeof e.message));
  }
  return out;
}

}  // namespace topomorph::storage
