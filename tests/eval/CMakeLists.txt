# Evaluation library and HDBSCAN* (components/eval).
rdogm_add_gtest(eval_metrics_test
  SOURCES metrics_test.cpp
  LIBS rdogm_eval)
rdogm_add_gtest(eval_io_test
  SOURCES io_test.cpp
  LIBS rdogm_eval)
rdogm_add_gtest(eval_hdbscan_test
  SOURCES hdbscan_test.cpp
  LIBS rdogm_hdbscan)
