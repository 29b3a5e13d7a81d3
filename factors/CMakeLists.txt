ealio_add_module(factors PUBLIC_DEPS ealio::core Ceres::ceres)
