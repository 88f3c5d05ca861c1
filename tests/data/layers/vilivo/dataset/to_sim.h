#include "sim/scene/scene.h"
