// SPDX-License-Identifier: GPL-3.0-or-later
// Bad input as a user meets it, one table: malformed and hostile shape files, out-of-range options,
// missing inputs, unknown ids, damaged stores and unwritable outputs, each run through the real
// binary. Every row must give its documented exit code (README "Exit codes"), a message that names
// what is wrong, and never a signal or an internal error. With TOPOMORPH_BAD_INPUT_TABLE=FILE the
// test also writes the table (input, exit code, first line of the message) as markdown, the table
// the trust issue's closing note quotes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/support/shared_data.h"
#include "tests/support/temp_dir.h"

namespace topomorph {
namespace {

using namespace topomorph::testing;
namespace fs = std::filesystem;

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

/// One bad input: the command line after `topomorph` (placeholders below), the exit code, and a
/// fragment the message must contain.
struct BadInput {
  std::string what;      ///< the input, as the table names it
  std::string args;      ///< {M} malformed fixtures, {S} shipped sample, {A}/{B} two chairs, {R} a store, {T} scratch
  int exit_code;         ///< README's exit-code table
  std::string fragment;  ///< in stdout or stderr
};

/// Each malformed fixture under `info` (65 bad input, 66 a mesh that is missing or a folder); the
/// fragment is what the message must say about it.
const std::vector<BadInput>& fixture_rows() {
  static const std::vector<BadInput> rows = {
      {"mesh reference with an absolute path", "info {M}/absolute_mesh.xml", 65, "lies outside the folder tree"},
      {"OBJ face naming an undefined vertex", "info {M}/bad_mesh.xml", 65, "face index 7"},
      {"part type neither CURVE nor SHEET", "info {M}/bad_type.xml", 65, "'TUBE' is neither CURVE nor SHEET"},
      {"billion laughs (XML entities)", "info {M}/billion_laughs.xml", 65, "defines XML entities"},
      {"every control point at the origin", "info {M}/coincident_points.xml", 65, "every control point lies at"},
      {"a curve collapsed to one point", "info {M}/collapsed_part.xml", 65, "coincide at"},
      {"a node defined twice", "info {M}/duplicate_node.xml", 65, "node 'a' is defined twice"},
      {"contact coordinate outside [0,1]", "info {M}/edge_coordinate_out_of_range.xml", 65, "outside [0,1]"},
      {"contact with one <coord>", "info {M}/edge_missing_coord.xml", 65, "needs two <coord>"},
      {"contact with one end", "info {M}/edge_one_end.xml", 65, "needs exactly two <n>"},
      {"empty XML file", "info {M}/empty.xml", 65, "empty file"},
      {"empty OBJ mesh", "info {M}/empty_mesh.xml", 65, "has 0 vertices and 0 faces"},
      {"external DTD", "info {M}/external_dtd.xml", 65, "external DTD"},
      {"symmetry group of one member", "info {M}/group_one_member.xml", 65, "has 1 member(s)"},
      {"mesh vertex at 1e300", "info {M}/huge_mesh_vertex.xml", 65, "exceeds the coordinate bound"},
      {"control point at 1e300 (XML)", "info {M}/huge_point.xml", 65, "exceeds the coordinate bound"},
      {"control point inf", "info {M}/inf_point.xml", 65, "is not finite"},
      {"mesh reference that is a folder", "info {M}/mesh_is_folder.xml", 66, "is a folder"},
      {"node without <controls>", "info {M}/missing_controls.xml", 65, "missing <controls>"},
      {"mesh file that does not exist", "info {M}/missing_mesh.xml", 66, "does not exist"},
      {"control point nan", "info {M}/nan_point.xml", 65, "is not finite"},
      {"two parts, no contacts", "info {M}/no_contacts.xml", 65, "no contacts"},
      {"XML without <document>", "info {M}/no_document_root.xml", 65, "no <document> root element"},
      {"non-numeric coordinate", "info {M}/non_numeric_point.xml", 65, "not a number"},
      {"mesh reference ../../etc/passwd", "info {M}/outside_mesh.xml", 65, "lies outside the folder tree"},
      {"point with two numbers", "info {M}/point_with_two_numbers.xml", 65, "has 2 numbers, needs 3"},
      {"several unknown nodes in edges (all named)", "info {M}/several_unknown_nodes.xml", 65, "'spook'"},
      {"sheet with one control count", "info {M}/sheet_one_count.xml", 65, "needs two <c> counts"},
      {"truncated XML", "info {M}/truncated.xml", 65, "not well-formed XML"},
      {"unknown node in an edge", "info {M}/unknown_node_in_edge.xml", 65, "names unknown node 'ghost'"},
      {"unknown node in a group", "info {M}/unknown_node_in_group.xml", 65, "names unknown node 'phantom'"},
      {"weights count differs from points", "info {M}/weights_mismatch.xml", 65, "3 <weights> for 2 points"},
      {"whitespace-only XML", "info {M}/whitespace_only.xml", 65, "empty file"},
      {"fewer points than <controls> promise", "info {M}/wrong_point_count.xml", 65, "promise 3 points, found 2"},
      {"XXE entity", "info {M}/xxe_entity.xml", 65, "defines XML entities"},
      {"native graph of an unknown version", "info {M}/bad_version.json", 65, "unsupported version"},
      {"reflection point at 1e300", "info {M}/generator_point_huge.json", 65, "generator point"},
      {"control point at 1e300 (JSON)", "info {M}/huge_point.json", 65, "exceeds the coordinate bound"},
      {"part without points", "info {M}/missing_points.json", 65, "missing field 'points'"},
      {"rotation order beyond an integer", "info {M}/order_overflow.json", 65, "groups[0].generator.order"},
      {"number 1e999", "info {M}/overflow_point.json", 65, "number overflow"},
      {"reflection normal of length 2", "info {M}/reflection_long_normal.json", 65, "is not a unit vector (length 2)"},
      {"reflection normal [0,0,0]", "info {M}/reflection_zero_normal.json", 65, "is not a unit vector (length 0)"},
      {"rotation of order 0", "info {M}/rotation_order_zero.json", 65, "a rotation has order ≥ 2"},
      {"rotation axis [0,0,0]", "info {M}/rotation_zero_axis.json", 65, "axis [0, 0, 0] is not a unit vector"},
      {"several unknown parts in contacts (all named)", "info {M}/several_unknown_parts.json", 65, "'yy'"},
      {"translation by zero", "info {M}/translation_zero_step.json", 65, "non-zero vector"},
      {"truncated JSON", "info {M}/truncated.json", 65, "not valid JSON"},
      {"unknown part in a contact", "info {M}/unknown_part_in_contact.json", 65, "names unknown part 'zz'"},
      {"invalid graph under validate (every problem listed)", "validate {M}/several_unknown_parts.json", 1, "'zz'"},
      {"unreadable graph under validate", "validate {M}/truncated.xml", 2, "not well-formed XML"},
  };
  return rows;
}

/// Options, missing inputs, unknown ids, stores and outputs.
const std::vector<BadInput>& command_rows() {
  static const std::vector<BadInput> rows = {
      {"no subcommand", "", 64, "A subcommand is required"},
      {"unknown flag", "info {S} --bogus", 64, "--bogus"},
      {"correspond with one shape", "correspond {A}", 64, "expected SRC TGT"},
      {"--threshold nan", "correspond {A} {B} --threshold nan", 64, "--threshold: 'nan' is not a finite number"},
      {"--tolerance -1", "correspond {A} {B} --tolerance -1", 64, "--tolerance"},
      {"--log-level shout", "--log-level shout info {S}", 64, "--log-level"},
      {"generate --count 0", "generate --count 0 --out {T}/g", 64, "--count"},
      {"generate an unknown category", "generate --category sofa --out {T}/g", 64, "--category: sofa"},
      {"blend-at --t 1.5", "blend-at {A} {B} --t 1.5 --out {T}/x.json", 64, "--t"},
      {"blend --paths 0", "blend {A} {B} --paths 0 --out {T}/b", 64, "--paths"},
      {"store nearest -k 0", "store nearest {R} chair_000 -k 0", 64, "-k: '0'"},
      {"render --size 0 0", "render {S} --size 0 0 --out {T}/x.png", 64, "--size"},
      {"render to .gif", "render {S} --out {T}/x.gif", 64, "unknown picture extension"},
      {"render an unknown view", "render {S} --view diagonal --out {T}/x.png", 64, "--view: diagonal"},
      {"mesh to .stl", "mesh {S} --out {T}/x.stl", 64, "--out"},
      {"serve on 0.0.0.0 without a token", "serve {R} --listen 0.0.0.0:50051", 64, "without --token-file"},
      {"evaluate without inputs", "evaluate", 64, "give either --collection"},
      {"shape file that does not exist", "info {T}/absent.xml", 66, "cannot open"},
      {"shape path that is a folder", "correspond {A} {T}", 66, "is a folder"},
      {"store that does not exist", "store info {T}/absent", 66, "no manifest.json"},
      {"blend run that does not exist", "blend-show {T}/absent", 66, "no blends.h5"},
      {"analyze a folder that is no store", "analyze {T}", 66, "allpairs --collection"},
      {"ingest a folder without meshes", "ingest {T}/empty --out {T}/x.json", 65, "no part meshes"},
      {"allpairs over a folder without shapes", "allpairs --collection {T}/empty --out {T}/s", 66, "no shape files"},
      {"store show of an unknown shape", "store show {R} chair_000 ghost", 65, "no shape named 'ghost'"},
      {"store nearest of an unknown shape", "store nearest {R} ghost", 65, "no shape named 'ghost'"},
      {"blend-at with a correspondence.txt naming nothing",
       "blend-at {A} {B} --t 0.5 --correspondence {T}/bad.txt --out {T}/x.json", 65, "bad.txt:1"},
      {"blend-at with a JSON correspondence lacking its source",
       "blend-at {A} {B} --t 0.5 --correspondence {T}/bad.json --out {T}/x.json", 65, "source: missing"},
      {"blend-at with a correspondence of unknown format",
       "blend-at {A} {B} --t 0.5 --correspondence {T}/bad.csv --out {T}/x.json", 65, "unknown correspondence format"},
      {"part blending of an unknown part", "blend-at {A} {B} --t 0.5 --parts ghost --out {T}/x.json", 65, "no part 'ghost'"},
      {"allpairs into a store of another seed", "allpairs --collection {T}/chairs --out {R} --seed 5", 74,
       "refusing to mix runs"},
      {"store check: results.h5 with 4 bytes flipped", "store check {T}/flipped", 1, "differs from its journaled hash"},
      {"store check: journal deleted", "store check {T}/no_journal", 1, "no publish line"},
      {"store check: manifest seed edited", "store check {T}/edited", 74, "does not match its method, seed and parameters"},
      {"store check: a journal line duplicated", "store check {T}/duplicated", 1, "journaled twice"},
      {"store check: the batch deleted", "store check {T}/no_batch", 1, "journaled but missing"},
      {"store check: manifest not JSON", "store check {T}/garbage_manifest", 74, "unreadable manifest"},
      {"store check: manifest format is a number", "store check {T}/format_number", 74, "not a topomorph result store manifest"},
      {"store info: manifest schema_version is a string", "store info {T}/version_string", 74, "schema version 0"},
      {"store info of a damaged results.h5 (served from batches)", "store info {T}/flipped", 0, "not served"},
      {"generate into a folder whose collection.json is an array", "generate --count 2 --out {T}/array_collection", 73,
       "holds a different collection"},
      {"convert to an unknown format", "convert {S} {T}/x.obj", 73, "unknown shape format '.obj'"},
      {"output under /proc", "convert {S} /proc/forbidden/x.json", 73, "cannot create folder"},
      {"query a server that is not there", "query 127.0.0.1:1 nearest chair_000 -k 2", 69, "UNAVAILABLE"},
  };
  return rows;
}

std::string expand(std::string args, const std::vector<std::pair<std::string, std::string>>& values) {
  for (const auto& [key, value] : values) {
    for (std::size_t at = args.find(key); at != std::string::npos; at = args.find(key, at + value.size()))
      args.replace(at, key.size(), value);
  }
  return args;
}

/// A chair collection, its all-pairs store and damaged copies of it.
class BadInputTable : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new TempDir("topomorph-bad-inputs");
    const fs::path t = tmp_->path();
    run("--log-level warn generate --category chair --count 3 --out " + q(t / "chairs"));
    run("--log-level warn allpairs --collection " + q(t / "chairs") + " --out " + q(t / "store") + " --threads 1");
    fs::create_directories(t / "empty");
    write_text(t / "bad.txt", "Seat ghost\n");
    write_text(t / "bad.json", R"({"format":"topomorph-correspondence"})");
    write_text(t / "bad.csv", "a,b\n");
    for (const char* copy :
         {"flipped", "no_journal", "edited", "duplicated", "no_batch", "garbage_manifest", "format_number", "version_string"})
      fs::copy(t / "store", t / copy, fs::copy_options::recursive);
    {
      std::fstream f(t / "flipped" / "results.h5", std::ios::in | std::ios::out | std::ios::binary);
      f.seekp(static_cast<std::streamoff>(fs::file_size(t / "flipped" / "results.h5") / 2));
      f.write("\xff\xff\xff\xff", 4);
    }
    fs::remove(t / "no_journal" / "journal.log");
    std::string manifest = read_text(t / "edited" / "manifest.json");
    const std::size_t seed = manifest.find("2026");
    ASSERT_NE(seed, std::string::npos) << manifest;
    manifest.replace(seed, 4, "2027");
    write_text(t / "edited" / "manifest.json", manifest);
    const std::string journal = read_text(t / "duplicated" / "journal.log");
    write_text(t / "duplicated" / "journal.log", journal + journal.substr(0, journal.find('\n') + 1));
    for (const auto& batch : fs::directory_iterator(t / "no_batch" / "batches")) fs::remove(batch.path());
    write_text(t / "garbage_manifest" / "manifest.json", "garbage\n");
    write_text(t / "format_number" / "manifest.json", R"({"format": 1})");
    write_text(t / "array_collection" / "collection.json", "[1]\n");
    std::string versioned = read_text(t / "version_string" / "manifest.json");
    const std::size_t version = versioned.find("\"schema_version\": 2");
    ASSERT_NE(version, std::string::npos) << versioned;
    versioned.replace(version, 19, "\"schema_version\": \"2\"");
    write_text(t / "version_string" / "manifest.json", versioned);
  }
  static void TearDownTestSuite() {
    delete tmp_;
    tmp_ = nullptr;
  }
  static void run(const std::string& args) {
    const auto r = run_command(q(topomorph_binary()) + " " + args);
    ASSERT_EQ(r.exit_code, 0) << args << "\n" << r.err;
  }
  static std::vector<std::pair<std::string, std::string>> placeholders() {
    const fs::path t = tmp_->path();
    return {{"{M}", (source_dir() / "tests" / "storage" / "malformed").string()},
            {"{S}", (source_dir() / "deploy" / "samples" / "bar_stool.json").string()},
            {"{A}", (t / "chairs" / "chair" / "chair_000.xml").string()},
            {"{B}", (t / "chairs" / "chair" / "chair_001.xml").string()},
            {"{R}", (t / "store").string()},
            {"{T}", t.string()}};
  }
  static TempDir* tmp_;
};
TempDir* BadInputTable::tmp_ = nullptr;

