#include "spatialcot/sim/predicates.h"
#include <gtest/gtest.h>
