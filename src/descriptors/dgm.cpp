#include "descriptors/dgm.h"
