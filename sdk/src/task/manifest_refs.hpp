// The quantities a manifest declares, looked up by the parts that name them (bindings,
// demonstration columns, checks). Defined in manifest.cpp.
#pragma once

#include "segue/task/json_reader.hpp"
#include "segue/task/manifest.hpp"

#include <string>
#include <vector>

namespace segue::task {

// The quantity of that name, nullptr when none.
const QuantityEntry *find_quantity(const std::vector<QuantityEntry> &quantities,
                                   const std::string                &name);

// Fails at `node` (a string) unless it names a declared quantity, with a did-you-mean.
void expect_quantity(const JsonNode &node, const std::vector<QuantityEntry> &quantities);

} // namespace segue::task
