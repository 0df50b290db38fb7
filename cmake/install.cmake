# The installed CMake package: find_package(headeye) gives headeye::model
# (abseil only), headeye::proto (headeye.v1 messages and gRPC stubs),
# headeye::model_file (model files, proto3 JSON), headeye::client,
# headeye::export, headeye::plot and headeye::calibration, whichever were
# built;
# the .proto files go to share/headeye/proto for users who generate their own
# stubs in other languages.
include(CMakePackageConfigHelpers)

set(HEADEYE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/headeye)
set(headeye_install_targets headeye_model headeye_proto
  headeye_model_file headeye_model_file_proto)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/model/include/headeye
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(FILES ${PROJECT_BINARY_DIR}/model/include/headeye/model/version.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/headeye/model)
install(FILES ${PROJECT_BINARY_DIR}/proto/gen/headeye/v1/headeye.pb.h
              ${PROJECT_BINARY_DIR}/proto/gen/headeye/v1/headeye.grpc.pb.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/headeye/v1)
install(FILES ${PROJECT_BINARY_DIR}/proto/gen/headeye/v1/model_file.pb.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/headeye/v1)
install(FILES ${PROJECT_SOURCE_DIR}/proto/model_file.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/headeye/proto)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/proto/headeye
  DESTINATION ${CMAKE_INSTALL_DATADIR}/headeye/proto FILES_MATCHING PATTERN "*.proto")
if(HEADEYE_BUILD_CLIENT)
  list(APPEND headeye_install_targets headeye_client headeye_wire headeye_health_proto)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/client/include/headeye
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
endif()
if(HEADEYE_BUILD_EXPORT)
  list(APPEND headeye_install_targets headeye_export)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/export/include/headeye
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
endif()
if(HEADEYE_BUILD_PLOT)
  list(APPEND headeye_install_targets headeye_plot)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/plot/include/headeye
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
endif()
if(HEADEYE_BUILD_CALIBRATION)
  list(APPEND headeye_install_targets headeye_calibration)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/calibration/include/headeye
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
endif()

install(TARGETS ${headeye_install_targets} EXPORT headeyeTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT headeyeTargets NAMESPACE headeye:: DESTINATION ${HEADEYE_CMAKE_DIR})

# What the config file must find again for the targets it defines.
set(HEADEYE_HAS_CLIENT ${HEADEYE_BUILD_CLIENT})
set(HEADEYE_HAS_EXPORT ${HEADEYE_BUILD_EXPORT})
set(HEADEYE_HAS_PLOT ${HEADEYE_BUILD_PLOT})
set(HEADEYE_HAS_CALIBRATION ${HEADEYE_BUILD_CALIBRATION})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/headeyeConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/headeyeConfig.cmake
  INSTALL_DESTINATION ${HEADEYE_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/headeyeConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/headeyeConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/headeyeConfigVersion.cmake
  DESTINATION ${HEADEYE_CMAKE_DIR})
