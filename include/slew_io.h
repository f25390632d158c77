/**
 * @file slew_io.h
 * @brief libslew_io: the files of slew (system INI files read with
 *        libinih, MATLAB v5 files written with libmatio, the writers of
 *        slew_analysis.h, output files and directories that never lose a
 *        user's file, the report's Markdown, gnuplot scripts and the
 *        figures gnuplot draws from them).
 *
 * A separate library (pkg-config `slew_io`, CMake `slew::slew_io`) so that
 * a program that only needs the numerics of slew.h links neither inih nor
 * matio. It links libslew; the conventions of slew.h hold here too.
 */
#ifndef SLEW_IO_H
#define SLEW_IO_H

#include <stddef.h>
#include <stdio.h>

#include "slew.h"
#include "slew_analysis.h"
#include "slew_fit.h"
#include "slew_nlsim.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * The number grammar of every number a user gives slew (system files and
 * command-line options): the whole text is [+-]D[.D][(e|E)[+-]D], D a run of
 * decimal digits (one may be empty around the point, not both), as in
 * "1", "-2.5", ".5", "3.", "1e-3". No spaces, hex, inf, nan or trailing
 * text. SLEW_OK and *out (finite; an underflow gives a tiny value or 0, and
 * -0 gives 0); SLEW_ERR_PARSE for any other text, SLEW_ERR_RANGE when the
 * value overflows (1e999), SLEW_ERR_ARG for NULL. *out is untouched on
 * failure.
 */
slew_status slew_number_parse(const char *text, double *out);

/**
 * Reads a system INI file (sections [beam] [motor] [gear] [hub] [servo],
 * SI units, `#` and `;` comments; see the README). Required: [beam] length,
 * EI (or E and I), rho (or density and area); [motor] Kt, Kb, Ra, Im;
 * [servo] Kp. Optional keys default to absent: [motor] cv = 0, [gear]
 * ratio = 1, [hub] inertia = 0, [servo] Kv = 0. Unknown sections or keys,
 * duplicates, non-numeric or non-physical values are errors. On failure
 * returns SLEW_ERR_PARSE / SLEW_ERR_IO / SLEW_ERR_ARG, leaves *sys untouched
 * and writes one line "FILE:LINE: [section] key: problem" into msg (LINE is
 * the section header's for a missing key, absent if there is none).
 */
slew_status slew_system_load(const char *path, slew_system *sys, char *msg,
                             size_t msglen);

/** The same for the len bytes at text (need not end in a NUL; a NUL byte
 *  inside is an error, as in a file), read exactly as slew_system_load
 *  reads a file; name stands for FILE in the message. */
slew_status slew_system_parse(const char *text, size_t len, const char *name,
                              slew_system *sys, char *msg, size_t msglen);

/** Writes a model to a MATLAB v5 file with libmatio, through a temporary
 *  file renamed into place, under the names of slew_write_model: model,
 *  modes, M, Dmp, K, F (second-order form), A, B, C, D (state space:
 *  ss(S.A, S.B, S.C, S.D) in MATLAB/Octave), outputs, states. */
slew_status slew_model_write_mat(const slew_model *m, const char *path);

/* ------------------------------------------------------------------------ */
/** @name Output files                                                       */
/* ------------------------------------------------------------------------ */

/**
 * An output file written so that a user's file is never lost: opened by
 * slew_outfile_open (or _open_named), then slew_outfile_commit to put the
 * complete output in place, or slew_outfile_abort to leave the target as
 * it was. What happens to each kind of target:
 *  - NULL or "-": standard output, written directly;
 *  - a new or regular file, or a symbolic link to one: the output goes to a
 *    temporary beside the real file (links resolved: a link stays a link),
 *    which on commit gets the old file's mode (and owner, as root) and is
 *    renamed over it, atomically;
 *  - a file with several hard links: the temporary is copied into its
 *    inode on commit (every link sees the new content; space is reserved
 *    first, so a full disk fails before the old content is touched);
 *  - a character device or FIFO (/dev/null, /dev/stdout, a terminal):
 *    written through;
 *  - a directory, block device, socket or read-only file: refused.
 * Temporaries are removed by exit() and on SIGINT, SIGTERM and SIGHUP: the
 * first open installs handlers for those signals (not for one the process
 * ignores) that remove them and _exit with 128 + the signal.
 * Failures return NULL or SLEW_ERR_IO with one line in msg (when msglen >
 * 0; "cannot write 'FILE': why", without a program's prefix).
 */
