# Tests mirror the source tree:
#   tests/core/<area>/*_test.cpp  -> one GoogleTest executable per area: pickline_core_<area>_tests
#   tests/widgets/*_test.cpp      -> one Qt Test executable per file (offscreen platform)
#   tests/app/*_test.cpp          -> one Qt Test executable per file (offscreen platform)
#   tests/app/cli/*_test.cpp      -> GoogleTest executable that runs the real pickline-cli binary
#   tests/benchmarks/*_bench.cpp  -> Google Benchmark programs (not part of ctest; `cmake --build . --target bench`)
# Files whose name ends in _gl_test.cpp need a real X server (Xvfb): they run on the xcb platform.
# Never QUIET: a missing test framework is a configuration error, not a silently empty suite.
find_package(GTest REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(fmt REQUIRED)
include(GoogleTest)

# Test code (not the code under test) compiles at -Og in Release builds: the libraries it tests keep
# -O3, and -Og takes about 35 % less compile time than -O3 for these gtest / nlohmann-json heavy
# files (the largest share of a full build). Benchmarks keep -O3 (they measure inlined core code).
function(pickline_test_code target)
  target_compile_options(${target} PRIVATE $<$<CONFIG:Release>:-Og>)
endfunction()

set(PICKLINE_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

file(GLOB core_area_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/core/*)
foreach(dir IN LISTS core_area_dirs)
  if(NOT IS_DIRECTORY ${dir})
    continue()
  endif()
  get_filename_component(area ${dir} NAME)
  file(GLOB area_tests CONFIGURE_DEPENDS ${dir}/*_test.cpp)
  if(NOT area_tests)
    continue()
  endif()
  set(target pickline_core_${area}_tests)
  add_executable(${target} ${area_tests})
  pickline_test_code(${target})
  target_link_libraries(${target} PRIVATE pickline::core GTest::gtest GTest::gtest_main
    GTest::gmock pickline::warnings)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  if(TARGET pickline_vision AND area STREQUAL "vision")
    # The vision tests draw their own scenes with OpenCV (independent of the renderer under test).
    find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
    target_link_libraries(${target} PRIVATE pickline::vision ${OpenCV_LIBS})
    target_include_directories(${target} SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  endif()
  target_compile_definitions(${target} PRIVATE
    PICKLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PICKLINE_TEST_DATA_DIR="${PICKLINE_TEST_DATA_DIR}")
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS core)
endforeach()

# Architecture rule: core/ never includes a Qt header and no core target links Qt.
set(core_links)
foreach(core_target pickline_core pickline_vision)
  if(TARGET ${core_target})
    get_target_property(links ${core_target} LINK_LIBRARIES)
    get_target_property(ilinks ${core_target} INTERFACE_LINK_LIBRARIES)
    list(APPEND core_links ${links} ${ilinks})
  endif()
endforeach()
string(GENEX_STRIP "${core_links}" core_links)
list(JOIN core_links "," core_links_text)
add_test(NAME architecture.core_is_qt_free
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} "-DCORE_LINKS=${core_links_text}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_core_qt_free.cmake)
set_tests_properties(architecture.core_is_qt_free PROPERTIES LABELS architecture)

# Architecture rule: the motion core never links OpenCV; vision stays in pickline_vision.
get_target_property(motion_core_links pickline_core LINK_LIBRARIES)
get_target_property(motion_core_ilinks pickline_core INTERFACE_LINK_LIBRARIES)
set(motion_core_links ${motion_core_links} ${motion_core_ilinks})
string(GENEX_STRIP "${motion_core_links}" motion_core_links)
list(JOIN motion_core_links "," motion_core_links_text)
add_test(NAME architecture.core_is_opencv_free
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} "-DCORE_LINKS=${motion_core_links_text}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_core_opencv_free.cmake)
set_tests_properties(architecture.core_is_opencv_free PROPERTIES LABELS architecture)

# CLI contract tests: run the real executable.
file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/cli/*_test.cpp)
if(cli_tests)
  add_executable(pickline_cli_tests ${cli_tests})
  pickline_test_code(pickline_cli_tests)
  target_link_libraries(pickline_cli_tests PRIVATE pickline::core GTest::gtest GTest::gtest_main
    nlohmann_json::nlohmann_json fmt::fmt pickline::warnings)
  target_include_directories(pickline_cli_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(pickline_cli_tests PRIVATE
    PICKLINE_CLI="$<TARGET_FILE:pickline_cli>" PICKLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PICKLINE_TEST_DATA_DIR="${PICKLINE_TEST_DATA_DIR}" PICKLINE_VERSION_TEXT="${PROJECT_VERSION}")
  add_dependencies(pickline_cli_tests pickline_cli)
  # The vision commands' tests draw their own images (OpenCV) and use the camera simulator's snapshots.
  if(TARGET pickline_vision)
    find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
    target_link_libraries(pickline_cli_tests PRIVATE pickline::vision ${OpenCV_LIBS})
    target_include_directories(pickline_cli_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
    target_compile_definitions(pickline_cli_tests PRIVATE PICKLINE_CAMERA_SIM="$<TARGET_FILE:pickline_camera_sim>")
    add_dependencies(pickline_cli_tests pickline_camera_sim)
  endif()
  gtest_discover_tests(pickline_cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "cli")
endif()

# Acquisition over real GigE Vision: pickline-camera-sim runs as a process on 127.0.0.1 and the
# tests receive its frames through Aravis. One GigE Vision camera per address and port: the tests
# hold a resource lock so that ctest -j never starts two at once.
file(GLOB acquisition_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/acquisition/*_test.cpp)
if(acquisition_tests AND TARGET pickline_acquisition)
  add_executable(pickline_acquisition_tests ${acquisition_tests})
  pickline_test_code(pickline_acquisition_tests)
  target_link_libraries(pickline_acquisition_tests PRIVATE pickline::acquisition pickline::vision pickline::core
    GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json fmt::fmt pickline::warnings)
  target_include_directories(pickline_acquisition_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(pickline_acquisition_tests PRIVATE
    PICKLINE_CAMERA_SIM="$<TARGET_FILE:pickline_camera_sim>" PICKLINE_CLI="$<TARGET_FILE:pickline_cli>")
  add_dependencies(pickline_acquisition_tests pickline_camera_sim pickline_cli)
  gtest_discover_tests(pickline_acquisition_tests DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS "acquisition" RESOURCE_LOCK gige_loopback_3956 TIMEOUT 120)
endif()

# Link layer (app/link): real loopback TCP and Modbus peers (a QTcpServer / QModbusTcpServer in the
# test process, and a pymodbus server process). GoogleTest with a QCoreApplication main.
file(GLOB link_layer_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/link/*_test.cpp)
if(link_layer_tests AND TARGET pickline_link)
  set(PICKLINE_PYTHON3 /usr/bin/python3 CACHE FILEPATH "Debian's python3 (with python3-pymodbus) for the Modbus peer")
  add_executable(pickline_app_link_tests ${link_layer_tests} ${CMAKE_CURRENT_SOURCE_DIR}/app/link/test_main.cpp)
  pickline_test_code(pickline_app_link_tests)
  set_target_properties(pickline_app_link_tests PROPERTIES AUTOMOC ON)
  target_link_libraries(pickline_app_link_tests PRIVATE pickline::link GTest::gtest pickline::warnings)
  target_include_directories(pickline_app_link_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support
    ${CMAKE_CURRENT_SOURCE_DIR}/app/link)
  target_compile_definitions(pickline_app_link_tests PRIVATE PICKLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PICKLINE_PYTHON3="${PICKLINE_PYTHON3}")
  gtest_discover_tests(pickline_app_link_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "link" TIMEOUT 120)
endif()

# Controller simulator (app/robot-sim): the real pickline-robot-sim process started by the test,
# real loopback TCP (plain POSIX sockets and the core codecs, independent of app/link), ports from
# its JSON start line, and a pymodbus client process for the encoder.
file(GLOB robot_sim_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/robot_sim/*_test.cpp)
if(robot_sim_tests AND TARGET pickline_robot_sim)
  set(PICKLINE_PYTHON3 /usr/bin/python3 CACHE FILEPATH "Debian's python3 (with python3-pymodbus) for the Modbus peer")
  add_executable(pickline_robot_sim_tests ${robot_sim_tests})
  pickline_test_code(pickline_robot_sim_tests)
  target_link_libraries(pickline_robot_sim_tests PRIVATE pickline::core GTest::gtest GTest::gtest_main
    nlohmann_json::nlohmann_json pickline::warnings)
  target_include_directories(pickline_robot_sim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support
    ${CMAKE_CURRENT_SOURCE_DIR}/app/robot_sim)
  target_compile_definitions(pickline_robot_sim_tests PRIVATE PICKLINE_ROBOT_SIM="$<TARGET_FILE:pickline_robot_sim>"
    PICKLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PICKLINE_PYTHON3="${PICKLINE_PYTHON3}")
  add_dependencies(pickline_robot_sim_tests pickline_robot_sim)
  gtest_discover_tests(pickline_robot_sim_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "robot_sim" TIMEOUT 120)
  # The link library's sessions against the simulator process (Qt event loop: app/link's test main).
  file(GLOB robot_sim_session_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/robot_sim/sessions/*_test.cpp)
  if(robot_sim_session_tests AND TARGET pickline_link)
    add_executable(pickline_robot_sim_session_tests ${robot_sim_session_tests} ${CMAKE_CURRENT_SOURCE_DIR}/app/link/test_main.cpp)
    pickline_test_code(pickline_robot_sim_session_tests)
    set_target_properties(pickline_robot_sim_session_tests PROPERTIES AUTOMOC ON)
    target_link_libraries(pickline_robot_sim_session_tests PRIVATE pickline::link GTest::gtest
      nlohmann_json::nlohmann_json pickline::warnings)
    target_include_directories(pickline_robot_sim_session_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support
      ${CMAKE_CURRENT_SOURCE_DIR}/app/robot_sim ${CMAKE_CURRENT_SOURCE_DIR}/app/link)
    target_compile_definitions(pickline_robot_sim_session_tests PRIVATE
      PICKLINE_ROBOT_SIM="$<TARGET_FILE:pickline_robot_sim>" PICKLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_dependencies(pickline_robot_sim_session_tests pickline_robot_sim)
    gtest_discover_tests(pickline_robot_sim_session_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS robot_sim TIMEOUT 120)
  endif()
endif()

# History (app/history, issue 10): real SQLite files, checked with the sqlite3 C library as well.
file(GLOB history_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/history/*_test.cpp)
if(history_tests AND TARGET pickline_history)
  find_package(SQLite3 REQUIRED)
  add_executable(pickline_app_history_tests ${history_tests})
  pickline_test_code(pickline_app_history_tests)
  target_link_libraries(pickline_app_history_tests PRIVATE pickline::history SQLite::SQLite3 GTest::gtest pickline::warnings)
  gtest_discover_tests(pickline_app_history_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "history" TIMEOUT 120)
endif()

# The closed loop's library (app/cellrun): the Dashboard's counters from hand-written event lines.
file(GLOB cellrun_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/cellrun/*_test.cpp)
if(cellrun_tests AND TARGET pickline_cellrun)
  add_executable(pickline_app_cellrun_tests ${cellrun_tests})
  pickline_test_code(pickline_app_cellrun_tests)
  target_link_libraries(pickline_app_cellrun_tests PRIVATE pickline::cellrun GTest::gtest GTest::gtest_main pickline::warnings)
  gtest_discover_tests(pickline_app_cellrun_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "app" TIMEOUT 60)
endif()

# Closed loop end to end (issue 9, sections 4 and 6): the real pickline-cli `run` against the real
# pickline-robot-sim, both child processes on loopback TCP. Serial: they run in (scaled) real time.
file(GLOB closed_loop_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/closed_loop/*_test.cpp)
if(closed_loop_tests AND TARGET pickline_robot_sim)
  add_executable(pickline_closed_loop_tests ${closed_loop_tests})
  pickline_test_code(pickline_closed_loop_tests)
  find_package(SQLite3 REQUIRED)  # issue 10: the history file read without the code under test
  target_link_libraries(pickline_closed_loop_tests PRIVATE GTest::gtest GTest::gtest_main
    nlohmann_json::nlohmann_json SQLite::SQLite3 pickline::warnings)
  target_include_directories(pickline_closed_loop_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/app/closed_loop)
  target_compile_definitions(pickline_closed_loop_tests PRIVATE PICKLINE_CLI="$<TARGET_FILE:pickline_cli>"
    PICKLINE_ROBOT_SIM="$<TARGET_FILE:pickline_robot_sim>" PICKLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(pickline_closed_loop_tests pickline_cli pickline_robot_sim)
  gtest_discover_tests(pickline_closed_loop_tests DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS "closed_loop" TIMEOUT 180 RUN_SERIAL TRUE)
endif()

# Plant side (issue 10 section 5): `pickline-cli run --mqtt` against a real mosquitto broker on
# 127.0.0.1 (started by the tests on a free port with a generated config) and the real simulator;
# the tests subscribe with libmosquitto themselves. Serial: a broker is restarted on a fixed port.
find_package(Threads REQUIRED)
find_program(PICKLINE_MOSQUITTO_BROKER mosquitto PATHS /usr/sbin /usr/local/sbin)
file(GLOB mqtt_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/mqtt/*_test.cpp)
if(mqtt_tests AND TARGET pickline_robot_sim AND TARGET pickline_plant AND PICKLINE_MOSQUITTO_BROKER)
  add_executable(pickline_mqtt_tests ${mqtt_tests})
  pickline_test_code(pickline_mqtt_tests)
  target_link_libraries(pickline_mqtt_tests PRIVATE GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json
    PkgConfig::MOSQUITTO Threads::Threads pickline::plant pickline::warnings)
  target_include_directories(pickline_mqtt_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/app/closed_loop)
  target_compile_definitions(pickline_mqtt_tests PRIVATE PICKLINE_CLI="$<TARGET_FILE:pickline_cli>"
    PICKLINE_ROBOT_SIM="$<TARGET_FILE:pickline_robot_sim>" PICKLINE_MOSQUITTO="${PICKLINE_MOSQUITTO_BROKER}")
  add_dependencies(pickline_mqtt_tests pickline_cli pickline_robot_sim)
  gtest_discover_tests(pickline_mqtt_tests DISCOVERY_TIMEOUT 60
    # One label: a list ("a;b") would be spread over the PROPERTIES pairs (LABELS a, b TIMEOUT, ...).
    # `ctest -L closed_loop` and `ctest -L mqtt` both match it (-L is a regular expression).
    PROPERTIES LABELS "closed_loop_mqtt" TIMEOUT 180 RUN_SERIAL TRUE)
endif()

# The live cell's detections source on real parts: pickline-camera-sim (GigE Vision), `pickline-cli
# track --serve` (vision + tracking, the smart camera's TCP port) and DetectionsSession (app/link).
# Holds the GigE Vision resource lock like the acquisition tests.
file(GLOB live_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/live/*_test.cpp)
if(live_tests AND TARGET pickline_link AND TARGET pickline_acquisition)
  add_executable(pickline_app_live_tests ${live_tests} ${CMAKE_CURRENT_SOURCE_DIR}/app/link/test_main.cpp)
  pickline_test_code(pickline_app_live_tests)
  set_target_properties(pickline_app_live_tests PROPERTIES AUTOMOC ON)
  target_link_libraries(pickline_app_live_tests PRIVATE pickline::link pickline::core GTest::gtest
    nlohmann_json::nlohmann_json pickline::warnings)
  target_include_directories(pickline_app_live_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support
    ${CMAKE_CURRENT_SOURCE_DIR}/app/link)
  target_compile_definitions(pickline_app_live_tests PRIVATE
    PICKLINE_CAMERA_SIM="$<TARGET_FILE:pickline_camera_sim>" PICKLINE_CLI="$<TARGET_FILE:pickline_cli>")
  add_dependencies(pickline_app_live_tests pickline_camera_sim pickline_cli)
  gtest_discover_tests(pickline_app_live_tests DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS live RESOURCE_LOCK gige_loopback_3956 TIMEOUT 180)
endif()

if(PICKLINE_BUILD_GUI)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Test Widgets)
  file(GLOB qt_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/widgets/*_test.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/app/*_test.cpp)
  foreach(test_source IN LISTS qt_tests)
    get_filename_component(name ${test_source} NAME_WE)
    get_filename_component(layer_dir ${test_source} DIRECTORY)
    get_filename_component(layer ${layer_dir} NAME)
    set(target pickline_${layer}_${name})
    add_executable(${target} ${test_source})
    pickline_test_code(${target})
    set_target_properties(${target} PROPERTIES AUTOMOC ON)
    target_link_libraries(${target} PRIVATE pickline::widgets Qt6::Test pickline::warnings)
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
    if(layer STREQUAL "app" AND TARGET pickline_gui_lib)
      target_link_libraries(${target} PRIVATE pickline_gui_lib)
      # App tests may run the real CLI next to the GUI model.
      target_compile_definitions(${target} PRIVATE PICKLINE_CLI="$<TARGET_FILE:pickline_cli>")
      add_dependencies(${target} pickline_cli)
      # ... and the controller simulator (the connection panel's tests: tests/app/robot_sim harness).
      if(TARGET pickline_robot_sim)
        target_compile_definitions(${target} PRIVATE PICKLINE_ROBOT_SIM="$<TARGET_FILE:pickline_robot_sim>")
        target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/app/robot_sim)
        target_link_libraries(${target} PRIVATE nlohmann_json::nlohmann_json)
        add_dependencies(${target} pickline_robot_sim)
      endif()
    endif()
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
    if(name MATCHES "^history_")  # the history browser: its expectations read the file with the sqlite3 C library
      find_package(SQLite3 REQUIRED)
      target_link_libraries(${target} PRIVATE SQLite::SQLite3)
    endif()
    if(name MATCHES "^camera_" AND TARGET pickline_vision)
      target_link_libraries(${target} PRIVATE pickline::vision)  # renders and detects the frames it shows
    endif()
    target_compile_definitions(${target} PRIVATE PICKLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      PICKLINE_TEST_DATA_DIR="${PICKLINE_TEST_DATA_DIR}")
    add_test(NAME ${layer}.${name} COMMAND ${target})
    if(name MATCHES "_gl_test$")
      set_tests_properties(${layer}.${name} PROPERTIES LABELS "${layer};gl" ENVIRONMENT "QT_QPA_PLATFORM=xcb")
    else()
      set_tests_properties(${layer}.${name} PROPERTIES LABELS "${layer}" ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
    endif()
  endforeach()
endif()

if(PICKLINE_BUILD_BENCHMARK)
  find_package(benchmark REQUIRED)
  file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/*_bench.cpp)
  set(bench_targets)
  foreach(bench_source IN LISTS bench_sources)
    get_filename_component(name ${bench_source} NAME_WE)
    set(target pickline_${name})
    # widgets_*_bench.cpp measure Qt widgets code (own main() with a QApplication, offscreen).
    if(name MATCHES "^widgets_" AND NOT TARGET pickline_widgets)
      continue()
    endif()
    add_executable(${target} ${bench_source})
    target_link_libraries(${target} PRIVATE pickline::core benchmark::benchmark pickline::warnings)
    if(name MATCHES "^history_" AND TARGET pickline_history)  # the SQLite history (own main)
      target_link_libraries(${target} PRIVATE pickline::history)
      if(TARGET pickline_gui_lib)  # ... and the GUI's history browser model and report painter
        target_link_libraries(${target} PRIVATE pickline_gui_lib)
        target_compile_definitions(${target} PRIVATE PICKLINE_HISTORY_BENCH_GUI=1)
      endif()
    endif()
    if(name MATCHES "^link_" AND TARGET pickline_link)  # benchmarks of the Qt link layer
      set_target_properties(${target} PROPERTIES AUTOMOC ON)
      target_link_libraries(${target} PRIVATE pickline::link)
      target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support ${CMAKE_CURRENT_SOURCE_DIR}/app/link)
    endif()
    if(name MATCHES "^widgets_")
      target_link_libraries(${target} PRIVATE pickline::widgets)
    endif()
    target_compile_definitions(${target} PRIVATE PICKLINE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      PICKLINE_CLI="$<TARGET_FILE:pickline_cli>")
    list(APPEND bench_targets ${target})
  endforeach()
  if(bench_targets)
    set(bench_commands)
    foreach(t IN LISTS bench_targets)
      list(APPEND bench_commands COMMAND $<TARGET_FILE:${t}> --benchmark_counters_tabular=true)
    endforeach()
    add_custom_target(bench ${bench_commands} DEPENDS ${bench_targets} pickline_cli
      USES_TERMINAL COMMENT "Running Pickline benchmarks")
  endif()
endif()
