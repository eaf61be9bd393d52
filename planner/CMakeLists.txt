# spatialcot::planner — sources are listed here as the module is written.