typedef struct slew_outfile slew_outfile;

/** Opens path for writing as described above: the stream to write (stdout
 *  for NULL or "-"), *out to commit or abort; NULL on failure. The stream
 *  belongs to *out: commit or abort closes it. */
FILE *slew_outfile_open(const char *path, slew_outfile **out, char *msg,
                        size_t msglen);

/** For slew_outfile_open_named: a device or FIFO target is written by the
 *  writer itself under its own name (gnuplot's `set output`), instead of
 *  through a temporary in $TMPDIR copied in on commit. */
#define SLEW_OUTFILE_DEVICE_BY_NAME 1u

/** The same for a writer that opens files by name (libmatio, gnuplot): the
 *  name it must write (the temporary, which suffix ends: keep the
 *  extension, ".png"), or NULL on failure. The writer may replace that file
 *  (rename over it): commit gives the result the target's permissions. */
const char *slew_outfile_open_named(const char *path, const char *suffix,
                                    unsigned flags, slew_outfile **out,
                                    char *msg, size_t msglen);

/** Whether f writes straight through to its target (standard output, a
 *  device or FIFO): nothing is left to check in a temporary. */
int slew_outfile_direct(const slew_outfile *f);

/** Flushes and closes the stream, checks for write errors and puts the
 *  output in place; releases f. On failure the target is untouched. */
slew_status slew_outfile_commit(slew_outfile *f, char *msg, size_t msglen);

/** Abandons the output: closes the stream, removes the temporary, releases
 *  f (NULL is fine). */
void slew_outfile_abort(slew_outfile *f);

/** 1 when the names a and b write the same file (the same device and inode
 *  for existing files, the same canonical name, links followed, for new
 *  ones), so that a program can refuse two outputs that would overwrite
 *  each other, or an output that names its input. 0 otherwise, and always
 *  for a character device (writing twice there loses nothing) or a name
 *  that cannot be resolved (opening it will say why). */
int slew_file_same(const char *a, const char *b);

/**
 * An output directory of several files (slew report's), replaced as a
 * whole and only when that is safe. Its files are written into a
 * temporary sibling DIR.tmp-XXXXXX (slew_outdir_tmp; with slew_outfile_*,
 * flat: no subdirectories), which commit swaps into DIR's place, so a
 * failure never leaves half of it nor destroys the previous one. DIR is
 * replaced only when it is absent, empty, or an earlier output directory:
 * it holds exactly the files its manifest `.slew-report` (written by
 * commit, last) lists, at the sizes listed; anything else is refused (a
 * mistyped -o $HOME must not wipe a directory). A symbolic link DIR stays
 * a link: the files go where it points. The temporary directory is removed
 * on the signals of the output files.
 */
typedef struct slew_outdir slew_outdir;

/** Checks DIR (trailing slashes ignored), creates its parents and the
 *  temporary directory; NULL after one line in msg. */
slew_outdir *slew_outdir_open(const char *dir, char *msg, size_t msglen);

/** The temporary directory to write the files into (NULL for NULL). */
const char *slew_outdir_tmp(const slew_outdir *d);

/** A message in msg[0..len-1] that names the temporary directory names the
 *  directory instead (as given, without a trailing slash): what a user
 *  reads never points at the temporary. */
void slew_outdir_untmp(const slew_outdir *d, char *msg, size_t len);

/** Writes the manifest, publishes the files with the usual permissions
 *  (the umask's) and swaps the directory into place (atomically where the
 *  file system can exchange two names), then removes the earlier one;
 *  releases d. On failure the temporary directory is removed and DIR left
 *  as it was. SLEW_OK may still leave one line in msg: an earlier
 *  directory that could not be removed entirely (something appeared in
 *  it). */
slew_status slew_outdir_commit(slew_outdir *d, char *msg, size_t msglen);

/** Removes the temporary directory and its files; releases d (NULL is
 *  fine). */
