# pickline-robot-sim: the SCARA controller simulator (docs/robot-sim.md). Headless: Qt Core +
# Network + SerialBus through pickline_link, no Widgets.
file(GLOB pickline_robot_sim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
add_executable(pickline_robot_sim ${pickline_robot_sim_sources})
set_target_properties(pickline_robot_sim PROPERTIES OUTPUT_NAME pickline-robot-sim AUTOMOC ON
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(pickline_robot_sim PRIVATE pickline::link pickline::core CLI11::CLI11 fmt::fmt
  nlohmann_json::nlohmann_json pickline::warnings)
