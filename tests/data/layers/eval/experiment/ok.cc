#include "sim/dataset/rendered_sequence.h"
#include "vilivo/backend/pose_tracker.h"
