/* Plumbing shared by the subcommands. See cli.h. */
#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

#include "cli.h"

static void vmessage(const char *fmt, va_list ap)
    __attribute__((format(printf, 1, 0)));

/* cli_errors_keep: messages go here instead of stderr. */
static char *kept;
static size_t kept_len;
static int kept_now; /* the last message was the one kept */

void cli_errors_keep(char *buf, size_t len)
{
    kept = buf;
    kept_len = len;
    if (buf && len)
        buf[0] = '\0';
}

static void vmessage(const char *fmt, va_list ap)
{
    /* Messages quote arguments and file contents: a control character
     * from there (a newline, a CR, an escape) must not break the line. */
    char text[1024];
    vsnprintf(text, sizeof text, fmt, ap);
    for (char *c = text; *c; c++)
        if (iscntrl((unsigned char)*c))
            *c = '?';
    if (kept) {
        kept_now = !kept[0]; /* the first message is the cause */
        if (kept_now)
            snprintf(kept, kept_len, "%s", text);
        return;
    }
    fputs("slew: ", stderr);
    fputs(text, stderr);
}

int cli_error(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vmessage(fmt, ap);
    va_end(ap);
    if (!kept)
        fputc('\n', stderr);
    return CLI_EXIT_USAGE;
}

int cli_fail(slew_status st, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vmessage(fmt, ap);
    va_end(ap);
    if (kept) {
        size_t n = kept_now ? strlen(kept) : kept_len;
        if (n + 1 < kept_len)
            snprintf(kept + n, kept_len - n, ": %s", slew_status_str(st));
    } else {
        fprintf(stderr, ": %s\n", slew_status_str(st));
    }
    return CLI_EXIT_FAIL;
}

static int cli_model_list(const char *text, size_t max, slew_model_kind *k,
                          size_t *n);
static int cli_format_parse(const char *text, unsigned allowed,
                            cli_format *out);

/* The option name for messages: "--name", or "-c" for a short-only row. */
static void opt_label(const cli_opt *o, char *buf, size_t len)
{
    if (o->name)
        snprintf(buf, len, "--%s", o->name);
    else
        snprintf(buf, len, "-%c", o->letter);
}

int cli_profile(const char *opt, const char *text, unsigned flags,
                slew_profile_kind *kind)
{
    int free_ok = (flags & CLI_PROFILE_FREE) != 0;
    int release_ok = (flags & CLI_PROFILE_RELEASE) != 0;
    if (release_ok && strcmp(text, "release") == 0)
        return 1;
    slew_profile_kind k;
    if (slew_profile_parse(text, &k) != SLEW_OK ||
        (k == SLEW_PROFILE_FREE && !free_ok))
        return cli_error("%s: unknown profile '%s' (expected step, ramp, "
                         "cycloidal, quintic%s)",
                         opt, text,
                         free_ok      ? ", sine or free"
                         : release_ok ? ", sine or release"
                                      : " or sine"), -1;
    *kind = k;
    return 0;
}

/* One option's value into its target: 0, or -1 after one line. */
static int take(const cli_opt *o, const char *cmd, const char *text)
{
    char opt[64];
    opt_label(o, opt, sizeof opt);
    switch (o->kind) {
    case CLI_OPT_FLAG:
        *(int *)o->target = 1;
        return 0;
    case CLI_OPT_SIZE:
        return cli_size(opt, text, (size_t)o->lo, (size_t)o->hi, o->target);
    case CLI_OPT_DOUBLE:
        return cli_double(opt, text, o->lo, o->hi, o->flags, o->target);
    case CLI_OPT_STRING:
        *(const char **)o->target = text;
        return 0;
    case CLI_OPT_DOUBLES: {
        double **v = o->target;
        free(*v); /* a repeat replaces the list */
        *v = NULL;
        if (cli_double_list(opt, text, o->lo, o->hi, o->flags, v, o->count))
            return -1;
        if (o->max && *o->count > o->max)
            return cli_error("%s: at most %zu values", opt, o->max);
        return 0;
    }
    case CLI_OPT_MODELS:
        return cli_model_list(text, o->max, o->target, o->count);
    case CLI_OPT_CHOICES:
        return cli_model_choices(text, o->max, o->target, o->count);
    case CLI_OPT_PROFILE:
        return cli_profile(opt, text, o->flags, o->target) == 0 ? 0 : -1;
    case CLI_OPT_FORMAT:
        return cli_format_parse(text, o->flags, o->target);
    case CLI_OPT_OUTPUT:
    case CLI_OPT_PLOT:
        /* Claimed as parsed: two outputs naming one file are refused
         * before either is written. */
        if (cli_claim(cmd, o->kind == CLI_OPT_PLOT ? "--plot" : "-o", text))
            return -1;
        *(const char **)o->target = text;
        return 0;
    case CLI_OPT_CUSTOM:
        return o->parse(o, cmd, text) == 0 ? 0 : -1;
    }
    return -1;
}

