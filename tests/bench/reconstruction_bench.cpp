// SPDX-License-Identifier: GPL-3.0-or-later
// Meshes on demand (issue 10 "Speed": one in-between's mesh ≤ 2 s on one core at a resolution
// comparable to Poisson depth 7, memory bounded): per benchmark pair and on the authors' chair
// pair, the preparation and reconstruction time of EVERY matched part pair at local t = 0.5 (an
// upper bound: in a real in-between only the parts in mid-blend are reconstructed), closedness,
// the accuracy at t = 0 / 1 (symmetric mean surface distance to the input mesh, % of its box
// diagonal), and CGAL Poisson beside the default implicit mesher on a subset of parts.
// Serial, one thread. Usage:
//   topomorph_reconstruction_bench [--pairs N] [--seed S] [--poisson-parts K] [--depth D] [--category C] [--inbetweens]
//                                  [--verbose]
// --inbetweens adds real in-betweens of blend plans (default schedule, t = 0.25 / 0.5 / 0.75);
// --chair-pair runs only the authors' pair's in-betweens (its peak RSS alone).
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <map>
#include <string>
#include <vector>

#include "core/blend/blend_order.h"
#include "core/blend/inbetween_mesh.h"
#include "core/blend/point_implicit.h"
#include "core/blend/reconstruct_part.h"
#include "core/geometry/cgal/aabb_mesh.h"
#include "core/geotopo/correspond.h"
#include "core/synthetic/collection.h"
#include "storage/correspondence_txt.h"
#include "storage/shape_io.h"
#include "tests/core/blend/reconstruction_fixtures.h"
#include "tests/support/shared_data.h"

namespace topomorph {
namespace {

// CPU time of this (single-threaded) process: the machine is shared, so wall time would measure
// the neighbours too.
struct Clock {
  using time_point = double;
  static double now() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
  }
};
double ms_since(double t0) { return Clock::now() - t0; }

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

std::string fmt_box(const Box3& b) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "[%.3f %.3f %.3f]-[%.3f %.3f %.3f]", b.min().x(), b.min().y(), b.min().z(), b.max().x(),
                b.max().y(), b.max().z());
  return buf;
}

struct Args {
  std::size_t pairs = 2;
  std::uint64_t seed = 2026;
  std::size_t poisson_parts = 3;
  std::size_t depth = 7;
  bool verbose = false;          ///< one line per part pair
  bool inbetweens = false;       ///< also mesh real in-betweens of blend plans (inbetween_mesh.h)
  bool chair_pair_only = false;  ///< only the authors' pair's in-betweens
  bool diagnose = false;         ///< with --verbose: boxes, ray statistics, implicit checks
  std::string category;          ///< only this category (and no chair pair); empty = all
  PartSurfaceOptions prepare{};
  ReconstructOptions reconstruct{};
};

struct PairFigures {
  std::size_t parts = 0, rays = 0, faces = 0, not_closed = 0, converted = 0;
  double prepare_ms = 0, reconstruct_ms = 0, slowest_part_ms = 0;
  double err_sum = 0, err_max = 0;
  std::size_t err_count = 0;
  std::size_t bytes = 0;
};

