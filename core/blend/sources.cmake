# SPDX-License-Identifier: GPL-3.0-or-later
# Topology-varying blending (thesis chapter 4, issue 10); paths relative to core/.
list(APPEND core_sources
  blend/augmented_graph.cpp
  blend/blend_evaluator.cpp
  blend/blend_frame.cpp
  blend/blend_op.cpp
  blend/blend_order.cpp
  blend/blend_path.cpp
  blend/blend_plan.cpp
  blend/blend_quality.cpp
  blend/geometry_util.cpp
  blend/inbetween.cpp
  blend/inbetween_descriptor.cpp
  blend/part_alignment.cpp
  blend/part_blend.cpp
  blend/part_morph.cpp
  blend/plausibility.cpp
  blend/recursive_blend.cpp
  blend/sample_blend_paths.cpp
  blend/seed_region.cpp
  blend/select_distinct.cpp
  blend/spline_fit.cpp
  blend/structure_path.cpp)
# The D2 histogram's pair loop: sqrt without an errno branch per pair (the same values).
set_source_files_properties(blend/inbetween_descriptor.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
