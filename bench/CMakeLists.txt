add_executable(zomefab_bench bench_main.cpp bench_anneal.cpp bench_graph_cut.cpp bench_boolean.cpp bench_simplify.cpp bench_queries.cpp)
target_link_libraries(zomefab_bench PRIVATE zomefab_core benchmark::benchmark)
target_include_directories(zomefab_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)  # connect/fuse_cache.hpp
zomefab_use_tcmalloc(zomefab_bench)
target_compile_definitions(zomefab_bench PRIVATE ZOMEFAB_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")

# The generated models of the robustness corpus (scripts/corpus.py --generated).
add_executable(zomefab_shapes corpus_shapes.cpp)
target_include_directories(zomefab_shapes PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(zomefab_shapes PRIVATE zomefab_core OpenVDB::openvdb TBB::tbb)
# The generated corpus models must come out closed, manifold and usable (one part each but the two-part pair and plinth) (the program
# says which is not and exits 1): a winding slip in a primitive is caught here, not in a corpus run.
add_test(NAME CorpusShapes.GeneratedModelsAreUsable COMMAND zomefab_shapes ${CMAKE_CURRENT_BINARY_DIR}/generated_shapes)

# What a build holds live as it grows (bench/heap_profile.sh; docs/benchmarks.md has what it found).
add_library(zomefab_heap_sampler SHARED heap_sampler.cpp)
target_link_libraries(zomefab_heap_sampler PRIVATE ${TCMALLOC_LIBRARY})
