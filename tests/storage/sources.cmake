list(APPEND storage_test_sources
  storage/malformed_input_test.cpp
  storage/result_store_parameters_test.cpp
  storage/topoblender_xml_test.cpp)
