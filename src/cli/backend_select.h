// Which refinement backend --backend names. One place to extend when a GPU backend lands: add its factory to
// make_backend() in backend_select.cpp (and its name to kAutoOrder there).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "refine/backend.h"

namespace gdmr {

// The names --backend accepts ("auto" picks the first available of backend_preference()).
const std::vector<std::string>& backend_names();

// Creates the backend called `name`. Returns nullptr when it cannot be had, with the reason in why_not
// (e.g. "backend vulkan is not built/available yet"); an unknown name also gives nullptr and a reason.
std::unique_ptr<Backend> make_backend(const std::string& name, std::string& why_not);

}  // namespace gdmr
