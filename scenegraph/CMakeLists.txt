# spatialcot::scenegraph — sources are listed here as the module is written.
