rdogm_add_gtest(test_convert SOURCES convert_test.cpp LIBS rdogm_convert)
