#include "mesh/validate.h"
