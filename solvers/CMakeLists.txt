# spatialcot::solvers — sources are listed here as the module is written.
