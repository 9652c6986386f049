#pragma once
// How primer's functions are linked (docs/architecture.md, "Two ways to link").
//
// Header-only (primer::primer, the default): every function is defined in the headers, inline.
// Compiled (primer::compiled, which defines PRIMER_COMPILED): the headers declare the functions
// that are not templates, and the library libprimer_compiled defines them once, so a program
// that includes them parses declarations only. Link one or the other, never both.
//
// A header keeps its declarations first and its definitions after `#if PRIMER_DEFINITIONS`; a
// function defined there carries PRIMER_INLINE in its declaration and its definition.

#if defined(PRIMER_COMPILED) && defined(PRIMER_SOURCE)
#error "PRIMER_SOURCE builds libprimer_compiled itself; a program that links it defines PRIMER_COMPILED only"
#endif

#if defined(PRIMER_SOURCE)  // src/primer.cpp: the definitions, out of line
#define PRIMER_DEFINITIONS 1
#define PRIMER_INLINE
#elif defined(PRIMER_COMPILED)  // a program linking primer::compiled: the declarations
#define PRIMER_DEFINITIONS 0
#define PRIMER_INLINE
#else  // header-only
#define PRIMER_DEFINITIONS 1
#define PRIMER_INLINE inline
#endif
