/* Shared plumbing of the slew command-line program: strict argument
 * parsing, atomic output files, JSON, plots through gnuplot, progress.
 * No physics here: every number comes from include/slew.h. */
#ifndef SLEW_CLI_H
#define SLEW_CLI_H

#include <float.h>
#include <getopt.h>
#include <stdio.h>

#include "slew.h"
#include "slew_analysis.h"
#include "slew_io.h"

/* Exit codes: 0 success, 1 a computation or I/O failed, 2 bad usage/input. */
enum { CLI_EXIT_OK = 0, CLI_EXIT_FAIL = 1, CLI_EXIT_USAGE = 2 };

/* The whole program (main.c): argv[1] names the subcommand. */
int slew_main(int argc, char **argv);

/* Subcommands (one file each in cli/). argv[0] is the subcommand name. */
int cmd_eigen(int argc, char **argv);
int cmd_table2(int argc, char **argv);
int cmd_modes(int argc, char **argv);
int cmd_slope(int argc, char **argv);
/* bench eigen|step|locus|sim: argv[1] names the workload. */
int cmd_bench(int argc, char **argv);
int cmd_info(int argc, char **argv);
int cmd_model(int argc, char **argv);
int cmd_poles(int argc, char **argv);
int cmd_bode(int argc, char **argv);
int cmd_compare(int argc, char **argv);
int cmd_step(int argc, char **argv);
int cmd_report(int argc, char **argv);
int cmd_sweep(int argc, char **argv);
int cmd_locus(int argc, char **argv);
int cmd_shape(int argc, char **argv);
int cmd_sweep_merge(int argc, char **argv);
int cmd_fit(int argc, char **argv);
int cmd_sim(int argc, char **argv);
int cmd_friction_map(int argc, char **argv);

/* One line "slew: <message>" on stderr; returns CLI_EXIT_USAGE. */
int cli_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/* While buf is set (not NULL), the first message of cli_error and
 * cli_fail goes into buf[0..len-1] (without "slew: ") instead of stderr,
 * and later ones are dropped: for a command that reports a failed part
 * in its own words (the report). NULL restores stderr. */
