#include "retrieval/metrics.h"