enum { MAX_OPTS = 40, LONG_BASE = 256 }; /* getopt_long's val: row + base */

/* Frees every CLI_OPT_DOUBLES list of opts (and sets it to NULL). */
static void free_lists(cli_opt *opts)
{
    for (cli_opt *o = opts; o->name || o->letter; o++)
        if (o->kind == CLI_OPT_DOUBLES) {
            free(*(double **)o->target);
            *(double **)o->target = NULL;
        }
}

int cli_parse(int argc, char **argv, cli_opt *opts, const char *help)
{
    struct option longopts[MAX_OPTS + 2];
    /* ':' reports a missing argument as ':'; no '+': SYSTEM may come
     * anywhere. */
    char shortopts[2 * MAX_OPTS + 4] = ":h";
    size_t n = 0, nl = 0, ns = 2;
    for (cli_opt *o = opts; (o->name || o->letter) && n < MAX_OPTS; o++, n++) {
        int arg = o->kind == CLI_OPT_FLAG ? no_argument : required_argument;
        o->seen = 0;
        if (o->name)
            longopts[nl++] = (struct option){o->name, arg, NULL,
                                             LONG_BASE + (int)n};
        if (o->letter) {
            shortopts[ns++] = (char)o->letter;
            if (arg == required_argument)
                shortopts[ns++] = ':';
        }
    }
    shortopts[ns] = '\0';
    longopts[nl++] = (struct option){"help", no_argument, NULL, 'h'};
    longopts[nl] = (struct option){NULL, 0, NULL, 0};

    optind = 0; /* 0 makes glibc re-initialise its state */
    opterr = 0;
    cli_claims_reset();
    int c, rc = CLI_OPT_TAKEN;
    while (rc == CLI_OPT_TAKEN &&
           (c = getopt_long(argc, argv, shortopts, longopts, NULL)) != -1) {
        const char *arg = argv[optind - 1];
        cli_opt *o = c >= LONG_BASE ? &opts[c - LONG_BASE] : NULL;
        for (cli_opt *r = opts; !o && (r->name || r->letter); r++)
            if (r->letter == c)
                o = r;
        if (c == 'h') {
            fputs(help, stdout);
            rc = CLI_OPT_HELP;
        } else if (c == ':') {
            rc = (cli_error("%s: option '%s' needs a value", argv[0], arg),
                  CLI_OPT_BAD);
        } else if (!o) { /* '?' */
            if (optopt && optopt < LONG_BASE &&
                !(arg[0] == '-' && arg[1] == '-'))
                cli_error("%s: unknown option '-%c' (see 'slew %s --help')",
                          argv[0], optopt, argv[0]);
            else
                cli_error("%s: unknown option '%s' (see 'slew %s --help')",
                          argv[0], arg, argv[0]);
            rc = CLI_OPT_BAD;
        } else {
            o->seen++;
            if (take(o, argv[0], optarg) != 0)
                rc = CLI_OPT_BAD;
        }
    }
    /* on an error or --help the caller returns at once: free the lists */
    if (rc != CLI_OPT_TAKEN)
        free_lists(opts);
    return rc;
}

