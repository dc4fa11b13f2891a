# Object extraction (components/dogm/objects).
rdogm_add_gtest(test_objects SOURCES test_object_extractor.cpp LIBS rdogm_objects yaml-cpp)
