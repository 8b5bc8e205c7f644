# libFuzzer targets (top-level option ZOMEFAB_FUZZ; scripts/fuzz.sh builds and runs them). The
# library is built with -fsanitize=fuzzer-no-link,address,undefined (top-level CMakeLists.txt);
# each target adds libFuzzer's main. One target per reader of untrusted input: corpus/<name>/.
# The whole library is built but for partition/seams.cpp, which clang-14 cannot compile (a lambda
# captures structured bindings, C++20 that clang supports from 16 on) and no reader needs. The
# targets link 28 of its units at 823f31a (their link maps: build-fuzz/fuzz_NAME.map); building
# only those was tried and dropped: mesh intake now pulls in the repair code (609e31f), and a
# hand-kept list breaks the fuzz build whenever a reader gains a dependency. A clean build of the
# library with clang, ASan and UBSan takes about 30 minutes on two cores; ccache keeps rebuilds
# short.
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/partition/seams.cpp DIRECTORY ${PROJECT_SOURCE_DIR}/src
  PROPERTIES HEADER_FILE_ONLY ON)

set(ZOMEFAB_FUZZ_TARGETS
  mesh_obj mesh_stl_ascii mesh_stl_binary mesh_ply mesh_off
  vzome vef frame_json inventory printer pieces_json assembly_json bom)
foreach(name IN LISTS ZOMEFAB_FUZZ_TARGETS)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE zomefab_core)
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer -Wl,-Map=fuzz_${name}.map)
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endforeach()
