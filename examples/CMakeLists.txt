# Examples of embedding kdpack: the README's minimal program and the kdpack-render renderer.

# minimal.cpp is also compiled and run by tests/examples, which checks what it prints.
add_executable(kdpack-minimal minimal.cpp)
target_link_libraries(kdpack-minimal PRIVATE kdpack::kdpack kdpack_warnings)
