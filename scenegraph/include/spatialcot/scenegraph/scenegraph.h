// The scenegraph module: everything.
#pragma once

#include "spatialcot/scenegraph/builder.h"
#include "spatialcot/scenegraph/cloud_io.h"
#include "spatialcot/scenegraph/egocentric.h"
#include "spatialcot/scenegraph/navigation_map.h"
#include "spatialcot/scenegraph/queries.h"
#include "spatialcot/scenegraph/render.h"
#include "spatialcot/scenegraph/scoring.h"
