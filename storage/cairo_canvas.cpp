// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the Cairo canvas.
#include "storage/cairo_canvas.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <memory>
#include <regex>
#include <type_traits>

#include "core/common/errors.h"
#include "storage/durable_file.h"

namespace topomorph::storage {
namespace {

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using ContextPtr = std::unique_ptr<cairo_t, ContextDeleter>;

cairo_status_t append_bytes(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

void check_status(cairo_status_t status, const char* what) {
  if (status != CAIRO_STATUS_SUCCESS) throw IoError(std::string("cairo: ") + what + ": " + cairo_status_to_string(status));
}

void set_colour(cairo_t* cr, const Rgb& c) { cairo_set_source_rgb(cr, c.r, c.g, c.b); }

void draw(cairo_t* cr, const FilledPolygon& p) {
  TOPOMORPH_CHECK(p.points.size() >= 3, "paint: a polygon needs at least 3 points");
  cairo_move_to(cr, p.points[0].x(), p.points[0].y());
  for (std::size_t k = 1; k < p.points.size(); ++k) cairo_line_to(cr, p.points[k].x(), p.points[k].y());
  cairo_close_path(cr);
  set_colour(cr, p.fill);
  if (p.outline_width > 0.0) {
    cairo_fill_preserve(cr);
    set_colour(cr, p.outline);
    cairo_set_line_width(cr, p.outline_width);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_stroke(cr);
  } else {
    cairo_fill(cr);
  }
}

void draw(cairo_t* cr, const LineSegment& l) {
  cairo_move_to(cr, l.from.x(), l.from.y());
  cairo_line_to(cr, l.to.x(), l.to.y());
  set_colour(cr, l.colour);
  cairo_set_line_width(cr, l.width);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  cairo_stroke(cr);
}

void draw(cairo_t* cr, const TextLabel& t) {
  if (t.text.empty()) return;
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                         t.is_bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, t.size);
  cairo_text_extents_t extents;
  cairo_text_extents(cr, t.text.c_str(), &extents);
  double x = t.position.x();
  if (t.anchor == TextAnchor::Middle) x -= 0.5 * extents.x_advance;
  if (t.anchor == TextAnchor::End) x -= extents.x_advance;
  cairo_move_to(cr, x, t.position.y());
  cairo_text_path(cr, t.text.c_str());
  if (t.has_halo) {
    cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
    cairo_set_line_width(cr, std::max(2.0, 0.25 * t.size));
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_stroke_preserve(cr);
  }
  set_colour(cr, t.colour);
  cairo_fill(cr);
}

void paint_onto(cairo_t* cr, const DrawList& list) {
  set_colour(cr, list.background);
  cairo_paint(cr);
  for (const auto& item : list.items) std::visit([cr](const auto& i) { draw(cr, i); }, item);
  check_status(cairo_status(cr), "drawing");
}

/// Cairo numbers SVG surfaces (and the patterns, clips and glyph symbols that name them) with
/// process-wide counters, so a second picture in one process would get other ids. Renumbering every
/// id="surfaceN" (and its #surfaceN references) in order of first appearance makes the bytes
/// depend on the picture alone.
std::string renumber_svg_surfaces(const std::string& svg) {
  static const std::regex surface_id("surface([0-9]+)");
  std::string out;
  out.reserve(svg.size());
  std::vector<std::string> seen;
  auto begin = std::sregex_iterator(svg.begin(), svg.end(), surface_id);
  std::size_t last = 0;
  for (auto it = begin; it != std::sregex_iterator(); ++it) {
    const auto& m = *it;
    out.append(svg, last, static_cast<std::size_t>(m.position()) - last);
    const std::string id = m[1].str();
    auto found = std::find(seen.begin(), seen.end(), id);
    if (found == seen.end()) found = seen.insert(seen.end(), id);
    out += "surface" + std::to_string(found - seen.begin() + 1);
    last = static_cast<std::size_t>(m.position() + m.length());
  }
  out.append(svg, last, std::string::npos);
  return out;
}

/// The PDF creation date from SOURCE_DATE_EPOCH (the reproducible-builds convention: seconds since
/// 1970 UTC) as Cairo's ISO 8601 text, or nullopt when unset or not a plain non-negative integer.
std::optional<std::string> pdf_creation_date() {
  const char* epoch = std::getenv("SOURCE_DATE_EPOCH");
  if (epoch == nullptr || *epoch == '\0') return std::nullopt;
  char* end = nullptr;
  const long long seconds = std::strtoll(epoch, &end, 10);
  if (*end != '\0' || seconds < 0) return std::nullopt;
  const auto t = static_cast<std::time_t>(seconds);
  std::tm utc{};
  if (gmtime_r(&t, &utc) == nullptr) return std::nullopt;
  char text[32];
  if (std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc) == 0) return std::nullopt;
  return std::string(text);
}

}  // namespace

