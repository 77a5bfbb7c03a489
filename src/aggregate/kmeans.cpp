#include "aggregate/kmeans.h"
