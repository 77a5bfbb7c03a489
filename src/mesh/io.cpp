#include "mesh/io.h"
