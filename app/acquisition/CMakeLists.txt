# pickline_acquisition: frames from GigE Vision / GenICam cameras (Aravis 0.8, GLib: not Qt) and
# from files, image folders and USB cameras (OpenCV videoio), behind one interface
# (include/pickline/acquisition/frame_source.hpp). Kept out of the core: it links Aravis and GLib.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ARAVIS REQUIRED IMPORTED_TARGET aravis-0.8)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc videoio)
find_package(fmt REQUIRED)

file(GLOB pickline_acquisition_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(pickline_acquisition STATIC ${pickline_acquisition_sources})
add_library(pickline::acquisition ALIAS pickline_acquisition)
target_include_directories(pickline_acquisition PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(pickline_acquisition SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_features(pickline_acquisition PUBLIC cxx_std_20)
target_link_libraries(pickline_acquisition PUBLIC pickline::core
  PRIVATE pickline::vision PkgConfig::ARAVIS ${OpenCV_LIBS} fmt::fmt pickline::warnings)