// Prepares and reconstructs every part pair of (source, target); errors at t = 0 and 1 are
// measured with copying and deforming off, so the reconstruction itself is what is measured.
PairFigures run_pair(const StructureGraph& source, const StructureGraph& target, const Args& args, bool measure_error) {
  PairFigures f;
  const std::vector<testing::PartPairCase> cases = testing::matched_part_pairs(source, target);
  ReconstructOptions options = args.reconstruct;
  options.depth = args.depth;
  ReconstructOptions forced = options;
  forced.copy_unchanged = false;
  forced.deform_at_ends = false;
  for (const auto& c : cases) {
    auto t0 = Clock::now();
    const PartSurfacePair pair = prepare_part_surface(c.name, c.source, &c.source_mesh, c.target, &c.target_mesh, args.prepare);
    const double prep = ms_since(t0);
    // The in-between skeleton at t = 0.5: the controls' midpoint (blending moves skeletons by its
    // own rules; any skeleton of the same layout serves to measure the surface side).
    PartGeometry mid = c.source;
    std::visit(
        [&](auto& g) {
          const auto& other = std::visit([](const auto& x) -> const std::vector<Vec3>& { return x.controls(); }, c.target);
          for (std::size_t i = 0; i < g.controls().size(); ++i) g.controls()[i] = 0.5 * (g.controls()[i] + other[i]);
        },
        mid);
    t0 = Clock::now();
    const TriangleMesh m = reconstruct_part(pair, mid, 0.5, options);
    const double rec = ms_since(t0);
    f.parts += 1;
    f.converted += c.converted ? 1 : 0;
    f.rays += pair.rays().size();
    f.faces += m.faces.size();
    f.bytes += pair.memory_bytes();
    f.prepare_ms += prep;
    f.reconstruct_ms += rec;
    f.slowest_part_ms = std::max(f.slowest_part_ms, prep + rec);
    const std::string problem = m.faces.empty() ? "empty" : testing::closed_oriented_problem(m);
    if (!problem.empty()) ++f.not_closed;
    if (args.verbose && args.diagnose) {
      for (const double t : {0.0, 1.0}) {
        const RebuiltPoints r0 = rebuild_points(pair, t == 0.0 ? c.source : c.target, t);
        const AabbMesh tree(t == 0.0 ? c.source_mesh : c.target_mesh);
        double dsum = 0, dmax = 0;
        std::size_t bad_normals = 0, far = 0;
        for (std::size_t i = 0; i < r0.points.size(); ++i) {
          const auto cl = tree.closest(r0.points[i]);
          const double d = std::sqrt(cl.squared_distance);
          dsum += d;
          dmax = std::max(dmax, d);
          if (d > 0.01) ++far;
          if (tree.face_normal(cl.face).dot(r0.normals[i]) < 0.0) ++bad_normals;
        }
        std::printf("  t=%.0f: %zu points, mean dist %.5f max %.5f, far(>1cm) %zu, normals against face %zu\n", t,
                    r0.points.size(), dsum / static_cast<double>(r0.points.size()), dmax, far, bad_normals);
      }
      const RebuiltPoints rp = rebuild_points(pair, mid, 0.5);
      if (args.diagnose) {
        const Box3 b = bounding_box(rp.points);
        const double cell = 1.1 * b.sizes().maxCoeff() / 128.0;
        const double width = std::max(cell, rp.spacing);
        const GridImplicit g = point_implicit(rp.points, rp.normals, {.cell = std::max(cell, 0.5 * width), .width = width});
        std::size_t neg = 0, crossings = 0;
        const auto [nx, ny, nz] = g.dims;
        for (std::size_t i = 0; i < g.values.size(); ++i) {
          if (g.values[i] < 0) ++neg;
          if (i % nx + 1 < nx && (g.values[i] < 0) != (g.values[i + 1] < 0)) ++crossings;
        }
        std::size_t wrong_in = 0, wrong_out = 0;
        double on_sum = 0;
        for (std::size_t i = 0; i < rp.points.size(); ++i) {
          on_sum += std::abs(g.value(rp.points[i]));
          if (g.value(rp.points[i] - 1.5 * g.cell * rp.normals[i]) > 0) ++wrong_in;
          if (g.value(rp.points[i] + 1.5 * g.cell * rp.normals[i]) < 0) ++wrong_out;
        }
        std::printf(
            "  implicit: nodes %zu neg %zu x-crossings %zu | |f| at points %.5f (cell %.5f) wrong inside %zu outside %zu\n",
            g.values.size(), neg, crossings, on_sum / static_cast<double>(rp.points.size()), g.cell, wrong_in, wrong_out);
        (void)ny;
        (void)nz;
      }
      const Box3 rb = bounding_box(rp.points);
      auto skel_box = [](const PartGeometry& g) {
        return bounding_box(std::visit([](const auto& x) -> const std::vector<Vec3>& { return x.controls(); }, g));
      };
      if (args.diagnose) {
        std::size_t shown = 0;
        for (const EncodedRay& ray : pair.rays())
          if ((std::abs(ray.offset[0]) > 0.3 || std::abs(ray.offset[1]) > 0.3) && shown++ < 4) {
            std::printf("  big ray: sampled %d u %.4f v %.4f dir (%.3f %.3f %.3f) offsets %.4f %.4f\n",
                        static_cast<int>(ray.sampled), ray.u, ray.v, ray.direction[0], ray.direction[1], ray.direction[2],
                        ray.offset[0], ray.offset[1]);
            const SkeletonFrame f = pair.frames(PairSide::Source).at(ray.u, ray.v);
            const Vec3 w = f.axes * Vec3(ray.direction[0], ray.direction[1], ray.direction[2]);
            const AabbMesh tree(c.source_mesh);
            const auto h = tree.first_hit(f.origin, w);
            if (h) {
              const auto& fc = c.source_mesh.faces[h->face];
              const Vec3 hp = f.origin + h->distance * w.normalized();
              std::printf("    hit point (%.4f %.4f %.4f) face %u: (%.4f %.4f %.4f) (%.4f %.4f %.4f) (%.4f %.4f %.4f)\n", hp.x(),
                          hp.y(), hp.z(), h->face, c.source_mesh.vertices[fc[0]].x(), c.source_mesh.vertices[fc[0]].y(),
                          c.source_mesh.vertices[fc[0]].z(), c.source_mesh.vertices[fc[1]].x(), c.source_mesh.vertices[fc[1]].y(),
                          c.source_mesh.vertices[fc[1]].z(), c.source_mesh.vertices[fc[2]].x(), c.source_mesh.vertices[fc[2]].y(),
                          c.source_mesh.vertices[fc[2]].z());
            }
            std::printf("    origin (%.4f %.4f %.4f) world dir (%.3f %.3f %.3f) hit %s %.4f; source mesh %zu v %zu f\n",
                        f.origin.x(), f.origin.y(), f.origin.z(), w.x(), w.y(), w.z(), h ? "yes" : "no", h ? h->distance : -1.0,
                        c.source_mesh.vertices.size(), c.source_mesh.faces.size());
          }
      }
      if (args.diagnose)
        std::printf("  skeletons %s | %s | mid %s\n", fmt_box(skel_box(c.source)).c_str(), fmt_box(skel_box(c.target)).c_str(),
                    fmt_box(skel_box(mid)).c_str());
      if (args.diagnose)
        std::printf("  source box %s | target box %s | rebuilt box %s | stats misses %zu back %zu\n",
                    fmt_box(c.source_mesh.bounding_box()).c_str(), fmt_box(c.target_mesh.bounding_box()).c_str(),
                    fmt_box(rb).c_str(), pair.stats().misses, pair.stats().backward_hits);
    }
    if (args.verbose) {
      std::vector<std::uint32_t> parent(m.vertices.size());
      for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<std::uint32_t>(i);
      auto find = [&](std::uint32_t x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
      };
      for (const auto& fc : m.faces) {
        parent[find(fc[1])] = find(fc[0]);
        parent[find(fc[2])] = find(fc[0]);
      }
      std::map<std::uint32_t, std::size_t> comp;
      for (const auto& fc : m.faces) ++comp[find(fc[0])];
      std::size_t largest = 0;
      for (const auto& [k, n] : comp) largest = std::max(largest, n);
      if (args.diagnose)
        std::printf("  mesh box %s components %zu largest %zu faces\n", fmt_box(m.bounding_box()).c_str(), comp.size(), largest);
    }
    if (args.verbose)
      std::printf("  %-36s %6zu rays %8.1f ms prep %8.1f ms recon %7zu faces %s\n", c.name.c_str(), pair.rays().size(), prep, rec,
                  m.faces.size(), problem.c_str());
    if (measure_error) {
      for (const double t : {0.0, 1.0}) {
        const TriangleMesh& input = t == 0.0 ? c.source_mesh : c.target_mesh;
        const TriangleMesh r = reconstruct_part(pair, t == 0.0 ? c.source : c.target, t, forced);
        const double e = r.faces.empty() ? 1.0 : testing::mean_surface_distance(r, input, 1500) / testing::diagonal(input);
        f.err_sum += e;
        f.err_max = std::max(f.err_max, e);
        ++f.err_count;
        if (args.verbose)
          std::printf("    t=%.0f reconstructed: %zu faces, error %.2f%% of diagonal %.3f, %s\n", t, r.faces.size(), 100 * e,
                      testing::diagonal(input), r.faces.empty() ? "empty" : testing::closed_oriented_problem(r).c_str());
      }
    }
  }
  return f;
}

