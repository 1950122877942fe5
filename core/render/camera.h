// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: an orthographic camera for pictures of shapes (z up): four fixed views, fitted to what
// it shows.
#pragma once

#include <optional>
#include <string_view>
#include <vector>

#include "core/common/math.h"

namespace topomorph {

/// The fixed views. World axes: z up, the front of a shape faces −y.
enum class View {
  Iso,    ///< from the front right, above: the viewer along (1, −1, 1)
  Front,  ///< from −y: x to the right, z up
  Side,   ///< from +x: y to the right, z up
  Top,    ///< from +z: x to the right, y up
};

[[nodiscard]] const char* to_string(View view);
/// The view spelled as to_string() does ("iso", "front", "side", "top"); nullopt otherwise.
[[nodiscard]] std::optional<View> parse_view(std::string_view name);

/// A rectangle of the picture, pixels (x right, y down, origin top left).
struct Viewport {
  double x = 0.0;
  double y = 0.0;
  double width = 0.0;
  double height = 0.0;
};

/// Orthographic projection of a view, scaled and centred so given points fill a viewport.
class Camera {
 public:
  /// Fits `points` (N × 3, metres) into `viewport` minus a margin of `margin` × its smaller side on
  /// every edge, keeping the aspect ratio. Points all at one spot (or none) get a scale that maps
  /// one metre to the viewport's inner smaller side.
  /// \pre viewport width and height > 0, 0 <= margin < 0.5 (throws InvalidInput)
  Camera(View view, const std::vector<Vec3>& points, const Viewport& viewport, double margin = 0.06);

  /// Picture position (x, y pixels) and depth (z, metres, larger = nearer the viewer) of p.
  [[nodiscard]] Vec3 project(const Vec3& p) const;
  /// Unit vector from the scene towards the viewer (world coordinates).
  [[nodiscard]] Vec3 towards_viewer() const { return rotation_.row(2).transpose(); }
  /// World → camera rotation: rows are the screen's right, up and towards-viewer axes.
  [[nodiscard]] const Mat3& rotation() const { return rotation_; }
  /// Pixels per metre.
  [[nodiscard]] double scale() const { return scale_; }
  [[nodiscard]] View view() const { return view_; }

 private:
  View view_;
  Mat3 rotation_;
  double scale_ = 1.0;
  Vec2 offset_ = Vec2::Zero();  ///< picture position of the camera-space origin
};

/// The eight corners of a box (an empty box gives none).
[[nodiscard]] std::vector<Vec3> box_corners(const Box3& box);

}  // namespace topomorph
