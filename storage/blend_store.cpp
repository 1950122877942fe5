// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the writer of a blend run — manifest, commits, consolidation into blends.h5.
#include "storage/blend_store.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <tuple>

#include "core/common/errors.h"
#include "core/graph/structure_graph.h"
#include "storage/blend_graph_codec.h"
#include "storage/durable_file.h"
#include "storage/file_util.h"
#include "storage/hdf5_file.h"
#include "storage/hdf5_library.h"
#include "storage/json_fields.h"
#include "storage/parallel_for.h"
#include "storage/result_schema.h"
#include "storage/run_parameters.h"

namespace topomorph::storage {
namespace fs = std::filesystem;
using detail::H5File;
using nlohmann::json;

namespace {

const char* split_name(SplitForm s) {
  switch (s) {
    case SplitForm::Clone:
      return "clone";
    case SplitForm::Cut:
      return "cut";
    case SplitForm::None:
      break;
  }
  return "none";
}

template <typename T>
void write_column(H5File& f, const std::string& name, hid_t type, const std::vector<T>& v) {
  f.write_array(name, type, v.data(), v.size(), sizeof(T));
}

}  // namespace

std::string BlendManifest::fingerprint() const {
  std::string identity;
  const auto text = [&identity](const std::string& s) { identity += std::to_string(s.size()) + ":" + s + "\n"; };
  for (const BlendShapeEntry& shape : shapes) {
    text(shape.name);
    text(shape.graph_json);
  }
  for (const BlendPairManifest& pair : pairs) {
    identity += fmt::format("pair {} {}\n", pair.source, pair.target);
    text(pair.correspondence_json);
    text(pair.error);
    for (const std::string& n : pair.nodes) identity += "node " + n + "\n";
    for (const BlendManifestOp& op : pair.ops)
      identity += "op " + op.kind + " " + fmt::format("{}", fmt::join(op.nodes, ",")) + "\n";
  }
  text(parameters);
  identity += fmt::format("seed={} paths={} inbetweens={} distinct={}\n", seed, paths, inbetweens, distinct);
  return content_hash(identity);
}

std::uint32_t BlendManifest::add_shape(const std::string& name, const std::string& path, const std::string& graph_json) {
  for (std::size_t i = 0; i < shapes.size(); ++i)
    if (shapes[i].name == name) return static_cast<std::uint32_t>(i);
  shapes.push_back({name, path, graph_json});
  return static_cast<std::uint32_t>(shapes.size() - 1);
}

std::string format_blend_correspondence(const Correspondence& c, const StructureGraph& source, const StructureGraph& target) {
  json matches = json::array();
  for (const PartMatch& m : c.matches) {
    json s = json::array(), t = json::array();
    for (PartId p : m.source) s.push_back(source.parts[p].name);
    for (PartId p : m.target) t.push_back(target.parts[p].name);
    json jm = {{"source", s}, {"target", t}, {"split", split_name(m.split)}};
    if (!m.pieces.empty()) jm["pieces"] = m.pieces;
    matches.push_back(jm);
  }
  return json({{"matches", matches}}).dump();
}

Correspondence parse_blend_correspondence(std::string_view text, const StructureGraph& source, const StructureGraph& target,
                                          std::string_view name) {
  Correspondence c;
  try {
    const json j = json::parse(text);
    for (const json& jm : j.at("matches")) {
      PartMatch m;
      m.origin = MatchOrigin::Given;
      for (const auto& [side, graph, key] : {std::tuple{&m.source, &source, "source"}, std::tuple{&m.target, &target, "target"}})
        for (const json& n : jm.at(key)) {
          const std::string part = n.get<std::string>();
          const auto id = graph->find_part(part);
          if (!id) throw NotFound(fmt::format("{}: shape {} has no part '{}'", name, graph->name, part));
          side->push_back(*id);
        }
      const std::string split = jm.at("split").get<std::string>();
      m.split = split == "clone" ? SplitForm::Clone : split == "cut" ? SplitForm::Cut : SplitForm::None;
      if (split != "clone" && split != "cut" && split != "none") throw FormatError(fmt::format("{}: split '{}'", name, split));
      if (jm.contains("pieces")) m.pieces = jm.at("pieces").get<std::vector<std::uint16_t>>();
      c.matches.push_back(std::move(m));
    }
  } catch (const json::exception& e) {
    throw FormatError(fmt::format("{}: malformed correspondence ({})", name, e.what()));
  }
  return c;
}

std::string format_blend_manifest(const BlendManifest& m) {
  json j;
  j["format"] = schema::kBlendFormatName;
  j["schema_version"] = schema::kBlendVersion;
  j["run_kind"] = schema::kRunBlend;
  j["run_fingerprint"] = m.fingerprint();
  j["pair_selection"] = m.pair_selection;
  j["seed"] = m.seed;
  j["paths"] = m.paths;
  j["inbetweens"] = m.inbetweens;
  j["distinct"] = m.distinct;
  j[schema::kManifestParameters] = parameter_lines(m.parameters);
  j["shapes"] = json::array();
  for (const BlendShapeEntry& s : m.shapes) j["shapes"].push_back({{"name", s.name}, {"path", s.path}, {"graph", s.graph_json}});
  j["pairs"] = json::array();
  for (const BlendPairManifest& p : m.pairs) {
    json jp = {{"source", p.source},
               {"target", p.target},
               {"correspondence", {{"origin", p.correspondence_origin}, {"json", p.correspondence_json}}},
               {"error", p.error},
               {"nodes", p.nodes},
               {"ops", json::array()}};
    for (const BlendManifestOp& op : p.ops) jp["ops"].push_back({{"kind", op.kind}, {"nodes", op.nodes}});
    j["pairs"].push_back(std::move(jp));
  }
  j["topomorph_version"] = m.tool_version;
  return j.dump(1) + "\n";
}

BlendManifest read_blend_manifest(const fs::path& dir) {
  const fs::path path = dir / schema::kManifestFile;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw MissingInput(dir.string() + ": not a topomorph blend run (no " + schema::kManifestFile + ")");
  json j;
  try {
    j = json::parse(read_file(path));
  } catch (const json::exception& e) {
    throw StoreError(path.string() + ": unreadable manifest (" + e.what() + ")");
  }
  if (!j.is_object() || member_or<std::string>(j, "format", "") != schema::kBlendFormatName ||
      member_or<std::string>(j, "run_kind", "") != schema::kRunBlend)
    throw StoreError(path.string() + ": not a topomorph blend run manifest");
  if (const int version = member_or<int>(j, "schema_version", 0); version != schema::kBlendVersion)
    throw StoreError(fmt::format("{}: blend run of schema version {}, this topomorph reads version {}", path.string(), version,
                                 schema::kBlendVersion));
  BlendManifest m;
  try {
    m.pair_selection = member_or<std::string>(j, "pair_selection", "");
    m.seed = j.at("seed").get<std::uint64_t>();
    m.paths = j.at("paths").get<std::uint32_t>();
    m.inbetweens = j.at("inbetweens").get<std::uint32_t>();
    m.distinct = j.at("distinct").get<std::uint32_t>();
    for (const json& line : j.at(schema::kManifestParameters)) m.parameters += line.get<std::string>() + "\n";
    for (const json& s : j.at("shapes"))
      m.shapes.push_back({s.at("name").get<std::string>(), s.at("path").get<std::string>(), s.at("graph").get<std::string>()});
    for (const json& jp : j.at("pairs")) {
      BlendPairManifest p;
      p.source = jp.at("source").get<std::uint32_t>();
      p.target = jp.at("target").get<std::uint32_t>();
      p.correspondence_origin = jp.at("correspondence").at("origin").get<std::string>();
      p.correspondence_json = jp.at("correspondence").at("json").get<std::string>();
      p.error = jp.at("error").get<std::string>();
      p.nodes = jp.at("nodes").get<std::vector<std::string>>();
      for (const json& op : jp.at("ops"))
        p.ops.push_back({op.at("kind").get<std::string>(), op.at("nodes").get<std::vector<std::uint32_t>>()});
      if (p.source >= m.shapes.size() || p.target >= m.shapes.size())
        throw StoreError(fmt::format("{}: pair {} names shape {} or {} of {}", path.string(), m.pairs.size(), p.source, p.target,
                                     m.shapes.size()));
      m.pairs.push_back(std::move(p));
    }
    m.tool_version = member_or<std::string>(j, "topomorph_version", "");
  } catch (const json::exception& e) {
    throw StoreError(path.string() + ": malformed manifest (" + e.what() + ")");
  }
  if (m.pairs.empty()) throw StoreError(path.string() + ": a blend run without pairs");
  if (m.fingerprint() != member_or<std::string>(j, "run_fingerprint", ""))
    throw StoreError(path.string() + ": run fingerprint does not match its content (edited or damaged)");
  return m;
}

namespace {

/// Why two manifests of different fingerprints differ, for people.
std::string manifest_difference(const fs::path& dir, const BlendManifest& old, const BlendManifest& now) {
  if (old.pairs.size() != now.pairs.size())
    return fmt::format("it blends {} pairs, this run {}", old.pairs.size(), now.pairs.size());
  for (std::size_t q = 0; q < old.pairs.size(); ++q)
    if (old.source_name(q) != now.source_name(q) || old.target_name(q) != now.target_name(q))
      return fmt::format("its pair {} is {} -> {}, in this run {} -> {}", q, old.source_name(q), old.target_name(q),
                         now.source_name(q), now.target_name(q));
  if (old.seed != now.seed || old.paths != now.paths || old.inbetweens != now.inbetweens || old.distinct != now.distinct)
    return fmt::format("it has seed {}, {} paths, {} in-betweens, k {}; this run seed {}, {} paths, {} in-betweens, k {}",
                       old.seed, old.paths, old.inbetweens, old.distinct, now.seed, now.paths, now.inbetweens, now.distinct);
  if (const std::string p = parameter_mismatch("run " + dir.string(), old.parameters, now.parameters); !p.empty()) return p;
  for (std::size_t q = 0; q < old.pairs.size(); ++q)
    if (old.pairs[q] != now.pairs[q] || old.shapes[old.pairs[q].source] != now.shapes[now.pairs[q].source] ||
        old.shapes[old.pairs[q].target] != now.shapes[now.pairs[q].target])
      return fmt::format("pair {} ({} -> {}): its shapes, correspondence or plan differ", q, old.source_name(q),
                         old.target_name(q));
  return "its shapes, correspondences or plans differ";
}

}  // namespace

BlendStore BlendStore::open(const fs::path& dir, BlendManifest manifest, bool resume) {
  TOPOMORPH_CHECK(manifest.paths >= 1, "a blend run needs at least one path per pair");
  TOPOMORPH_CHECK(!manifest.pairs.empty(), "a blend run needs at least one pair");
  for (const BlendPairManifest& p : manifest.pairs)
    TOPOMORPH_CHECK(p.source < manifest.shapes.size() && p.target < manifest.shapes.size(),
                    fmt::format("pair names shape {} or {} of {}", p.source, p.target, manifest.shapes.size()));
  BlendStore store;
  std::error_code ec;
  if (!fs::exists(dir / schema::kManifestFile, ec)) {
    if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) throw CannotCreate(dir.string() + ": exists and is not a folder");
    if (fs::exists(dir, ec) && !is_empty_dir(dir))
      throw StoreError(dir.string() + ": folder is not empty and is not a topomorph blend run; choose another --out");
    fs::create_directories(dir / schema::kBatchDir, ec);
    if (ec) throw CannotCreate(dir.string() + ": cannot create the run folder (" + ec.message() + ")");
    write_file_atomically(dir / schema::kManifestFile, format_blend_manifest(manifest));
  } else {
    const BlendManifest old = read_blend_manifest(dir);
    if (old.fingerprint() != manifest.fingerprint())
      throw StoreError(fmt::format("{}: refusing to mix runs: {}; use a new run folder", dir.string(),
                                   manifest_difference(dir, old, manifest)));
    if (!resume)
      throw StoreError(dir.string() + ": already holds this blend run; pass --resume to continue it, or choose another folder");
    manifest = old;
  }
  store.manifest_ = std::move(manifest);
  store.log_.emplace(BatchLog::open(dir, {schema::kRunBlend, store.manifest_.fingerprint(), 0}, store.manifest_.task_total()));
  return store;
}