/* The row of kind k, or NULL. */
static const cli_opt *row_of(const cli_opt *opts, cli_opt_kind k)
{
    for (const cli_opt *o = opts; o->name || o->letter; o++)
        if (o->kind == k)
            return o;
    return NULL;
}

int cli_parse_command(int argc, char **argv, cli_opt *opts, const char *help,
                      const char **path)
{
    int rc = cli_parse(argc, argv, opts, help);
    if (rc != CLI_OPT_TAKEN)
        return rc;
    const cli_opt *f = row_of(opts, CLI_OPT_FORMAT);
    const char *out = *(const char **)row_of(opts, CLI_OPT_OUTPUT)->target;
    int bad = cli_format_resolve(argv[0], f->target, out, f->flags,
                                 row_of(opts, CLI_OPT_PLOT) != NULL) != 0;
    if (!bad && path)
        bad = cli_system_operand(argc, argv, path) != 0;
    else if (!bad && optind < argc) /* a command without a SYSTEM operand */
        bad = cli_error("%s: unexpected argument '%s' (see 'slew %s --help')",
                        argv[0], argv[optind], argv[0]) != 0;
    if (bad)
        free_lists(opts);
    return bad ? CLI_OPT_BAD : CLI_OPT_TAKEN;
}

int cli_word(const char *text, const char *const *words)
{
    for (int i = 0; words[i]; i++)
        if (strcmp(text, words[i]) == 0)
            return i;
    return -1;
}

int cli_seen(const cli_opt *opts, const char *name)
{
    for (const cli_opt *o = opts; o->name || o->letter; o++)
        if (o->name && strcmp(o->name, name) == 0)
            return o->seen;
    return 0;
}

int cli_double(const char *opt, const char *text, double lo, double hi,
               unsigned flags, double *out)
{
    if (!text || !*text) {
        cli_error("%s: empty value (a number is needed)", opt);
        return -1;
    }
    /* The system file's grammar (slew_number_parse), plus the word inf. */
    double v;
    slew_status st = SLEW_OK;
    if (strcmp(text, "inf") == 0)
        v = INFINITY;
    else
        st = slew_number_parse(text, &v);
    if (st == SLEW_ERR_RANGE) { /* 1e999: only the word inf is infinite */
        cli_error("%s: '%s' is out of range", opt, text);
        return -1;
    }
    if (st != SLEW_OK) {
        cli_error("%s: '%s' is not a number", opt, text);
        return -1;
    }
    if (isinf(v) && !(flags & CLI_ALLOW_INF)) {
        cli_error("%s: '%s' must be finite", opt, text);
        return -1;
    }
    int low_bad = (flags & CLI_LO_OPEN) ? !(v > lo) : !(v >= lo);
    if (low_bad || (!isinf(v) && v > hi)) {
        cli_error("%s: %s is outside the allowed range %s%g, %g]", opt, text,
                  (flags & CLI_LO_OPEN) ? "(" : "[", lo, hi);
        return -1;
    }
    *out = v;
    return 0;
}

int cli_size(const char *opt, const char *text, size_t lo, size_t hi,
             size_t *out)
{
    if (!text || !*text) {
        cli_error("%s: empty value (a whole number is needed)", opt);
        return -1;
    }
    if (*text == '-') {
        cli_error("%s: '%s' must not be negative", opt, text);
        return -1;
    }
    /* Digits only (strtoull alone would take spaces, a sign and 0x). */
    const char *p = text + (*text == '+');
    size_t ndigits = strspn(p, "0123456789");
    if (ndigits == 0 || p[ndigits] != '\0') {
        cli_error("%s: '%s' is not a whole number", opt, text);
        return -1;
    }
    errno = 0;
    unsigned long long v = strtoull(p, NULL, 10);
    if (errno == ERANGE || v < lo || v > hi) {
        cli_error("%s: %s is outside the allowed range [%zu, %zu]", opt, text,
                  lo, hi);
        return -1;
    }
    *out = (size_t)v;
    return 0;
}

