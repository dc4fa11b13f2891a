# Pure DOGM core (Section III of the paper): no middleware.
add_library(rdogm_dogm_core
  src/params.cpp
  src/cell_grid.cpp
  src/state_block.cpp
  src/detections.cpp
  src/ism.cpp
  src/cell_state_model.cpp
  src/state_correction.cpp
  src/particle_set.cpp
  src/prediction.cpp
  src/dogm_filter.cpp)
target_include_directories(rdogm_dogm_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rdogm_dogm_core PUBLIC rdogm_common rdogm_config Eigen3::Eigen PRIVATE yaml-cpp)
# -ffp-contract=off: no fused multiply-add, so every build and CPU (src/clones.hpp) computes the
# same values.
target_compile_options(rdogm_dogm_core PRIVATE ${RDOGM_WARNINGS} -fno-math-errno -ffp-contract=off)
target_compile_features(rdogm_dogm_core PUBLIC cxx_std_17)
