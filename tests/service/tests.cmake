# SPDX-License-Identifier: GPL-3.0-or-later
# The gRPC query service (issue 13): C++ stubs against an in-process server, real `serve` / `query`
# processes, and two independent clients written against the .proto alone (Node.js, Python).
topomorph_add_test_binary(topomorph_service_tests LABEL service
  SOURCES service/query_service_test.cpp service/serve_process_test.cpp service/blend_service_test.cpp
    service/fifo_gate_test.cpp service/blend_progress_test.cpp
  LIBS topomorph_engine)
add_dependencies(topomorph_service_tests topomorph)

# Node.js client (@grpc/grpc-js + @grpc/proto-loader + grpc-health-check, pinned in
# package-lock.json, installed by `npm ci` into the build folder); skipped (exit 77) without npm.
add_test(NAME service.node_client
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/service/node/run.sh $<TARGET_FILE:topomorph> ${CMAKE_BINARY_DIR}/service-node)
set_tests_properties(service.node_client PROPERTIES LABELS service SKIP_RETURN_CODE 77 TIMEOUT 600)

# Python (Debian python3-grpcio): health check and reflection listing; skipped (exit 77) without it.
add_test(NAME service.python_health_reflection
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/service/python/run.sh $<TARGET_FILE:topomorph> ${CMAKE_BINARY_DIR}/service-python)
set_tests_properties(service.python_health_reflection PROPERTIES LABELS service SKIP_RETURN_CODE 77 TIMEOUT 300)
