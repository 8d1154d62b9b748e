# SPDX-License-Identifier: BSD-3-Clause
# libFuzzer targets, one per loader (scripts/fuzz.sh runs them; corpora in tests/fuzz/corpus).
function(subsim_fuzz name)
  add_executable(${name} ${name}.cc)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE subsim::model subsim::io subsim::reports subsim::estimation subsim::fitting subsim::sensitivity subsim::warnings)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE SUBSIM_DATASETS="${PROJECT_SOURCE_DIR}/datasets")
endfunction()

foreach(t fuzz_vehicle fuzz_geometry fuzz_maneuver fuzz_fit_config fuzz_sensitivity_config fuzz_trial_csv fuzz_override fuzz_fit_report fuzz_gnuplot_quote fuzz_output_guard)
  subsim_fuzz(${t})
endforeach()

# The command line's option parsing: the CLI's code with argv from the fuzzer.
subsim_fuzz(fuzz_cli)
target_link_libraries(fuzz_cli PRIVATE subsim_cli)
