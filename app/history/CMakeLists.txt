# pickline_history (pickline::history): the cell's history in SQLite through Qt SQL (Qt Core + Sql,
# no Widgets), for `pickline-cli run --history`, `pickline-cli history` and the GUI dashboard.
# docs/history.md.
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Sql)
add_library(pickline_history STATIC History.cpp History.h)
add_library(pickline::history ALIAS pickline_history)
set_target_properties(pickline_history PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(pickline_history PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(pickline_history PUBLIC cxx_std_20)
target_link_libraries(pickline_history PUBLIC Qt6::Core Qt6::Sql PRIVATE pickline::warnings)
