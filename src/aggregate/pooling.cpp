#include "aggregate/pooling.h"
