// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of storage/cairo_canvas: golden pictures checked by pixel statistics with a tolerance (not
// byte equality across Cairo versions), SVG validity, same bytes twice, bad file names.
#include "storage/cairo_canvas.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <pugixml.hpp>

#include "core/common/errors.h"
#include "core/render/palette.h"
#include "core/render/pictures.h"
#include "storage/durable_file.h"
#include "tests/support/graph_builders.h"
#include "tests/support/temp_dir.h"

namespace topomorph {
namespace {

using storage::ImageFormat;

bool is_background(const std::uint8_t* p) { return p[0] > 250 && p[1] > 250 && p[2] > 250; }

double foreground_share(const storage::RgbImage& image) {
  std::size_t count = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) count += is_background(image.at(x, y)) ? 0 : 1;
  return static_cast<double>(count) / (static_cast<double>(image.width) * image.height);
}

TEST(CairoCanvas, PaintsPolygonsWhereTheListPutsThem) {
  DrawList list{.width = 100, .height = 80, .background = Rgb{1, 1, 1}};
  list.items.emplace_back(rectangle(10, 10, 30, 20, Rgb{1, 0, 0}));
  list.items.emplace_back(rectangle(50, 40, 40, 30, Rgb{0, 0, 1}));
  list.items.emplace_back(rectangle(60, 50, 10, 10, Rgb{0, 1, 0}));  // on top of the blue one
  const auto image = storage::decode_png(storage::paint(list, ImageFormat::Png), "test");
  ASSERT_EQ(image.width, 100);
  ASSERT_EQ(image.height, 80);
  const auto* red = image.at(25, 20);
  EXPECT_EQ(red[0], 255);
  EXPECT_EQ(red[1], 0);
  const auto* blue = image.at(55, 45);
  EXPECT_EQ(blue[2], 255);
  EXPECT_EQ(blue[0], 0);
  const auto* green = image.at(65, 55);
  EXPECT_EQ(green[1], 255);
  EXPECT_TRUE(is_background(image.at(5, 5)));
  // 600 + 1200 px of 8000.
  EXPECT_NEAR(foreground_share(image), 1800.0 / 8000.0, 0.01);
}

TEST(CairoCanvas, ShapePictureIsNotBlankAndShowsEveryPartColour) {
  const StructureGraph table = testing::simple_table();
  // The iso view shows all four legs (the front view hides the back legs behind the front ones).
  const DrawList list = shape_picture(table, {.width = 320, .height = 320, .drawing = {.view = View::Iso}});
  const auto image = storage::decode_png(storage::paint(list, ImageFormat::Png), "table");
  const double share = foreground_share(image);
  EXPECT_GT(share, 0.05);
  EXPECT_LT(share, 0.8);
  // Every part shows pixels near its own hue: the pixel closest to each base colour (up to shading).
  const auto colours = part_colours(table);
  for (const PartId p : table.parts.ids()) {
    const Rgb base = colours[p];
    double best = 1e9;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) {
        const auto* px = image.at(x, y);
        if (is_background(px)) continue;
        // Compare chromaticity (colour over its own sum), which flat shading leaves unchanged.
        const double s = px[0] + px[1] + px[2] + 1e-9;
        const double sb = base.r + base.g + base.b;
        const double d =
            std::abs(px[0] / s - base.r / sb) + std::abs(px[1] / s - base.g / sb) + std::abs(px[2] / s - base.b / sb);
        best = std::min(best, d);
      }
    EXPECT_LT(best, 0.03) << table.parts[p].name;
  }
}

TEST(CairoCanvas, PngAndSvgBytesAreTheSameTwice) {
  const StructureGraph chair = testing::simple_chair();
  const DrawList list = shape_picture(chair, {.width = 200, .height = 200, .drawing = {.has_labels = true}});
  EXPECT_EQ(storage::paint(list, ImageFormat::Png), storage::paint(list, ImageFormat::Png));
  const std::string svg = storage::paint(list, ImageFormat::Svg);
  EXPECT_EQ(svg, storage::paint(list, ImageFormat::Svg));
  EXPECT_NE(svg.find("surface1"), std::string::npos);
}

TEST(CairoCanvas, SvgIsWellFormedAndSized) {
  const DrawList list = shape_picture(testing::simple_chair(), {.width = 300, .height = 240, .drawing = {.has_labels = true}});
  const std::string svg = storage::paint(list, ImageFormat::Svg);
  pugi::xml_document doc;
  const auto parsed = doc.load_buffer(svg.data(), svg.size());
  ASSERT_TRUE(parsed) << parsed.description();
  const auto root = doc.child("svg");
  ASSERT_TRUE(root);
  EXPECT_STREQ(root.attribute("version").value(), "1.1");
  EXPECT_EQ(std::string(root.attribute("width").value()).substr(0, 3), "300");
  EXPECT_EQ(std::string(root.attribute("height").value()).substr(0, 3), "240");
  EXPECT_GT(doc.select_nodes("//path").size(), 100u);
}

TEST(CairoCanvas, PdfHasItsSignatureAndRepeatsUnderSourceDateEpoch) {
  const DrawList list = shape_picture(testing::simple_table(), {.width = 100, .height = 100});
  ::setenv("SOURCE_DATE_EPOCH", "1700000000", 1);
  const std::string pdf = storage::paint(list, ImageFormat::Pdf);
  const std::string again = storage::paint(list, ImageFormat::Pdf);
  ::unsetenv("SOURCE_DATE_EPOCH");
  EXPECT_EQ(pdf.substr(0, 5), "%PDF-");
  EXPECT_NE(pdf.find("%%EOF"), std::string::npos);
  EXPECT_NE(pdf.find("20231114221320"), std::string::npos);  // 1700000000 s in UTC as the creation date
  EXPECT_EQ(pdf, again);
}

TEST(CairoCanvas, WritesByExtensionAndRefusesOthers) {
  const testing::TempDir tmp;
  const DrawList list = shape_picture(testing::simple_table(), {.width = 100, .height = 100});
  EXPECT_EQ(storage::image_format_for("a/B.PNG"), ImageFormat::Png);
  EXPECT_EQ(storage::image_format_for("x.svg"), ImageFormat::Svg);
  EXPECT_EQ(storage::image_format_for("x.pdf"), ImageFormat::Pdf);
  EXPECT_FALSE(storage::image_format_for("x.jpg").has_value());
  storage::write_picture(list, tmp / "t.png");
  EXPECT_TRUE(std::filesystem::exists(tmp / "t.png"));
  EXPECT_FALSE(std::filesystem::exists(storage::temporary_path(tmp / "t.png")));
  try {
    storage::write_picture(list, tmp / "t.jpg");
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("t.jpg"), std::string::npos);
  }
  EXPECT_THROW((void)storage::decode_png("not a png", "junk"), FormatError);
}

}  // namespace
}  // namespace topomorph
