# The GUI: pickline_gui_lib holds everything but main() so that app tests can drive it.
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui Widgets Svg Concurrent)
# Only for the versions in Help > About: VTK's runtime version (CommonCore, no rendering, no Qt5)
# and OpenCV's version header.
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore)
find_package(OpenCV 4 REQUIRED COMPONENTS core)
set(CMAKE_AUTOMOC ON)
set(CMAKE_AUTORCC ON)

file(GLOB pickline_gui_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
list(FILTER pickline_gui_sources EXCLUDE REGEX ".*/main\\.cpp$")
add_library(pickline_gui_lib STATIC ${pickline_gui_sources} ${PROJECT_SOURCE_DIR}/resources/pickline.qrc)
target_include_directories(pickline_gui_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(pickline_gui_lib PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(pickline_gui_lib PUBLIC pickline::widgets pickline::link pickline::history pickline::cellrun Qt6::Widgets Qt6::Svg
  PRIVATE Qt6::Concurrent VTK::CommonCore pickline::vision pickline::acquisition pickline::warnings)
target_compile_definitions(pickline_gui_lib PRIVATE PICKLINE_VERSION="${PROJECT_VERSION}"
  PICKLINE_RESOURCE_DIR="${PROJECT_SOURCE_DIR}/resources")

add_executable(pickline main.cpp)
set_target_properties(pickline PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_compile_definitions(pickline PRIVATE PICKLINE_VERSION="${PROJECT_VERSION}")
target_link_libraries(pickline PRIVATE pickline_gui_lib pickline::warnings)
