#include "operators/factorization.h"
