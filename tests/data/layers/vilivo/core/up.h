#include "vilivo/frontend/laser_scan.h"
