// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the compact bytes of a blend run's in-between graph (README "Blends at scale"). A kept
// in-between travels from the worker to its batch file as these bytes (exact doubles, part ids
// instead of names); consolidation turns them once into the native JSON text blends.h5 stores.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "core/graph/structure_graph.h"

namespace topomorph::storage {

/// Version byte leading every encoded graph.
inline constexpr std::uint8_t kBlendGraphCodec = 1;

/// Little-endian bytes of `graph` (core/common/byte_codec.h): its name; per part its name, kind,
/// control counts, control points (metres, exact doubles) and mesh path; per contact its name,
/// kind, part ids and coordinates on both sides; per group its part ids, kind and generator.
/// Meshes and surface samples are left out, as in the native JSON. About a third of the JSON size.
[[nodiscard]] std::string encode_blend_graph(const StructureGraph& graph);

/// Inverse of encode_blend_graph: decode(encode(g)) == parse_native_graph(format_native_graph(g)).
/// \throw FormatError naming `name` (truncated, trailing bytes, unknown codec version or kind, a
///        part id out of range, a control grid that does not match its points)
[[nodiscard]] StructureGraph decode_blend_graph(std::string_view bytes, std::string_view name);

/// decode_blend_graph's checks without building the graph (what reading a record costs).
/// \throw FormatError as decode_blend_graph
void check_blend_graph(std::string_view bytes, std::string_view name);

/// The native graph text of encoded bytes, byte for byte format_native_graph(decode_blend_graph(...)),
/// written without building a JSON document. \throw FormatError as decode_blend_graph
[[nodiscard]] std::string blend_graph_json(std::string_view bytes, std::string_view name);

/// format_native_graph(graph), written directly (no JSON document): the same bytes, ~5x faster.
[[nodiscard]] std::string native_graph_json(const StructureGraph& graph);

}  // namespace topomorph::storage
