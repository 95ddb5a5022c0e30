/* The command-line helpers of tools/evaluate and tools/hover: an option's
 * value, and numbers checked against a range, each saying on stderr, after
 * the program's name, what is wrong. */
#ifndef LT_TOOLS_OPT_H
#define LT_TOOLS_OPT_H

#include <errno.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>

/* The value of option argv[*i], *i moved onto it; NULL, with "PROG: OPT
 * needs a value", when the option is the last argument. */
static inline const char *
opt_value(const char *prog, int argc, char **argv, int *i)
{
    if (*i + 1 >= argc) {
        fprintf(stderr, "%s: %s needs a value\n", prog, argv[*i]);
        return NULL;
    }
    return argv[++*i];
}

/* arg as a number in lo..hi (strtod, the whole string) in *out; false,
 * with a message, otherwise (NaN included). */
static inline bool
opt_number(const char *prog, const char *opt, const char *arg, double lo,
           double hi, double *out)
{
    char *end;

    errno = 0;
    *out = strtod(arg, &end);
    if (*arg == '\0' || *end != '\0' || errno != 0 || !(*out >= lo) ||
        !(*out <= hi)) {
        fprintf(stderr, "%s: %s needs a number in %g..%g, not '%s'\n", prog,
                opt, lo, hi, arg);
        return false;
    }
    return true;
}

/* arg as a decimal integer in lo..hi (strtol, the whole string; lo and hi
 * within int) in *out; false, with a message, otherwise. */
static inline bool
opt_integer(const char *prog, const char *opt, const char *arg, long lo,
            long hi, int *out)
{
    char *end;
    long v;

    errno = 0;
    v = strtol(arg, &end, 10);
    if (*arg == '\0' || *end != '\0' || errno != 0 || v < lo || v > hi) {
        fprintf(stderr, "%s: %s needs an integer in %ld..%ld, not '%s'\n",
                prog, opt, lo, hi, arg);
        return false;
    }
    *out = (int)v;
    return true;
}

#endif
