#include "operators/laplacian.h"
