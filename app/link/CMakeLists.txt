# pickline_link (pickline::link): the live layer on Qt Core + Network + SerialBus, without Widgets,
# so the CLI and the controller simulator use it as well as the GUI. Transports (links) run on
# the LinkManager's worker thread; the protocol codecs are pickline::core's (core/link); the
# sessions on top keep the protocol state. docs/link-layer.md.
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Network SerialBus)

file(GLOB pickline_link_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
add_library(pickline_link STATIC ${pickline_link_sources})
add_library(pickline::link ALIAS pickline_link)
set_target_properties(pickline_link PROPERTIES AUTOMOC ON POSITION_INDEPENDENT_CODE ON)
target_include_directories(pickline_link PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(pickline_link PUBLIC cxx_std_20)
target_link_libraries(pickline_link PUBLIC pickline::core Qt6::Core Qt6::Network Qt6::SerialBus
  PRIVATE pickline::warnings)
