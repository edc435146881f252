# pickline_plant (pickline::plant): the plant-side MQTT transport (issue 10 section 5,
# docs/mqtt.md) on libmosquitto (Debian libmosquitto-dev), plain C++20: no Qt.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MOSQUITTO REQUIRED IMPORTED_TARGET GLOBAL libmosquitto)
find_package(Threads REQUIRED)
add_library(pickline_plant STATIC MqttPublisher.cpp MqttPublisher.h)
add_library(pickline::plant ALIAS pickline_plant)
set_target_properties(pickline_plant PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(pickline_plant PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(pickline_plant PUBLIC cxx_std_20)
target_link_libraries(pickline_plant PUBLIC PkgConfig::MOSQUITTO Threads::Threads PRIVATE pickline::warnings)
