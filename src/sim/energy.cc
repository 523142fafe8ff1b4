#include "sim/energy.h"
