# libFuzzer harnesses of the link codecs (PICKLINE_BUILD_FUZZ=ON, clang only; scripts/fuzz.sh
# configures build-fuzz/ and runs them for a bounded time). The codecs are compiled from their
# sources here with ASan + UBSan and fuzzer coverage; nothing else of the project is built.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "PICKLINE_BUILD_FUZZ needs clang (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
find_package(fmt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

get_property(link_tables_cpp GLOBAL PROPERTY PICKLINE_LINK_TABLES_CPP)
file(GLOB link_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/core/src/link/*.cpp)
set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)

add_library(pickline_link_codecs_fuzz STATIC ${link_sources} ${link_tables_cpp}
  ${PROJECT_SOURCE_DIR}/core/src/common/validation.cpp)
target_include_directories(pickline_link_codecs_fuzz PUBLIC ${PROJECT_SOURCE_DIR}/core/include
  PRIVATE ${PROJECT_SOURCE_DIR}/core/src/link)
target_compile_features(pickline_link_codecs_fuzz PUBLIC cxx_std_20)
target_compile_options(pickline_link_codecs_fuzz PUBLIC ${sanitizers} PRIVATE -fsanitize=fuzzer-no-link)
target_link_options(pickline_link_codecs_fuzz PUBLIC ${sanitizers})
target_link_libraries(pickline_link_codecs_fuzz PUBLIC fmt::fmt PRIVATE nlohmann_json::nlohmann_json)

file(GLOB fuzz_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
set(fuzz_targets)
foreach(src IN LISTS fuzz_sources)
  get_filename_component(name ${src} NAME_WE)
  add_executable(pickline_${name} ${src})
  target_compile_options(pickline_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(pickline_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(pickline_${name} PRIVATE pickline_link_codecs_fuzz)
  set_target_properties(pickline_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  list(APPEND fuzz_targets pickline_${name})
endforeach()
add_custom_target(fuzz_harnesses DEPENDS ${fuzz_targets})
