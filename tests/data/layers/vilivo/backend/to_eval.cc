#include "eval/evaluation.h"
