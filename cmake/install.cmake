# The installed CMake package, one export file per component so that a
# consumer loads, and finds the dependencies of, only what it asks for:
#
#   component    targets                     its own dependencies
#   model        headeye::model              abseil
#   behaviour    headeye::behaviour          model
#   proto        headeye::proto              Protobuf, gRPC
#   model_file   headeye::model_file         model; Protobuf, OpenSSL
#   client       headeye::client             model, behaviour, proto; gRPC
#   export       headeye::export             model; nlohmann_json
#   plot         headeye::plot               model; cairo (pkg-config)
#   calibration  headeye::calibration        model, model_file; Ceres, cairo
#   c            headeye::c (libheadeye_c)   model, proto
#
# client, export, plot, calibration and c exist when they were built. The
# .proto files go to share/headeye/proto for users who generate their own
# stubs in other languages; the Python client, its stubs and their
# generator to share/headeye/python; the reference plan evaluator
# (examples/engine) as source to share/headeye/engine.
include(CMakePackageConfigHelpers)

set(HEADEYE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/headeye)

# headeye_install_component(<component> <target>...): installs the targets
# into the export file headeye-<component>-targets.cmake.
set(HEADEYE_INSTALLED_COMPONENTS)
function(headeye_install_component component)
  install(TARGETS ${ARGN} EXPORT headeye-${component}-targets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT headeye-${component}-targets NAMESPACE headeye::
    DESTINATION ${HEADEYE_CMAKE_DIR})
  set(HEADEYE_INSTALLED_COMPONENTS ${HEADEYE_INSTALLED_COMPONENTS} ${component}
    PARENT_SCOPE)
endfunction()

headeye_install_component(model headeye_model)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/model/include/headeye
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(FILES ${PROJECT_BINARY_DIR}/model/include/headeye/model/version.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/headeye/model)

headeye_install_component(behaviour headeye_behaviour)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/behaviour/include/headeye
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")

headeye_install_component(proto headeye_proto)
install(FILES ${PROJECT_BINARY_DIR}/proto/gen/headeye/v1/headeye.pb.h
              ${PROJECT_BINARY_DIR}/proto/gen/headeye/v1/headeye.grpc.pb.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/headeye/v1)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/proto/headeye
  DESTINATION ${CMAKE_INSTALL_DATADIR}/headeye/proto FILES_MATCHING PATTERN "*.proto")

headeye_install_component(model_file headeye_model_file headeye_model_file_proto)
install(FILES ${PROJECT_BINARY_DIR}/proto/gen/headeye/v1/model_file.pb.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/headeye/v1)
install(FILES ${PROJECT_SOURCE_DIR}/proto/model_file.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/headeye/proto)

if(HEADEYE_BUILD_CLIENT)
  # headeye_wire and the health stubs are the static client's private parts.
  headeye_install_component(client headeye_client headeye_wire headeye_health_proto)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/client/include/headeye
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
endif()
if(HEADEYE_BUILD_EXPORT)
  headeye_install_component(export headeye_export)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/export/include/headeye
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
endif()
if(HEADEYE_BUILD_PLOT)
  headeye_install_component(plot headeye_plot)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/plot/include/headeye
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
endif()
if(HEADEYE_BUILD_C_API)
  headeye_install_component(c headeye_c)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/capi/include/headeye
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
  install(FILES ${PROJECT_SOURCE_DIR}/bindings/csharp/Headeye.cs
    DESTINATION ${CMAKE_INSTALL_DATADIR}/headeye/csharp)
endif()
if(HEADEYE_BUILD_CALIBRATION)
  headeye_install_component(calibration headeye_calibration)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/calibration/include/headeye
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
endif()

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/headeyeConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/headeyeConfig.cmake
  INSTALL_DESTINATION ${HEADEYE_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/headeyeConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/headeyeConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/headeyeConfigVersion.cmake
  DESTINATION ${HEADEYE_CMAKE_DIR})

# The reference plan evaluator, as source to copy into an engine.
install(FILES ${PROJECT_SOURCE_DIR}/examples/engine/plan_evaluator.h
              ${PROJECT_SOURCE_DIR}/examples/engine/plan_evaluator.cc
  DESTINATION ${CMAKE_INSTALL_DATADIR}/headeye/engine)
# The Python client with its generated stubs (headeye/v1/*_pb2*.py beside
# it, where it looks first) and the script that regenerates them from
# share/headeye/proto.
if(HEADEYE_BUILD_PYTHON_STUBS)
  install(PROGRAMS ${PROJECT_SOURCE_DIR}/examples/python/headeye_client.py
                   ${PROJECT_SOURCE_DIR}/examples/python/generate_stubs.sh
    DESTINATION ${CMAKE_INSTALL_DATADIR}/headeye/python)
  install(FILES ${HEADEYE_PYTHON_STUB_DIR}/headeye/v1/headeye_pb2.py
                ${HEADEYE_PYTHON_STUB_DIR}/headeye/v1/headeye_pb2_grpc.py
    DESTINATION ${CMAKE_INSTALL_DATADIR}/headeye/python/headeye/v1)
endif()
