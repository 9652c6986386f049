// libprimer_compiled (primer::compiled): the functions the headers declare under PRIMER_COMPILED,
// defined once (include/primer/model/config.hpp). The optional components (compare/optim_filters,
// design/, dart/) stay header-only; they need their own dependencies.
#define PRIMER_SOURCE
#include "primer/primer.hpp"
