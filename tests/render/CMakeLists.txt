# Grid rendering (components/render).
rdogm_add_gtest(test_render SOURCES test_render.cpp LIBS rdogm_render)
