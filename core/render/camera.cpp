// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the orthographic camera.
#include "core/render/camera.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/errors.h"

namespace topomorph {
namespace {

/// Rows: screen right, screen up, towards the viewer; right × up = towards, so the frame is
/// right-handed and a view never mirrors the shape.
Mat3 view_rotation(View view) {
  Vec3 right;
  Vec3 up;
  switch (view) {
    case View::Front:
      right = Vec3::UnitX();
      up = Vec3::UnitZ();
      break;
    case View::Side:
      right = Vec3::UnitY();
      up = Vec3::UnitZ();
      break;
    case View::Top:
      right = Vec3::UnitX();
      up = Vec3::UnitY();
      break;
    case View::Iso:
    default: {
      const Vec3 towards = Vec3(1.0, -1.0, 1.0).normalized();
      right = Vec3(1.0, 1.0, 0.0).normalized();
      up = towards.cross(right);
      break;
    }
  }
  Mat3 r;
  r.row(0) = right.transpose();
  r.row(1) = up.transpose();
  r.row(2) = right.cross(up).transpose();
  return r;
}

}  // namespace

const char* to_string(View view) {
  switch (view) {
    case View::Iso:
      return "iso";
    case View::Front:
      return "front";
    case View::Side:
      return "side";
    case View::Top:
      return "top";
  }
  return "iso";
}

std::optional<View> parse_view(std::string_view name) {
  for (const View v : {View::Iso, View::Front, View::Side, View::Top})
    if (name == to_string(v)) return v;
  return std::nullopt;
}

Camera::Camera(View view, const std::vector<Vec3>& points, const Viewport& viewport, double margin)
    : view_(view), rotation_(view_rotation(view)) {
  TOPOMORPH_CHECK(viewport.width > 0.0 && viewport.height > 0.0, "camera: the viewport must have a positive size");
  TOPOMORPH_CHECK(margin >= 0.0 && margin < 0.5, "camera: margin must lie in [0, 0.5)");
  const double pad = margin * std::min(viewport.width, viewport.height);
  const double inner_w = viewport.width - 2.0 * pad;
  const double inner_h = viewport.height - 2.0 * pad;
  Eigen::AlignedBox2d extent;
  for (const auto& p : points) {
    const Vec3 c = rotation_ * p;
    extent.extend(Vec2(c.x(), c.y()));
  }
  const Vec2 size = extent.isEmpty() ? Vec2::Zero() : Vec2(extent.sizes());
  const Vec2 centre = extent.isEmpty() ? Vec2::Zero() : Vec2(extent.center());
  constexpr double kTiny = 1e-12;
  double s = std::numeric_limits<double>::infinity();
  if (size.x() > kTiny) s = std::min(s, inner_w / size.x());
  if (size.y() > kTiny) s = std::min(s, inner_h / size.y());
  scale_ = std::isfinite(s) ? s : std::min(inner_w, inner_h);
  // Screen y grows downwards, camera "up" upwards.
  offset_ =
      Vec2(viewport.x + 0.5 * viewport.width - scale_ * centre.x(), viewport.y + 0.5 * viewport.height + scale_ * centre.y());
}

Vec3 Camera::project(const Vec3& p) const {
  const Vec3 c = rotation_ * p;
  return {offset_.x() + scale_ * c.x(), offset_.y() - scale_ * c.y(), c.z()};
}

std::vector<Vec3> box_corners(const Box3& box) {
  std::vector<Vec3> out;
  if (box.isEmpty()) return out;
  for (int k = 0; k < 8; ++k)
    out.emplace_back((k & 1) ? box.max().x() : box.min().x(), (k & 2) ? box.max().y() : box.min().y(),
                     (k & 4) ? box.max().z() : box.min().z());
  return out;
}

}  // namespace topomorph
