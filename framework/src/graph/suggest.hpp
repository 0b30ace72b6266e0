#pragma once
#include "lvo/graph/param_text.hpp"
