ealio_add_module(mapping PUBLIC_DEPS ealio::core)
