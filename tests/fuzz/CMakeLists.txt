# libFuzzer harnesses, one per reader of user files (docs/reliability.md);
# built with SURFSCOUT_FUZZ=ON by scripts/fuzz, each with its seed corpus in
# corpus/<name>/.
foreach(entry "config surfscout_sim" "sweep surfscout_experiments" "ply surfscout_sdk"
        "tsplib surfscout_sdk" "urdf surfscout_sim")
  separate_arguments(entry)
  list(GET entry 0 name)
  list(GET entry 1 library)
  add_executable(${name}_fuzzer ${name}_fuzzer.cpp)
  target_link_libraries(${name}_fuzzer PRIVATE ${library})
  target_compile_options(${name}_fuzzer PRIVATE ${SURFSCOUT_WARNINGS})
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
endforeach()
