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

#ifdef __cplusplus
}
#endif

#endif /* SLEW_IO_H */
