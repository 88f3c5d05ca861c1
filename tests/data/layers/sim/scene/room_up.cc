#include "sim/trajectory/scenario.h"
