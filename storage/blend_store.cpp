// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the writer of a blend run — manifest, commits, consolidation into blends.h5.
#include "storage/blend_store.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "core/common/errors.h"
#include "core/graph/structure_graph.h"
#include "storage/durable_file.h"
#include "storage/file_util.h"
#include "storage/hdf5_file.h"
#include "storage/hdf5_library.h"
#include "storage/result_schema.h"
#include "storage/run_parameters.h"

namespace topomorph::storage {
namespace fs = std::filesystem;
using detail::H5File;
using nlohmann::json;

namespace {

bool is_empty_dir(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(dir, ec) && fs::directory_iterator(dir, ec) == fs::directory_iterator();
}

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
  for (const std::string* s :
       {&source_name, &target_name, &source_graph_json, &target_graph_json, &correspondence_json, &parameters}) {
    identity += std::to_string(s->size()) + ":" + *s + "\n";
  }
  identity += fmt::format("seed={} paths={} inbetweens={} distinct={}\n", seed, paths, inbetweens, distinct);
  for (const std::string& n : nodes) identity += "node " + n + "\n";
  for (const BlendManifestOp& op : ops) identity += "op " + op.kind + " " + fmt::format("{}", fmt::join(op.nodes, ",")) + "\n";
  return content_hash(identity);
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

std::string format_blend_manifest(const BlendManifest& m) {
  json j;
  j["format"] = schema::kBlendFormatName;
  j["schema_version"] = schema::kBlendVersion;
  j["run_kind"] = schema::kRunBlend;
  j["run_fingerprint"] = m.fingerprint();
  j["source"] = {{"name", m.source_name}, {"path", m.source_path}, {"graph", m.source_graph_json}};
  j["target"] = {{"name", m.target_name}, {"path", m.target_path}, {"graph", m.target_graph_json}};
  j["correspondence"] = {{"origin", m.correspondence_origin}, {"json", m.correspondence_json}};
  j["seed"] = m.seed;
  j["paths"] = m.paths;
  j["inbetweens"] = m.inbetweens;
  j["distinct"] = m.distinct;
  j[schema::kManifestParameters] = parameter_lines(m.parameters);
  j["nodes"] = m.nodes;
  j["ops"] = json::array();
  for (const BlendManifestOp& op : m.ops) j["ops"].push_back({{"kind", op.kind}, {"nodes", op.nodes}});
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
  if (!j.is_object() || j.value("format", "") != schema::kBlendFormatName || j.value("run_kind", "") != schema::kRunBlend)
    throw StoreError(path.string() + ": not a topomorph blend run manifest");
  if (const int version = j.value("schema_version", 0); version != schema::kBlendVersion)
    throw StoreError(fmt::format("{}: blend run of schema version {}, this topomorph reads version {}", path.string(), version,
                                 schema::kBlendVersion));
  BlendManifest m;
  try {
    m.source_name = j.at("source").at("name").get<std::string>();
    m.source_path = j.at("source").at("path").get<std::string>();
    m.source_graph_json = j.at("source").at("graph").get<std::string>();
    m.target_name = j.at("target").at("name").get<std::string>();
    m.target_path = j.at("target").at("path").get<std::string>();
    m.target_graph_json = j.at("target").at("graph").get<std::string>();
    m.correspondence_origin = j.at("correspondence").at("origin").get<std::string>();
    m.correspondence_json = j.at("correspondence").at("json").get<std::string>();
    m.seed = j.at("seed").get<std::uint64_t>();
    m.paths = j.at("paths").get<std::uint32_t>();
    m.inbetweens = j.at("inbetweens").get<std::uint32_t>();
    m.distinct = j.at("distinct").get<std::uint32_t>();
    for (const json& line : j.at(schema::kManifestParameters)) m.parameters += line.get<std::string>() + "\n";
    m.nodes = j.at("nodes").get<std::vector<std::string>>();
    for (const json& op : j.at("ops"))
      m.ops.push_back({op.at("kind").get<std::string>(), op.at("nodes").get<std::vector<std::uint32_t>>()});
    m.tool_version = j.value("topomorph_version", "");
  } catch (const json::exception& e) {
    throw StoreError(path.string() + ": malformed manifest (" + e.what() + ")");
  }
  if (m.fingerprint() != j.value("run_fingerprint", ""))
    throw StoreError(path.string() + ": run fingerprint does not match its content (edited or damaged)");
  return m;
}

BlendStore BlendStore::open(const fs::path& dir, BlendManifest manifest, bool resume) {
  TOPOMORPH_CHECK(manifest.paths >= 1, "a blend run needs at least one path");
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
    if (old.fingerprint() != manifest.fingerprint()) {
      std::string why = "its pair, correspondence or plan differ";
      if (old.source_name != manifest.source_name || old.target_name != manifest.target_name)
        why = fmt::format("it blends {} -> {}, this run {} -> {}", old.source_name, old.target_name, manifest.source_name,
                          manifest.target_name);
      else if (old.seed != manifest.seed || old.paths != manifest.paths || old.inbetweens != manifest.inbetweens ||
               old.distinct != manifest.distinct)
        why = fmt::format("it has seed {}, {} paths, {} in-betweens, k {}; this run seed {}, {} paths, {} in-betweens, k {}",
                          old.seed, old.paths, old.inbetweens, old.distinct, manifest.seed, manifest.paths, manifest.inbetweens,
                          manifest.distinct);
      else if (const std::string p = parameter_mismatch("run " + dir.string(), old.parameters, manifest.parameters); !p.empty())
        why = p;
      throw StoreError(fmt::format("{}: refusing to mix runs: {}; use a new --out folder", dir.string(), why));
    }
    if (!resume)
      throw StoreError(dir.string() + ": already holds this blend run; pass --resume to continue it, or choose another --out");
    manifest = old;
  }
  store.manifest_ = std::move(manifest);
  store.log_.emplace(BatchLog::open(dir, {schema::kRunBlend, store.manifest_.fingerprint(), 0}, store.manifest_.paths));
  return store;
}

void BlendStore::commit(std::vector<TaskRecord> records) { log_->commit(std::move(records)); }

std::vector<BlendRecord> BlendStore::records() const {
  std::vector<BlendRecord> out;
  log_->for_each_in_task_order(0, [&](std::uint64_t task, std::string_view bytes, double) {
    BlendRecord r = decode_blend_record(bytes);
    if (r.path != task) throw StoreError(fmt::format("record of task {} is path {}", task, r.path));
    out.push_back(std::move(r));
  });
  return out;
}

void BlendStore::consolidate(const BlendSelection& selection) const {
  const BlendManifest& m = manifest_;
  const std::vector<BlendRecord> records = this->records();
  const std::size_t nodes = m.nodes.size();
  // Path columns, indexed by path (paths not committed have status failed and no rows).
  const std::size_t n = m.paths;
  std::vector<std::uint64_t> seed(n, 0), ib_offsets(n + 1, 0), slot_offsets(n + 1, 0), slot_op_offsets{0};
  std::vector<std::uint8_t> status(n, 1);
  std::vector<double> score(n, 0.0);
  std::vector<std::uint32_t> rank(n, 0xffffffffu), sampled(n, 0), kept(n, 0), rg(n, 0), rp(n, 0), rc(n, 0), slot_ops;
  std::vector<std::string> errors(n, "not computed");
  for (std::size_t r = 0; r < selection.ranking.size(); ++r) {
    TOPOMORPH_CHECK(selection.ranking[r] < n, fmt::format("ranked path {} out of range", selection.ranking[r]));
    rank[selection.ranking[r]] = static_cast<std::uint32_t>(r);
  }
  // In-between columns, by (path, index).
  std::vector<std::uint32_t> ib_path, ib_index, groups_checked, contacts_checked;
  std::vector<double> ib_t, deviations, ib_score, local_t;
  std::vector<std::uint8_t> flags, distinct;
  std::string graphs;
  std::vector<std::uint64_t> graph_offsets{0}, distinct_rows;
  std::size_t next = 0;  // selection.distinct position
  for (const BlendRecord& rec : records) {
    const std::size_t p = rec.path;
    seed[p] = rec.seed;
    status[p] = rec.ok ? 0 : 1;
    score[p] = rec.score;
    sampled[p] = rec.sampled;
    kept[p] = rec.kept;
    rg[p] = rec.rejected_global;
    rp[p] = rec.rejected_group;
    rc[p] = rec.rejected_contact;
    errors[p] = rec.ok ? "" : rec.error;
    for (const auto& slot : rec.order.slots) {
      for (BlendOpId op : slot) slot_ops.push_back(op.value);
      slot_op_offsets.push_back(slot_ops.size());
    }
    slot_offsets[p + 1] = rec.order.slots.size();
    ib_offsets[p + 1] = rec.inbetweens.size();
    for (const BlendInBetweenRecord& b : rec.inbetweens) {
      TOPOMORPH_CHECK(b.local_t.size() == nodes,
                      fmt::format("path {} in-between {}: {} local times for {} nodes", p, b.index, b.local_t.size(), nodes));
      const std::uint64_t row = ib_path.size();
      ib_path.push_back(rec.path);
      ib_index.push_back(b.index);
      ib_t.push_back(b.t);
      deviations.insert(deviations.end(), {b.scores.global_symmetry, b.scores.group_symmetry, b.scores.contact});
      groups_checked.push_back(b.scores.groups_checked);
      contacts_checked.push_back(b.scores.contacts_checked);
      flags.push_back(static_cast<std::uint8_t>((b.scores.global_checked ? 1 : 0) | (b.scores.global_rejected ? 2 : 0) |
                                                (b.scores.group_rejected ? 4 : 0) | (b.scores.contact_rejected ? 8 : 0)));
      ib_score.push_back(b.scores.score());
      local_t.insert(local_t.end(), b.local_t.begin(), b.local_t.end());
      graphs += b.graph_json;
      graph_offsets.push_back(graphs.size());
      const bool is_distinct = next < selection.distinct.size() && selection.distinct[next].first == rec.path &&
                               selection.distinct[next].second == b.index;
      distinct.push_back(is_distinct ? 1 : 0);
      if (is_distinct) {
        distinct_rows.push_back(row);
        ++next;
      }
    }
  }
  if (next != selection.distinct.size())
    throw StoreError(fmt::format("distinct in-between {} of {} is not a committed in-between (or not in (path, index) order)",
                                 next + 1, selection.distinct.size()));
  for (std::size_t p = 0; p < n; ++p) {
    ib_offsets[p + 1] += ib_offsets[p];
    slot_offsets[p + 1] += slot_offsets[p];
  }
  std::vector<std::string> op_kinds;
  std::vector<std::uint64_t> op_offsets{0};
  std::vector<std::uint32_t> op_nodes;
  for (const BlendManifestOp& op : m.ops) {
    op_kinds.push_back(op.kind);
    op_nodes.insert(op_nodes.end(), op.nodes.begin(), op.nodes.end());
    op_offsets.push_back(op_nodes.size());
  }

  const fs::path tmp = temporary_path(dir() / schema::kBlendsFile);
  try {
    H5File f = H5File::create(tmp);
    f.attr_string("/", schema::kAttrFormat, schema::kBlendFormatName);
    f.attr_u64("/", schema::kAttrVersion, schema::kBlendVersion);
    f.attr_string("/", schema::kAttrRunFingerprintRoot, m.fingerprint());
    f.attr_string("/", schema::kAttrSourceName, m.source_name);
    f.attr_string("/", schema::kAttrTargetName, m.target_name);
    f.attr_string("/", schema::kAttrCorrespondenceOrigin, m.correspondence_origin);
    f.attr_u64("/", schema::kAttrSeed, m.seed);
    f.attr_u64("/", schema::kAttrPathCount, m.paths);
    f.attr_u64("/", schema::kAttrInBetweensPerPath, m.inbetweens);
    f.attr_u64("/", schema::kAttrDistinctK, m.distinct);
    f.attr_u64("/", schema::kAttrPathsCommitted, records.size());
    f.attr_u64("/", schema::kAttrComplete, records.size() == n ? 1 : 0);
    f.attr_string("/", schema::kAttrParameters, json({{schema::kManifestParameters, parameter_lines(m.parameters)}}).dump());
    f.attr_string("/", schema::kAttrToolVersion, m.tool_version);
    f.attr_string("/", schema::kAttrHdf5Version, hdf5_version());

    f.create_group(schema::kBlendInputsGroup);
    f.write_array(schema::kBlendSourceGraph, H5T_NATIVE_UINT8, m.source_graph_json.data(), m.source_graph_json.size(), 1);
    f.write_array(schema::kBlendTargetGraph, H5T_NATIVE_UINT8, m.target_graph_json.data(), m.target_graph_json.size(), 1);
    f.write_array(schema::kBlendCorrespondence, H5T_NATIVE_UINT8, m.correspondence_json.data(), m.correspondence_json.size(), 1);

    f.create_group(schema::kBlendPlanGroup);
    f.write_strings(schema::kBlendNodeNames, m.nodes);
    f.write_strings(schema::kBlendOpKinds, op_kinds);
    write_column(f, schema::kBlendOpNodeOffsets, H5T_NATIVE_UINT64, op_offsets);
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
    write_column(f, schema::kBlendRanking, H5T_NATIVE_UINT32, selection.ranking);
    write_column(f, schema::kBlendPathInBetweenOffsets, H5T_NATIVE_UINT64, ib_offsets);
    write_column(f, schema::kBlendPathSlotOffsets, H5T_NATIVE_UINT64, slot_offsets);
    write_column(f, schema::kBlendSlotOpOffsets, H5T_NATIVE_UINT64, slot_op_offsets);
    write_column(f, schema::kBlendSlotOps, H5T_NATIVE_UINT32, slot_ops);

    f.create_group(schema::kBlendInBetweensGroup);
    write_column(f, schema::kBlendIbPath, H5T_NATIVE_UINT32, ib_path);
    write_column(f, schema::kBlendIbIndex, H5T_NATIVE_UINT32, ib_index);
    write_column(f, schema::kBlendIbT, H5T_NATIVE_DOUBLE, ib_t);
    f.write_matrix(schema::kBlendIbDeviations, deviations.data(), ib_path.size(), 3);
    write_column(f, schema::kBlendIbFlags, H5T_NATIVE_UINT8, flags);
    write_column(f, schema::kBlendIbGroupsChecked, H5T_NATIVE_UINT32, groups_checked);
    write_column(f, schema::kBlendIbContactsChecked, H5T_NATIVE_UINT32, contacts_checked);
    write_column(f, schema::kBlendIbScore, H5T_NATIVE_DOUBLE, ib_score);
    write_column(f, schema::kBlendIbDistinct, H5T_NATIVE_UINT8, distinct);
    f.write_matrix(schema::kBlendIbLocalT, local_t.data(), ib_path.size(), nodes);
    write_column(f, schema::kBlendIbGraphOffsets, H5T_NATIVE_UINT64, graph_offsets);
    f.write_array(schema::kBlendIbGraphs, H5T_NATIVE_UINT8, graphs.data(), graphs.size(), 1);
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
