# install() rules and the package config, so that consumers can find_package(kdpack CONFIG).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(KDPACK_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/kdpack)

install(TARGETS kdpack_kernels kdpack_accel kdpack EXPORT kdpackTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/kernels/include/ ${PROJECT_SOURCE_DIR}/accel/include/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT kdpackTargets NAMESPACE kdpack:: DESTINATION ${KDPACK_CMAKE_DIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/kdpackConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/kdpackConfig.cmake
                              INSTALL_DESTINATION ${KDPACK_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/kdpackConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/kdpackConfig.cmake ${PROJECT_BINARY_DIR}/kdpackConfigVersion.cmake
        DESTINATION ${KDPACK_CMAKE_DIR})
