# HDBSCAN* and the oriented box (components/cluster).
rdogm_add_gtest(test_cluster_hdbscan
  SOURCES hdbscan_test.cpp
  LIBS rdogm_cluster)
