find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

# pickline_link: the live layer (Qt Core + Network + SerialBus, no Widgets), for the CLI, the
# simulator and the GUI.
add_subdirectory(link)

# pickline-robot-sim: the controller simulator (its own executable, on pickline_link).
add_subdirectory(robot-sim)

# pickline-cli: headless front end. Every app/cli/command_*.cpp registers its own sub-command
# (see app/cli/command_registry.hpp), so the sources are compiled straight into the executable.
file(GLOB pickline_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(pickline_cli ${pickline_cli_sources})
set_target_properties(pickline_cli PROPERTIES OUTPUT_NAME pickline-cli
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_compile_definitions(pickline_cli PRIVATE
  PICKLINE_RESOURCE_DIR="${PROJECT_SOURCE_DIR}/resources" PICKLINE_VERSION="${PROJECT_VERSION}")
target_link_libraries(pickline_cli PRIVATE pickline::core CLI11::CLI11 fmt::fmt
  nlohmann_json::nlohmann_json pickline::warnings)

if(PICKLINE_BUILD_GUI)
  add_subdirectory(gui)
endif()