void cli_errors_keep(char *buf, size_t len);
/* The same with the status text appended; returns CLI_EXIT_FAIL. */
int cli_fail(slew_status st, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/* Declarative options: a subcommand lists its options in a table, one
 * cli_opt row each (the last row {0}), and cli_parse parses argv against
 * it (getopt_long's tables are built from it; SYSTEM operands may come
 * anywhere and stay in argv[optind..]). -h/--help is implicit: it prints
 * help. Each row names the long option (NULL: short only), its short
 * letter (0: long only) and what its value becomes in *target:
 *   CLI_OPT_FLAG     no value; int 1
 *   CLI_OPT_SIZE     size_t in [lo, hi] (cli_size)
 *   CLI_OPT_DOUBLE   double in [lo, hi] with flags (cli_double)
 *   CLI_OPT_STRING   const char *, the text itself
 *   CLI_OPT_DOUBLES  double *, malloc'ed (cli_double_list; the count in
 *                    *count, at most max items); a repeat replaces it
 *   CLI_OPT_MODELS   slew_model_kind[max] (--model LIST), count *count
 *   CLI_OPT_CHOICES  slew_model_choice[max] (cli_model_choices)
 *   CLI_OPT_PROFILE  slew_profile_kind; "free" only with CLI_PROFILE_FREE
 *   CLI_OPT_FORMAT   cli_format of --format, one of flags' formats
 *   CLI_OPT_OUTPUT   const char *, claimed as "-o" (cli_claim)
 *   CLI_OPT_PLOT     const char *, claimed as "--plot"
 *   CLI_OPT_CUSTOM   parse(row, cmd, text): 0, or -1 after one line
 * Every row counts in `seen` how often it was given (cli_seen), for the
 * checks of combinations after parsing. CLI_OPT_TAKEN: parsing done;
 * CLI_OPT_HELP: help printed (exit 0); CLI_OPT_BAD: one line printed
 * (exit 2), and every CLI_OPT_DOUBLES list freed and set to NULL.
 * A successful parse leaves the lists to the caller to free. Starts the
 * command's output claims afresh (cli_claims_reset). At most 40 rows. */
typedef enum {
    CLI_OPT_FLAG = 1,
    CLI_OPT_SIZE,
    CLI_OPT_DOUBLE,
    CLI_OPT_STRING,
    CLI_OPT_DOUBLES,
    CLI_OPT_MODELS,
    CLI_OPT_CHOICES,
    CLI_OPT_PROFILE,
    CLI_OPT_FORMAT,
    CLI_OPT_OUTPUT,
    CLI_OPT_PLOT,
    CLI_OPT_CUSTOM
} cli_opt_kind;
/* beside CLI_ALLOW_INF, CLI_LO_OPEN; RELEASE: for cli_profile */
enum { CLI_PROFILE_FREE = 4, CLI_PROFILE_RELEASE = 8 };
typedef struct cli_opt {
    const char *name;
    int letter;
    cli_opt_kind kind;
    void *target;
    double lo, hi;  /* SIZE, DOUBLE, DOUBLES: the range */
    unsigned flags; /* DOUBLE(S): CLI_ALLOW_INF, CLI_LO_OPEN; FORMAT: the
                       formats; PROFILE: CLI_PROFILE_FREE */
    size_t max;     /* DOUBLES, MODELS, CHOICES: at most max items ... */
    size_t *count;  /* ... their number */
    int (*parse)(const struct cli_opt *o, const char *cmd, const char *text);
    int seen;
} cli_opt;
enum { CLI_OPT_TAKEN = 0, CLI_OPT_HELP = 1, CLI_OPT_BAD = 2 };
/* Exit code for a cli_parse result other than CLI_OPT_TAKEN. */
#define CLI_OPT_EXIT(r) ((r) == CLI_OPT_HELP ? CLI_EXIT_OK : CLI_EXIT_USAGE)
int cli_parse(int argc, char **argv, cli_opt *opts, const char *help);
/* The index of text in words (NULL-terminated), or -1: the word of a
 * closed list, e.g. an enum's names in its order. */
int cli_word(const char *text, const char *const *words);
/* How often the option `name` (its long name) was given. */
int cli_seen(const cli_opt *opts, const char *name);
/* Rows of the common kinds (letter: the short option, 0 for none; the
 * designated tail keeps -Wmissing-field-initializers quiet), and of the
 * common options --format F, -o/--output FILE and --plot FILE. E.g.
 *   cli_opt opts[] = {CLI_SIZE("modes", 'n', &modes, 1, 100),
 *                     CLI_OPT_FMT(&fmt, CLI_FMTS_TEXT, 0),
 *                     CLI_OPT_OUT(&out), {0}};
 *   int r = cli_parse(argc, argv, opts, help);
 *   if (r != CLI_OPT_TAKEN)
 *       return CLI_OPT_EXIT(r); */
#define CLI_FLAG(name, letter, target) \
    {(name), (letter), CLI_OPT_FLAG, (target), .lo = 0}
#define CLI_SIZE(name, letter, target, lo_, hi_) \
    {(name), (letter), CLI_OPT_SIZE, (target), .lo = (lo_), .hi = (hi_)}
#define CLI_DOUBLE(name, letter, target, lo_, hi_, flags_)               \
    {(name), (letter), CLI_OPT_DOUBLE, (target), .lo = (lo_), .hi = (hi_), \
     .flags = (flags_)}
#define CLI_STRING(name, letter, target) \
    {(name), (letter), CLI_OPT_STRING, (target), .lo = 0}
#define CLI_CUSTOM(name, letter, target, fn) \
    {(name), (letter), CLI_OPT_CUSTOM, (target), .parse = (fn)}
#define CLI_OPT_FMT(fmt, formats, letter) \
    {"format", (letter), CLI_OPT_FORMAT, (fmt), .flags = (formats)}
#define CLI_OPT_OUT(out) {"output", 'o', CLI_OPT_OUTPUT, (out), .lo = 0}
#define CLI_OPT_PLOTFILE(plot, letter) \
    {"plot", (letter), CLI_OPT_PLOT, (plot), .lo = 0}

/* Strict numbers: the whole text must be a number of slew_number_parse's
 * grammar (the system file's), or the word inf where CLI_ALLOW_INF allows
 * it; in [lo, hi] (lo excluded with CLI_LO_OPEN). cli_size takes decimal
 * digits only (an optional leading +). Prints the error and returns -1 on
 * failure. */
enum { CLI_ALLOW_INF = 1, CLI_LO_OPEN = 2 };
int cli_double(const char *opt, const char *text, double lo, double hi,
               unsigned flags, double *out);
int cli_size(const char *opt, const char *text, size_t lo, size_t hi,
             size_t *out);
/* Comma-separated list of doubles (each as cli_double); *out malloc'ed. */
int cli_double_list(const char *opt, const char *text, double lo, double hi,
                    unsigned flags, double **out, size_t *n);

/* A --profile value (opt: its name for messages) into *kind: a name of
 * slew_profile_parse, "free" only with CLI_PROFILE_FREE in flags; with
 * CLI_PROFILE_RELEASE the word release too, returning 1 (*kind untouched).
 * 0 or 1, or -1 after one line naming the words taken. */
int cli_profile(const char *opt, const char *text, unsigned flags,
                slew_profile_kind *kind);

/* --model LIST of models that may name the exact solution ("exact"): at
 * most max into c[0..*n-1]. 0, or -1 after one line. */
int cli_model_choices(const char *text, size_t max, slew_model_choice *c,
                      size_t *n);

typedef enum {
    CLI_FMT_DEFAULT = 0, /* no --format: from -o's extension, else table */
    CLI_FMT_TABLE = 1,
    CLI_FMT_CSV = 2,
    CLI_FMT_JSON = 4,
    CLI_FMT_MAT = 8
} cli_format;
/* The formats of every data-printing subcommand. */
#define CLI_FMTS_TEXT (CLI_FMT_TABLE | CLI_FMT_CSV | CLI_FMT_JSON)

/* After option parsing, with fmt starting as CLI_FMT_DEFAULT: settles the
 * format from --format and the extension of -o FILE (case-insensitive):
 * .txt table, .csv, .json, .mat. No --format: the extension's format, or
 * table for no or an unknown extension (-o out.dat is a table). Refused,
 * one line and -1: an extension naming another format than --format, a
 * format the command does not write (.mat outside `model`), and .svg/.png
 * (figures come from --plot FILE; has_plot says whether cmd has it). */
int cli_format_resolve(const char *cmd, cli_format *fmt, const char *out,
                       unsigned allowed, int has_plot);

/* The hub-condition and tip-payload options of the beam subcommands:
 * --bc (clamped|pinned|spring), --ratio (kL/EI, 0..inf: only the word inf
 * means a clamp), --hub-inertia (j), and the nondimensional payload
 * --tip-mass (MU), --tip-inertia (IOTA), --tip-offset (C), for every hub
 * kind: CLI_BC_OPTS(&bc) are their rows (long names only). */
int cli_bc_kind_option(const cli_opt *o, const char *cmd, const char *text);
#define CLI_BC_OPTS(bc)                                                     \
    CLI_CUSTOM("bc", 0, &(bc)->kind, cli_bc_kind_option),                   \
        CLI_DOUBLE("ratio", 0, &(bc)->ratio, 0.0, DBL_MAX, CLI_ALLOW_INF),  \
        CLI_DOUBLE("hub-inertia", 0, &(bc)->hub_inertia, 0.0,               \
                   SLEW_HUB_INERTIA_MAX, 0),                                \
        CLI_DOUBLE("tip-mass", 0, &(bc)->tip_mass, 0.0,                     \
                   SLEW_HUB_INERTIA_MAX, 0),                                \
        CLI_DOUBLE("tip-inertia", 0, &(bc)->tip_inertia, 0.0,               \
                   SLEW_HUB_INERTIA_MAX, 0),                                \
        CLI_DOUBLE("tip-offset", 0, &(bc)->tip_offset, -1.0,                \
                   SLEW_TIP_OFFSET_MAX, CLI_LO_OPEN)
#define CLI_BC_HELP                                                          \
    "  --tip-mass MU         tip payload mass m / (rho L), 0..1e12 (default 0)\n" \
    "  --tip-inertia IOTA    payload's rotary inertia about its centre,\n"      \
    "                        J_p / (rho L^3), 0..1e12 (default 0)\n"            \
    "  --tip-offset C        payload centre beyond the tip, c / L, -1 < C <= 10\n" \
    "                        (default 0)\n"
/* Whether any of them was given. */
int cli_bc_seen(const cli_opt *opts);
/* After parsing: refuses --ratio or --hub-inertia without --bc spring, and
 * a condition slew_bc_check refuses. 0, or the exit code after one line. */
int cli_bc_finish(const char *cmd, const slew_bc *bc, const cli_opt *opts);

/* The optional SYSTEM operand left after option parsing into *path (NULL
 * when there is none). More than one: one error line and -1. */
int cli_system_operand(int argc, char **argv, const char **path);
/* cli_parse of a command (rows for --format and -o required), then
 * cli_format_resolve (has_plot: a CLI_OPT_PLOT row is there) and
 * cli_system_operand into *path (path NULL: no operand is taken):
 * cli_parse's result, CLI_OPT_BAD after one line (the lists freed) when
 * one of them refuses. */
int cli_parse_command(int argc, char **argv, cli_opt *opts, const char *help,
                      const char **path);

/* Loads SYSTEM (a path) or the embedded default when path is NULL. Prints
 * the error and returns -1 on failure. */
int cli_load_system(const char *path, slew_system *sys);
/* cli_load_system after refusing a bad --plot FILE (cli_plot_check; plot
 * NULL: none), so that a command refuses it before any work or output. */
int cli_load_system_plotted(const char *plot, const char *path,
                            slew_system *sys);

/* Output files (cli/output.c): slew_outfile_* of libslew_io (its rules
 * are in slew_io.h and README.md, "Output files"), with the message of a
 * failure printed as one line. path NULL or "-" is stdout. */
typedef struct {
    FILE *fp;
    const char *path; /* the name given, for messages; NULL for stdout */
    slew_outfile *o;
} cli_file;
int cli_file_open(cli_file *f, const char *path);
/* Flushes, checks for write errors, puts the output in place. 0 on
 * success, else prints and returns -1 (the target is left untouched). */
int cli_file_close(cli_file *f);
/* Abandons the output: removes the temporary file. */
void cli_file_discard(cli_file *f);
/* For a writer that takes a file name (the MAT writer): *tmp is the name
 * to write (it may be replaced by rename), then cli_file_close or
 * cli_file_discard as above; f->fp stays NULL. */
int cli_file_open_named(cli_file *f, const char *path, const char **tmp);

/* A library writer (slew_write_*) behind a common signature. */
typedef slew_status (*cli_writer)(FILE *fp, const void *result,
                                  slew_format fmt);
/* Writes result with write into out (path, NULL or "-" for stdout) as
 * cli_file_open does, in fmt: on success the file is put in place; on a
 * failure it is discarded, after one line naming cmd (SLEW_ERR_RANGE: a
 * non-finite number). CLI_EXIT_OK or CLI_EXIT_FAIL. */
int cli_write(const char *out, cli_writer write, const void *result,
              cli_format fmt, const char *cmd);
/* Defines name, the cli_writer of the library writer `writer` of results
 * of type T (slew_status writer(FILE *, const T *, slew_format)):
 *   CLI_WRITER(write_poles, slew_write_poles, slew_poles)
 * at file scope, without a semicolon. CLI_DRAW likewise defines the
 * cli_plot_draw of a slew_plot_* function. */
#define CLI_WRITER(name, writer, T)                                   \
    static slew_status name(FILE *fp, const void *r, slew_format fmt) \
    {                                                                 \
        return writer(fp, (const T *)r, fmt);                         \
    }
#define CLI_DRAW(name, plot, T)                        \
    static slew_status name(FILE *gp, const void *r)   \
    {                                                  \
        return plot(gp, (const T *)r);                 \
    }
/* One line "slew: <cmd>: <detail>" (or the status text) for a failed
 * compute; returns CLI_EXIT_USAGE for SLEW_ERR_ARG (the input was wrong),
 * CLI_EXIT_FAIL otherwise. */
int cli_analysis_fail(const char *cmd, slew_status st,
                      const slew_detail *detail);

/* Two outputs of one command naming the same file, or an output naming
 * the input, are refused before anything is written. cli_parse claims the
 * value of every CLI_OPT_OUTPUT and CLI_OPT_PLOT option, cli_load_system
 * the SYSTEM file; a claim naming the same file as an earlier one of
 * another role prints one line and returns -1 (same device and inode for
 * existing files, same canonical name otherwise; character devices are
 * never in conflict). cmd names the command in the message (NULL: the one
 * of the previous claim). cli_parse starts a new command's claims. */
int cli_claim(const char *cmd, const char *role, const char *path);
void cli_claims_reset(void);


/* Plots through gnuplot into FILE (.svg or .png): the figures of
 * libslew_io (slew_figures_*, whose rules slew_io.h gives), each message
 * printed as one line. Write gnuplot commands (and $data << EOD blocks) to
 * p->gp after cli_plot_open; cli_plot_close finishes and puts the figure in
 * place. */
typedef struct {
    FILE *gp;
    slew_figures *figs;
    size_t drawn; /* after cli_plot_close: figures put in place */
} cli_plot;
int cli_plot_open(cli_plot *p, const char *path);
/* Ends the current figure and starts the next one, FILE, in the same
 * gnuplot (one process for many figures; settings start afresh). 0, or -1
 * after one line (the figures so far stay open: close them). On
 * cli_plot_close the figures gnuplot finished before a failure are put in
 * place (the first `drawn`, in order), the others discarded; the one
 * error line names the first figure lost. */
int cli_plot_next(cli_plot *p, const char *path);
/* The check cli_plot_open makes first (.svg or .png), for commands that
 * must refuse a bad --plot before writing any other output. 0 or -1. */
int cli_plot_check(const char *path);
int cli_plot_close(cli_plot *p);
/* A library plot into FILE (.svg or .png): draw(gp, result), a slew_plot_*
 * script behind a common signature (CLI_DRAW). 0, or -1 after one line. */
typedef slew_figure_draw cli_plot_draw;
int cli_plot_with(const char *path, cli_plot_draw draw, const void *result);
/* cli_plot_with draw into plot (when set), then, when the figure was
 * drawn, cli_write of result: as every command with --plot does, so that
 * a failed figure leaves no data on stdout. CLI_EXIT_OK or CLI_EXIT_FAIL. */
int cli_write_plot(const char *out, cli_writer write, const char *plot,
                   cli_plot_draw draw, const void *result, cli_format fmt,
                   const char *cmd);

/* Progress on stderr, only when stderr is a terminal. frac in [0,1];
 * frac >= 1 ends the line. */
void cli_progress(const char *what, double frac);
/* The same from a library compute: sets set->progress to cli_progress
 * with what (a string that outlives the compute). */
void cli_progress_attach(slew_analysis_settings *set, const char *what);

/* Shared help text fragments. */
#define CLI_FORMAT_HELP                                                        \
    "  --format table|csv|json   output format (default: from -o FILE's\n"      \
    "                            .txt, .csv or .json, else table)\n"
#define CLI_OUTPUT_HELP \
    "  -o, --output FILE   write to FILE instead of standard output\n"
#define CLI_DATA_OUTPUT_HELP \
    "  -o, --output FILE   write the data to FILE instead of standard output\n"

/* --shaper NAME and --modes-to-cancel LIST (cli/cmd_shape.c, shared with
 * slew step and slew sim): rows with targets slew_shaper_kind and
 * size_t[SLEW_SHAPER_MAX_MODES] (count: size_t). */
int cli_shaper_option(const cli_opt *o, const char *cmd, const char *text);
int cli_modes_option(const cli_opt *o, const char *cmd, const char *text);
/* After cli_parse of CLI_SHAPER_OPTS rows, with sys loaded: *out = NULL
 * without --shaper, else sh designed on sys's exact poles and *out = sh.
 * 0, or an exit code after one line (--modes-to-cancel without --shaper,
 * a design that fails). */
int cli_shaper_design(const cli_opt *opts, const char *cmd,
                      const slew_system *sys, slew_shaper_kind kind,
                      const size_t *cancel, size_t ncancel, slew_shaper *sh,
                      const slew_shaper **out);
#define CLI_SHAPER_OPTS(kind, modes, nmodes, letter_s, letter_c)             \
    CLI_CUSTOM("shaper", (letter_s), (kind), cli_shaper_option),             \
        {"modes-to-cancel", (letter_c), CLI_OPT_CUSTOM, (modes),            \
         .count = (nmodes), .parse = cli_modes_option}

#endif
