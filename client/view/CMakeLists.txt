# headeye view and headeye play: their sources (in cli/commands/, registered
# in the command table), and the page's files. The page is index.html and
# viewer.js from here, three.js from the pinned npm package
# (tools/node_modules/three, installed by scripts/setup.sh's full profile)
# and the example scripts. They are copied into the build tree at the same
# place relative to the headeye binary as they are installed
# (share/headeye/view relative to bin/), so `headeye view` finds them in
# both without --assets.
find_path(CIVETWEB_INCLUDE_DIR civetweb.h REQUIRED)
find_library(CIVETWEB_LIBRARY civetweb REQUIRED)
target_sources(headeye_cli PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/../cli/commands/play_command.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/../cli/commands/view_command.cc
  ${CMAKE_CURRENT_SOURCE_DIR}/../cli/commands/vmc.cc)
target_include_directories(headeye_cli SYSTEM PRIVATE ${CIVETWEB_INCLUDE_DIR})
target_link_libraries(headeye_cli PUBLIC ${CIVETWEB_LIBRARY})

set(HEADEYE_VIEW_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/headeye/view)
file(RELATIVE_PATH view_relative
  ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}
  ${CMAKE_INSTALL_PREFIX}/${HEADEYE_VIEW_INSTALL_DIR})
target_compile_definitions(headeye_cli PRIVATE
  "HEADEYE_VIEW_ASSETS_RELATIVE=\"${view_relative}\"")

set(HEADEYE_THREE_DIR ${PROJECT_SOURCE_DIR}/tools/node_modules/three
  CACHE PATH "The npm package three (its build/three.module.js) the page uses")
set(view_files ${CMAKE_CURRENT_SOURCE_DIR}/index.html
  ${CMAKE_CURRENT_SOURCE_DIR}/viewer.js)
set(three_files ${HEADEYE_THREE_DIR}/build/three.module.js
  ${HEADEYE_THREE_DIR}/build/three.core.js)
if(NOT EXISTS ${HEADEYE_THREE_DIR}/build/three.module.js)
  message(STATUS "headeye view: no ${HEADEYE_THREE_DIR}/build/three.module.js "
    "(scripts/setup.sh installs the npm tools); view will say so when run")
  set(three_files "")
endif()
file(GLOB example_scripts CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/examples/scripts/*.json)

# The build tree's copy, refreshed whenever a source file changes.
set(view_build_dir $<TARGET_FILE_DIR:headeye>/${view_relative})
add_custom_target(headeye_view_assets
  COMMAND ${CMAKE_COMMAND} -E make_directory ${view_build_dir}/examples
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${view_files} ${three_files}
    ${view_build_dir}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${example_scripts}
    ${view_build_dir}/examples
  DEPENDS ${view_files} ${three_files} ${example_scripts}
  COMMENT "headeye view: the page's files beside the binary"
  VERBATIM)
add_dependencies(headeye headeye_view_assets)

install(FILES ${view_files} ${three_files} DESTINATION ${HEADEYE_VIEW_INSTALL_DIR})
if(three_files)
  install(FILES ${HEADEYE_THREE_DIR}/LICENSE DESTINATION ${HEADEYE_VIEW_INSTALL_DIR}
    RENAME three.LICENSE)
endif()
install(FILES ${example_scripts} DESTINATION ${HEADEYE_VIEW_INSTALL_DIR}/examples)
