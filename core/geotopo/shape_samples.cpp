// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: a shape prepared once for the GeoTopo energy and search.
#include "core/geotopo/shape_samples.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/common/errors.h"
#include "core/geometry/bspline_basis.h"
#include "core/geometry/cgal/convex_hull.h"
#include "core/graph/validate.h"

namespace topomorph {
namespace {

// Nominal part thickness for mesh-less shapes (unit-height units): a curve stands for a rod of this
// diameter, a sheet for a plate of this thickness (documented fallback of the solidity and volumes).
constexpr double kNominalThickness = 0.02;

// Normalised coordinate of p in box, 0.5 on axes where the box is flat (the original divided by zero).
Vec3 normalized_in(const Box3& box, const Vec3& p) {
  Vec3 out = Vec3::Constant(0.5);
  if (box.isEmpty()) return out;
  for (int k = 0; k < 3; ++k) {
    const double size = box.max()[k] - box.min()[k];
    if (size > 1e-12) out[k] = (p[k] - box.min()[k]) / size;
  }
  return out;
}

std::vector<Vec3> part_points(const Part& part) {
  if (part.mesh && !part.mesh->vertices.empty()) return part.mesh->vertices;
  return part.sample(6);
}

double part_volume_of(const Part& part) {
  if (part.mesh && part.mesh->vertices.size() >= 4) {
    const double v = convex_hull_volume(part.mesh->vertices);
    if (v > 0.0 && std::isfinite(v)) return v;
  }
  const double extent = part.extent();
  const double v = part.is_curve() ? extent * kNominalThickness * kNominalThickness : extent * kNominalThickness;
  return std::isfinite(v) ? std::max(v, 1e-12) : 1e-12;
}

// Points standing for the solid of a part in the hull form: mesh vertices, else its samples pushed
// out by the nominal thickness along the axes (so curves and flat sheets get a non-zero hull).
std::vector<Vec3> solid_points(const Part& part) {
  if (part.mesh && part.mesh->vertices.size() >= 4) return part.mesh->vertices;
  std::vector<Vec3> out;
  const double h = 0.5 * kNominalThickness;
  for (const Vec3& s : part.sample(6))
    for (int k = 0; k < 3; ++k)
      for (double sign : {-1.0, 1.0}) {
        Vec3 q = s;
        q[k] += sign * h;
        out.push_back(q);
      }
  return out;
}

// ALGORITHM-NOTES "Solidity": the code's PCA-line fill ratio (EvaluateCorrespondence::prepare).
double pca_fill_solidity(const StructureGraph& g, const SearchGroup& group) {
  const std::size_t n = group.members.size();
  if (n <= 1) return 1.0;
  if (group.kind == SymmetryKind::Rotation) return 1.0 / static_cast<double>(n);
  Vec3 centroid = Vec3::Zero();
  for (PartId p : group.members) centroid += g.parts[p].centre();
  centroid /= static_cast<double>(n);
  Mat3 cov = Mat3::Zero();
  for (PartId p : group.members) {
    const Vec3 d = g.parts[p].centre() - centroid;
    cov += d * d.transpose();
  }
  if (!(cov.norm() > 1e-18)) return 0.9;  // members on top of each other: fully filled
  const Eigen::SelfAdjointEigenSolver<Mat3> pca(cov);
  const Vec3 line = pca.eigenvectors().col(2);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, smallest = lo;
  bool has_mesh = true;
  for (PartId p : group.members) {
    const Part& part = g.parts[p];
    has_mesh = has_mesh && part.mesh && !part.mesh->vertices.empty();
    double plo = std::numeric_limits<double>::infinity(), phi = -plo;
    for (const Vec3& q : part_points(part)) {
      const double t = (q - centroid).dot(line);
      plo = std::min(plo, t);
      phi = std::max(phi, t);
    }
    double ext = phi - plo;
    if (!(part.mesh && !part.mesh->vertices.empty())) ext += kNominalThickness;
    lo = std::min(lo, plo);
    hi = std::max(hi, phi);
    smallest = std::min(smallest, ext);
  }
  double filled = static_cast<double>(n) * smallest;
  if (n == 2) {
    const Box3 b0 = g.parts[group.members[0]].bounding_box(), b1 = g.parts[group.members[1]].bounding_box();
    const Vec3 d0 = b0.sizes(), d1 = b1.sizes();
    if (d0.norm() > 1e-12 && d1.norm() > 1e-12 && std::abs(d0.normalized().dot(d1.normalized())) < 0.2) {
      const Part& first = g.parts[group.members[0]];
      const Box3 box = has_mesh ? first.mesh->bounding_box() : b0;
      filled = box.sizes().minCoeff() + (has_mesh ? 0.0 : kNominalThickness);
    }
  }
  const double extent = hi - lo + (has_mesh ? 0.0 : kNominalThickness);
  if (!(extent > 1e-12)) return 0.9;
  return std::clamp(filled / extent, 0.0, 0.9);
}

double hull_solidity(const StructureGraph& g, const SearchGroup& group) {
  if (group.members.size() <= 1) return 1.0;
  double parts = 0.0;
  std::vector<Vec3> all;
  for (PartId p : group.members) {
    const std::vector<Vec3> pts = solid_points(g.parts[p]);
    parts += convex_hull_volume(pts);
    all.insert(all.end(), pts.begin(), pts.end());
  }
  const double hull = convex_hull_volume(all);
  if (!(hull > 1e-18)) return 1.0;
  return std::clamp(parts / hull, 0.0, 1.0);
}

// Mean distance from each mirrored point to the nearest original point (a symmetry residual).
double mirror_error(const std::vector<Vec3>& pts, int axis, double centre) {
  if (pts.empty()) return 0.0;
  double total = 0.0;
  for (const Vec3& p : pts) {
    Vec3 q = p;
    q[axis] = 2.0 * centre - q[axis];
    double best = std::numeric_limits<double>::infinity();
    for (const Vec3& r : pts) best = std::min(best, (q - r).squaredNorm());
    total += std::sqrt(best);
  }
  return total / static_cast<double>(pts.size());
}

}  // namespace

SampleBasis sample_basis(const Part& part, double u, double v) {
  SampleBasis out;
  if (part.is_curve()) {
    const BasisAtParameter b = clamped_basis(part.curve().control_count(), u);
    out.first_u = static_cast<std::uint32_t>(b.first);
    out.count_u = static_cast<std::uint32_t>(b.count);
    out.wu = b.weight;
    out.count_v = 1;
    out.wv = {1.0, 0.0, 0.0, 0.0};
    return out;
  }
  const BSplineSheet& s = part.sheet();
  const BasisAtParameter bu = clamped_basis(s.count_u(), u), bv = clamped_basis(s.count_v(), v);
  out.first_u = static_cast<std::uint32_t>(bu.first);
  out.count_u = static_cast<std::uint32_t>(bu.count);
  out.wu = bu.weight;
  out.first_v = static_cast<std::uint32_t>(bv.first);
  out.count_v = static_cast<std::uint32_t>(bv.count);
  out.wv = bv.weight;
  return out;
}

Vec3 apply_basis(const SampleBasis& b, std::span<const Vec3> controls, std::size_t count_v) {
  Vec3 p = Vec3::Zero();
  for (std::uint32_t a = 0; a < b.count_u; ++a) {
    const std::size_t row = (b.first_u + a) * count_v + b.first_v;
    Vec3 r = Vec3::Zero();
    for (std::uint32_t c = 0; c < b.count_v; ++c) r += b.wv[c] * controls[row + c];
    p += b.wu[a] * r;
  }
  return p;
}

ShapeSamplesOptions shape_samples_options(const GeoTopoOptions& options) {
  ShapeSamplesOptions out;
  out.samples_per_direction = options.samples_per_direction;
  out.use_symmetry = options.use_symmetry;
  out.solidity = options.solidity;
  out.max_cut_pieces = options.splits.max_cut_pieces;
  return out;
}

std::span<const Vec3> ShapeSamples::piece_samples(PartId p, std::size_t piece, std::size_t pieces) const {
  if (pieces <= 1) return original_samples(p);
  const std::size_t e = sample_count_[p];
  // Blocks for pieces = 2..max, each `pieces` runs of e samples.
  std::size_t offset = piece_offset_[p];
  for (std::size_t m = 2; m < pieces; ++m) offset += m * e;
  return {piece_samples_.data() + offset + piece * e, e};
}

ShapeSamples::ShapeSamples(const StructureGraph& input, const ShapeSamplesOptions& options) : options_(options) {
  const std::string shape = "shape '" + input.name + "'";
  TOPOMORPH_CHECK(input.part_count() > 0, shape + " has no parts");
  TOPOMORPH_CHECK(options.samples_per_direction >= 2, "GeoTopo needs at least 2 samples per direction");
  TOPOMORPH_CHECK(options.samples_per_direction <= 64, "GeoTopo samples per direction must be at most 64");
  // Odd but well-formed graphs (no contacts, point-like) are matched; files are held to more.
  const auto issues = validate(input, {.rules = ValidationRules::Structure});
  if (!issues.empty()) throw InvalidInput(shape + ": " + issues.front().text());

  graph_ = input;
  to_prepared_ = options.normalize ? normalization_transform(graph_) : Affine3::Identity();
  to_prepared_ = options.placement * to_prepared_;
  graph_.transform(to_prepared_);
  for (const Part& part : graph_.parts)
    for (const Vec3& c : part.controls())
      TOPOMORPH_CHECK(c.allFinite(), shape + " part '" + part.name + "' has a non-finite control point");

  const std::size_t e = options.samples_per_direction;
  const std::size_t n_parts = graph_.parts.size();
  sample_count_.resize(n_parts);
  sample_offset_.resize(n_parts);
  control_offset_.resize(n_parts);
  control_count_.resize(n_parts);
  count_v_.resize(n_parts);
  piece_offset_.resize(n_parts);
  part_volume_.resize(n_parts);
  const double step = 1.0 / static_cast<double>(e - 1);
  for (PartId p : graph_.parts.ids()) {
    const Part& part = graph_.parts[p];
    sample_offset_[p] = static_cast<std::uint32_t>(basis_.size());
    control_offset_[p] = static_cast<std::uint32_t>(total_controls_);
    control_count_[p] = static_cast<std::uint32_t>(part.control_count());
    count_v_[p] = part.is_curve() ? 1u : static_cast<std::uint32_t>(part.sheet().count_v());
    total_controls_ += part.control_count();
    if (part.is_curve()) {
      for (std::size_t i = 0; i < e; ++i) basis_.push_back(topomorph::sample_basis(part, static_cast<double>(i) * step, 0.0));
    } else {
      for (std::size_t i = 0; i < e; ++i)
        for (std::size_t j = 0; j < e; ++j)
          basis_.push_back(topomorph::sample_basis(part, static_cast<double>(i) * step, static_cast<double>(j) * step));
    }
    sample_count_[p] = static_cast<std::uint32_t>(basis_.size() - sample_offset_[p]);
    for (std::size_t s = sample_offset_[p]; s < basis_.size(); ++s)
      original_samples_.push_back(apply_basis(basis_[s], part.controls(), count_v_[p]));
    piece_offset_[p] = static_cast<std::uint32_t>(piece_samples_.size());
    if (part.is_curve()) {
      for (std::size_t m = 2; m <= options.max_cut_pieces; ++m)
        for (std::size_t piece = 0; piece < m; ++piece)
          for (std::size_t i = 0; i < e; ++i)
            piece_samples_.push_back(
                part.point((static_cast<double>(piece) + static_cast<double>(i) * step) / static_cast<double>(m), 0.0));
    }
    part_volume_[p] = part_volume_of(part);
  }

  // Structural rods (thesis Fig. 3.4a): unit vectors of every original sample pair across a contact.
  contacts_of_.resize(n_parts);
  neighbours_.resize(n_parts);
  for (ContactId c : graph_.contacts.ids()) {
    const Contact& contact = graph_.contacts[c];
    ContactRods r;
    r.a = contact.a;
    r.b = contact.b;
    r.is_line = contact.kind == ContactKind::Line && contact.coords_a.size() > 1 && contact.coords_b.size() > 1;
    const Part& pa = graph_.parts[r.a];
    const Part& pb = graph_.parts[r.b];
    r.coord_a = contact.middle_a();
    r.coord_b = contact.middle_b();
    r.first_coord_a = contact.coords_a.front();
    r.last_coord_a = contact.coords_a.back();
    r.first_coord_b = contact.coords_b.front();
    r.last_coord_b = contact.coords_b.back();
    r.mid_a = topomorph::sample_basis(pa, r.coord_a.u, r.coord_a.v);
    r.mid_b = topomorph::sample_basis(pb, r.coord_b.u, r.coord_b.v);
    r.first_a = topomorph::sample_basis(pa, r.first_coord_a.u, r.first_coord_a.v);
    r.last_a = topomorph::sample_basis(pa, r.last_coord_a.u, r.last_coord_a.v);
    r.first_b = topomorph::sample_basis(pb, r.first_coord_b.u, r.first_coord_b.v);
    r.last_b = topomorph::sample_basis(pb, r.last_coord_b.u, r.last_coord_b.v);
    r.offset = apply_basis(r.mid_a, pa.controls(), count_v_[r.a]) - apply_basis(r.mid_b, pb.controls(), count_v_[r.b]);
    r.n_a = sample_count_[r.a];
    r.n_b = sample_count_[r.b];
    r.unit_offset = static_cast<std::uint32_t>(units_.size());
    r.shortest = std::numeric_limits<double>::infinity();
    r.longest = 0.0;
    const auto sa = original_samples(r.a);
    const auto sb = original_samples(r.b);
    for (const Vec3& x : sa)
      for (const Vec3& y : sb) {
        const Vec3 rod = x - y;
        const double len = rod.norm();
        units_.push_back(len > 1e-12 ? Vec3(rod / len) : Vec3(Vec3::Zero()));
        r.shortest = std::min(r.shortest, len);
        r.longest = std::max(r.longest, len);
      }
    contacts_.push_back(r);
    contacts_of_[r.a].push_back(c);
    contacts_of_[r.b].push_back(c);
    neighbours_[r.a].push_back(r.b);
    neighbours_[r.b].push_back(r.a);
  }
  for (auto& list : neighbours_) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }

