# Installs kdpack into a temporary prefix and builds a tiny consumer against it with
# find_package(kdpack CONFIG), proving the exported targets and package files work.
add_test(NAME package_consumer
         COMMAND ${CMAKE_COMMAND}
                 -DKDPACK_BUILD_DIR=${PROJECT_BINARY_DIR}
                 -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_work
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(package_consumer PROPERTIES LABELS "package" TIMEOUT 300)
