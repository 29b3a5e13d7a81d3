ealio_add_module(sim PUBLIC_DEPS ealio::core ealio::io PRIVATE_DEPS yaml-cpp)
