// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the offline HTML report.
#include "storage/report_html.h"

#include <fmt/format.h>

#include <set>

#include "core/common/errors.h"
#include "storage/durable_file.h"

namespace topomorph::storage {
namespace fs = std::filesystem;
namespace {

std::string escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

/// Every byte outside [A-Za-z0-9._~/-] as %XX (UTF-8 bytes one by one), so any shape name is a
/// valid relative URL.
std::string url_path(const std::string& s) {
  std::string out;
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if ((u >= 'a' && u <= 'z') || (u >= 'A' && u <= 'Z') || (u >= '0' && u <= '9') || c == '.' || c == '_' || c == '~' ||
        c == '/' || c == '-')
      out += c;
    else
      out += fmt::format("%{:02X}", u);
  }
  return out;
}

void check_image(const ReportImage& image, const std::string& section) {
  const fs::path p(image.file);
  bool leaves = false;
  for (const auto& part : p) leaves = leaves || part == "..";
  if (image.file.empty() || p.is_absolute() || leaves || image.file.find('\\') != std::string::npos)
    throw InvalidInput(
        fmt::format("report section '{}': image '{}' must be a relative path inside the report folder", section, image.file));
}

std::string image_html(const ReportImage& image, const char* css_class) {
  std::string size;
  if (image.width > 0 && image.height > 0) size = fmt::format(" width=\"{}\" height=\"{}\"", image.width, image.height);
  std::string out = fmt::format("<figure class=\"{}\"><a href=\"{}\"><img src=\"{}\" alt=\"{}\"{} loading=\"eager\"></a>",
                                css_class, url_path(image.file), url_path(image.file), escape(image.alt), size);
  if (!image.caption.empty()) out += "<figcaption>" + escape(image.caption) + "</figcaption>";
  return out + "</figure>\n";
}

bool valid_id(const std::string& id) {
  if (id.empty()) return false;
  for (const char c : id)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-')) return false;
  return true;
}

struct BlockWriter {
  std::string& out;
  const std::string& section;

  void operator()(const ReportParagraph& p) const { out += "<p>" + escape(p.text) + "</p>\n"; }
  void operator()(const ReportFacts& f) const {
    out += "<dl class=\"facts\">\n";
    for (const auto& [key, value] : f.items) out += "<dt>" + escape(key) + "</dt><dd>" + escape(value) + "</dd>\n";
    out += "</dl>\n";
  }
  void operator()(const ReportTable& t) const {
    if (!t.numeric.empty() && t.numeric.size() != t.header.size())
      throw InvalidInput(fmt::format("report section '{}': table '{}' has {} columns but {} numeric flags", section, t.caption,
                                     t.header.size(), t.numeric.size()));
    const auto cell_class = [&](std::size_t c) { return !t.numeric.empty() && t.numeric[c] ? " class=\"num\"" : ""; };
    out += "<table>\n";
    if (!t.caption.empty()) out += "<caption>" + escape(t.caption) + "</caption>\n";
    out += "<thead><tr>";
    for (std::size_t c = 0; c < t.header.size(); ++c) out += fmt::format("<th{}>{}</th>", cell_class(c), escape(t.header[c]));
    out += "</tr></thead>\n<tbody>\n";
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      const auto& row = t.rows[r];
      if (row.size() != t.header.size())
        throw InvalidInput(fmt::format("report section '{}': table '{}' row {} has {} cells, the header {}", section, t.caption,
                                       r, row.size(), t.header.size()));
      out += "<tr>";
      for (std::size_t c = 0; c < row.size(); ++c) out += fmt::format("<td{}>{}</td>", cell_class(c), escape(row[c]));
      out += "</tr>\n";
    }
    out += "</tbody>\n</table>\n";
  }
  void operator()(const ReportImage& image) const {
    check_image(image, section);
    out += image_html(image, "figure");
  }
  void operator()(const ReportGalleryRow& row) const {
    out += "<div class=\"gallery\">\n<div class=\"gallery-label\">" + escape(row.label) + "</div>\n";
    for (const auto& image : row.images) {
      check_image(image, section);
      out += image_html(image, "thumb");
    }
    out += "</div>\n";
  }
};

}  // namespace

