# The thin DDS layer every component uses: RAII participant, typed writer/reader, QoS presets,
# XML profile loading, wait-for-match, shutdown on SIGINT/SIGTERM. No algorithm code includes it.
add_library(rdogm_dds src/participant.cpp src/qos.cpp src/shutdown.cpp src/link_emulation.cpp)
target_include_directories(rdogm_dds PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rdogm_dds PUBLIC fastrtps fastcdr Threads::Threads)
target_compile_options(rdogm_dds PRIVATE ${RDOGM_WARNINGS})
target_compile_definitions(rdogm_dds PRIVATE RDOGM_CONFIG_DIR="${RDOGM_CONFIG_DIR}")
