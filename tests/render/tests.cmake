# SPDX-License-Identifier: GPL-3.0-or-later
# Pictures (issue 17): draw lists, the Cairo canvas and `topomorph render`.
topomorph_add_test_binary(topomorph_render_tests LABEL fast
  SOURCES render/draw_list_test.cpp render/cairo_canvas_test.cpp render/render_cli_test.cpp
    render/strip_and_map_test.cpp render/report_html_test.cpp
  LIBS topomorph::storage pugixml::pugixml nlohmann_json::nlohmann_json)
add_dependencies(topomorph_render_tests topomorph)

# `topomorph report` in a real browser: Debian's headless chromium driven by playwright-core
# (pinned in tests/render/browser/package-lock.json); skipped (77) only without chromium, node or npm.
add_test(NAME render.browser_report
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/render/browser/run.sh $<TARGET_FILE:topomorph> ${CMAKE_BINARY_DIR}/render-browser)
set_tests_properties(render.browser_report PROPERTIES LABELS browser SKIP_RETURN_CODE 77 TIMEOUT 600)
