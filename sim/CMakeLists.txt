# spatialcot::sim — sources are listed here as the module is written.
