# The one place where the project's own targets get their warnings and common properties.
function(ealio_set_target_properties target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
  target_compile_features(${target} PUBLIC cxx_std_17)
endfunction()

# One library per folder: every .cc in the calling folder, exported as ealio::<name>, headers
# installed under include/ealio/<name>/ so consumers write #include "<name>/header.h".
function(ealio_add_module name)
  cmake_parse_arguments(ARG "" "" "PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB _srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cc")
  if(NOT _srcs)
    message(WARNING "ealio: module ${name} has no sources yet; skipped")
    return()
  endif()
  add_library(ealio_lib_${name} ${_srcs})
  add_library(ealio::${name} ALIAS ealio_lib_${name})
  set_target_properties(ealio_lib_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME ealio_${name}
    POSITION_INDEPENDENT_CODE ON)
  target_include_directories(ealio_lib_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ealio>)
  target_link_libraries(ealio_lib_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  ealio_set_target_properties(ealio_lib_${name})
  install(TARGETS ealio_lib_${name} EXPORT ealioTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ealio/${name}
    FILES_MATCHING PATTERN "*.h")
endfunction()
