# DOGM core tests: equations and units, then behaviour of the whole filter.
rdogm_add_gtest(test_dogm_units SOURCES test_dogm_units.cpp LIBS rdogm_dogm_core yaml-cpp)
rdogm_add_gtest(test_dogm_filter SOURCES test_dogm_filter.cpp LIBS rdogm_dogm_core)
rdogm_add_gtest(test_dogm_alloc SOURCES test_dogm_alloc.cpp LIBS rdogm_dogm_core)