void print_header() {
  std::printf("%-28s %5s %4s %7s %9s %9s %9s %9s %8s %7s %7s %6s\n", "pair", "parts", "conv", "rays", "prep ms", "recon ms",
              "total ms", "max part", "faces", "err%", "max%", "open");
}

void print_row(const std::string& name, const PairFigures& f) {
  std::printf("%-28s %5zu %4zu %7zu %9.1f %9.1f %9.1f %9.1f %8zu %7.2f %7.2f %6zu\n", name.c_str(), f.parts, f.converted, f.rays,
              f.prepare_ms, f.reconstruct_ms, f.prepare_ms + f.reconstruct_ms, f.slowest_part_ms, f.faces,
              f.err_count ? 100.0 * f.err_sum / static_cast<double>(f.err_count) : 0.0, 100.0 * f.err_max, f.not_closed);
}

// ImplicitMesh against CGAL Poisson on the first `count` part pairs of a shape pair, at t = 0, 0.5, 1.
void compare_methods(const std::string& label, const StructureGraph& source, const StructureGraph& target, const Args& args) {
  const std::vector<testing::PartPairCase> cases = testing::matched_part_pairs(source, target);
  for (std::size_t k = 0; k < std::min(args.poisson_parts, cases.size()); ++k) {
    const auto& c = cases[k];
    const PartSurfacePair pair = prepare_part_surface(c.name, c.source, &c.source_mesh, c.target, &c.target_mesh);
    for (const SurfaceMethod method : {SurfaceMethod::ImplicitMesh, SurfaceMethod::Poisson}) {
      const ReconstructOptions o{.method = method, .depth = args.depth, .copy_unchanged = false, .deform_at_ends = false};
      double total_ms = 0, err = 0;
      std::size_t faces = 0, open = 0;
      for (const double t : {0.0, 1.0}) {
        const auto t0 = Clock::now();
        const TriangleMesh m = reconstruct_part(pair, t == 0.0 ? c.source : c.target, t, o);
        total_ms += ms_since(t0);
        const TriangleMesh& input = t == 0.0 ? c.source_mesh : c.target_mesh;
        err += m.faces.empty() ? 1.0 : testing::mean_surface_distance(m, input, 1500) / testing::diagonal(input);
        faces += m.faces.size();
        open += testing::closed_oriented_problem(m).empty() && !m.faces.empty() ? 0 : 1;
      }
      std::printf("%-10s %-34s %-12s %8zu rays %10.1f ms/mesh %8zu faces/mesh  err %6.2f%%  open %zu\n", label.c_str(),
                  c.name.c_str(), method == SurfaceMethod::Poisson ? "Poisson" : "ImplicitMesh", pair.rays().size(),
                  total_ms / 2.0, faces / 2, 50.0 * err, open);
    }
  }
}

