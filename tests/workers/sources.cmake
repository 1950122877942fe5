# SPDX-License-Identifier: GPL-3.0-or-later
# workers tests; paths relative to tests/.
list(APPEND workers_test_sources workers/correspondence_parameters_test.cpp workers/prepared_shapes_test.cpp)