std::optional<ImageFormat> image_format_for(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".png") return ImageFormat::Png;
  if (ext == ".svg") return ImageFormat::Svg;
  if (ext == ".pdf") return ImageFormat::Pdf;
  return std::nullopt;
}

std::string paint(const DrawList& list, ImageFormat format) {
  TOPOMORPH_CHECK(list.width > 0 && list.height > 0, "paint: the picture must have a positive size");
  std::string bytes;
  SurfacePtr surface;
  switch (format) {
    case ImageFormat::Png:
      surface.reset(cairo_image_surface_create(CAIRO_FORMAT_RGB24, list.width, list.height));
      break;
    case ImageFormat::Svg:
      surface.reset(cairo_svg_surface_create_for_stream(append_bytes, &bytes, list.width, list.height));
      cairo_svg_surface_restrict_to_version(surface.get(), CAIRO_SVG_VERSION_1_1);
      break;
    case ImageFormat::Pdf:
      surface.reset(cairo_pdf_surface_create_for_stream(append_bytes, &bytes, list.width, list.height));
      cairo_pdf_surface_restrict_to_version(surface.get(), CAIRO_PDF_VERSION_1_5);
      cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_CREATOR, "topomorph");
      if (const auto date = pdf_creation_date())
        cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_CREATE_DATE, date->c_str());
      break;
  }
  check_status(cairo_surface_status(surface.get()), "creating the surface");
  {
    ContextPtr cr(cairo_create(surface.get()));
    paint_onto(cr.get(), list);
  }
  if (format == ImageFormat::Png) {
    check_status(cairo_surface_write_to_png_stream(surface.get(), append_bytes, &bytes), "encoding the PNG");
  } else {
    cairo_surface_finish(surface.get());
    check_status(cairo_surface_status(surface.get()), "finishing the document");
  }
  surface.reset();
  return format == ImageFormat::Svg ? renumber_svg_surfaces(bytes) : bytes;
}

void write_picture(const DrawList& list, const std::filesystem::path& path) {
  const auto format = image_format_for(path);
  if (!format)
    throw InvalidInput("picture " + path.string() + ": unknown extension '" + path.extension().string() +
                       "' (expected .png, .svg or .pdf)");
  write_file_atomically(path, paint(list, *format));
}

RgbImage decode_png(std::string_view bytes, std::string_view name) {
  struct Reader {
    std::string_view data;
    std::size_t offset = 0;
  } reader{bytes};
  const auto read = [](void* closure, unsigned char* data, unsigned int length) {
    auto* r = static_cast<Reader*>(closure);
    if (r->data.size() - r->offset < length) return CAIRO_STATUS_READ_ERROR;
    std::memcpy(data, r->data.data() + r->offset, length);
    r->offset += length;
    return CAIRO_STATUS_SUCCESS;
  };
  SurfacePtr surface(cairo_image_surface_create_from_png_stream(read, &reader));
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS)
    throw FormatError(std::string(name) + ": not a PNG (" + cairo_status_to_string(cairo_surface_status(surface.get())) + ")");
  cairo_surface_flush(surface.get());
  RgbImage image{.width = cairo_image_surface_get_width(surface.get()), .height = cairo_image_surface_get_height(surface.get())};
  const int stride = cairo_image_surface_get_stride(surface.get());
  const cairo_format_t format = cairo_image_surface_get_format(surface.get());
  const unsigned char* data = cairo_image_surface_get_data(surface.get());
  image.rgb.resize(3 * static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height));
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      std::uint32_t pixel = 0;
      std::memcpy(&pixel, data + static_cast<std::ptrdiff_t>(y) * stride + 4 * x, 4);
      // ARGB32 is premultiplied: un-premultiply so a translucent PNG reads as its colour.
      const std::uint32_t a = format == CAIRO_FORMAT_ARGB32 ? (pixel >> 24) & 0xffu : 0xffu;
      std::uint8_t* out = image.rgb.data() +
                          3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) + static_cast<std::size_t>(x));
      for (int c = 0; c < 3; ++c) {
        const std::uint32_t v = (pixel >> (16 - 8 * c)) & 0xffu;
        out[c] = static_cast<std::uint8_t>(a == 0 ? 0 : std::min<std::uint32_t>(255, (v * 255 + a / 2) / a));
      }
    }
  return image;
}

}  // namespace topomorph::storage
