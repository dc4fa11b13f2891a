# Grid snapshots to PNG in the paper's colours (Fig. 1), with velocity arrows, object and ground-truth
# boxes, scale bar and timestamp. Pure: libpng only. Used by dogm_eval and the recorder.
add_library(rdogm_render
  src/image.cpp
  src/font.cpp
  src/render.cpp)
target_include_directories(rdogm_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rdogm_render PUBLIC rdogm_common PRIVATE PNG::PNG)
target_compile_options(rdogm_render PRIVATE ${RDOGM_WARNINGS})
target_compile_features(rdogm_render PUBLIC cxx_std_17)
