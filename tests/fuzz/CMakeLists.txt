# The dump-reader fuzz target: clang's libFuzzer with ASan and UBSan (preset `fuzz`).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "jamvib: JAMVIB_FUZZ needs clang (cmake --preset fuzz); found ${CMAKE_CXX_COMPILER_ID}")
endif()
add_executable(fuzz_dump_reader fuzz_dump_reader.cpp)
target_link_libraries(fuzz_dump_reader PRIVATE jamvib::core)
target_compile_options(fuzz_dump_reader PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
                                               -fno-omit-frame-pointer -g)
target_link_options(fuzz_dump_reader PRIVATE -fsanitize=fuzzer,address,undefined)
