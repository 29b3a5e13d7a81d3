# Every apps/<name>.cc is one command-line tool named <name>.
file(GLOB _apps CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cc")
foreach(_src IN LISTS _apps)
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(${_name} ${_src})
  target_link_libraries(${_name} PRIVATE ealio::ealio gflags)
  ealio_set_target_properties(${_name})
  install(TARGETS ${_name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()
