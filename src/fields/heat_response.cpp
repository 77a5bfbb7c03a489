#include "fields/heat_response.h"
