# Offline tools (not part of the renderer). reduce_mesh regenerates scenes/meshes/*.ply.
add_executable(reduce_mesh reduce_mesh.cpp)
target_include_directories(reduce_mesh PRIVATE ${CLI11_INCLUDE_DIR})
target_link_libraries(reduce_mesh PRIVATE conetrace_lib meshoptimizer::meshoptimizer)
