ealio_add_module(eval PUBLIC_DEPS ealio::core ealio::io)
