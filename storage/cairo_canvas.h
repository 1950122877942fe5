// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: paints a draw list to PNG, SVG or PDF with Cairo (the only file that includes Cairo),
// and reads PNGs back for tests and checks.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/render/draw_list.h"

namespace topomorph::storage {

enum class ImageFormat { Png, Svg, Pdf };

/// The format of a file name's extension (.png, .svg, .pdf, any case); nullopt otherwise.
[[nodiscard]] std::optional<ImageFormat> image_format_for(const std::filesystem::path& path);

/// The draw list as the bytes of a file of `format`, through one Cairo code path for all three.
/// PNG: 8-bit RGB (alpha-free), anti-aliased; SVG 1.1 and PDF 1.5 sized in points, 1 pt per pixel.
/// Text uses the "sans-serif" face that fontconfig resolves (DejaVu Sans on Debian).
/// Deterministic: the same list gives the same PNG and SVG bytes, in one process or across runs
/// (SVG element ids are renumbered from 1 per document; Cairo counts surfaces process-wide). PDF
/// bytes carry a creation date: the current time, or SOURCE_DATE_EPOCH (seconds since 1970 UTC)
/// when that environment variable is set, which makes PDF bytes repeatable too.
/// \throw InvalidInput when the list's size is not positive or a polygon has < 3 points;
///        IoError when Cairo fails (out of memory, no font)
[[nodiscard]] std::string paint(const DrawList& list, ImageFormat format);

/// Paints the list in the format of the file's extension and writes it atomically
/// (write_file_atomically). \throw InvalidInput naming the file when its extension is none of
/// .png / .svg / .pdf; CannotCreate / IoError when it cannot be written
void write_picture(const DrawList& list, const std::filesystem::path& path);

/// A decoded PNG: `width` × `height` pixels, row-major, 3 bytes (R, G, B) each.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb{};
  [[nodiscard]] const std::uint8_t* at(int x, int y) const {
    return rgb.data() + 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x));
  }
};

/// Decodes PNG bytes (through Cairo). \throw FormatError naming `name` when they are no PNG
[[nodiscard]] RgbImage decode_png(std::string_view bytes, std::string_view name);

}  // namespace topomorph::storage
