find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

# pickline_link: the live layer (Qt Core + Network + SerialBus, no Widgets), for the CLI, the
# simulator and the GUI.
add_subdirectory(link)

# pickline_history: the cell's history in SQLite (Qt Core + Sql), for the CLI and the GUI.
add_subdirectory(history)

# pickline_plant: the plant-side MQTT publisher (libmosquitto, no Qt), for `run --mqtt`.
add_subdirectory(plant)
# pickline_cellrun: the closed loop (`run`) as a library, for the CLI and the GUI's Dashboard.
add_subdirectory(cellrun)

# pickline-robot-sim: the controller simulator (its own executable, on pickline_link).
add_subdirectory(robot-sim)

add_subdirectory(acquisition)
add_subdirectory(camera-sim)

# pickline-cli: headless front end. Every app/cli/command_*.cpp registers its own sub-command
# (see app/cli/command_registry.hpp), so the sources are compiled straight into the executable.
# Two executables share the objects: pickline-cli (planning, prediction, simulation, the live
# `run`, history, replay: no OpenCV) and pickline-cli-vision (the same plus the camera commands,
# linked with OpenCV imgcodecs/videoio and Aravis, ~250 shared libraries, ~300 ms to start).
# pickline-cli runs its own commands and hands anything else (the camera commands, --help,
# --version, a mistyped command) to pickline-cli-vision next to it with execv: one command line,
# and the planning commands start in ~20 ms.
file(GLOB pickline_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
set(pickline_cli_vision_sources)
foreach(name command_acquire command_calibrate command_detect command_detect_bench command_simulate_vision
             command_track detection_server vision_common)
  list(APPEND pickline_cli_vision_sources ${CMAKE_CURRENT_SOURCE_DIR}/cli/${name}.cpp)
endforeach()
list(REMOVE_ITEM pickline_cli_sources ${pickline_cli_vision_sources} ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cpp)
add_library(pickline_cli_objects OBJECT ${pickline_cli_sources})
target_compile_definitions(pickline_cli_objects PUBLIC
  PICKLINE_RESOURCE_DIR="${PROJECT_SOURCE_DIR}/resources" PICKLINE_VERSION="${PROJECT_VERSION}")
# `run` (closed-loop picking) drives the live layer: pickline_link (Qt Core/Network/SerialBus, no
# Widgets).
target_link_libraries(pickline_cli_objects PUBLIC pickline::core pickline::link pickline::cellrun pickline::history pickline::plant CLI11::CLI11
  fmt::fmt nlohmann_json::nlohmann_json PRIVATE pickline::warnings)

add_executable(pickline_cli_vision ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cpp ${pickline_cli_vision_sources})
set_target_properties(pickline_cli_vision PROPERTIES OUTPUT_NAME pickline-cli-vision
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_compile_definitions(pickline_cli_vision PRIVATE PICKLINE_CLI_FULL=1)
target_link_libraries(pickline_cli_vision PRIVATE pickline_cli_objects pickline::vision pickline::acquisition
  pickline::warnings)

add_executable(pickline_cli ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cpp)
set_target_properties(pickline_cli PROPERTIES OUTPUT_NAME pickline-cli
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_compile_definitions(pickline_cli PRIVATE PICKLINE_CLI_FULL=0)
target_link_libraries(pickline_cli PRIVATE pickline_cli_objects pickline::warnings)
# Whatever uses pickline-cli (the tests, the README commands) gets the camera commands too.
add_dependencies(pickline_cli pickline_cli_vision)

if(PICKLINE_BUILD_GUI)
  add_subdirectory(gui)
endif()
