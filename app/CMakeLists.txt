add_executable(zomefab main.cpp)
target_link_libraries(zomefab PRIVATE zomefab_core CLI11::CLI11)
zomefab_use_tcmalloc(zomefab)
# The binary sits at the top of the build tree: build/zomefab.
set_target_properties(zomefab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
