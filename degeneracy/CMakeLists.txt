ealio_add_module(degeneracy PUBLIC_DEPS ealio::core)