/* A comma-separated list of every list option: splits text into *n items
 * (*items: one malloc'ed block, free(*items) releases all). An empty list
 * or an empty item ("a,", ",a", "a,,b") is an error (printed, -1). */
static int cli_list_split(const char *opt, const char *text, char ***items,
                   size_t *n)
{
    *items = NULL;
    *n = 0;
    if (!text || !*text) {
        cli_error("%s: empty list", opt);
        return -1;
    }
    size_t cap = 1;
    for (const char *p = text; *p; p++)
        cap += (*p == ',');
    /* One block: the pointers, then a copy of the text they point into. */
    size_t len = strlen(text) + 1;
    char **v = malloc(cap * sizeof *v + len);
    if (!v) {
        cli_error("%s: out of memory", opt);
        return -1;
    }
    char *tok = memcpy((char *)(v + cap), text, len);
    /* By hand, not strtok, which would merge "1,,2" and drop "a,". */
    for (size_t k = 0; k < cap; k++) {
        char *comma = strchr(tok, ',');
        if (comma)
            *comma = '\0';
        if (!*tok) {
            cli_error("%s: empty item %zu in '%s'", opt, k + 1, text);
            free(v);
            return -1;
        }
        v[k] = tok;
        if (comma)
            tok = comma + 1;
    }
    *items = v;
    *n = cap;
    return 0;
}

int cli_double_list(const char *opt, const char *text, double lo, double hi,
                    unsigned flags, double **out, size_t *n)
{
    char **items;
    size_t k;
    if (cli_list_split(opt, text, &items, &k) != 0)
        return -1;
    double *v = malloc(k * sizeof *v);
    if (!v) {
        free(items);
        cli_error("%s: out of memory", opt);
        return -1;
    }
    for (size_t i = 0; i < k; i++) {
        if (cli_double(opt, items[i], lo, hi, flags, &v[i]) != 0) {
            free(v);
            free(items);
            return -1;
        }
    }
    free(items);
    *out = v;
    *n = k;
    return 0;
}

/* The extension of the file name in path (".svg", with the dot), or ""
 * when its last component has none. */
static const char *cli_extension(const char *path)
{
    const char *slash = strrchr(path, '/');
    const char *dot = strrchr(path, '.');
    return (dot && (!slash || dot > slash)) ? dot : "";
}

/* The formats by --format name and by -o extension. */
static const struct {
    const char *name, *ext;
    cli_format fmt;
} format_names[] = {{"table", ".txt", CLI_FMT_TABLE},
                    {"csv", ".csv", CLI_FMT_CSV},
                    {"json", ".json", CLI_FMT_JSON},
                    {"mat", ".mat", CLI_FMT_MAT}};
#define NFORMATS (sizeof format_names / sizeof format_names[0])

static const char *format_name(cli_format fmt)
{
    for (size_t i = 0; i < NFORMATS; i++)
        if (format_names[i].fmt == fmt)
            return format_names[i].name;
    return "?";
}

/* --model LIST into kinds k or, when c is given, choices c (exact
 * allowed). */
static int model_list(const char *text, size_t max, slew_model_kind *k,
                      slew_model_choice *c, size_t *n)
{
    char **items;
    size_t ni;
    if (cli_list_split("--model", text, &items, &ni) != 0)
        return -1;
    int rc = 0;
    *n = 0;
    for (size_t i = 0; i < ni && rc == 0; i++) {
        if (*n == max)
            rc = (cli_error("--model: at most %zu models", max), -1);
        else if ((c ? slew_model_choice_parse(items[i], &c[*n])
                    : slew_model_parse(items[i], &k[*n])) != SLEW_OK)
            rc = (cli_error("--model: unknown model '%s' (expected %s)",
                            items[i],
                            c ? "exact, case1, case2, case3, servo or auto"
                              : "open-clamped, open-pinned, case1, case2, "
                                "case3, servo, open-voltage or auto"),
                  -1);
        else
            (*n)++;
    }
    free(items);
    return rc;
}

