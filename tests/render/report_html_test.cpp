// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of storage/report_html: the report page escapes what it shows, names only files of its
// folder, and refuses documents that would break.
#include "storage/report_html.h"

#include <gtest/gtest.h>

#include "core/common/errors.h"
#include "storage/file_util.h"
#include "tests/support/temp_dir.h"

namespace topomorph {
namespace {

using namespace topomorph::storage;

ReportDocument sample_document() {
  ReportDocument d{.title = "report <of> a & b", .subtitle = "15 shapes"};
  ReportSection summary{.id = "summary", .title = "Run summary"};
  summary.blocks.emplace_back(ReportFacts{{{"method", "baseline"}, {"store", "/tmp/x\"y"}}});
  summary.blocks.emplace_back(ReportParagraph{"<script>alert(1)</script>"});
  summary.blocks.emplace_back(
      ReportTable{.caption = "P/R", .header = {"category", "precision"}, .rows = {{"chair", "0.750"}}, .numeric = {false, true}});
  summary.blocks.emplace_back(ReportImage{.file = "thumbs/chair 1é.png", .alt = "a chair", .width = 10, .height = 10});
  d.sections.push_back(summary);
  d.sections.push_back({.id = "gallery",
                        .title = "Gallery",
                        .blocks = {ReportGalleryRow{.label = "q", .images = {{.file = "heat.png", .alt = "h"}}}}});
  return d;
}

TEST(ReportHtml, EscapesTextAndEncodesImagePaths) {
  const std::string html = format_report_html(sample_document());
  EXPECT_NE(html.find("<!DOCTYPE html>"), std::string::npos);
  EXPECT_NE(html.find("report &lt;of&gt; a &amp; b"), std::string::npos);
  EXPECT_EQ(html.find("<script>"), std::string::npos);
  EXPECT_NE(html.find("&lt;script&gt;"), std::string::npos);
  EXPECT_NE(html.find("/tmp/x&quot;y"), std::string::npos);
  EXPECT_NE(html.find("src=\"thumbs/chair%201%C3%A9.png\""), std::string::npos);
  EXPECT_NE(html.find("<td class=\"num\">0.750</td>"), std::string::npos);
  EXPECT_NE(html.find("href=\"#gallery\""), std::string::npos);
  EXPECT_NE(html.find("<link rel=\"stylesheet\" href=\"style.css\">"), std::string::npos);
  EXPECT_EQ(html.find("http"), std::string::npos);  // nothing from the network
  EXPECT_EQ(format_report_html(sample_document()), html);
}

TEST(ReportHtml, RefusesBadIdsRowsAndPathsOutsideTheFolder) {
  auto d = sample_document();
  d.sections[1].id = "summary";
  EXPECT_THROW((void)format_report_html(d), InvalidInput);
  d = sample_document();
  d.sections[0].id = "Has Space";
  EXPECT_THROW((void)format_report_html(d), InvalidInput);
  d = sample_document();
  std::get<ReportTable>(d.sections[0].blocks[2]).rows.push_back({"only one"});
  EXPECT_THROW((void)format_report_html(d), InvalidInput);
  for (const char* bad : {"../x.png", "/etc/x.png", "", "a\\b.png"}) {
    d = sample_document();
    std::get<ReportImage>(d.sections[0].blocks[3]).file = bad;
    EXPECT_THROW((void)format_report_html(d), InvalidInput) << bad;
  }
}

TEST(ReportHtml, WritesThePageOnlyWhenEveryImageIsThere) {
  const testing::TempDir tmp;
  const auto d = sample_document();
  EXPECT_THROW(write_report(d, tmp.path()), MissingInput);
  EXPECT_FALSE(std::filesystem::exists(tmp / "index.html"));
  std::filesystem::create_directories(tmp / "thumbs");
  testing::write_text(tmp / "thumbs" / "chair 1é.png", "x");
  testing::write_text(tmp / "heat.png", "x");
  write_report(d, tmp.path());
  EXPECT_EQ(read_file(tmp / "index.html"), format_report_html(d));
  EXPECT_EQ(read_file(tmp / "style.css"), report_stylesheet());
}

}  // namespace
}  // namespace topomorph