void BlendStore::commit(std::vector<TaskRecord> records) { log_->commit(std::move(records)); }

namespace {

BlendRecord decode_checked(std::uint64_t task, std::string_view bytes, std::uint32_t paths) {
  BlendRecord r = decode_blend_record(bytes);
  if (static_cast<std::uint64_t>(r.pair) * paths + r.path != task || r.path >= paths)
    throw StoreError(fmt::format("record of task {} is pair {} path {}", task, r.pair, r.path));
  return r;
}

}  // namespace

std::vector<BlendRecord> BlendStore::records() const {
  std::vector<BlendRecord> out;
  log_->for_each_in_task_order(0, [&](std::uint64_t task, std::string_view bytes, double) {
    out.push_back(decode_checked(task, bytes, manifest_.paths));
  });
  return out;
}

void BlendStore::for_each_pair(
    const std::function<void(std::uint32_t pair, const std::vector<BlendRecord>& records)>& visit) const {
  visit_pairs([&](std::uint32_t pair, std::vector<BlendRecord>& records) { visit(pair, records); });
}

void BlendStore::visit_pairs(const std::function<void(std::uint32_t pair, std::vector<BlendRecord>& records)>& visit) const {
  std::vector<BlendRecord> current;
  std::uint32_t next = 0;  // the next pair to visit
  const auto flush_until = [&](std::uint32_t pair) {
    for (; next < pair; ++next) {
      visit(next, current);
      current.clear();
    }
  };
  // Records arrive one at a time in task order, so memory stays at about one pair's records.
  log_->for_each_in_task_order(0, [&](std::uint64_t task, std::string_view bytes, double) {
    BlendRecord r = decode_checked(task, bytes, manifest_.paths);
    flush_until(r.pair);
    current.push_back(std::move(r));
  });
  flush_until(static_cast<std::uint32_t>(manifest_.pairs.size()));
}