/* --model LIST of the truncated models: at most max kinds into
 * k[0..*n-1]. 0, or -1 after one line. */
static int cli_model_list(const char *text, size_t max, slew_model_kind *k,
                   size_t *n)
{
    return model_list(text, max, k, NULL, n);
}

int cli_model_choices(const char *text, size_t max, slew_model_choice *c,
                      size_t *n)
{
    return model_list(text, max, NULL, c, n);
}

static int cli_format_parse(const char *text, unsigned allowed, cli_format *out)
{
    for (size_t i = 0; i < NFORMATS; i++) {
        if (strcmp(text, format_names[i].name) == 0 &&
            (allowed & format_names[i].fmt)) {
            *out = format_names[i].fmt;
            return 0;
        }
    }
    char list[64] = "";
    for (size_t i = 0; i < NFORMATS; i++) {
        if (allowed & format_names[i].fmt) {
            if (*list)
                strcat(list, "|");
            strcat(list, format_names[i].name);
        }
    }
    cli_error("--format: unknown format '%s' (expected %s)", text, list);
    return -1;
}

int cli_format_resolve(const char *cmd, cli_format *fmt, const char *out,
                       unsigned allowed, int has_plot)
{
    const char *ext = out ? cli_extension(out) : "";
    if (strcasecmp(ext, ".svg") == 0 || strcasecmp(ext, ".png") == 0) {
        if (has_plot)
            cli_error("%s: -o '%s' writes data, not a figure: use --plot "
                      "'%s' (and -o for a .txt, .csv or .json file)",
                      cmd, out, out);
        else
            cli_error("%s: -o '%s': %s draws no figures (write a .txt, .csv "
                      "or .json file)",
                      cmd, out, cmd);
        return -1;
    }
    cli_format from_ext = CLI_FMT_DEFAULT;
    for (size_t i = 0; i < NFORMATS; i++)
        if (strcasecmp(ext, format_names[i].ext) == 0)
            from_ext = format_names[i].fmt;
    if (from_ext != CLI_FMT_DEFAULT && !(allowed & from_ext)) {
        cli_error("%s: -o '%s': %s does not write %s files", cmd, out, cmd,
                  format_name(from_ext));
        return -1;
    }
    if (from_ext != CLI_FMT_DEFAULT && *fmt != CLI_FMT_DEFAULT &&
        *fmt != from_ext) {
        cli_error("%s: --format %s contradicts -o '%s' (a %s file): give "
                  "one of them",
                  cmd, format_name(*fmt), out, format_name(from_ext));
        return -1;
    }
    /* An unknown or no extension (out.dat, results) keeps --format, or the
     * terminal's table as without -o. */
    if (*fmt == CLI_FMT_DEFAULT)
        *fmt = from_ext != CLI_FMT_DEFAULT ? from_ext : CLI_FMT_TABLE;
    return 0;
}

int cli_bc_kind_option(const cli_opt *o, const char *cmd, const char *text)
{
    static const char *const kinds[] = {"clamped", "pinned", "spring", NULL};
    int k = cli_word(text, kinds); /* in slew_bc_kind's order */
    if (k < 0)
        return cli_error("%s: --bc: unknown condition '%s' (expected "
                         "clamped|pinned|spring)",
                         cmd, text);
    *(slew_bc_kind *)o->target = (slew_bc_kind)k;
    return 0;
}

int cli_bc_seen(const cli_opt *opts)
{
    return cli_seen(opts, "bc") || cli_seen(opts, "ratio") ||
           cli_seen(opts, "hub-inertia") || cli_seen(opts, "tip-mass") ||
           cli_seen(opts, "tip-inertia") || cli_seen(opts, "tip-offset");
}

