// Output files are written whole or not at all (mvnplan/core/atomic_file.hpp, CONTRACT.md:
// never a partial output file).
#pragma once

#include "mvnplan/core/atomic_file.hpp"

namespace mvnplan::app {

/// The project's one atomic writer; throws InputError naming the file when it cannot be written.
using mvnplan::write_file_atomically;

}  // namespace mvnplan::app
