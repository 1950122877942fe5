// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: local frames along a part's skeleton, in which surface points are encoded (thesis
// §4.4.5 "Geometry reconstruction": "for each surface point p′, we set up a local orthonormal frame
// with the tangent, normal, and binormal at the point f(p′)").
#pragma once

#include <utility>
#include <vector>

#include "core/common/math.h"
#include "core/graph/part.h"

namespace topomorph {

/// How finely a skeleton's frames are sampled.
struct SkeletonFrameOptions {
  /// Rotation-minimising frames along a curve, at u = i/(n−1) (the authors used 101). ≥ 2.
  std::size_t curve_samples = 101;
  /// Tangent/normal frames of a sheet on an n × n grid of (u, v) (bilinear between nodes). ≥ 2.
  std::size_t sheet_samples = 33;
};

/// A point expressed against a skeleton: the parameters of its skeleton point and its coordinates
/// in the local frame there.
struct SkeletonCoord {
  double u = 0.0;  ///< curve or sheet parameter in [0, 1]
  double v = 0.0;  ///< sheet parameter in [0, 1]; 0 on curves
  /// Local coordinates, metres: curves (tangent, normal, binormal); sheets (∂S/∂u direction, its
  /// in-sheet perpendicular, the sheet normal).
  Vec3 local = Vec3::Zero();
};

/// An orthonormal frame: the skeleton point and the frame axes as the columns of `axes`.
struct SkeletonFrame {
  Vec3 origin = Vec3::Zero();
  Mat3 axes = Mat3::Identity();
};

/// Frames along a curve (rotation-minimising frames by the double reflection method, Wang et al.
/// 2008, at uniform parameters; the polyline through the samples is the curve here) or over a
/// sheet (grid of frames from its derivatives). Encoding projects a point onto the polyline / the
/// triangulated sample grid and reads it in the frame there (quaternion-interpolated between
/// samples), so decode(encode(p)) == p to rounding on the same frames.
/// A plain value: const use is thread-safe.
class SkeletonFrames {
 public:
  SkeletonFrames() = default;
  /// \pre finite control points (checked by callers that know the part's name).
  explicit SkeletonFrames(const PartGeometry& skeleton, const SkeletonFrameOptions& options = {});

  [[nodiscard]] PartKind kind() const { return kind_; }
  [[nodiscard]] std::size_t samples() const { return n_; }

  /// Curves: rotates every frame about its tangent by one common angle, the weighted circular
  /// mean of the angles that carry each frame's normal onto each reference's normal at the same
  /// parameter (references are curve frames, weights ≥ 0), so frames of corresponding curves twist
  /// alike (a rotation-minimising frame rotated by a constant angle stays rotation-minimising).
  /// Sheets: no effect (their frames follow the parametrisation).
  void align_twist(const std::vector<std::pair<const SkeletonFrames*, double>>& references);

  /// The skeleton point closest to p and p's coordinates in the frame there.
  [[nodiscard]] SkeletonCoord encode(const Vec3& p) const;
  /// Frame at (u, v) (v ignored on curves), parameters clamped to [0, 1].
  [[nodiscard]] SkeletonFrame at(double u, double v) const;
  /// The point with coordinates c against these frames.
  [[nodiscard]] Vec3 decode(const SkeletonCoord& c) const {
    const SkeletonFrame f = at(c.u, c.v);
    return f.origin + f.axes * c.local;
  }

 private:
  PartKind kind_ = PartKind::Curve;
  std::size_t n_ = 0;                          // samples per direction
  std::vector<Vec3> points_;                   // n (curve) or n × n u-major (sheet)
  std::vector<Eigen::Quaterniond> rotations_;  // same layout
};

}  // namespace topomorph