namespace {

/// Bytes per compressed chunk of the in-between graph texts (~16 KB of JSON per kept in-between,
/// most of blends.h5). The store's 4096-row chunks are 4 KiB here: deflate then restarts every
/// 4 KiB, costs 1.7x the CPU and keeps half the ratio of 256 KiB chunks (measured on a batch of 64
/// paths: 0.66 s and 6.8 MB against 0.38 s and 3.4 MB for 20 MB of records); a reader of one graph
/// inflates at most two 256 KiB chunks.
constexpr std::size_t kGraphChunkBytes = std::size_t{256} << 10;
/// Pairs whose distinct selections are computed together on the first pass.
constexpr std::size_t kSelectWindowPairs = 8;

/// How consolidation names an in-between graph in its errors.
std::string graph_name(std::uint32_t pair, const BlendRecord& rec, const BlendInBetweenRecord& b) {
  return fmt::format("pair {} path {} in-between {} graph", pair, rec.path, b.index);
}

/// The native texts of a run's in-between graphs between consolidation's two passes, as the
/// deflated chunks of blends.h5's graph column: the first pass appends the texts in row order and
/// deflates the chunks as they fill (deflate_chunk_like_hdf5, a pair's chunks in parallel) into a
/// scratch file beside blends.h5; the second pass hands them to the column's RowWriter in order
/// (RowWriter::deflated_from), which writes them at the moments it would have deflated and written
/// them, so blends.h5 keeps its bytes while the texts are neither spooled raw nor read back.
/// Disk: the deflated chunks (about a fifth of the texts); memory: one pair's chunks while they
/// are deflated, the raw first chunk (it is written through HDF5's cache) and one size per text.
class GraphChunkSpool {
 public:
  explicit GraphChunkSpool(fs::path path) : path_(std::move(path)) {
    file_ = std::fopen(path_.c_str(), "w+b");
    if (file_ == nullptr) throw CannotCreate(path_.string() + ": cannot create the consolidation scratch file");
  }
  GraphChunkSpool(const GraphChunkSpool&) = delete;
  GraphChunkSpool& operator=(const GraphChunkSpool&) = delete;
  ~GraphChunkSpool() {
    std::fclose(file_);
    std::error_code ec;
    fs::remove(path_, ec);
  }
  /// The next text in row order (first pass).
  void append(const std::string& text) {
    sizes_.push_back(text.size());
    total_ += text.size();
    for (std::size_t at = 0; at < text.size();) {
      const std::size_t take = std::min(text.size() - at, kGraphChunkBytes - filling_.size());
      filling_.insert(filling_.end(), text.data() + at, text.data() + at + take);
      at += take;
      if (filling_.size() == kGraphChunkBytes) {
        full_.push_back(std::move(filling_));
        filling_ = std::vector<char>();
        filling_.reserve(kGraphChunkBytes);
      }
    }
  }
  /// Deflates the chunks filled so far, in parallel, and spools them in order.
  void deflate_full(const ParallelFor& parallel) { deflate(parallel, kGraphChunkBytes); }
  /// After the last text: the last chunk too (partial: zero-padded as HDF5 pads it), then back to
  /// the first chunk for chunk().
  void finish(const ParallelFor& parallel) {
    if (!filling_.empty()) full_.push_back(std::move(filling_));
    filling_ = std::vector<char>();
    deflate(parallel, static_cast<std::size_t>(std::min<std::uint64_t>(kGraphChunkBytes, total_)));
    if (std::fflush(file_) != 0 || std::fseek(file_, 0, SEEK_SET) != 0) fail("rewind");
  }
  /// Bytes of every text.
  [[nodiscard]] std::uint64_t total() const { return total_; }
  /// The next text's size (second pass). \throw StoreError when it has more rows than the first
  std::uint64_t next_size() {
    if (sizes_read_ == sizes_.size())
      throw StoreError(fmt::format("{} in-betweens on the first pass, more on the second (batches changed?)", sizes_.size()));
    return sizes_[sizes_read_++];
  }
  /// Deflated chunk `k` (second pass, in order), and for k = 0 its raw bytes in `*raw`.
  std::vector<unsigned char> chunk(std::size_t k, std::vector<char>* raw) {
    if (k != chunks_read_ || k >= deflated_sizes_.size())
      throw StoreError(fmt::format("graph chunk {} asked for, {} spooled and {} read (batches changed?)", k,
                                   deflated_sizes_.size(), chunks_read_));
    std::vector<unsigned char> bytes(deflated_sizes_[chunks_read_++]);
    if (std::fread(bytes.data(), 1, bytes.size(), file_) != bytes.size()) fail("read");
    if (raw != nullptr) *raw = first_raw_;
    return bytes;
  }