std::string format_report_html(const ReportDocument& document) {
  std::string out;
  out += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  out += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  out += "<title>" + escape(document.title) + "</title>\n<link rel=\"stylesheet\" href=\"style.css\">\n</head>\n<body>\n";
  out += "<header><h1>" + escape(document.title) + "</h1>\n";
  if (!document.subtitle.empty()) out += "<p class=\"subtitle\">" + escape(document.subtitle) + "</p>\n";
  out += "<nav><ul>\n";
  std::set<std::string> ids;
  for (const auto& s : document.sections) {
    if (!valid_id(s.id) || !ids.insert(s.id).second)
      throw InvalidInput(fmt::format("report section '{}': id '{}' must be [a-z0-9-]+ and unique", s.title, s.id));
    out += fmt::format("<li><a href=\"#{}\">{}</a></li>\n", s.id, escape(s.title));
  }
  out += "</ul></nav>\n</header>\n<main>\n";
  for (const auto& s : document.sections) {
    out += fmt::format("<section id=\"{}\">\n<h2>{}</h2>\n", s.id, escape(s.title));
    for (const auto& block : s.blocks) std::visit(BlockWriter{out, s.title}, block);
    out += "</section>\n";
  }
  out += "</main>\n<footer>Written by topomorph report. Every picture and style is a file of this folder.</footer>\n";
  out += "</body>\n</html>\n";
  return out;
}

std::string report_stylesheet() {
  return R"(/* topomorph report */
:root { color-scheme: light; }
body { font-family: "DejaVu Sans", sans-serif; margin: 0; color: #16161a; background: #fafafb; line-height: 1.45; }
header { background: #1f2a44; color: #fff; padding: 1.2em 2em 0.6em; }
header h1 { margin: 0 0 0.2em; font-size: 1.6em; }
.subtitle { margin: 0 0 0.6em; color: #c9d1e6; }
nav ul { list-style: none; padding: 0; margin: 0; display: flex; flex-wrap: wrap; gap: 0.4em 1.2em; }
nav a { color: #ffd479; text-decoration: none; }
main { padding: 0.5em 2em 2em; max-width: 1600px; }
section { margin-top: 1.6em; }
h2 { border-bottom: 2px solid #d8dce6; padding-bottom: 0.2em; }
dl.facts { display: grid; grid-template-columns: max-content 1fr; gap: 0.2em 1.2em; }
dl.facts dt { font-weight: bold; }
dl.facts dd { margin: 0; }
table { border-collapse: collapse; margin: 0.8em 0; background: #fff; }
caption { text-align: left; font-weight: bold; padding: 0.3em 0; }
th, td { border: 1px solid #d8dce6; padding: 0.25em 0.7em; }
th { background: #eef0f5; }
td.num, th.num { text-align: right; font-variant-numeric: tabular-nums; }
figure { margin: 0.8em 0; }
figure.figure img { max-width: 100%; height: auto; border: 1px solid #d8dce6; background: #fff; }
figcaption { color: #55555c; font-size: 0.9em; }
.gallery { display: flex; flex-wrap: wrap; align-items: flex-start; gap: 0.5em; margin: 0.4em 0; }
.gallery-label { width: 11em; font-weight: bold; padding-top: 2em; overflow-wrap: anywhere; }
figure.thumb { margin: 0; width: 140px; }
figure.thumb img { width: 140px; height: auto; border: 1px solid #d8dce6; background: #fff; }
figure.thumb figcaption { font-size: 0.8em; overflow-wrap: anywhere; }
footer { color: #777; font-size: 0.85em; padding: 1em 2em 2em; }
)";
}

void write_report(const ReportDocument& document, const fs::path& dir) {
  const std::string html = format_report_html(document);
  for (const auto& s : document.sections)
    for (const auto& block : s.blocks) {
      std::vector<const ReportImage*> images;
      if (const auto* image = std::get_if<ReportImage>(&block)) images.push_back(image);
      if (const auto* row = std::get_if<ReportGalleryRow>(&block))
        for (const auto& image : row->images) images.push_back(&image);
      for (const ReportImage* image : images) {
        std::error_code ec;
        if (!fs::is_regular_file(dir / image->file, ec))
          throw MissingInput(
              fmt::format("report: section '{}' shows {}, which is not in {}", s.title, image->file, dir.string()));
      }
    }
  write_file_atomically(dir / "style.css", report_stylesheet());
  write_file_atomically(dir / "index.html", html);
}

}  // namespace topomorph::storage
