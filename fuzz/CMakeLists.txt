# libFuzzer targets (top-level option ZOMEFAB_FUZZ; scripts/fuzz.sh builds and runs them). The
# library is built with -fsanitize=fuzzer-no-link,address,undefined (top-level CMakeLists.txt);
# each target adds libFuzzer's main. One target per reader of untrusted input: corpus/<name>/.
# Only the library's translation units the targets link are compiled (a clean build of the whole
# library with ASan on two cores takes about 30 minutes): the others are marked header-only here.
# The list is what the targets' link maps (build-fuzz/fuzz_NAME.map) show them pulling in; a
# target that comes to need another unit fails to link with its symbol named: add the unit here.
# (partition/seams.cpp, for one, does not compile with clang-14: a lambda captures structured
# bindings, C++20 that clang supports from 16 on.)
set(ZOMEFAB_FUZZ_CORE_SOURCES
  zome/golden.cpp zome/holes.cpp zome/catalogue.cpp zome/collision.cpp
  frame/frame.cpp frame/energy.cpp frame/work_frame.cpp frame/anneal.cpp
  mesh/triangle_mesh.cpp mesh/mesh_check.cpp mesh/cgal_io.cpp mesh/cgal_distance.cpp mesh/cgal_raycast.cpp
  mesh/vdb_distance.cpp mesh/cgal_intersect.cpp mesh/cgal_self_intersect.cpp
  connect/peg_shape.cpp connect/sweep.cpp
  io/vzome.cpp io/vef.cpp io/frame_json.cpp io/bom.cpp io/preview.cpp io/stl.cpp io/output_folder.cpp
  validate/validate.cpp validate/assembly_checks.cpp
  fab/print_orientation.cpp)
get_target_property(zomefab_core_sources zomefab_core SOURCES)
foreach(src IN LISTS zomefab_core_sources)
  if(NOT src IN_LIST ZOMEFAB_FUZZ_CORE_SOURCES)
    set_source_files_properties(${PROJECT_SOURCE_DIR}/src/${src} DIRECTORY ${PROJECT_SOURCE_DIR}/src PROPERTIES HEADER_FILE_ONLY ON)
  endif()
endforeach()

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