 private:
  void deflate(const ParallelFor& parallel, std::size_t chunk_bytes) {
    if (full_.empty()) return;
    if (deflated_sizes_.empty()) first_raw_ = full_.front();
    std::vector<std::vector<unsigned char>> deflated(full_.size());
    std::vector<char> ok(full_.size(), 1);
    run_parallel(parallel, full_.size(),
                 [&](std::size_t i) { ok[i] = detail::deflate_chunk_like_hdf5(full_[i], chunk_bytes, deflated[i]) ? 1 : 0; });
    for (std::size_t i = 0; i < deflated.size(); ++i) {
      if (ok[i] == 0) throw IoError(fmt::format("{}: deflate failed (zlib) for graph chunk {}", path_.string(), i));
      if (std::fwrite(deflated[i].data(), 1, deflated[i].size(), file_) != deflated[i].size()) fail("write");
      deflated_sizes_.push_back(deflated[i].size());
    }
    full_.clear();
  }
  [[noreturn]] void fail(const char* what) const {
    throw IoError(fmt::format("{}: cannot {} the consolidation scratch file", path_.string(), what));
  }
  fs::path path_;
  std::FILE* file_ = nullptr;
  std::vector<char> filling_;                  ///< the chunk being filled
  std::vector<std::vector<char>> full_;        ///< filled chunks not deflated yet
  std::vector<char> first_raw_;                ///< chunk 0 as it was filled
  std::vector<std::uint64_t> sizes_;           ///< per text
  std::vector<std::uint64_t> deflated_sizes_;  ///< per spooled chunk
  std::uint64_t total_ = 0;
  std::size_t sizes_read_ = 0, chunks_read_ = 0;
};

/// uint8 texts back to back and their n+1 offsets.
void write_texts(H5File& f, const char* offsets_name, const char* bytes_name, const std::vector<const std::string*>& texts) {
  std::string bytes;
  std::vector<std::uint64_t> offsets{0};
  for (const std::string* t : texts) {
    bytes += *t;
    offsets.push_back(bytes.size());
  }
  write_column(f, offsets_name, H5T_NATIVE_UINT64, offsets);
  f.write_array(bytes_name, H5T_NATIVE_UINT8, bytes.data(), bytes.size(), 1);
}

}  // namespace