void slew_outdir_abort(slew_outdir *d);

/* ------------------------------------------------------------------------ */
/** @name The report                                                         */
/* ------------------------------------------------------------------------ */

/** The data files of the eigenvalue sets, by SLEW_REPORT_EIG_* (an
 *  initializer). */
#define SLEW_REPORT_EIGEN_FILES                                                \
    {"eigen-pinned.json", "eigen-spring.json", "eigen-spring-hub.json",        \
     "eigen-clamped.json"}

/** The figures, in the order they are drawn, and their file names without
 *  the extension (SLEW_REPORT_FIGURE_NAMES, an initializer). */
enum {
    SLEW_REPORT_FIG_MODES,
    SLEW_REPORT_FIG_POLES,
    SLEW_REPORT_FIG_BODE_HUB,
    SLEW_REPORT_FIG_BODE_TIP,
    SLEW_REPORT_FIG_MANEUVER,
    SLEW_REPORT_FIG_COMPARE,
    SLEW_REPORT_FIG_MAP,
    SLEW_REPORT_FIG_LOCUS,
    SLEW_REPORT_FIG_FRICTION, /**< only for a system with friction */
    SLEW_REPORT_NFIG
};
#define SLEW_REPORT_FIGURE_NAMES                                               \
    {"modes", "poles", "bode-hub", "bode-tip", "maneuver", "compare",          \
     "compare-map", "locus", "friction-map"}

/**
 * A report as its Markdown and figures show it: the results of
 * slew_analysis_report, the figures drawn beside them, and how it was
 * made. slew_write_report turns it into Markdown, slew_write_report_data
 * writes the data file behind each part, slew_plot_report draws a figure.
 */
typedef struct {
    /* How it was made. */
    const char *system_path; /**< the SYSTEM file, NULL: the built-in one */
    const char *dir;         /**< the directory, as named by the user */
    int argc;                /**< the command line quoted in the heading */
    char *const *argv;
    const char *fig_ext;       /**< ".svg" or ".png" */
    const char *measured_path; /**< the measured response's file */
    slew_report_results *res;  /**< what it shows (the caller's) */
    /* Figures (fig[k].ok: drawn, as SLEW_REPORT_FIGURE_NAMES[k] fig_ext). */
    slew_report_part fig[SLEW_REPORT_NFIG];
    double pole_floor; /**< zeta of the pole map's bottom line, 0: none */
    /* Parts that failed: how many, and the first in one line. */
    size_t nwarn;
    char first_warn[400];
} slew_report;

/**
 * Writes the data file of every part of r->res that is there into the
 * temporary directory of d, as JSON (the slew_write_* writers, as `slew
 * poles/bode/compare/step/... --format json` print them; each file atomic,
 * slew_outfile): poles-MODEL.json, poles-exact.json,
 * SLEW_REPORT_EIGEN_FILES, modes.json, bode-hub.json, bode-tip.json,
 * compare.json, compare-map.json, step.json, locus.json and
 * friction-map.json. A file that cannot be written fails its part (why
 * names the file in d's directory, not the temporary one) and frees its
 * result. Counts every failed part of r->res (computed or written) into
 * r->nwarn, the first as "WHAT: why" in r->first_warn. SLEW_OK, or
 * SLEW_ERR_ARG for NULL.
 */
slew_status slew_write_report_data(slew_report *r, slew_outdir *d);

/** Counts the figures of r not drawn (fig[k].ok 0; the friction map's
 *  only for a system with friction) into r->nwarn after its parts, as
 *  "NAME figure: why". */
void slew_report_count_figures(slew_report *r);

/** Writes r's Markdown (slew_write_report) into d as report.md, atomic as
 *  the data files. SLEW_OK, or SLEW_ERR_IO with one line in msg naming the
 *  file in d's directory (SLEW_ERR_ARG for NULL). */
slew_status slew_write_report_markdown(const slew_report *r, slew_outdir *d,
                                       char *msg, size_t msglen);

/** Writes the report r as Markdown (report.md) to fp. SLEW_OK, or
 *  SLEW_ERR_IO on a write error. */
slew_status slew_write_report(FILE *fp, const slew_report *r);

