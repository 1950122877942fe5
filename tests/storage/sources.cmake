list(APPEND storage_test_sources
  storage/analysis_store_test.cpp
  storage/batch_log_test.cpp
  storage/blend_store_test.cpp
  storage/malformed_input_test.cpp
  storage/result_store_parameters_test.cpp
  storage/store_reader_test.cpp
  storage/topoblender_xml_test.cpp
  storage/blend_run_progress_test.cpp
  storage/hdf5_row_writer_test.cpp
  storage/blend_graph_codec_test.cpp)