// Real in-betweens: the default schedule of a plan at t = 0.25, 0.5, 0.75; per in-between the
// preparation of its mid-blend parts (prepare_blend_surfaces on nodes_to_reconstruct) plus every
// part's mesh (mesh_inbetween), CPU ms. Returns the slowest.
double run_inbetweens(const std::string& label, const StructureGraph& source, const StructureGraph& target,
                      const Correspondence& c, const Args& args) {
  const BlendPlan plan(source, target, c);
  const BlendOrder order = default_blend_order(plan);
  InBetweenMeshOptions options;
  options.reconstruct = args.reconstruct;
  options.reconstruct.depth = args.depth;
  double slowest = 0.0;
  for (const double t : {0.25, 0.5, 0.75}) {
    const InBetween ib = evaluate_inbetween(plan, order, t);
    const auto t0 = Clock::now();
    const std::vector<BlendNodeId> nodes = nodes_to_reconstruct(plan, ib);
    const BlendSurfaces surfaces = prepare_blend_surfaces(plan, nodes, args.prepare);
    const double prep = ms_since(t0);
    const auto t1 = Clock::now();
    const std::vector<InBetweenPartResult> meshes = mesh_inbetween(plan, surfaces, ib, options);
    const double rec = ms_since(t1);
    std::size_t faces = 0, open = 0;
    for (const auto& m : meshes) {
      faces += m.mesh.faces.size();
      if (m.how == InBetweenPartMesh::Reconstructed && !testing::closed_oriented_problem(m.mesh).empty()) ++open;
    }
    std::printf("%-28s t=%.2f %3zu parts %3zu reconstructed %8.1f ms prep %8.1f ms mesh %8.1f ms total %8zu faces %zu open\n",
                label.c_str(), t, meshes.size(), nodes.size(), prep, rec, prep + rec, faces, open);
    slowest = std::max(slowest, prep + rec);
  }
  return slowest;
}

}  // namespace
}  // namespace topomorph

