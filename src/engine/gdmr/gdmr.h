// The gdmr library in one include, under the library's own name: #include <gdmr/gdmr.h> (installed as
// P/include/gdmr/gdmr/gdmr.h, found through the include directory gdmr::gdmr sets). Everything is in api/gdmr.h.
#pragma once
#include "api/gdmr.h"
