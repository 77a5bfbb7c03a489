#include "aggregate/pca.h"
