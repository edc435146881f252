# pickline_core: the planning engine. Plain C++20 + Eigen; no Qt, no OpenCV.
# Sources are collected per area (motion, path, pick, kinematics, cell, sim, link, common); each
# area's files are named after the algorithm step they implement.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(fmt REQUIRED)
find_package(Boost 1.74 REQUIRED)

set(PICKLINE_CORE_AREAS common motion path pick kinematics cell sim link record camera)
set(pickline_core_sources)
foreach(area IN LISTS PICKLINE_CORE_AREAS)
  file(GLOB area_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${area}/*.cpp)
  list(APPEND pickline_core_sources ${area_sources})
endforeach()

# link: the protocol tables shipped as data in resources/link are compiled in (one generated file).
set(link_tables_json ${PROJECT_SOURCE_DIR}/resources/link/dobot_protocol_tables.json
    ${PROJECT_SOURCE_DIR}/resources/link/epson_remote_errors.json)
file(READ ${PROJECT_SOURCE_DIR}/resources/link/dobot_protocol_tables.json PICKLINE_DOBOT_TABLES_JSON)
file(READ ${PROJECT_SOURCE_DIR}/resources/link/epson_remote_errors.json PICKLINE_EPSON_ERRORS_JSON)
set(link_tables_cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/protocol_tables_data.cpp)
configure_file(src/link/protocol_tables_data.cpp.in ${link_tables_cpp} @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${link_tables_json})
set_property(GLOBAL PROPERTY PICKLINE_LINK_TABLES_CPP ${link_tables_cpp})
list(APPEND pickline_core_sources ${link_tables_cpp})

add_library(pickline_core STATIC ${pickline_core_sources})
add_library(pickline::core ALIAS pickline_core)
target_include_directories(pickline_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/link)
target_compile_features(pickline_core PUBLIC cxx_std_20)
target_link_libraries(pickline_core
  PUBLIC Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json fmt::fmt Boost::headers pickline::warnings)
set_target_properties(pickline_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# pickline_vision: camera-side code. The only core target that links OpenCV; the motion math never does.
file(GLOB pickline_vision_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/vision/*.cpp)
if(pickline_vision_sources)
  find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
  add_library(pickline_vision STATIC ${pickline_vision_sources})
  add_library(pickline::vision ALIAS pickline_vision)
  target_include_directories(pickline_vision PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(pickline_vision PUBLIC pickline::core PRIVATE ${OpenCV_LIBS} fmt::fmt pickline::warnings)
  target_compile_features(pickline_vision PUBLIC cxx_std_20)
  set_target_properties(pickline_vision PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(pickline_vision SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
endif()