int cli_bc_finish(const char *cmd, const slew_bc *bc, const cli_opt *opts)
{
    int ratio = cli_seen(opts, "ratio");
    if (bc->kind != SLEW_BC_SPRING && (ratio || cli_seen(opts, "hub-inertia")))
        return cli_error("%s: --%s applies to --bc spring only", cmd,
                         ratio ? "ratio" : "hub-inertia");
    slew_status st = slew_bc_check(bc);
    if (st == SLEW_ERR_RANGE) {
        /* The options' own ranges hold: only the ratio's bound is left. */
        return cli_error("%s: --ratio must be 0 or at least %g (1e-300 "
                         "(1 + hub inertia + tip mass (1 + tip offset)^2 + "
                         "tip inertia))",
                         cmd, slew_bc_ratio_min(bc));
    }
    if (st != SLEW_OK)
        return cli_fail(st, "%s: bad hub condition", cmd);
    return 0;
}

int cli_system_operand(int argc, char **argv, const char **path)
{
    *path = NULL;
    for (; optind < argc; optind++) {
        if (*path) {
            cli_error("%s: more than one SYSTEM file ('%s', '%s')", argv[0],
                      *path, argv[optind]);
            return -1;
        }
        *path = argv[optind];
    }
    return 0;
}

int cli_load_system(const char *path, slew_system *sys)
{
    if (!path) {
        slew_system_default(sys);
        return 0;
    }
    if (cli_claim(NULL, "SYSTEM", path) != 0)
        return -1;
    char msg[512];
    slew_status st = slew_system_load(path, sys, msg, sizeof msg);
    if (st != SLEW_OK) {
        cli_error("%s", msg);
        return -1;
    }
    return 0;
}

int cli_load_system_plotted(const char *plot, const char *path,
                            slew_system *sys)
{
    if (plot && cli_plot_check(plot) != 0)
        return -1;
    return cli_load_system(path, sys);
}

/* The library's format for a CLI format (table for anything else). */
static slew_format cli_slew_format(cli_format fmt)
{
    return fmt == CLI_FMT_JSON  ? SLEW_FORMAT_JSON
           : fmt == CLI_FMT_CSV ? SLEW_FORMAT_CSV
                                : SLEW_FORMAT_TABLE;
}

int cli_write(const char *out, cli_writer write, const void *result,
              cli_format fmt, const char *cmd)
{
    cli_file f;
    if (cli_file_open(&f, out) != 0)
        return CLI_EXIT_FAIL;
    slew_status st = write(f.fp, result, cli_slew_format(fmt));
    if (st == SLEW_OK || st == SLEW_ERR_IO) /* close names the I/O error */
        return cli_file_close(&f) == 0 && st == SLEW_OK ? CLI_EXIT_OK
                                                        : CLI_EXIT_FAIL;
    cli_file_discard(&f);
    cli_error("%s: cannot build the output: %s", cmd, slew_status_str(st));
    return CLI_EXIT_FAIL;
}

int cli_write_plot(const char *out, cli_writer write, const char *plot,
                   cli_plot_draw draw, const void *result, cli_format fmt,
                   const char *cmd)
{
    /* the figure first: when gnuplot fails, nothing has reached stdout */
    if (plot && cli_plot_with(plot, draw, result) != 0)
        return CLI_EXIT_FAIL;
    return cli_write(out, write, result, fmt, cmd);
}

int cli_analysis_fail(const char *cmd, slew_status st,
                      const slew_detail *detail)
{
    cli_error("%s: %s", cmd,
              detail && detail->text[0] ? detail->text : slew_status_str(st));
    return st == SLEW_ERR_ARG ? CLI_EXIT_USAGE : CLI_EXIT_FAIL;
}

void cli_progress(const char *what, double frac)
{
    static int tty = -1;
    if (tty < 0)
        tty = isatty(STDERR_FILENO);
    if (!tty)
        return;
    if (frac >= 1.0)
        fprintf(stderr, "\r%s: done      \n", what);
    else
        fprintf(stderr, "\r%s: %3.0f%%", what, 100.0 * frac);
    fflush(stderr);
}

static void progress_of_settings(double fraction, void *what)
{
    cli_progress((const char *)what, fraction);
}

void cli_progress_attach(slew_analysis_settings *set, const char *what)
{
    set->progress = progress_of_settings;
    set->progress_ctx = (void *)what;
}
