# SPDX-License-Identifier: GPL-3.0-or-later
# Pictures as 2-D draw lists (issue 17); painted by storage/cairo_canvas. Paths relative to core/.
list(APPEND core_sources
  render/blend_strip.cpp
  render/camera.cpp
  render/draw_list.cpp
  render/exploration_map.cpp
  render/palette.cpp
  render/part_surface.cpp
  render/pictures.cpp
  render/shape_drawing.cpp)
