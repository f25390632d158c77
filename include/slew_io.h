/**
 * @file slew_io.h
 * @brief libslew_io: the file formats of slew (system INI files read with
 *        libinih, MATLAB v5 files written with libmatio).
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

/** The temporary directory to write the files into. */
const char *slew_outdir_tmp(const slew_outdir *d);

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

#ifdef __cplusplus
}
#endif

#endif /* SLEW_IO_H */