int main(int argc, char** argv) {
  using namespace topomorph;
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // progress shows line by line when piped
  Args args;
  for (int i = 1; i < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--diagnose") {
      args.diagnose = true;
      --i;
      continue;
    }
    if (flag == "--chair-pair") {
      args.chair_pair_only = true;
      --i;
      continue;
    }
    if (flag == "--inbetweens") {
      args.inbetweens = true;
      --i;
      continue;
    }
    if (flag == "--verbose") {
      args.verbose = true;
      --i;
      continue;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "flag %s needs a value\n", flag.c_str());
      return 64;
    }
    const unsigned long long value = std::strtoull(argv[i + 1], nullptr, 10);
    if (flag == "--category") {
      args.category = argv[i + 1];
      continue;
    }
    const double real = std::strtod(argv[i + 1], nullptr);
    if (flag == "--spacing") {
      args.prepare.sample_spacing = real;
      continue;
    }
    if (flag == "--facet-size") {
      args.reconstruct.facet_size = real;
      continue;
    }
    if (flag == "--facet-distance") {
      args.reconstruct.facet_distance = real;
      continue;
    }
    if (flag == "--smoothing") {
      args.reconstruct.smoothing = real;
      continue;
    }
    if (flag == "--pairs")
      args.pairs = value;
    else if (flag == "--seed")
      args.seed = value;
    else if (flag == "--poisson-parts")
      args.poisson_parts = value;
    else if (flag == "--depth")
      args.depth = value;
    else {
      std::fprintf(stderr, "unknown flag %s\n", flag.c_str());
      return 64;
    }
  }
  if (args.chair_pair_only) {
    // The authors' pair alone, in-betweens only: its time per in-between and this process' peak RSS.
    const auto dir = topomorph::testing::chair_pair_dir();
    if (!dir) {
      std::fprintf(stderr, "the authors' chair pair is absent (set TOPOMORPH_SHARED_DATA)\n");
      return 66;
    }
    const StructureGraph s = storage::read_shape(*dir / "Source" / "SimpleChair1.xml");
    const StructureGraph t = storage::read_shape(*dir / "Target" / "shortChair01.xml");
    const Correspondence c = resolve_names(storage::read_correspondence_txt(*dir / "correspondence.txt"), s, t);
    const double slowest = run_inbetweens("authors' chair CB1->CB2", s, t, c, args);
    std::printf("slowest in-between mesh %.0f ms (CPU, one thread); peak RSS %.0f MB\n", slowest, peak_rss_mb());
    return 0;
  }
  std::printf(
      "meshes on demand: every matched part of a pair prepared and reconstructed at t = 0.5 (one thread, CPU ms, depth %zu)\n",
      args.depth);
  print_header();
  PairFigures all;
  for (const Category category : kAllCategories) {
    if (!args.category.empty() && args.category != to_string(category)) continue;
    for (std::size_t i = 0; i < args.pairs; ++i) {
      const ShapeOptions o;
      const GeneratedShape a = generate_shape(category, o, shape_seed(args.seed, category, 2 * i));
      const GeneratedShape b = generate_shape(category, o, shape_seed(args.seed, category, 2 * i + 1));
      const PairFigures f = run_pair(a.graph, b.graph, args, true);
      print_row(std::string(to_string(category)) + " " + std::to_string(2 * i) + "-" + std::to_string(2 * i + 1), f);
      all.parts += f.parts;
      all.err_sum += f.err_sum;
      all.err_count += f.err_count;
      all.err_max = std::max(all.err_max, f.err_max);
      all.not_closed += f.not_closed;
      all.slowest_part_ms = std::max(all.slowest_part_ms, f.prepare_ms + f.reconstruct_ms);
      all.bytes = std::max(all.bytes, f.bytes);
    }
  }
  if (const auto dir = topomorph::testing::chair_pair_dir(); dir && args.category.empty()) {
    const StructureGraph s = storage::read_shape(*dir / "Source" / "SimpleChair1.xml");
    const StructureGraph t = storage::read_shape(*dir / "Target" / "shortChair01.xml");
    const PairFigures f = run_pair(s, t, args, true);
    print_row("authors' chair CB1->CB2", f);
    all.slowest_part_ms = std::max(all.slowest_part_ms, f.prepare_ms + f.reconstruct_ms);
  }
  std::printf(
      "benchmark pairs: %zu parts, mean error %.2f%%, max %.2f%%, %zu open; slowest in-between (all parts) %.0f ms; "
      "largest pair encoding %.1f MB; peak RSS %.0f MB\n",
      all.parts, all.err_count ? 100.0 * all.err_sum / static_cast<double>(all.err_count) : 0.0, 100.0 * all.err_max,
      all.not_closed, all.slowest_part_ms, static_cast<double>(all.bytes) / 1e6, peak_rss_mb());
  if (args.inbetweens) {
    std::printf("\nin-betweens of the default schedule (mid-blend parts prepared and reconstructed, the rest moved copies):\n");
    double slowest = 0.0;
    for (const Category category : kAllCategories) {
      if (!args.category.empty() && args.category != to_string(category)) continue;
      for (std::size_t i = 0; i < args.pairs; ++i) {
        const GeneratedShape a = generate_shape(category, {}, shape_seed(args.seed, category, 2 * i));
        const GeneratedShape b = generate_shape(category, {}, shape_seed(args.seed, category, 2 * i + 1));
        slowest = std::max(slowest, run_inbetweens(std::string(to_string(category)) + " " + std::to_string(2 * i) + "-" +
                                                       std::to_string(2 * i + 1),
                                                   a.graph, b.graph, correspond(a.graph, b.graph).correspondence, args));
      }
    }
    if (const auto dir = topomorph::testing::chair_pair_dir(); dir && args.category.empty()) {
      const StructureGraph s = storage::read_shape(*dir / "Source" / "SimpleChair1.xml");
      const StructureGraph t = storage::read_shape(*dir / "Target" / "shortChair01.xml");
      const Correspondence c = resolve_names(storage::read_correspondence_txt(*dir / "correspondence.txt"), s, t);
      slowest = std::max(slowest, run_inbetweens("authors' chair CB1->CB2", s, t, c, args));
    }
    std::printf("slowest in-between mesh %.0f ms (CPU, one thread); peak RSS %.0f MB\n", slowest, peak_rss_mb());
  }
  if (args.poisson_parts > 0) {
    std::printf("\nImplicitMesh vs CGAL Poisson (same facet criteria), t = 0 and 1 reconstructed:\n");
    for (const Category category : kAllCategories) {
      const ShapeOptions o;
      const GeneratedShape a = generate_shape(category, o, shape_seed(args.seed, category, 0));
      const GeneratedShape b = generate_shape(category, o, shape_seed(args.seed, category, 1));
      compare_methods(to_string(category), a.graph, b.graph, args);
    }
    std::printf("peak RSS %.0f MB\n", peak_rss_mb());
  }
  return 0;
}
