# pickline_cellrun (pickline::cellrun): the closed loop of `pickline-cli run` (closed_loop_run),
# its hooks and its record / replay (run_journal), on Qt Core + pickline_link only (no Widgets), so
# that pickline-cli runs it on its main thread and the GUI's Dashboard on a worker thread.
# docs/closed-loop.md, docs/dashboard.md.
find_package(Qt6 6.4 REQUIRED COMPONENTS Core)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
add_library(pickline_cellrun STATIC closed_loop_run.cpp closed_loop_run.hpp run_hooks.hpp run_journal.cpp
  run_journal.hpp run_control.hpp run_counters.cpp run_counters.hpp)
add_library(pickline::cellrun ALIAS pickline_cellrun)
set_target_properties(pickline_cellrun PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(pickline_cellrun PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(pickline_cellrun PUBLIC cxx_std_20)
target_link_libraries(pickline_cellrun PUBLIC pickline::core pickline::link Qt6::Core fmt::fmt
  nlohmann_json::nlohmann_json PRIVATE pickline::warnings)