  // Search nodes: symmetry groups in file order of their first member, single parts otherwise.
  group_of_.resize(n_parts);
  for (PartId p : graph_.parts.ids()) {
    if (group_of_[p].is_valid()) continue;
    SearchGroup g;
    const auto sym = options.use_symmetry ? graph_.group_of(p) : std::nullopt;
    if (sym) {
      const SymmetryGroup& s = graph_.groups[*sym];
      g.members = s.members;
      g.kind = s.kind;
      g.generator = s.generator;
    } else {
      g.members = {p};
    }
    const SearchGroupId id(groups_.size());
    for (PartId m : g.members) group_of_[m] = id;
    groups_.push_back(std::move(g));
  }
  const Box3 shape_box = graph_.bounding_box();
  for (SearchGroup& g : groups_) {
    for (PartId m : g.members) g.box.extend(graph_.parts[m].bounding_box());
    g.normalized_centre = normalized_in(shape_box, g.box.center());
    for (PartId m : g.members) g.member_position.push_back(normalized_in(g.box, graph_.parts[m].centre()));
    for (PartId m : g.members) g.volume += part_volume_[m];
    const Part& first = graph_.parts[g.members.front()];
    if (first.is_curve()) {
      const auto& c = first.curve().controls();
      const double len = first.curve().length();
      g.is_loop = c.size() > 2 && len > 1e-12 && (c.front() - c.back()).norm() < 0.01 * len;
    }
    if (g.kind == SymmetryKind::Rotation && g.members.size() > 2) {
      Vec3 centroid = Vec3::Zero();
      for (PartId m : g.members) centroid += graph_.parts[m].centre();
      centroid /= static_cast<double>(g.members.size());
      g.axis_point = centroid;
      const Vec3 axis = g.generator.axis.normalized();
      auto flat = [&](PartId m) {
        Vec3 d = graph_.parts[m].centre() - centroid;
        return Vec3(d - d.dot(axis) * axis);
      };
      const Vec3 r0 = flat(g.members.front());
      for (PartId m : g.members) {
        const Vec3 rm = flat(m);
        g.member_angle.push_back(std::atan2(r0.cross(rm).dot(axis), r0.dot(rm)));
      }
      if (!(r0.norm() > 1e-12) || !axis.allFinite()) g.kind = SymmetryKind::Unknown;
    }
    g.solidity = options.solidity == SolidityForm::PcaFill ? pca_fill_solidity(graph_, g) : hull_solidity(graph_, g);
    if (!std::isfinite(g.solidity)) g.solidity = 1.0;
  }
  for (const ContactRods& r : contacts_) {
    const SearchGroupId ga = group_of_[r.a], gb = group_of_[r.b];
    if (ga == gb) continue;
    groups_[ga].neighbours.push_back(gb);
    groups_[gb].neighbours.push_back(ga);
  }
  for (SearchGroup& g : groups_) {
    std::sort(g.neighbours.begin(), g.neighbours.end());
    g.neighbours.erase(std::unique(g.neighbours.begin(), g.neighbours.end()), g.neighbours.end());
  }

