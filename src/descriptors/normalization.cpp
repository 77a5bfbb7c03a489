#include "descriptors/normalization.h"
