// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the original TopoBlender XML graph format.
#include "storage/topoblender_xml.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <optional>
#include <pugixml.hpp>

#include "core/common/errors.h"
#include "storage/file_util.h"
#include "storage/text_parse.h"

namespace topomorph::storage {
namespace {

class XmlContext {
 public:
  XmlContext(std::string_view text, std::string_view name) : text_(text), name_(name) {}

  [[nodiscard]] FormatError error(const pugi::xml_node& at, const std::string& what) const {
    return FormatError(name_ + ":" + std::to_string(line_of(at)) + ": " + what);
  }
  [[nodiscard]] std::size_t line_of(const pugi::xml_node& at) const {
    const std::ptrdiff_t offset = at.offset_debug();
    if (offset < 0 || static_cast<std::size_t>(offset) > text_.size()) return 0;
    return 1 + static_cast<std::size_t>(std::count(text_.begin(), text_.begin() + offset, '\n'));
  }
  [[nodiscard]] const std::string& name() const { return name_; }
  /// "name:LINE: ", the prefix of an issue's where.
  [[nodiscard]] std::string where(const pugi::xml_node& at) const { return name_ + ":" + std::to_string(line_of(at)) + ": "; }

 private:
  std::string_view text_;
  std::string name_;
};

std::string trimmed(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n");
  return std::string(s.substr(first, last - first + 1));
}

std::string child_text(const pugi::xml_node& node, const char* tag) { return trimmed(node.child(tag).text().get()); }

// Numbers of one element's text; every token must be a number (non-finite values are the caller's
// to report, with the element they belong to).
std::vector<double> numbers(const XmlContext& ctx, const pugi::xml_node& element, const std::string& owner) {
  std::vector<double> out;
  for (std::string_view token : detail::split_whitespace(element.text().get())) {
    const auto value = detail::parse_double(token);
    if (!value)
      throw ctx.error(element, owner + ": <" + std::string(element.name()) + "> has '" + std::string(token) + "', not a number");
    out.push_back(*value);
  }
  return out;
}

Part read_node(const XmlContext& ctx, const pugi::xml_node& node) {
  Part part;
  part.name = child_text(node, "id");
  if (part.name.empty()) throw ctx.error(node, "<node> has no <id>");
  const std::string owner = "node '" + part.name + "'";

  std::string type = child_text(node, "type");
  std::transform(type.begin(), type.end(), type.begin(), [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  if (type.empty()) throw ctx.error(node, owner + ": missing <type> (CURVE or SHEET)");
  if (type != "CURVE" && type != "SHEET")
    throw ctx.error(node.child("type"), owner + ": <type> '" + type + "' is neither CURVE nor SHEET");
  part.mesh_path = child_text(node, "mesh");

  const pugi::xml_node controls = node.child("controls");
  if (!controls) throw ctx.error(node, owner + ": missing <controls>");
  std::vector<std::size_t> counts;
  for (const pugi::xml_node c : controls.children("c")) {
    const auto value = detail::parse_integer(trimmed(c.text().get()));
    if (!value || *value == 0 || *value > 1'000'000)
      throw ctx.error(c, owner + ": <controls> count '" + trimmed(c.text().get()) + "' is not a positive integer");
    counts.push_back(static_cast<std::size_t>(*value));
  }
  if (counts.empty()) throw ctx.error(controls, owner + ": <controls> has no <c> count");
  if (type == "SHEET" && counts.size() < 2) throw ctx.error(controls, owner + ": a SHEET needs two <c> counts (u and v)");

  std::vector<Vec3> points;
  std::size_t index = 0;
  for (const pugi::xml_node p : node.children("point")) {
    const std::vector<double> xyz = numbers(ctx, p, owner);
    if (xyz.size() != 3)
      throw ctx.error(p,
                      owner + ": <point> " + std::to_string(index) + " has " + std::to_string(xyz.size()) + " numbers, needs 3");
    const Vec3 v{xyz[0], xyz[1], xyz[2]};
    if (!v.allFinite()) throw ctx.error(p, owner + ": <point> " + std::to_string(index) + " is not finite");
    points.push_back(v);
    ++index;
  }
  const std::size_t expected = type == "SHEET" ? counts.front() * counts.back() : counts.front();
  if (points.size() != expected)
    throw ctx.error(
        node, owner + ": <controls> promise " + std::to_string(expected) + " points, found " + std::to_string(points.size()));

  if (const pugi::xml_node weights = node.child("weights")) {
    const std::vector<double> w = numbers(ctx, weights, owner);
    if (w.size() != points.size())
      throw ctx.error(weights,
                      owner + ": " + std::to_string(w.size()) + " <weights> for " + std::to_string(points.size()) + " points");
    for (double x : w)
      if (x != 1.0)
        throw ctx.error(weights, owner + ": rational weights (here " + exact_number(x) + ") are not supported; all must be 1");
  }

  if (type == "SHEET")
    part.geometry = BSplineSheet(counts.front(), counts.back(), std::move(points));
  else
    part.geometry = BSplineCurve(std::move(points));
  return part;
}

std::vector<PartCoord> read_coords(const XmlContext& ctx, const pugi::xml_node& coord, const std::string& owner) {
  std::vector<PartCoord> out;
  for (const pugi::xml_node uv : coord.children("uv")) {
    const std::vector<double> values = numbers(ctx, uv, owner);
    if (values.empty()) throw ctx.error(uv, owner + ": empty <uv>");
    for (double x : values)
      if (!std::isfinite(x)) throw ctx.error(uv, owner + ": <uv> is not finite");
    out.push_back({values[0], values.size() > 1 ? values[1] : 0.0});
  }
  if (out.empty()) throw ctx.error(coord, owner + ": <coord> has no <uv>");
  return out;
}

/// An edge, or nullopt when an end names no node (each such end is added to `unknown`).
std::optional<Contact> read_edge(const XmlContext& ctx, const pugi::xml_node& edge, const StructureGraph& graph,
                                 std::vector<ValidationIssue>& unknown) {
  Contact c;
  c.name = child_text(edge, "id");
  std::vector<std::string> ends;
  std::vector<pugi::xml_node> end_nodes;
  for (const pugi::xml_node n : edge.children("n")) {
    ends.push_back(trimmed(n.text().get()));
    end_nodes.push_back(n);
  }
  const std::string owner = "edge '" + (c.name.empty() ? std::string("(no id)") : c.name) + "'";
  if (ends.size() != 2) throw ctx.error(edge, owner + ": needs exactly two <n>, has " + std::to_string(ends.size()));
  const auto a = graph.find_part(ends[0]), b = graph.find_part(ends[1]);
  for (std::size_t k = 0; k < 2; ++k)
    if (!(k == 0 ? a : b))
      unknown.push_back({ctx.where(end_nodes[k]) + owner, "<n> " + std::to_string(k) + " names unknown node '" + ends[k] + "'"});
  // The rest of the edge is still read, so its other defects are reported too.
  const bool resolved = a && b;
  if (resolved) {
    c.a = *a;
    c.b = *b;
  }
  if (c.name.empty()) c.name = ends[0] + " : " + ends[1];

  std::vector<pugi::xml_node> coords;
  for (const pugi::xml_node coord : edge.children("coord")) coords.push_back(coord);
  if (coords.size() != 2)
    throw ctx.error(edge, owner + ": needs two <coord> (one per node), has " + std::to_string(coords.size()));
  c.coords_a = read_coords(ctx, coords[0], owner);
  c.coords_b = read_coords(ctx, coords[1], owner);

  std::string type = child_text(edge, "type");
  std::transform(type.begin(), type.end(), type.begin(), [](unsigned char ch) { return static_cast<char>(std::toupper(ch)); });
  if (type.empty())
    c.kind = c.coords_a.size() > 1 && c.coords_b.size() > 1 ? ContactKind::Line : ContactKind::Point;
  else if (type == "POINT")
    c.kind = ContactKind::Point;
  else if (type == "LINE")
    c.kind = ContactKind::Line;
  else
    throw ctx.error(edge.child("type"), owner + ": <type> '" + type + "' is neither POINT nor LINE");
  if (!resolved) return std::nullopt;
  return c;
}

/// Entity definitions are where XML external entities (XXE) and entity expansion ("billion
/// laughs") come from; pugixml never expands them, but a file that defines them is hostile or
/// broken, and saying so beats reporting the unexpanded "&name;" as an unknown node later.
void refuse_entities(const XmlContext& ctx, const pugi::xml_document& doc) {
  for (const pugi::xml_node child : doc.children()) {
    if (child.type() != pugi::node_doctype) continue;
    const std::string_view value = child.value();
    if (value.find("ENTITY") != std::string_view::npos)
      throw ctx.error(child,
                      "the document type declaration defines XML entities (<!ENTITY ...>); they are refused and never "
                      "expanded (XML external entity / entity expansion attack, or not a TopoBlender file)");
    if (value.find("SYSTEM") != std::string_view::npos || value.find("PUBLIC") != std::string_view::npos)
      throw ctx.error(child,
                      "the document type declaration names an external DTD (SYSTEM/PUBLIC); external definitions are "
                      "refused and never fetched (XML external entity attack, or not a TopoBlender file)");
  }
}

}  // namespace

StructureGraph parse_topoblender_xml(std::string_view text, std::string_view name, std::vector<ValidationIssue>* references) {
  const XmlContext ctx(text, name);
  if (trimmed(text).empty()) throw FormatError(std::string(name) + ": empty file, expected a TopoBlender <document>");
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed =
      doc.load_buffer(text.data(), text.size(), pugi::parse_default | pugi::parse_doctype, pugi::encoding_utf8);
  if (!parsed) {
    const std::size_t line =
        1 + static_cast<std::size_t>(std::count(
                text.begin(), text.begin() + std::min<std::ptrdiff_t>(parsed.offset, static_cast<std::ptrdiff_t>(text.size())),
                '\n'));
    throw FormatError(std::string(name) + ":" + std::to_string(line) + ": not well-formed XML (" + parsed.description() + ")");
  }
  refuse_entities(ctx, doc);
  const pugi::xml_node root = doc.child("document");
  if (!root) throw FormatError(std::string(name) + ": no <document> root element; not a TopoBlender graph");

  StructureGraph graph;
  for (const pugi::xml_node node : root.children("node")) {
    Part part = read_node(ctx, node);
    if (graph.find_part(part.name)) throw ctx.error(node, "node '" + part.name + "' is defined twice");
    graph.parts.push_back(std::move(part));
  }
  if (graph.parts.empty()) throw FormatError(ctx.name() + ": <document> has no <node>");
  std::vector<ValidationIssue> unknown;
  for (const pugi::xml_node edge : root.children("edge"))
    if (auto c = read_edge(ctx, edge, graph, unknown)) graph.contacts.push_back(std::move(*c));
  std::size_t group_index = 0;
  for (const pugi::xml_node group : root.children("group")) {
    SymmetryGroup g;
    std::size_t k = 0;
    for (const pugi::xml_node n : group.children("n")) {
      const std::string member = trimmed(n.text().get());
      if (const auto id = graph.find_part(member))
        g.members.push_back(*id);
      else
        unknown.push_back({ctx.where(n) + "group " + std::to_string(group_index),
                           "<n> " + std::to_string(k) + " names unknown node '" + member + "'"});
      ++k;
    }
    graph.groups.push_back(std::move(g));
    ++group_index;
  }
  if (!unknown.empty()) {
    if (references != nullptr) {
      references->insert(references->end(), unknown.begin(), unknown.end());
    } else {
      std::string message = std::string(name) + ": " + std::to_string(unknown.size()) + " reference(s) to unknown nodes:";
      for (const auto& u : unknown) message += "\n  " + u.text();
      throw FormatError(message);
    }
  }
  return graph;
}

std::string format_topoblender_xml(const StructureGraph& graph) {
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n<document>\n";
  auto escaped = [](const std::string& s) {
    std::string e;
    for (char c : s) {
      switch (c) {
        case '&':
          e += "&amp;";
          break;
        case '<':
          e += "&lt;";
          break;
        case '>':
          e += "&gt;";
          break;
        default:
          e += c;
      }
    }
    return e;
  };
  for (const Part& p : graph.parts) {
    out += "<node>\n\t<id>" + escaped(p.name) + "</id>\n\t<type>" + (p.is_curve() ? "CURVE" : "SHEET") + "</type>\n";
    if (!p.mesh_path.empty()) out += "\t<mesh>" + escaped(p.mesh_path) + "</mesh>\n";
    out += "\n\t<controls>\n";
    if (p.is_curve()) {
      out += "\t\t<c>" + std::to_string(p.control_count()) + "</c>\n";
    } else {
      out += "\t\t<c>" + std::to_string(p.sheet().count_u()) + "</c>\n\t\t<c>" + std::to_string(p.sheet().count_v()) + "</c>\n";
    }
    out += "\t</controls>\n\n";
    for (const Vec3& c : p.controls())
      out += "\t<point>" + exact_number(c.x()) + " " + exact_number(c.y()) + " " + exact_number(c.z()) + "</point>\n";
    out += "\n\t<weights>";
    for (std::size_t i = 0; i < p.control_count(); ++i) out += "1 ";
    out += "</weights>\n</node>\n\n";
  }
  for (const Contact& c : graph.contacts) {
    out += "<edge>\n\t<id>" + escaped(c.name) + "</id>\n\t<type>" + (c.kind == ContactKind::Point ? "POINT" : "LINE") +
           "</type>\n\n";
    out += "\t<n>" + escaped(graph.parts[c.a].name) + "</n>\n\t<n>" + escaped(graph.parts[c.b].name) + "</n>\n";
    for (const auto* side : {&c.coords_a, &c.coords_b}) {
      out += "\t<coord>\n";
      for (const PartCoord& uv : *side) out += "\t\t<uv>" + exact_number(uv.u) + " " + exact_number(uv.v) + " 0 0</uv>\n";
      out += "\t</coord>\n";
    }
    out += "</edge>\n\n";
  }
  for (const SymmetryGroup& g : graph.groups) {
    out += "<group>\n";
    for (PartId m : g.members) out += "\t<n>" + escaped(graph.parts[m].name) + "</n>\n";
    out += "</group>\n\n";
  }
  out += "</document>\n";
  return out;
}

}  // namespace topomorph::storage
