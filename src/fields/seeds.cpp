#include "fields/seeds.h"
