#include "vilivo/backend/pose_tracker.h"
