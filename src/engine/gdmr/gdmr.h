// The gdmr library in one include, under the library's own name: #include <gdmr/gdmr.h>. Everything is in
// api/gdmr.h. Installed, this file is P/include/gdmr/gdmr.h, beside api/ and core/ (cmake/Install.cmake), so the
// include below is found next to it and consumers need only P/include; in the source tree it sits one folder down
// and the include resolves through the engine's include directory instead. It is the one header whose includes
// are not relative to its own folder in the source tree (scripts/check-header-includes.sh exempts it).
#pragma once
#include "api/gdmr.h"
