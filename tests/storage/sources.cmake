list(APPEND storage_test_sources storage/topoblender_xml_test.cpp)
