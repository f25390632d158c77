/* Shared by the output files (src/io/outfile.c) and the output directory
 * (src/io/outdir.c): the temporaries removed on a signal, and names. */
#ifndef SLEW_OUTFILE_INTERNAL_H
#define SLEW_OUTFILE_INTERNAL_H

#include <signal.h>
#include <stddef.h>
#include <sys/types.h>

/* "..." into msg[0..msglen-1] (NULL or 0: nothing); returns -1. */
int slew_msg_(char *msg, size_t msglen, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* malloc'ed printf; NULL when out of memory. */
char *slew_asprintf_(const char *fmt, ...)
    __attribute__((format(printf, 1, 2)));

/* Holds the cleanup signals back (SIGINT, SIGTERM, SIGHUP; installing the
 * handlers that remove the temporaries the first time) and lets them in
 * again, around a step that must not be cut in two such as a rename into
 * place. */
void slew_signals_hold_(sigset_t *old);
void slew_signals_release_(const sigset_t *old);

/* A temporary directory made by the caller, removed on a signal with every
 * file committed into it afterwards; forgotten once renamed or removed.
 * 0, or -1 (message in msg). */
int slew_temp_dir_add_(const char *dir, char *msg, size_t msglen);
void slew_temp_dir_forget_(const char *dir);

/* A child process that writes temporaries by name (gnuplot), recorded
 * while it runs: the cleanup (a signal, exit()) kills and reaps it before
 * it removes the temporaries, so that it cannot create one again after
 * them. Add it with the signals held, from its start; forget it once it
 * has ended but before it is reaped (waitid WNOWAIT), with the signals
 * held, so that its pid is never someone else's. 0, or -1 when MAX_CHILDREN
 * are recorded already. */
int slew_child_add_(pid_t pid);
void slew_child_forget_(pid_t pid);

/* path with its symbolic links followed (the last target need not exist)
 * and its directory made canonical: the file an output really writes.
 * malloc'ed; NULL with errno on failure. */
char *slew_real_path_(const char *path);

/* mkdir -p dir. 0, or -1 (message in msg). */
int slew_mkdirs_(const char *dir, char *msg, size_t msglen);

#endif
