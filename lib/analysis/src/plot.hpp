// analyze's figures use lib/io's PLplot layer (idem/io/plot.hpp) as analysis::plot.
#pragma once

#include "idem/io/plot.hpp"

namespace idem::analysis {
namespace plot = io::plot;
}  // namespace idem::analysis
