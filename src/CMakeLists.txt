# The pipeline library. CGAL-heavy code is kept to a few translation units (mesh/cgal_*.cpp)
# so that a clean build stays within CI's time on two cores.
add_library(zomefab_core STATIC
  zome/golden.cpp
  zome/holes.cpp
  zome/catalogue.cpp
  zome/collision.cpp
  frame/frame.cpp
  frame/cube_lattice.cpp
  frame/surface_samples.cpp
  frame/energy.cpp
  frame/work_frame.cpp
  frame/anneal.cpp
  frame/coverage.cpp
  frame/free_region.cpp
  frame/segment_init.cpp
  mesh/triangle_mesh.cpp
  mesh/mesh_order.cpp
  mesh/mesh_check.cpp
  mesh/mesh_parts.cpp
  mesh/cgal_io.cpp
  mesh/cgal_distance.cpp
  mesh/cgal_raycast.cpp
  mesh/vdb_distance.cpp
  mesh/cgal_segmentation.cpp
  mesh/cgal_intersect.cpp
  mesh/cgal_cleanup.cpp
  mesh/cgal_repair.cpp
  mesh/mesh_repair.cpp
  mesh/cgal_self_intersect.cpp
  mesh/cgal_boolean.cpp
  mesh/cgal_convex_hull.cpp
  shell/offset_shell.cpp
  shell/cut_pieces.cpp
  shell/piece_cleanup.cpp
  shell/thin_features.cpp
  connect/peg_shape.cpp
  connect/label_text.cpp
  io/vzome.cpp
  io/vef.cpp
  io/frame_json.cpp
  io/bom.cpp
  io/preview.cpp
  io/stl.cpp
  io/output_folder.cpp
  io/pieces_io.cpp
  io/three_mf.cpp
  io/assembly_io.cpp
  io/assembly_view.cpp
  io/labeling_file.cpp
  validate/validate.cpp
  validate/assembly_checks.cpp
  validate/plate_checks.cpp
  pipeline/frame_job.cpp
  pipeline/build_job.cpp
  pipeline/pegs_to_fit.cpp
  pipeline/coupon_job.cpp
  pipeline/write_folder.cpp
  fab/print_orientation.cpp
  fab/slicer.cpp
  fab/vendor_profile.cpp
  fab/baseline_cut.cpp
  fab/costs.cpp
  fab/plates.cpp
  io/plate_3mf.cpp
  pipeline/fabrication_job.cpp
  report/picture.cpp
  report/report_html.cpp
  mesh/cgal_simplify.cpp
  partition/alpha_expansion.cpp
  partition/surface_partition.cpp
  partition/loose_parts.cpp
  connect/peg_placement.cpp
  connect/sweep.cpp
  connect/push_direction.cpp
  connect/assembly_order.cpp
  connect/assembly_plan.cpp
  connect/fuse_cache.cpp
  connect/piece_label.cpp
  partition/seams.cpp
)
target_include_directories(zomefab_core
  PUBLIC ${PROJECT_SOURCE_DIR}/include
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(zomefab_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json fmt::fmt
  PRIVATE CGAL::CGAL pugixml::pugixml TBB::tbb OpenVDB::openvdb PkgConfig::MAXFLOW PkgConfig::LIB3MF PkgConfig::XXHASH ZLIB::ZLIB)
target_compile_options(zomefab_core PRIVATE -Wall -Wextra)