void BlendStore::consolidate(const BlendSelector& select, const ParallelFor& parallel) const {
  const BlendManifest& m = manifest_;
  const std::size_t pair_count = m.pairs.size();
  const std::size_t n = m.paths;
  const std::size_t tasks = pair_count * n;
  // Pass 1, every record once: the path columns (one row per task; tasks not committed have status
  // 2 and no rows), each pair's selection, and the sizes of the in-between columns. Memory: the
  // path columns and one pair's records, never the in-betweens of the run.
  std::vector<std::uint64_t> seed(tasks, 0), ib_offsets(tasks + 1, 0), slot_offsets(tasks + 1, 0), slot_op_offsets{0};
  std::vector<std::uint8_t> status(tasks, schema::kBlendPathNotCommitted);
  std::vector<double> score(tasks, 0.0);
  std::vector<std::uint32_t> rank(tasks, 0xffffffffu), sampled(tasks, 0), kept(tasks, 0), rg(tasks, 0), rp(tasks, 0),
      rc(tasks, 0), slot_ops;
  std::vector<std::string> errors(tasks, "not computed");
  std::vector<std::uint32_t> ranking;
  std::vector<std::uint64_t> ranking_offsets{0}, distinct_offsets{0}, local_t_offsets{0};
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> distinct_of(pair_count);
  std::uint64_t committed = 0, ib_rows = 0, local_t_total = 0, graph_bytes = 0;

  const auto absorb = [&](std::uint32_t q, const std::vector<BlendRecord>& records, BlendSelection selection) {
    const std::size_t nodes = m.pairs[q].nodes.size();
    for (std::size_t r = 0; r < selection.ranking.size(); ++r) {
      TOPOMORPH_CHECK(selection.ranking[r] < n, fmt::format("pair {}: ranked path {} out of range", q, selection.ranking[r]));
      rank[q * n + selection.ranking[r]] = static_cast<std::uint32_t>(r);
    }
    ranking.insert(ranking.end(), selection.ranking.begin(), selection.ranking.end());
    ranking_offsets.push_back(ranking.size());
    std::size_t next = 0;  // selection.distinct position
    committed += records.size();
    for (const BlendRecord& rec : records) {
      const std::size_t row_of_path = q * n + rec.path;
      seed[row_of_path] = rec.seed;
      status[row_of_path] = rec.ok ? 0 : 1;
      score[row_of_path] = rec.score;
      sampled[row_of_path] = rec.sampled;
      kept[row_of_path] = rec.kept;
      rg[row_of_path] = rec.rejected_global;
      rp[row_of_path] = rec.rejected_group;
      rc[row_of_path] = rec.rejected_contact;
      errors[row_of_path] = rec.ok ? "" : rec.error;
      for (const auto& slot : rec.order.slots) {
        for (BlendOpId op : slot) slot_ops.push_back(op.value);
        slot_op_offsets.push_back(slot_ops.size());
      }
      slot_offsets[row_of_path + 1] = rec.order.slots.size();
      ib_offsets[row_of_path + 1] = rec.inbetweens.size();
      for (const BlendInBetweenRecord& b : rec.inbetweens) {
        TOPOMORPH_CHECK(b.local_t.size() == nodes, fmt::format("pair {} path {} in-between {}: {} local times for {} nodes", q,
                                                               rec.path, b.index, b.local_t.size(), nodes));
        ++ib_rows;
        local_t_total += b.local_t.size();
        if (next < selection.distinct.size() && selection.distinct[next].first == rec.path &&
            selection.distinct[next].second == b.index)
          ++next;
      }
    }
    if (next != selection.distinct.size())
      throw StoreError(
          fmt::format("pair {}: distinct in-between {} of {} is not a committed in-between (or not in (path, index) order)", q,
                      next + 1, selection.distinct.size()));
    distinct_of[q] = std::move(selection.distinct);
    distinct_offsets.push_back(distinct_offsets.back() + distinct_of[q].size());
    local_t_offsets.push_back(local_t_total);
  };
  // The selections of kSelectWindowPairs pairs at a time are computed in parallel (k-medoids over
  // each pair's descriptors), then absorbed in pair order. The window's records drop the graph
  // bytes the selection does not read (it reads a graph only for an in-between without a
  // descriptor), so memory stays at one pair's records and texts plus the window's descriptors.
  // Each pair's in-between graphs are written as native text once, here, a few at a time in
  // parallel, and appended in row order to the spool, which deflates the graph column's chunks as
  // they fill (the column's size must be known before it is created; the second pass writes the
  // spooled chunks).
  struct WindowPair {
    std::uint32_t pair = 0;
    std::vector<BlendRecord> records;
    BlendSelection selection;
  };
  std::vector<WindowPair> window;
  const auto absorb_window = [&] {
    run_parallel(parallel, window.size(),
                 [&](std::size_t i) { window[i].selection = select(window[i].pair, window[i].records); });
    for (WindowPair& w : window) absorb(w.pair, w.records, std::move(w.selection));
    window.clear();
  };
  GraphChunkSpool spool(temporary_path(dir() / "blends-graphs.spool"));
  std::vector<BlendInBetweenRecord*> pair_rows;
  std::vector<std::string> texts;
  visit_pairs([&](std::uint32_t q, std::vector<BlendRecord>& records) {
    pair_rows.clear();
    std::vector<const BlendRecord*> owners;
    for (BlendRecord& rec : records)
      for (BlendInBetweenRecord& b : rec.inbetweens) {
        pair_rows.push_back(&b);
        owners.push_back(&rec);
      }
    texts.assign(pair_rows.size(), std::string());
    run_parallel(parallel, pair_rows.size(), [&](std::size_t i) {
      texts[i] = blend_graph_json(pair_rows[i]->graph, graph_name(q, *owners[i], *pair_rows[i]));
    });
    for (std::size_t i = 0; i < texts.size(); ++i) {
      spool.append(texts[i]);
      graph_bytes += texts[i].size();
      if (pair_rows[i]->descriptor) std::string().swap(pair_rows[i]->graph);
    }
    spool.deflate_full(parallel);
    window.push_back({q, std::move(records), {}});
    if (window.size() == kSelectWindowPairs) absorb_window();
  });
  absorb_window();
  spool.finish(parallel);
  for (std::size_t t = 0; t < tasks; ++t) {
    ib_offsets[t + 1] += ib_offsets[t];
    slot_offsets[t + 1] += slot_offsets[t];
  }
  std::vector<std::string> shape_names, node_names, op_kinds, origins, pair_errors;
  std::vector<const std::string*> shape_graphs, correspondences;
  std::vector<std::uint32_t> pair_source, pair_target, op_nodes;
  std::vector<std::uint64_t> node_offsets{0}, op_offsets{0}, op_node_offsets{0};
  for (const BlendShapeEntry& s : m.shapes) {
    shape_names.push_back(s.name);
    shape_graphs.push_back(&s.graph_json);
  }
  for (const BlendPairManifest& p : m.pairs) {
    pair_source.push_back(p.source);
    pair_target.push_back(p.target);
    origins.push_back(p.correspondence_origin);
    pair_errors.push_back(p.error);
    correspondences.push_back(&p.correspondence_json);
    node_names.insert(node_names.end(), p.nodes.begin(), p.nodes.end());
    node_offsets.push_back(node_names.size());
    for (const BlendManifestOp& op : p.ops) {
      op_kinds.push_back(op.kind);
      op_nodes.insert(op_nodes.end(), op.nodes.begin(), op.nodes.end());
      op_node_offsets.push_back(op_nodes.size());
    }
    op_offsets.push_back(op_kinds.size());
  }

  const fs::path tmp = temporary_path(dir() / schema::kBlendsFile);
  try {
    H5File f = H5File::create(tmp);
    f.attr_string("/", schema::kAttrFormat, schema::kBlendFormatName);
    f.attr_u64("/", schema::kAttrVersion, schema::kBlendVersion);
    f.attr_string("/", schema::kAttrRunFingerprintRoot, m.fingerprint());
    f.attr_string("/", schema::kAttrPairSelection, m.pair_selection);
    f.attr_u64("/", schema::kAttrSeed, m.seed);
    f.attr_u64("/", schema::kAttrBlendPairCount, pair_count);
    f.attr_u64("/", schema::kAttrPathCount, m.paths);
    f.attr_u64("/", schema::kAttrInBetweensPerPath, m.inbetweens);
    f.attr_u64("/", schema::kAttrDistinctK, m.distinct);
    f.attr_u64("/", schema::kAttrPathsCommitted, committed);
    f.attr_u64("/", schema::kAttrComplete, committed == tasks ? 1 : 0);
    f.attr_string("/", schema::kAttrParameters, json({{schema::kManifestParameters, parameter_lines(m.parameters)}}).dump());
    f.attr_string("/", schema::kAttrToolVersion, m.tool_version);
    f.attr_string("/", schema::kAttrHdf5Version, hdf5_version());

    f.create_group(schema::kBlendInputsGroup);
    f.write_strings(schema::kBlendShapeNames, shape_names);
    write_texts(f, schema::kBlendGraphOffsets, schema::kBlendGraphs, shape_graphs);

    f.create_group(schema::kBlendPairsGroup);
    write_column(f, schema::kBlendPairSource, H5T_NATIVE_UINT32, pair_source);
    write_column(f, schema::kBlendPairTarget, H5T_NATIVE_UINT32, pair_target);
    f.write_strings(schema::kBlendPairOrigins, origins);
    f.write_strings(schema::kBlendPairErrors, pair_errors);
    write_texts(f, schema::kBlendCorrespondenceOffsets, schema::kBlendCorrespondences, correspondences);
    write_column(f, schema::kBlendPairNodeOffsets, H5T_NATIVE_UINT64, node_offsets);
    write_column(f, schema::kBlendPairOpOffsets, H5T_NATIVE_UINT64, op_offsets);
    write_column(f, schema::kBlendPairRankingOffsets, H5T_NATIVE_UINT64, ranking_offsets);
    write_column(f, schema::kBlendPairDistinctOffsets, H5T_NATIVE_UINT64, distinct_offsets);
    write_column(f, schema::kBlendPairLocalTOffsets, H5T_NATIVE_UINT64, local_t_offsets);

    f.create_group(schema::kBlendPlanGroup);
    f.write_strings(schema::kBlendNodeNames, node_names);
    f.write_strings(schema::kBlendOpKinds, op_kinds);
    write_column(f, schema::kBlendOpNodeOffsets, H5T_NATIVE_UINT64, op_node_offsets);
    write_column(f, schema::kBlendOpNodes, H5T_NATIVE_UINT32, op_nodes);

    f.create_group(schema::kBlendPathsGroup);
    write_column(f, schema::kBlendPathSeed, H5T_NATIVE_UINT64, seed);
    write_column(f, schema::kBlendPathStatus, H5T_NATIVE_UINT8, status);
    write_column(f, schema::kBlendPathScore, H5T_NATIVE_DOUBLE, score);
    write_column(f, schema::kBlendPathRank, H5T_NATIVE_UINT32, rank);
    write_column(f, schema::kBlendPathSampled, H5T_NATIVE_UINT32, sampled);
    write_column(f, schema::kBlendPathKept, H5T_NATIVE_UINT32, kept);
    write_column(f, schema::kBlendPathRejectedGlobal, H5T_NATIVE_UINT32, rg);
    write_column(f, schema::kBlendPathRejectedGroup, H5T_NATIVE_UINT32, rp);
    write_column(f, schema::kBlendPathRejectedContact, H5T_NATIVE_UINT32, rc);
    f.write_strings(schema::kBlendPathErrors, errors);
    write_column(f, schema::kBlendRanking, H5T_NATIVE_UINT32, ranking);
    write_column(f, schema::kBlendPathInBetweenOffsets, H5T_NATIVE_UINT64, ib_offsets);
    write_column(f, schema::kBlendPathSlotOffsets, H5T_NATIVE_UINT64, slot_offsets);
    write_column(f, schema::kBlendSlotOpOffsets, H5T_NATIVE_UINT64, slot_op_offsets);
    write_column(f, schema::kBlendSlotOps, H5T_NATIVE_UINT32, slot_ops);

    // Pass 2, every record again: the in-between columns streamed row by row, each compressed
    // chunk written once (memory: one chunk per column and one pair's records).
    f.create_group(schema::kBlendInBetweensGroup);
    std::vector<std::uint64_t> distinct_rows;
    {
      using detail::RowWriter;
      RowWriter ib_pair(f, schema::kBlendIbPair, H5T_NATIVE_UINT32, ib_rows, 4),
          ib_path(f, schema::kBlendIbPath, H5T_NATIVE_UINT32, ib_rows, 4),
          ib_index(f, schema::kBlendIbIndex, H5T_NATIVE_UINT32, ib_rows, 4),
          ib_t(f, schema::kBlendIbT, H5T_NATIVE_DOUBLE, ib_rows, 8);
      detail::MatrixRowWriter deviations(f, schema::kBlendIbDeviations, ib_rows, 3);
      RowWriter flags(f, schema::kBlendIbFlags, H5T_NATIVE_UINT8, ib_rows, 1),
          groups_checked(f, schema::kBlendIbGroupsChecked, H5T_NATIVE_UINT32, ib_rows, 4),
          contacts_checked(f, schema::kBlendIbContactsChecked, H5T_NATIVE_UINT32, ib_rows, 4),
          ib_score(f, schema::kBlendIbScore, H5T_NATIVE_DOUBLE, ib_rows, 8),
          distinct(f, schema::kBlendIbDistinct, H5T_NATIVE_UINT8, ib_rows, 1),
          local_t(f, schema::kBlendIbLocalT, H5T_NATIVE_DOUBLE, local_t_total, 8),
          graph_offsets(f, schema::kBlendIbGraphOffsets, H5T_NATIVE_UINT64, ib_rows + 1, 8),
          graphs(f, schema::kBlendIbGraphs, H5T_NATIVE_UINT8, graph_bytes, 1, kGraphChunkBytes);
      graphs.deflate_with(parallel);
      graphs.deflated_from([&spool](std::size_t k, std::vector<char>* raw) { return spool.chunk(k, raw); });
      std::uint64_t row = 0, graph_end = 0;
      graph_offsets.push(&graph_end);
      for_each_pair([&](std::uint32_t q, const std::vector<BlendRecord>& records) {
        const auto& chosen = distinct_of[q];
        std::size_t next = 0;
        for (const BlendRecord& rec : records)
          for (const BlendInBetweenRecord& b : rec.inbetweens) {
            const std::uint64_t graph_size = spool.next_size();
            ib_pair.push(&q);
            ib_path.push(&rec.path);
            ib_index.push(&b.index);
            ib_t.push(&b.t);
            const double dev[3] = {b.scores.global_symmetry, b.scores.group_symmetry, b.scores.contact};
            deviations.push(dev);
            const auto flag = static_cast<std::uint8_t>((b.scores.global_checked ? 1 : 0) | (b.scores.global_rejected ? 2 : 0) |
                                                        (b.scores.group_rejected ? 4 : 0) | (b.scores.contact_rejected ? 8 : 0));
            flags.push(&flag);
            groups_checked.push(&b.scores.groups_checked);
            contacts_checked.push(&b.scores.contacts_checked);
            const double s = b.scores.score();
            ib_score.push(&s);
            const bool is_distinct = next < chosen.size() && chosen[next].first == rec.path && chosen[next].second == b.index;
            const std::uint8_t d = is_distinct ? 1 : 0;
            distinct.push(&d);
            if (is_distinct) {
              distinct_rows.push_back(row);
              ++next;
            }
            local_t.push_rows(b.local_t.data(), b.local_t.size());
            graphs.push_counted(graph_size);
            graph_end += graph_size;
            graph_offsets.push(&graph_end);
            ++row;
          }
      });
      for (RowWriter* w : {&ib_pair, &ib_path, &ib_index, &ib_t, &flags, &groups_checked, &contacts_checked, &ib_score, &distinct,
                           &local_t, &graph_offsets, &graphs})
        w->finish();
      deviations.finish();
    }
    if (distinct_rows.size() != distinct_offsets.back())
      throw StoreError(fmt::format("{} distinct in-betweens on the second pass, {} on the first (batches changed?)",
                                   distinct_rows.size(), distinct_offsets.back()));
    write_column(f, schema::kBlendDistinctRows, H5T_NATIVE_UINT64, distinct_rows);
    f.close();
  } catch (const Error& e) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw IoError(std::string("cannot write ") + schema::kBlendsFile + ": " + e.what());
  }
  log_->publish(tmp, schema::kBlendsFile);
}

}  // namespace topomorph::storage