/* ------------------------------------------------------------------------ */
/** @name Plots (gnuplot scripts)                                            */
/* ------------------------------------------------------------------------ */

/** Points of all the curves of one plot together: gnuplot reads a pipe
 *  slowly (a few 10^4 lines a second), so the plots thin what they draw
 *  to this, and a program should refuse a grid that must not be thinned
 *  above it. */
#define SLEW_PLOT_MAX_POINTS ((size_t)20000)

/**
 * The gnuplot commands that draw a result, with the data inline (data
 * blocks), into gnuplot's current terminal and output: the caller runs
 * gnuplot, sets both and ends the figure (slew_figures_* and
 * slew_figure_write below do all three). SLEW_OK, SLEW_ERR_IO on a write
 * error, SLEW_ERR_ARG for NULL (or a time response without samples).
 *  - slew_plot_freqresp: magnitude and phase (hz: frequencies in Hz);
 *  - slew_plot_compare: the worst pole error against the mode count;
 *  - slew_plot_map: the first-two-pole error over kL/EI;
 *  - slew_plot_time: hub angle, tip deflection and voltage (thinned);
 *  - slew_plot_report: figure SLEW_REPORT_FIG_* of a report (its data
 *    must be there), in UTF-8.
 */
slew_status slew_plot_freqresp(FILE *gp, const slew_freqresp *r, int hz);
slew_status slew_plot_compare(FILE *gp, const slew_compare *c);
slew_status slew_plot_map(FILE *gp, const slew_map *m);
slew_status slew_plot_time(FILE *gp, const slew_time_response *r);
/** The sensitivity curves of a shaper (slew shape --plot): each cancelled
 *  mode's residual vibration against the frequency error, +-30 %. */
slew_status slew_plot_shaper(FILE *gp, const slew_shaper *sh);
/** Residual tip vibration against slew time (slew shape --slew-times
 *  --plot): the unshaped cycloid and each shaper, log scale. */
slew_status slew_plot_slew_times(FILE *gp, const slew_slew_times *r);
slew_status slew_plot_report(FILE *gp, const slew_report *r, int figure);
/** The same for slew poles (the poles in the complex plane, both members
 *  of a pair), slew slope (the paper's Fig. 6), slew modes (the first 10
 *  mode shapes of a grid, nondimensional or SI) and the paper's Fig. 4
 *  (the grids of slew_analysis_fig4, modes 1..3 in three panels); the
 *  curves are thinned to SLEW_PLOT_MAX_POINTS. */
slew_status slew_plot_poles(FILE *gp, const slew_poles *p);
slew_status slew_plot_slope(FILE *gp, const slew_slope *s);
slew_status slew_plot_modes(FILE *gp, const slew_mode_grid *g);
slew_status slew_plot_fig4(FILE *gp, slew_mode_grid *const g[SLEW_FIG4_RATIOS]);
/** The s-plane of a root locus: every branch of every series as a line. */
slew_status slew_plot_locus(FILE *gp, const slew_locus *l);

/** The damping ratio of the line at the bottom of a report's pole map, on
 *  which the poles with less damping (undamped or unstable ones included)
 *  are drawn; 0 when there is none. */
double slew_report_pole_floor(const slew_report *r);

/** s as a gnuplot string ("...", with " and \ escaped). */
void slew_gnuplot_string(FILE *gp, const char *s);

/* ------------------------------------------------------------------------ */
/** @name Figures (gnuplot run into output files)                            */
/* ------------------------------------------------------------------------ */

