# libFuzzer targets, run on demand (README, "Fuzzing"), never by `make test`. The `fuzz` preset
# builds the whole project with clang, AddressSanitizer and UBSan, instrumented for libFuzzer.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (cmake --preset fuzz)")
endif()

add_executable(fuzz_task_file fuzz_task_file.cpp)
target_link_libraries(fuzz_task_file PRIVATE rarl_kinds)
target_link_options(fuzz_task_file PRIVATE -fsanitize=fuzzer)

add_executable(fuzz_request fuzz_request.cpp)
target_link_libraries(fuzz_request PRIVATE rarl_kinds rarl_serve nlohmann_json::nlohmann_json)
target_link_options(fuzz_request PRIVATE -fsanitize=fuzzer)
target_compile_definitions(fuzz_request PRIVATE RARL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
