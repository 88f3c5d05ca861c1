#include "sim/dataset/rendered_sequence.h"
