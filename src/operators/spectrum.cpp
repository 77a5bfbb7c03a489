#include "operators/spectrum.h"