/**
 * Figures drawn by gnuplot into files, one gnuplot process for one or
 * several figures: slew_figures_open starts gnuplot (`gnuplot` found on
 * PATH, run directly, not through a shell) on the first figure; write
 * gnuplot commands (a slew_plot_* script, data inline) to
 * slew_figures_gnuplot; slew_figures_next ends a figure and starts the
 * next one (settings start afresh: `reset`); slew_figures_close ends the
 * last one and puts the figures in place. The rules:
 *  - a figure's file ends in .svg (gnuplot's svg terminal, 900x600) or
 *    .png (pngcairo, 1200x800), nothing else (slew_figure_check);
 *  - each figure is an output file of slew_outfile_open_named: written to
 *    a temporary beside it (removed on SIGINT, SIGTERM and SIGHUP and by
 *    exit() as the output files' are, after killing a gnuplot still
 *    running, which would create it again) and put in place on close
 *    only when gnuplot finished it; a user's file is never half-written.
 *    A device or FIFO (/dev/stdout: standard output is flushed before
 *    gnuplot starts) is written by gnuplot itself;
 *  - gnuplot reads its script as a file (/dev/stdin, about 30 times
 *    faster than interactive input) and stops at the first error. Its
 *    stderr is captured, never shown: when it fails, the figures it
 *    finished before are kept (the first *drawn, in order), the others
 *    discarded, and msg gets one line naming the first figure lost with
 *    gnuplot's reason ("gnuplot could not draw 'x.svg': undefined
 *    variable: foo", without gnuplot's "line N:"); its warnings on a
 *    figure it drew (an empty range it widened) are dropped;
 *  - while any figures are open SIGPIPE is ignored (gnuplot dying early
 *    costs the figure, not the process) and restored by the last close or
 *    abort; gnuplot starts with the signal mask and SIGPIPE as they were.
 *    At most 16 sets of figures are open at once; use each from one
 *    thread.
 * Messages are one line in msg (when msglen > 0), without a program's
 * prefix, as the output files' are.
 */
typedef struct slew_figures slew_figures;

/** SLEW_OK when path names a figure (ends in .svg or .png), else
 *  SLEW_ERR_ARG and "'PATH' must end in .svg or .png": for a program that
 *  must refuse a bad figure name before writing any other output. */
slew_status slew_figure_check(const char *path, char *msg, size_t msglen);

/** Checks path, opens its output file and starts gnuplot on it; *out to
 *  draw into. SLEW_OK; SLEW_ERR_ARG for a bad name, SLEW_ERR_IO when the
 *  file cannot be written or gnuplot not run ("cannot draw 'x.svg':
 *  gnuplot is not installed (or not on PATH)"), SLEW_ERR_NOMEM; on
 *  failure *out is NULL and nothing is left behind. */
slew_status slew_figures_open(const char *path, slew_figures **out, char *msg,
                              size_t msglen);

/** The stream of gnuplot's script: the current figure's commands go
 *  there, with its terminal and output set (NULL for NULL). */
FILE *slew_figures_gnuplot(const slew_figures *f);

/** Ends the current figure and starts the next one, into path. SLEW_OK, or
 *  a failure as for slew_figures_open (the figures so far stay open:
 *  close them). */
slew_status slew_figures_next(slew_figures *f, const char *path, char *msg,
                              size_t msglen);

/** Ends the script, waits for gnuplot and puts the figures it finished in
 *  place; releases f. SLEW_OK when every figure was drawn and put in
 *  place; else SLEW_ERR_IO (SLEW_ERR_ARG for NULL) with the line for the
 *  first one lost. *drawn (may be NULL): the figures put in place, the
 *  first ones in order. */
slew_status slew_figures_close(slew_figures *f, size_t *drawn, char *msg,
                               size_t msglen);

/** Stops gnuplot and discards every figure of f; releases f (NULL is
 *  fine). */
void slew_figures_abort(slew_figures *f);

/** Draws into gp (a slew_plot_* call on arg): SLEW_OK, or SLEW_ERR_IO on
 *  a write error (gnuplot's failure then says why), or another failure. */
typedef slew_status (*slew_figure_draw)(FILE *gp, const void *arg);

/** One figure in one call: draw(gp, arg) into path. The status of
 *  slew_figures_open / _close; or draw's own failure other than
 *  SLEW_ERR_IO (a NULL result...), with "cannot draw 'PATH': why" and no
 *  figure written. E.g. a Bode plot:
 *      static slew_status bode(FILE *gp, const void *r)
 *      { return slew_plot_freqresp(gp, r, 1); }
 *      ... slew_figure_write("bode.svg", bode, res, msg, sizeof msg) */
slew_status slew_figure_write(const char *path, slew_figure_draw draw,
                              const void *arg, char *msg, size_t msglen);

#ifdef __cplusplus
}
#endif

#endif /* SLEW_IO_H */
