# Fuzz targets (docs/fuzzing.md, scripts/fuzz.sh). Each target's LLVMFuzzerTestOneInput is
# built twice: with libFuzzer as fuzz_<target> (HSGSIM_BUILD_FUZZERS: the fuzz preset, clang),
# and with the plain main() of replay_main.cpp as fuzz_replay_<target>, which ctest runs on
# the target's corpus and regressions (test fuzz.<target>, labels unit and fuzz) whenever
# the tests and the app are built, with any compiler.
if(NOT HSGSIM_BUILD_APP)
  message(FATAL_ERROR "HSGSIM_BUILD_FUZZERS needs HSGSIM_BUILD_APP=ON: the targets read through hsgsim_pipeline")
endif()

set(HSGSIM_FUZZ_TARGETS case units vtk vtu vtm flow_h5 checkpoint)

add_library(hsgsim_fuzz_support STATIC fuzz_support.cpp h5_edit.cpp)
target_compile_definitions(hsgsim_fuzz_support PRIVATE HSGSIM_FUZZ_H5_BASE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/h5_base")
target_link_libraries(hsgsim_fuzz_support PUBLIC hsgsim_pipeline PRIVATE hsgsim_warnings)

# a sanitizer build gets more time per input than the campaigns' 10 s. Under ASan a malloc that
# cannot be served returns NULL, as it does without sanitizers (libhdf5 copes with that).
set(replay_limit 10)
if(CMAKE_CXX_FLAGS MATCHES "sanitize=address")
  set(replay_limit 60)
endif()

add_custom_target(fuzz_replay)
foreach(t IN LISTS HSGSIM_FUZZ_TARGETS)
  add_library(fuzz_target_${t} OBJECT)
  if(t STREQUAL "case" OR t STREQUAL "units" OR t STREQUAL "checkpoint")
    target_sources(fuzz_target_${t} PRIVATE fuzz_${t}.cpp)
  else()
    target_sources(fuzz_target_${t} PRIVATE fuzz_snapshot.cpp)
    target_compile_definitions(fuzz_target_${t} PRIVATE HSGSIM_FUZZ_FORMAT=${t})
  endif()
  target_link_libraries(fuzz_target_${t} PRIVATE hsgsim_fuzz_support hsgsim_warnings)
  if(HSGSIM_BUILD_FUZZERS)
    add_executable(fuzz_${t})
    target_link_libraries(fuzz_${t} PRIVATE fuzz_target_${t} hsgsim_fuzz_support)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  endif()
  if(HSGSIM_BUILD_TESTS)
    add_executable(fuzz_replay_${t} replay_main.cpp)
    target_link_libraries(fuzz_replay_${t} PRIVATE fuzz_target_${t} hsgsim_fuzz_support hsgsim_warnings)
    add_dependencies(fuzz_replay fuzz_replay_${t})
    add_test(NAME fuzz.${t} COMMAND fuzz_replay_${t} --max-seconds=${replay_limit} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t}
             --if-exists=${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
    set_tests_properties(fuzz.${t} PROPERTIES LABELS "unit;fuzz" TIMEOUT 900
                         ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0;ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1")
  endif()
endforeach()
