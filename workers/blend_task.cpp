// SPDX-License-Identifier: GPL-3.0-or-later
// topomorph: the blend task.
#include "workers/blend_task.h"

#include <chrono>
#include <exception>

#include "core/common/rng.h"

namespace topomorph::workers {

std::uint64_t blend_path_seed(const BlendParameters& parameters, const BlendTask& task) {
  return task_seed(parameters.seed, task.id.value);
}

PreparedBlendPair prepare_blend_pair(const StructureGraph& source, const StructureGraph& target,
                                     const Correspondence& correspondence, const BlendParameters& parameters) noexcept {
  PreparedBlendPair out;
  try {
    out.plan = prepare_blend(source, target, correspondence, parameters.options.plan);
  } catch (const std::exception& e) {
    out.error = source.name + " -> " + target.name + ": " + e.what();
  } catch (...) {
    out.error = source.name + " -> " + target.name + ": unknown error while preparing the blend";
  }
  return out;
}

BlendPathRecord run_blend_task(const BlendTask& task, const PreparedBlendPair& pair, const BlendParameters& parameters) noexcept {
  const auto t0 = std::chrono::steady_clock::now();
  BlendPathRecord r;
  r.task = task;
  r.seed = blend_path_seed(parameters, task);
  r.path.index = task.path;
  r.path.seed = r.seed;
  if (!pair.plan) {
    r.error = pair.error.empty() ? "the pair was not prepared" : pair.error;
  } else {
    try {
      BlendOptions options = parameters.options;
      options.describe = true;
      r.path = blend_path(*pair.plan, task.path, r.seed, options);
      r.ok = true;
    } catch (const std::exception& e) {
      r.error = "path " + std::to_string(task.path) + ": " + e.what();
    } catch (...) {
      r.error = "path " + std::to_string(task.path) + ": unknown error";
    }
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace topomorph::workers
