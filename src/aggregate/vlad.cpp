#include "aggregate/vlad.h"
