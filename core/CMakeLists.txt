ealio_add_module(core PUBLIC_DEPS Eigen3::Eigen Threads::Threads)