/// The shell command of `args` (words split at spaces after expansion, each quoted).
std::string command_line(const std::string& args) {
  std::string line = q(topomorph_binary());
  for (std::size_t begin = 0; begin < args.size();) {
    const std::size_t end = std::min(args.find(' ', begin), args.size());
    if (end > begin) line += " " + q(args.substr(begin, end - begin));
    begin = end + 1;
  }
  return line;
}

/// The line of `text` that holds `fragment` (else its first line), without its log time stamp,
/// shortened for a table cell.
std::string line_with(const std::string& text, const std::string& fragment) {
  const std::size_t at = text.find(fragment);
  const std::size_t begin = at == std::string::npos ? 0 : text.rfind('\n', at) + 1;  // npos + 1 == 0
  std::string line = text.substr(begin, text.find('\n', begin) - begin);
  if (!line.empty() && line.front() == '[') line = line.substr(line.find(']') + 2);
  while (!line.empty() && line.front() == ' ') line.erase(0, 1);
  if (line.size() > 160) line = line.substr(0, 157) + "...";
  for (char& c : line)
    if (c == '|') c = '/';
  return line;
}

TEST_F(BadInputTable, EveryRowExitsAsDocumentedAndSaysWhatIsWrong) {
  std::vector<BadInput> rows = fixture_rows();
  rows.insert(rows.end(), command_rows().begin(), command_rows().end());
  ASSERT_GE(rows.size(), 60u);
  for (const auto& [key, value] : placeholders())
    if (value.find(' ') != std::string::npos)
      GTEST_SKIP() << key << " = '" << value << "' holds a space; the table splits words at spaces";
  std::string table = "| # | input | command | exit | message |\n|---|---|---|---|---|\n";
  int number = 0;
  for (const BadInput& row : rows) {
    const std::string args = expand(row.args, placeholders());
    const auto r = run_command(command_line(args));
    const std::string said = r.err + r.out;
    EXPECT_EQ(r.exit_code, row.exit_code) << row.what << ": topomorph " << args << "\n" << said;
    EXPECT_NE(said.find(row.fragment), std::string::npos) << row.what << ": expected '" << row.fragment << "' in\n" << said;
    EXPECT_EQ(said.find("internal error"), std::string::npos) << row.what << "\n" << said;
    table += "| " + std::to_string(++number) + " | " + row.what + " | `topomorph " + row.args + "` | " +
             std::to_string(r.exit_code) + " | " + line_with(said, row.fragment) + " |\n";
  }
  if (const char* out = std::getenv("TOPOMORPH_BAD_INPUT_TABLE")) write_text(out, table);
}

}  // namespace
}  // namespace topomorph
