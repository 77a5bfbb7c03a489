#include "descriptors/moments.h"
