ealio_add_module(sim PUBLIC_DEPS ealio::core ealio::io PRIVATE_DEPS yaml-cpp)
if(TARGET ealio_lib_sim)
  # Where scene and suite files are found when $EALIO_CONFIG_DIR is not set: the source tree,
  # then the installed copy.
  target_compile_definitions(ealio_lib_sim PRIVATE
    EALIO_SIM_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
    EALIO_SIM_INSTALL_CONFIG_DIR="${CMAKE_INSTALL_FULL_DATADIR}/ealio/config")
endif()
