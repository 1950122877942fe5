# SPDX-License-Identifier: GPL-3.0-or-later
# Pictures (issue 17): draw lists, the Cairo canvas and `topomorph render`.
topomorph_add_test_binary(topomorph_render_tests LABEL fast
  SOURCES render/draw_list_test.cpp render/cairo_canvas_test.cpp render/render_cli_test.cpp
  LIBS topomorph::storage pugixml::pugixml nlohmann_json::nlohmann_json)
add_dependencies(topomorph_render_tests topomorph)
