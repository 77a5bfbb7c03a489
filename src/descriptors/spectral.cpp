#include "descriptors/spectral.h"
