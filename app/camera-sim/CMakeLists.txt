# pickline-camera-sim: the belt camera as a real GigE Vision camera (Aravis' fake GigE Vision camera
# on a local address, serving frames rendered by pickline_vision's BeltRenderer).
find_package(PkgConfig REQUIRED)
pkg_check_modules(ARAVIS REQUIRED IMPORTED_TARGET aravis-0.8)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

file(GLOB camera_sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(pickline_camera_sim ${camera_sim_sources})
set_target_properties(pickline_camera_sim PROPERTIES OUTPUT_NAME pickline-camera-sim
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(pickline_camera_sim PRIVATE pickline::core pickline::vision PkgConfig::ARAVIS CLI11::CLI11
  fmt::fmt nlohmann_json::nlohmann_json pickline::warnings)
