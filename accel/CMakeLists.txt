# kdpack::accel: the SAH kd-tree (build, flattened layout, traversal) and the Scene facade.
add_library(kdpack_accel INTERFACE)
add_library(kdpack::accel ALIAS kdpack_accel)
set_target_properties(kdpack_accel PROPERTIES EXPORT_NAME accel)
target_include_directories(kdpack_accel INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(kdpack_accel INTERFACE kdpack_kernels TBB::tbb)

# kdpack::kdpack: the umbrella most users link.
add_library(kdpack INTERFACE)
add_library(kdpack::kdpack ALIAS kdpack)
target_link_libraries(kdpack INTERFACE kdpack_accel kdpack_kernels)
