ealio_add_module(lio PUBLIC_DEPS ealio::core ealio::mapping ealio::factors ealio::degeneracy
  ealio::io PRIVATE_DEPS yaml-cpp)
