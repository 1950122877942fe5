list(APPEND scheduler_test_sources scheduler/local_executor_test.cpp)
list(APPEND scheduler_test_sources scheduler/all_pairs_test.cpp)
list(APPEND scheduler_test_sources scheduler/commit_writer_test.cpp)
list(APPEND scheduler_test_sources scheduler/task_dispatcher_test.cpp)
