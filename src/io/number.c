/* The one grammar for numbers a user types, in a system file or on the
 * command line (see slew_number_parse in slew.h). */
#include <ctype.h>
#include <math.h>
#include <stdlib.h>

#include "slew_io.h"

/* Skips a run of decimal digits; returns how many. */
static int digits(const char **q)
{
    int n = 0;
    while (isdigit((unsigned char)**q)) {
        (*q)++;
        n++;
    }
    return n;
}

slew_status slew_number_parse(const char *text, double *out)
{
    if (!text || !out)
        return SLEW_ERR_ARG;
    /* Checked by hand first: strtod alone would also take leading spaces,
     * hex, inf and nan. */
    const char *q = text;
    if (*q == '+' || *q == '-')
        q++;
    int n = digits(&q);
    if (*q == '.') {
        q++;
        n += digits(&q);
    }
    if (n == 0)
        return SLEW_ERR_PARSE;
    if (*q == 'e' || *q == 'E') {
        q++;
        if (*q == '+' || *q == '-')
            q++;
        if (digits(&q) == 0)
            return SLEW_ERR_PARSE;
    }
    if (*q != '\0')
        return SLEW_ERR_PARSE;
    double v = strtod(text, NULL);
    if (!isfinite(v))
        return SLEW_ERR_RANGE; /* 1e999; an underflow is a tiny value or 0 */
    *out = v + 0.0;            /* "-0" is 0 */
    return SLEW_OK;
}
