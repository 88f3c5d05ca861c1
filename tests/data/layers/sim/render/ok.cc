#include "sim/scene/scene.h"
#include "vilivo/dataset/dataset_files.h"
