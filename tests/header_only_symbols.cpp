// Every header, header-only (test linkage, cmake/check_linkage.cmake): a function that a header
// defines without `inline` would be a strong symbol of this object, and a second translation unit
// that includes the same header would collide with it at link time.
#include "primer/primer.hpp"