  // The code's fixed order: start at the group with most neighbour groups, then always the unvisited
  // neighbour of the visited set with most neighbours; a new component restarts at its best group.
  std::vector<char> visited(groups_.size(), 0);
  for (std::size_t step = 0; step < groups_.size(); ++step) {
    SearchGroupId best;
    std::size_t best_degree = 0;
    auto consider = [&](SearchGroupId g) {
      if (visited[g.index()]) return;
      const std::size_t d = groups_[g].neighbours.size();
      if (!best.is_valid() || d > best_degree || (d == best_degree && g < best)) {
        best = g;
        best_degree = d;
      }
    };
    for (SearchGroupId v : order_)
      for (SearchGroupId nb : groups_[v].neighbours) consider(nb);
    if (!best.is_valid())
      for (SearchGroupId g : groups_.ids()) consider(g);
    visited[best.index()] = 1;
    order_.push_back(best);
  }

  // Global mirror plane (x or y normal through the box centre), as ScorerLib's two candidates.
  std::vector<Vec3> pts;
  for (const Part& part : graph_.parts)
    for (const Vec3& s : part.sample(3)) pts.push_back(s);
  if (pts.size() > 2000) pts.resize(2000);
  if (!shape_box.isEmpty()) {
    const double ex = mirror_error(pts, 0, shape_box.center().x());
    const double ey = mirror_error(pts, 1, shape_box.center().y());
    const double best = std::min(ex, ey), other = std::max(ex, ey);
    if (best < 0.03 && other > 2.0 * best + 0.02) mirror_axis_ = ex < ey ? 0 : 1;
  }
  // Meshes served volumes and solidity above; nothing reads them from a prepared shape, and a
  // collection of 10⁴ prepared shapes must not hold every mesh several times over.
  for (Part& part : graph_.parts) {
    part.mesh.reset();
    part.surface_samples = {};
  }
}

std::size_t ShapeSamples::memory_bytes() const {
  std::size_t bytes = sizeof(*this) + graph_memory_bytes(graph_);
  bytes += basis_.capacity() * sizeof(SampleBasis);
  bytes += (original_samples_.capacity() + piece_samples_.capacity() + units_.capacity()) * sizeof(Vec3);
  bytes += contacts_.size() * sizeof(ContactRods);
  for (const auto& list : contacts_of_) bytes += list.capacity() * sizeof(ContactId);
  for (const auto& list : neighbours_) bytes += list.capacity() * sizeof(PartId);
  for (const SearchGroup& g : groups_)
    bytes += sizeof(SearchGroup) + g.members.capacity() * sizeof(PartId) + g.member_angle.capacity() * sizeof(double) +
             g.member_position.capacity() * sizeof(Vec3) + g.neighbours.capacity() * sizeof(SearchGroupId);
  bytes += order_.capacity() * sizeof(SearchGroupId) + 8 * graph_.parts.size() * sizeof(std::uint32_t);
  return bytes;
}

}  // namespace topomorph
