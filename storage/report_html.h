// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the offline HTML report of a store (`topomorph report`) — a document of sections
// (facts, paragraphs, tables, figures, galleries) written as DIR/index.html and DIR/style.css.
// Self-contained: no script, no network reference; every image is a file inside DIR.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace topomorph::storage {

/// A picture of the report: `file` relative to the report folder (forward slashes, no "..").
struct ReportImage {
  std::string file{};
  std::string alt{};      ///< what it shows, for the alt attribute
  std::string caption{};  ///< under it; empty = none
  int width = 0;          ///< pixels of the file (0 = unknown); a figure is shown at most this wide
  int height = 0;
};

struct ReportParagraph {
  std::string text{};
};

/// Key / value lines (the run summary).
struct ReportFacts {
  std::vector<std::pair<std::string, std::string>> items{};
};

struct ReportTable {
  std::string caption{};
  std::vector<std::string> header{};
  std::vector<std::vector<std::string>> rows{};  ///< each as long as header
  std::vector<bool> numeric{};                   ///< per column: right-aligned; empty = none
};

/// One row of small pictures with a label in front (a query and its nearest shapes).
struct ReportGalleryRow {
  std::string label{};
  std::vector<ReportImage> images{};
};

using ReportBlock = std::variant<ReportParagraph, ReportFacts, ReportTable, ReportImage, ReportGalleryRow>;

struct ReportSection {
  std::string id{};  ///< anchor: [a-z0-9-]+, unique in the document
  std::string title{};
  std::vector<ReportBlock> blocks{};
};

struct ReportDocument {
  std::string title{};
  std::string subtitle{};
  std::vector<ReportSection> sections{};
};

/// The document as an HTML5 page: a table of contents, then every section in order; all text is
/// escaped, image paths percent-encoded. Deterministic (no dates). Links only to style.css.
/// \throw InvalidInput naming the section when an id is malformed or repeated, a table row has
///        the wrong length, or an image path is absolute or leaves the folder
[[nodiscard]] std::string format_report_html(const ReportDocument& document);

/// The report's stylesheet (style.css).
[[nodiscard]] std::string report_stylesheet();

/// Writes DIR/index.html and DIR/style.css (atomically, each), after checking that every image
/// the document names exists under `dir`, so the report has no broken image.
/// \throw MissingInput naming the first image file that is absent; CannotCreate / IoError when
///        the files cannot be written; InvalidInput as format_report_html
void write_report(const ReportDocument& document, const std::filesystem::path& dir);

}  // namespace topomorph::storage
