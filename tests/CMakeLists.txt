include(GoogleTest)
# One test file per algorithm, built into one runner; CTest sees every test case.
add_executable(zomefab_tests
  test_golden.cpp
  test_holes.cpp
  test_catalogue.cpp
  test_collision.cpp
  test_mesh.cpp
  test_repair.cpp
  test_cube_lattice.cpp
  test_io_roundtrip.cpp
  test_validate.cpp
  test_cli.cpp
  test_anneal.cpp
  test_segment_init.cpp
  test_print_orientation.cpp
  test_distance_field.cpp
  test_segmentation.cpp
  test_shell.cpp
  test_pieces.cpp
  test_graph_cut.cpp
  test_labeling_file.cpp
  test_partition.cpp
  test_pieces_io.cpp
  test_peg_shape.cpp
  test_label_text.cpp
  test_coupon.cpp
  test_boolean.cpp
  test_assembly_order.cpp
  test_fuse_cache.cpp
  test_simplify.cpp
  test_assembly_checks.cpp
  test_assembly_view.cpp
  test_peg_placement.cpp
  test_piece_label.cpp
  test_seams.cpp
  test_piece_cleanup.cpp
  test_pegs_to_fit.cpp
  test_slicer.cpp
  test_vendor_profile.cpp
  test_baseline_cut.cpp
  test_costs.cpp
  test_plates.cpp
)
target_include_directories(zomefab_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(zomefab_tests PRIVATE zomefab_core GTest::gtest_main pugixml::pugixml PkgConfig::LIBZIP)
zomefab_use_tcmalloc(zomefab_tests)
target_compile_definitions(zomefab_tests PRIVATE
  ZOMEFAB_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
  ZOMEFAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ZOMEFAB_BINARY="$<TARGET_FILE:zomefab>")
add_dependencies(zomefab_tests zomefab)
# Timeouts are hang guards, not speed targets: the whole builds with PrusaSlicer's slices
# (Cli.BuildWritesPiecesThatValidate, the browser test) took over 1500 s and 806 s on a 2-core
# machine that was also running a 400 mm build.
gtest_discover_tests(zomefab_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 2400)

# The report in a real browser (Debian's chromium, headless, puppeteer-core from npm; both
# installed by scripts/setup.sh).
add_test(NAME Browser.ReportOpensOfflineAndDraws
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser/run.sh $<TARGET_FILE:zomefab> ${CMAKE_CURRENT_BINARY_DIR}/browser-report)
set_tests_properties(Browser.ReportOpensOfflineAndDraws PROPERTIES TIMEOUT 1800)
